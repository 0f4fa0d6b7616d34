//! The `mopl` program with the plugins mopl ships; `mopl_scenarios::cli::main` is the whole
//! program, and a plugin crate's binary is the same two lines with its own `register` call.

fn main() -> std::process::ExitCode {
    mopl_scenarios::cli::main(mopl_scenarios::Registry::with_defaults())
}
