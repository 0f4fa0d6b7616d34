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
    // The saved plan drawn again: the player page, whole.
    let page = dir.join("p.html");
    let o = mopl(&[
        "view",
        "mobile_blocked",
        plan_s,
        "--html",
        page.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!doctype html>") && html.trim_end().ends_with("</html>"));
    assert!(html.contains("<title>mobile_blocked · mopl_rrt · seed 1</title>"));
    // Asked to draw nothing, it says what it can draw.
    let o = mopl(&["view", "mobile_blocked", plan_s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--html PLAYER.html"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Without the `rerun` feature, `--rrd` is refused before any planning, saying how to build it.
#[cfg(not(feature = "rerun"))]
#[test]
fn a_recording_without_the_rerun_feature_is_refused_before_planning() {
    let o = mopl(&["plan", "mobile_blocked", "--rrd", "never-written.rrd"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--features rerun"), "{}", stderr(&o));
    assert!(stdout(&o).is_empty(), "it planned: {}", stdout(&o));
    assert!(!std::path::Path::new("never-written.rrd").exists());
}

#[test]
fn a_benchmark_draws_its_times_lengths_and_success() {
    let dir = temp_dir("bench-svg");
    let svg = dir.join("b.svg");
    let o = mopl(&[
        "bench",
        "mobile_blocked",
        "--runs",
        "3",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.contains("mobile_blocked: 3 of 3 runs solved by mopl_rrt"));
    assert!(picture.contains("<title>mobile_blocked: 3 of 3 runs solved by mopl_rrt</title>"));
    // The three charts' titles, each a text element of its own.
    for chart in ["search time", "path length", "success over time"] {
        assert!(picture.contains(&format!(">\n{chart}\n</text>")), "{chart}");
    }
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
        // One record per run, in seed order, with every figure the summaries have.
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let records = report["records"].as_array().expect("per-run records");
        assert_eq!(records.len(), 2);
        for (k, r) in records.iter().enumerate() {
            assert_eq!(r["seed"], k as u64 + 1);
            assert!(
                ["solved", "timed_out"].contains(&r["outcome"].as_str().unwrap()),
                "{r}"
            );
            assert!(r["figures"]["total_s"].as_f64().unwrap() > 0.0, "{r}");
            assert!(r["figures"].get("transits").is_some(), "{r}");
        }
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

/// Bundled cube task `k` at size step 6, written to `dir` (small roadmaps build in a moment; at
/// this step seed 1 solves task 2, a regrasp).
fn small_cube_task(dir: &std::path::Path, k: usize, edit: impl Fn(String) -> String) -> PathBuf {
    let name = format!("rmr_cube_{k}");
    let text = mopl_scenarios::bundled::get(&name).expect("bundled");
    assert!(text.contains("n: 25,"));
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, edit(text.replace("n: 25,", "n: 6,"))).unwrap();
    path
}

#[test]
fn a_saved_roadmap_is_queried_as_if_built_and_serves_every_task_of_its_scene() {
    let dir = temp_dir("roadmap");
    let task1 = small_cube_task(&dir, 1, |t| t);
    let task2 = small_cube_task(&dir, 2, |t| t);
    let (t1, t2) = (task1.to_str().unwrap(), task2.to_str().unwrap());
    let roadmap = dir.join("r.json");
    let r = roadmap.to_str().unwrap();
    let o = mopl(&["roadmap", t1, "--seed", "1", "--out", r]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("600 nodes"), "{}", stdout(&o));
    // Querying the file gives the plan a run with the same seed builds for itself.
    let (loaded, built) = (dir.join("loaded.json"), dir.join("built.json"));
    for (out, with) in [(&loaded, true), (&built, false)] {
        let mut args = vec!["plan", t1, "--seed", "1", "--out", out.to_str().unwrap()];
        if with {
            args.extend(["--roadmap", r]);
        }
        let o = mopl(&args);
        assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
        // `plan` runs the validator on its plan, the claimed cost included.
        assert!(stdout(&o).contains("as claimed"), "{}", stdout(&o));
    }
    assert_eq!(
        std::fs::read(&loaded).unwrap(),
        std::fs::read(&built).unwrap(),
        "the loaded roadmap is the built one"
    );
    // Task 2 shares the scene: the same roadmap serves it, in `plan` and in `bench`.
    let p2 = dir.join("p2.json");
    let o = mopl(&["plan", t2, "--roadmap", r, "--out", p2.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let o = mopl(&["validate", t2, p2.to_str().unwrap()]);
    assert!(
        stdout(&o).contains("as claimed"),
        "{}{}",
        stdout(&o),
        stderr(&o)
    );
    let o = mopl(&["bench", t2, "--runs", "2", "--roadmap", r]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("(2 of 2)"), "{}", stdout(&o));
    // A scenario that names the roadmap itself (relative to the scenario file) plans the same,
    // and its bench reads the file once for all runs.
    let own = dir.join("own");
    std::fs::create_dir_all(&own).unwrap();
    let named = small_cube_task(&own, 1, |t| {
        t.replace("n: 6,", "n: 6, roadmap: \"../r.json\",")
    });
    let n1 = named.to_str().unwrap();
    let p1 = dir.join("named.json");
    let o = mopl(&["plan", n1, "--seed", "1", "--out", p1.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert_eq!(
        std::fs::read(&p1).unwrap(),
        std::fs::read(&loaded).unwrap(),
        "the scenario's roadmap is the one given on the command line"
    );
    let o = mopl(&["bench", n1, "--runs", "3"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("(3 of 3)"), "{}", stdout(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn roadmap_files_that_do_not_fit_are_clear_errors() {
    let dir = temp_dir("roadmap-errors");
    let task1 = small_cube_task(&dir, 1, |t| t);
    let t1 = task1.to_str().unwrap();
    let roadmap = dir.join("r.json");
    let r = roadmap.to_str().unwrap();
    assert_eq!(mopl(&["roadmap", t1, "--out", r]).status.code(), Some(0));
    let fails = |args: &[&str], says: &str| {
        let o = mopl(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        stderr(&o)
    };
    // Another scene: a coarser collision resolution.
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    let moved = small_cube_task(&other, 1, |t| {
        t.replace("resolution: 0.0349066,", "resolution: 0.03,")
    });
    let err = fails(
        &["plan", moved.to_str().unwrap(), "--roadmap", r],
        "built for another scene",
    );
    assert!(err.starts_with(r), "names the roadmap file: {err}");
    // A planner without roadmaps.
    fails(
        &["plan", "mobile_blocked", "--roadmap", r],
        "roadmaps are RMR*'s",
    );
    fails(
        &["roadmap", "mobile_blocked", "--out", r],
        "roadmaps are RMR*'s",
    );
    // A missing file, a cut one, another JSON file.
    let missing = dir.join("missing.json");
    fails(
        &["plan", t1, "--roadmap", missing.to_str().unwrap()],
        "cannot read the roadmap",
    );
    let text = std::fs::read_to_string(&roadmap).unwrap();
    let cut = dir.join("cut.json");
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    let c = cut.to_str().unwrap();
    let err = fails(&["plan", t1, "--roadmap", c], "not a roadmap file");
    assert!(names_position(&err, c), "{err}");
    let plan = dir.join("plan.json");
    std::fs::write(&plan, r#"{"format": "mopl-plan", "version": 1}"#).unwrap();
    fails(
        &["plan", t1, "--roadmap", plan.to_str().unwrap()],
        "not `mopl-rmr-roadmap`",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
