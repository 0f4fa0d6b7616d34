//! `mopl check` through the program: goals no plan can reach are found with file, line and
//! column (and where the body in the way is declared), before `plan` runs to its timeout; the
//! robot's model is described (joints in order, held joints, pairs left out); every bundled
//! scenario checks without an error.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use mopl_scenarios::bundled;

fn mopl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mopl"))
        .args(args)
        .output()
        .expect("the mopl binary runs")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A scenario file written from `base` with `from` replaced by `to`, in a folder of the
/// test's own two levels below the repository (as docs/examples is, so the examples' relative
/// URDF paths still resolve); `at` gives `path:line:col` of a text in it, counted here.
struct Edited {
    path: PathBuf,
    text: String,
}

impl Edited {
    fn new(test: &str, base: &str, from: &str, to: &str) -> Edited {
        assert!(base.contains(from), "`{from}` not in the scenario");
        let dir = repo()
            .join("target")
            .join(format!("check-{}-{test}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{test}.ron"));
        let text = base.replacen(from, to, 1);
        std::fs::write(&path, &text).unwrap();
        Edited { path, text }
    }

    fn arg(&self) -> &str {
        self.path.to_str().unwrap()
    }

    fn at(&self, needle: &str) -> String {
        let off = self.text.find(needle).expect("text in the scenario");
        let before = &self.text[..off];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().unwrap().chars().count() + 1;
        format!("{}:{line}:{col}", self.arg())
    }
}

