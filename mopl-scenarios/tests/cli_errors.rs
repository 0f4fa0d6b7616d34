//! Bad scenario input through the `mopl` program, beyond tests/cli.rs: every subcommand that
//! takes a scenario exits 2 with the loader's whole message on stderr (file, line, column, spec
//! path, what was expected, a suggestion) and nothing on stdout.

use std::path::PathBuf;
use std::process::{Command, Output};

use mopl_scenarios::bundled;

fn mopl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mopl"))
        .args(args)
        .output()
        .expect("the mopl binary runs")
}

/// A fresh directory under the system's temp dir, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(test: &str) -> TempDir {
        let d = std::env::temp_dir().join(format!("mopl-cli-errors-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }

    /// Writes the four-object bundled scenario with `from` replaced by `to` as `name`; its
    /// path, and the 1-based line and column of `to` (counted here, not by the library).
    fn scenario(&self, name: &str, from: &str, to: &str) -> (String, usize, usize) {
        let base = bundled::get("mobile_blocked").unwrap();
        let off = base.find(from).expect("text in the scenario");
        let text = base.replacen(from, to, 1);
        let before = &text[..off];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().unwrap().chars().count() + 1;
        let path = self.0.join(name);
        std::fs::write(&path, text).unwrap();
        (path.to_str().unwrap().to_owned(), line, col)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Exit 2, nothing on stdout, and exactly `message` (one line) on stderr.
fn assert_bad_input(o: &Output, message: &str) {
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert_eq!(o.status.code(), Some(2), "stdout:\n{out}\nstderr:\n{err}");
    assert_eq!(out, "", "errors go to stderr");
    assert_eq!(err, format!("{message}\n"));
}

#[test]
fn unknown_primitive_kind_names_the_place_and_suggests() {
    let tmp = TempDir::new("kind");
    let (p, line, col) = tmp.scenario("kind.ron", "\"push\", params", "\"pushh\", params");
    let expected = format!(
        "{p}:{line}:{col}: primitives[1].kind: unknown primitive kind `pushh`, expected \
         `pickup`, `push`, `transfer_rigid` or `transit` (did you mean `push`?)"
    );
    assert_bad_input(&mopl(&["plan", &p]), &expected);
    // bench loads the scenario the same way, before doing anything else.
    assert_bad_input(&mopl(&["bench", &p, "--runs", "1"]), &expected);
    // validate builds only the problem, which needs no primitive plugin (segments are judged
    // by their contact kinds): it goes on to the plan, here missing.
    let plan = tmp.0.join("no-plan.json");
    let missing = format!(
        "{}: cannot read the plan: No such file or directory (os error 2)",
        plan.display()
    );
    assert_bad_input(&mopl(&["validate", &p, plan.to_str().unwrap()]), &missing);
}

#[test]
fn wrong_type_deep_in_plugin_parameters() {
    let tmp = TempDir::new("type");
    let (p, line, col) = tmp.scenario("type.ron", "stand_off: 0.41", "stand_off: \"far\"");
    // The column of the value, after `stand_off: `.
    let col = col + "stand_off: ".len();
    assert_bad_input(
        &mopl(&["plan", &p, "--seed", "3"]),
        &format!(
            "{p}:{line}:{col}: primitives[1].params.stand_off: expected a number, found \
             `\"far\"`"
        ),
    );
}

#[test]
fn start_in_collision_is_bad_input_not_a_failed_plan() {
    // A scenario that parses but cannot be built is exit 2, not 1 (no plan).
    let tmp = TempDir::new("collision");
    let (p, line, col) = tmp.scenario("c.ron", "start: [1.9, 1.9]", "start: [1.3, 1.9]");
    let col = col + "start: ".len();
    assert_bad_input(
        &mopl(&["plan", &p]),
        &format!(
            "{p}:{line}:{col}: start: the start configuration is in collision: `base` and \
             `package4`"
        ),
    );
}

#[test]
fn missing_scenario_file_lists_the_bundled_ones() {
    let tmp = TempDir::new("missing");
    let p = tmp.0.join("nothing-here.ron");
    let p = p.to_str().unwrap();
    assert_bad_input(
        &mopl(&["plan", p]),
        &format!(
            "`{p}` is neither a bundled scenario nor an existing file; bundled scenarios: \
             `mobile_blocked`, `mobile_blocked_3`, `kuka_table`, `kuka_cabinet`, `meka_cleanup`, \
             `rmr_cube_1`, `rmr_cube_2`, `rmr_cube_3`, `rmr_cube_4`, `rmr_cube_5`, `rmr_cube_6`, \
             `rmr_cube_7`, `ptr_cube_2`, `panda_cage` or `iiwa_cage`"
        ),
    );
}
