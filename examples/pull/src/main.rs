//! `mopl-pull`: the whole `mopl` program (every command and flag) with the default plugins and
//! this crate's pull.

fn main() -> std::process::ExitCode {
    let mut registry = mopl_scenarios::Registry::with_defaults();
    mopl_pull::register(&mut registry).expect("`pull` is not a default plugin's name");
    mopl_scenarios::cli::main(registry)
}
