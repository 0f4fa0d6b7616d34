//! End-to-end tests of the `mopl` program: listing, bad input (exit 2 with a position), and a
//! plan that the validator accepts.

use std::path::PathBuf;
use std::process::{Command, Output};

fn mopl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mopl"))
        .args(args)
        .output()
        .expect("the mopl binary runs")
}

/// A fresh directory for one test under the system's temp dir.
fn temp_dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mopl-cli-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Does `text` contain `path:LINE:COL:` with numeric line and column?
fn names_position(text: &str, path: &str) -> bool {
    text.match_indices(path).any(|(i, _)| {
        let rest = &text[i + path.len()..];
        let mut parts = rest.splitn(4, ':');
        parts.next() == Some("")
            && parts
                .next()
                .is_some_and(|l| !l.is_empty() && l.bytes().all(|b| b.is_ascii_digit()))
            && parts
                .next()
                .is_some_and(|c| !c.is_empty() && c.bytes().all(|b| b.is_ascii_digit()))
    })
}

#[test]
fn list_prints_the_bundled_scenarios() {
    let o = mopl(&["list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let names: Vec<&str> = out.lines().collect();
    assert!(names.contains(&"mobile_blocked"), "{out}");
    assert!(names.contains(&"mobile_blocked_3"), "{out}");
}

#[test]
fn plan_with_a_malformed_scenario_exits_2_naming_file_line_and_column() {
    let dir = temp_dir("bad-scenario");
    let path = dir.join("broken.ron");
    std::fs::write(&path, "(\n    name: \"broken\",\n    robot: (kind: ,\n)\n").unwrap();
    let p = path.to_str().unwrap();
    let o = mopl(&["plan", p]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(names_position(&stderr(&o), p), "stderr: {}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plan_with_an_unknown_scenario_exits_2() {
    let o = mopl(&["plan", "no_such_scenario_anywhere"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!stderr(&o).is_empty());
}

#[test]
fn bad_arguments_exit_2() {
    assert_eq!(mopl(&["plan"]).status.code(), Some(2));
    assert_eq!(
        mopl(&["bench", "mobile_blocked", "--runs", "0"])
            .status
            .code(),
        Some(2)
    );
    let o = mopl(&["plan", "mobile_blocked", "--timeout", "-1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn validate_with_malformed_plan_json_exits_2_naming_the_file() {
    let dir = temp_dir("bad-plan");
    let path = dir.join("plan.json");
    std::fs::write(
        &path,
        "{\n  \"format\": \"mopl-plan/1\",\n  \"seed\": oops\n}\n",
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let o = mopl(&["validate", "mobile_blocked", p]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(names_position(&err, p), "stderr: {err}");
    assert!(err.contains(&format!("{p}:3:")), "serde_json's line: {err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validate_with_a_missing_plan_file_exits_2() {
    let dir = temp_dir("missing-plan");
    let p = dir.join("nothing.json");
    let o = mopl(&["validate", "mobile_blocked", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_planned_path_is_valid() {
    let dir = temp_dir("plan-validate");
    let plan = dir.join("p.json");
    let svg = dir.join("p.svg");
    let (plan_s, svg_s) = (plan.to_str().unwrap(), svg.to_str().unwrap());
    let o = mopl(&[
        "plan",
        "mobile_blocked",
        "--seed",
        "1",
        "--out",
        plan_s,
        "--svg",
        svg_s,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("solved"), "{}", stdout(&o));
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") && picture.trim_end().ends_with("</svg>"));
    let o = mopl(&["validate", "mobile_blocked", plan_s]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).starts_with("valid: "), "{}", stdout(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn generated_scenes_plan_and_reports_are_written() {
    let d = temp_dir("generate");
    let mut reports = Vec::new();
    for n in ["2", "3"] {
        let scene = d.join(format!("mb{n}.ron"));
        let o = mopl(&[
            "generate",
            "mobile_blocked",
            "--objects",
            n,
            "--out",
            scene.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let json = d.join(format!("mb{n}.json"));
        let o = mopl(&[
            "bench",
            scene.to_str().unwrap(),
            "--runs",
            "2",
            "--json",
            json.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        reports.push(json);
    }
    let svg = d.join("scaling.svg");
    let mut args = vec!["report", "scaling", "--svg", svg.to_str().unwrap()];
    args.extend(reports.iter().map(|p| p.to_str().unwrap()));
    let o = mopl(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let md = stdout(&o);
    assert!(md.contains("| 2 | 2 | 100.0 % (2) |"), "{md}");
    assert!(md.contains("| 3 | 2 |"), "{md}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // Table I knows the four paper scenarios, not generated ones: a clear refusal.
    let o = mopl(&["report", "table1", reports[0].to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("Table I has no scenario `mobile_blocked_n2`"),
        "{}",
        stderr(&o)
    );
    let o = mopl(&["generate", "mobile_blocked", "--objects", "9"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("1 to 8 objects"), "{}", stderr(&o));
    std::fs::remove_dir_all(&d).unwrap();
}