impl Drop for Edited {
    fn drop(&mut self) {
        if let Some(dir) = self.path.parent() {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

fn mobile(test: &str, from: &str, to: &str) -> Edited {
    Edited::new(test, bundled::get("mobile_blocked").unwrap(), from, to)
}

#[test]
fn a_robot_goal_in_collision_is_found_before_planning() {
    // Inside box_west.
    let s = mobile(
        "robot_goal",
        "goal: [Fixed(0.0), Fixed(0.0)]",
        "goal: [Fixed(-1.0), Fixed(0.0)]",
    );
    let o = mopl(&["check", s.arg()]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}");
    let expected = format!(
        "{}: goal: error: the goal configuration is in collision: `base` and `box_west`; \
         `box_west` is declared at {}",
        s.at("[Fixed(-1.0)"),
        s.at("(name: \"box_west\"")
    );
    assert!(
        out.lines().any(|l| l == expected),
        "{out}\nexpected: {expected}"
    );
    assert!(out.ends_with("1 error, no warnings\n"), "{out}");
    // `plan` runs the same checks and stops at once with the same words.
    let o = mopl(&["plan", s.arg(), "--timeout", "600"]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}{err}");
    assert!(err.starts_with(&expected), "{err}");
    assert!(err.contains("no plan can exist (1 error;"), "{err}");
}

#[test]
fn an_object_goal_inside_an_obstacle_or_off_the_supports_is_found() {
    let from = "goal: At(-0.9, -0.9, 0.5)";
    let inside = mobile("object_goal", from, "goal: At(-1.0, 0.0, 0.5)");
    let o = mopl(&["check", inside.arg()]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}");
    let line = format!(
        "{}: objects[2].goal: error: the goal of `package3` is inside obstacle `box_west`",
        inside.at("At(-1.0, 0.0, 0.5)")
    );
    assert!(
        out.lines().any(|l| l.starts_with(&line)),
        "{out}\nexpected: {line}"
    );
    // A goal in the air: no support holds it, which the scenario's construction refuses.
    let air = mobile("object_air", from, "goal: At(-0.9, -0.9, 0.9)");
    let o = mopl(&["check", air.arg()]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with(&format!(
            "{}: objects[2].goal: the goal of object `package3` at (-0.9, -0.9, 0.9) lies on no \
             support surface",
            air.at("At(-0.9, -0.9, 0.9)")
        )),
        "{err}"
    );
}

#[test]
fn an_object_goal_out_of_the_arms_reach_is_reported() {
    let base = std::fs::read_to_string(repo().join("docs/examples/panda_pick.ron")).unwrap();
    // The table's support made long enough to hold a goal 1.5 m away.
    let far = Edited::new(
        "unreachable",
        &base.replace("x: (0.4, 0.7)", "x: (0.4, 1.6)"),
        "goal: At(0.5, -0.2, 0.351)",
        "goal: At(1.5, -0.2, 0.351)",
    );
    let o = mopl(&["check", far.arg()]);
    let (out, err) = text(&o);
    assert_eq!(
        o.status.code(),
        Some(0),
        "a warning is no error: {out}{err}"
    );
    let line = format!(
        "{}: objects[0].goal: warning: `transfer_rigid` cannot grasp `can` at its goal: the tool \
         cannot reach the grasp point",
        far.at("At(1.5, -0.2, 0.351)")
    );
    assert!(
        out.lines().any(|l| l.starts_with(&line)),
        "{out}\nexpected: {line}"
    );
}

#[test]
fn a_joint_value_in_degrees_is_named_and_recognised() {
    let s = Edited::new(
        "degrees",
        bundled::get("kuka_table").unwrap(),
        "start: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        "start: [0.0, 30.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    );
    let o = mopl(&["check", s.arg()]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}{err}");
    assert_eq!(
        err,
        format!(
            "{}: start[1]: expected a value within the limits [-2.0943951, 2.0943951] of joint \
             `a2` (1), found 30 (the value looks like degrees: 30° is 0.5236 rad)\n",
            s.at("30.0")
        )
    );
}

#[test]
fn the_robot_model_is_described_and_nothing_is_dropped_silently() {
    let o = mopl(&[
        "check",
        repo()
            .join("docs/examples/panda_cage.ron")
            .to_str()
            .unwrap(),
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    assert!(out.contains("robot `panda`: 7 joints, 12 links"), "{out}");
    assert!(
        out.contains("  [1] panda_joint2 [-1.7628, 1.7628] rad"),
        "{out}"
    );
    assert!(
        out.contains("held off the chain: panda_finger_joint1 = 0.04, panda_finger_joint2 = 0.04"),
        "{out}"
    );
    assert!(out.contains("self-collision: "), "{out}");
}

#[test]
fn every_bundled_scenario_checks_without_an_error() {
    for name in bundled::names() {
        let o = mopl(&["check", name]);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(0), "{name}:\n{out}{err}");
        assert!(out.contains("no errors"), "{name}:\n{out}");
    }
}

#[test]
fn a_run_without_a_plan_says_what_it_saw() {
    // package3's goal in the south-east corner, sealed off by two walls the checks cannot see
    // through: the goal itself is free and on the floor.
    let walls = "obstacles: [\n        \
        (name: \"seal_west\", shape: Cuboid(half_extents: (0.05, 0.45, 0.5)), position: (1.65, -2.05, 0.5)),\n        \
        (name: \"seal_north\", shape: Cuboid(half_extents: (0.45, 0.05, 0.5)), position: (2.05, -1.65, 0.5)),";
    let base = bundled::get("mobile_blocked")
        .unwrap()
        .replacen("obstacles: [", walls, 1);
    let s = Edited::new(
        "sealed",
        &base,
        "goal: At(-0.9, -0.9, 0.5)",
        "goal: At(2.2, -2.2, 0.5)",
    );
    let o = mopl(&["check", s.arg()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).0);
    let o = mopl(&["plan", s.arg(), "--timeout", "2"]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}{err}");
    assert!(out.contains("no plan within 2 s"), "{out}");
    let near = out
        .lines()
        .find(|l| l.starts_with("  nearest to goal  package3 "))
        .unwrap_or_else(|| panic!("no nearest approach:\n{out}"));
    let gap: f64 = near["  nearest to goal  package3 ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // The package never gets into the sealed corner: its centre stays outside the walls.
    assert!(gap > 0.3, "{near}");
    assert!(out.lines().any(|l| l.starts_with("  push ")), "{out}");
    let way = out
        .lines()
        .find(|l| l.starts_with("  in the way       "))
        .unwrap_or_else(|| panic!("no colliding pairs:\n{out}"));
    assert!(way.contains('–'), "{way}");
}
