//! Determinism through the `mopl` program: `bench` writes byte-identical plan files whatever
//! its thread count (for the mobile base and for the arm, whose runs go through IK), `plan --out` writes the same file as `bench` for that seed, and every file
//! passes `mopl validate`. (In-process determinism is tested in the workspace's tests/ package.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Three consecutive seeds that each solve `mobile_blocked` in well under a second today.
const SEED0: u64 = 16;
const RUNS: u64 = 3;
/// Per-run budget: generous, so that planner tuning does not make the test flaky.
const TIMEOUT: &str = "30";

fn mopl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mopl"))
        .args(args)
        .output()
        .expect("the mopl binary runs")
}

fn describe(o: &Output) -> String {
    format!(
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A fresh directory under the system's temp dir, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(test: &str) -> TempDir {
        let d =
            std::env::temp_dir().join(format!("mopl-determinism-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The names and bytes of the files in `dir`, sorted by name.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().into_string().unwrap(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn bench(scenario: &str, seeds: (u64, u64), plans: &Path, threads: &str, jobs: Option<&str>) {
    let (runs, seed0) = (seeds.1.to_string(), seeds.0.to_string());
    let mut args = vec![
        "bench",
        scenario,
        "--runs",
        &runs,
        "--seed0",
        &seed0,
        "--threads",
        threads,
        "--timeout",
        TIMEOUT,
        "--plans",
        plans.to_str().unwrap(),
    ];
    if let Some(j) = jobs {
        args.extend(["--jobs", j]);
    }
    let o = mopl(&args);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
}

/// Benches `scenario` for `runs` seeds from `seed0` with 1 and with 2 threads (and, with
/// `one_at_a_time`, 2 threads running one seed at a time): every run solves, the plan files are
/// byte-identical, and each one validates.
fn identical_over_thread_counts(scenario: &str, seed0: u64, runs: u64, one_at_a_time: bool) {
    let tmp = TempDir::new(&format!("bench-{scenario}"));
    let (one, two) = (tmp.0.join("threads-1"), tmp.0.join("threads-2"));
    bench(scenario, (seed0, runs), &one, "1", None);
    bench(scenario, (seed0, runs), &two, "2", None);
    if one_at_a_time {
        let alone = tmp.0.join("jobs-1");
        bench(scenario, (seed0, runs), &alone, "2", Some("1"));
        assert!(
            files(&alone) == files(&one),
            "{scenario}: --jobs 1 gives other plans"
        );
    }

    let (a, b) = (files(&one), files(&two));
    let names: Vec<String> = (seed0..seed0 + runs)
        .map(|s| format!("seed-{s}.json"))
        .collect();
    let found: Vec<&String> = a.iter().map(|(n, _)| n).collect();
    assert_eq!(
        found,
        names.iter().collect::<Vec<_>>(),
        "every run solves and writes its plan"
    );
    for ((name, x), (name2, y)) in a.iter().zip(&b) {
        assert_eq!(name, name2);
        assert!(x == y, "{scenario} {name} differs between 1 and 2 threads");
    }
    // The files carry their seed, so they differ from each other: the runs are not one run
    // copied.
    assert_ne!(a[0].1, a[1].1);

    for name in &names {
        let p = one.join(name);
        let o = mopl(&["validate", scenario, p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", describe(&o));
    }
}

#[test]
fn bench_plans_are_byte_identical_over_thread_counts() {
    identical_over_thread_counts("mobile_blocked", SEED0, RUNS, true);
}

#[test]
fn arm_bench_plans_are_byte_identical_over_thread_counts() {
    // Two seeds that solve kuka_table in about a second each in the dev profile.
    identical_over_thread_counts("kuka_table", 1, 2, false);
}

#[test]
fn plan_writes_the_same_file_as_bench() {
    let tmp = TempDir::new("plan");
    let dir = tmp.0.join("bench");
    let seed = SEED0.to_string();
    let o = mopl(&[
        "bench",
        "mobile_blocked",
        "--runs",
        "1",
        "--seed0",
        &seed,
        "--threads",
        "1",
        "--timeout",
        TIMEOUT,
        "--plans",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = tmp.0.join("plan.json");
    let o = mopl(&[
        "plan",
        "mobile_blocked",
        "--seed",
        &seed,
        "--timeout",
        TIMEOUT,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let from_bench = std::fs::read(dir.join(format!("seed-{seed}.json"))).unwrap();
    let from_plan = std::fs::read(&out).unwrap();
    assert!(
        from_bench == from_plan,
        "`plan --seed {seed}` and `bench --seed0 {seed}` wrote different plans"
    );
}
