//! The crate's own `mopl` program (`mopl-pull`: the stock command line with pull registered)
//! plans, validates, draws and benchmarks the alcove, and its plan files name pull contacts.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mopl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mopl-pull"))
}

fn alcove() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/alcove.ron")
        .display()
        .to_string()
}

/// A fresh directory for one test's files.
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mopl-pull-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(cmd: &mut Command) -> Output {
    let out = cmd.output().expect("the program runs");
    eprintln!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn plan_validate_view_and_bench_from_the_command_line() {
    let d = dir("cli");
    let plan = d.join("plan.json");
    let out = run(mopl()
        .args(["plan", &alcove(), "--seed", "1", "--timeout", "60", "--out"])
        .arg(&plan)
        .arg("--svg")
        .arg(d.join("plan.svg"))
        .arg("--html")
        .arg(d.join("plan.html")));
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("solved") && text.contains("validated"),
        "{text}"
    );
    assert!(text.contains(" pull"), "the summary counts pulls: {text}");

    let file = std::fs::read_to_string(&plan).unwrap();
    assert!(file.contains("\"format\": \"mopl-plan/2\""), "{file}");
    assert!(file.contains("\"contact\": \"pull\""), "{file}");
    assert!(!file.contains("\"contact\": \"hold\""), "{file}");
    assert!(std::fs::metadata(d.join("plan.svg")).unwrap().len() > 0);
    let page = std::fs::read_to_string(d.join("plan.html")).unwrap();
    assert!(
        page.contains("pull package"),
        "the player names the contact"
    );

    let out = run(mopl().args(["validate", &alcove()]).arg(&plan));
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("valid: "));

    // A segment relabelled with a primitive the scenario does not have is invalid.
    let teleport = d.join("teleport.json");
    std::fs::write(
        &teleport,
        file.replacen("\"primitive\": \"pull\"", "\"primitive\": \"teleport\"", 1),
    )
    .unwrap();
    let out = run(mopl().args(["validate", &alcove()]).arg(&teleport));
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("`teleport`"));

    let out = run(mopl()
        .args(["view", &alcove()])
        .arg(&plan)
        .arg("--svg")
        .arg(d.join("view.svg")));
    assert_eq!(out.status.code(), Some(0));

    let json = d.join("bench.json");
    let out = run(mopl()
        .args([
            "bench",
            &alcove(),
            "--runs",
            "3",
            "--timeout",
            "60",
            "--json",
        ])
        .arg(&json));
    assert_eq!(out.status.code(), Some(0));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("Contacts `pull`"), "{table}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["invalid"], 0);
    assert_eq!(report["solved"], 3, "{report}");
    assert!(report["stats"]["contacts"]["pull"]["min"].as_f64().unwrap() >= 1.0);
    assert_eq!(
        report["stats"]["transfers"]["max"], 0.0,
        "no pick-and-place counted"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_program_lists_and_reports_like_mopl() {
    let out = run(mopl().arg("list"));
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("mobile_blocked"));
    let out = run(mopl().arg("--help"));
    assert_eq!(out.status.code(), Some(0));
    let out = run(mopl().args(["plan", "no_such_scenario"]));
    assert_eq!(out.status.code(), Some(2));
}
