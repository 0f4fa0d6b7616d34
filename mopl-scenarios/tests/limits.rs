//! Planner limits, end to end: on an unsolvable scenario (tests/data/enclosed_goal.ron, the
//! robot's goal walled in) every run of `mopl` ends at its budget — time, iterations or
//! vertices — with "no plan" and exit status 1, not 2 (bad input). (How closely the planner
//! keeps its time limit is tested alone, in time_limit.rs.)

use std::process::{Command, Output};

const ENCLOSED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/enclosed_goal.ron");

fn mopl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mopl"))
        .args(args)
        .output()
        .expect("the mopl binary runs")
}

/// The figure on the summary line `name   value …` of `mopl plan`'s output.
fn figure(stdout: &str, name: &str) -> f64 {
    stdout
        .lines()
        .find_map(|l| l.trim().strip_prefix(name))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no `{name}` in:\n{stdout}"))
}

#[test]
fn no_plan_within_the_time_limit_exits_1() {
    let o = mopl(&["plan", ENCLOSED, "--timeout", "0.3"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("no plan within 0.3 s"), "{out}");
    assert!(figure(&out, "time") <= 0.35, "{out}");
}

#[test]
fn the_iteration_cap_stops_a_run_and_exits_1() {
    let o = mopl(&["plan", ENCLOSED, "--max-iterations", "250"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("no plan within 250 iterations"), "{out}");
    assert_eq!(figure(&out, "iterations"), 250.0, "{out}");
}

#[test]
fn the_vertex_cap_bounds_the_trees_and_exits_1() {
    let o = mopl(&["plan", ENCLOSED, "--max-vertices", "400"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("no plan within 400 vertices"), "{out}");
    // The cap is checked once per iteration, and one iteration adds a few vertices at most.
    let v = figure(&out, "vertices");
    assert!((400.0..450.0).contains(&v), "{out}");
}

#[test]
fn a_bench_of_the_unsolvable_scenario_reports_no_success_and_exits_0() {
    let o = mopl(&["bench", ENCLOSED, "--runs", "2", "--max-iterations", "100"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("0.0 % (0 of 2)"), "{out}");
}
