//! Campaigns in shards: `mopl bench --shard I/N` runs its share of the seeds, and `mopl report
//! merge` joins the shards' reports into the one-machine report: the same file byte for byte
//! from the same runs, and the same runs (every figure but the clock's) when the shards are
//! run apart. Incomplete or mismatched sets of shards are refused, naming the file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn mopl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mopl"))
        .args(args)
        .output()
        .expect("the mopl binary runs")
}

fn ok(args: &[&str]) -> String {
    let o = mopl(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn refused(args: &[&str]) -> String {
    let o = mopl(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mopl-shards-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `v` without what the clock decides: every figure measured in seconds, and the threads.
fn timeless(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| !k.ends_with("_s") && *k != "threads")
                .map(|(k, x)| (k.clone(), timeless(x)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(timeless).collect()),
        x => x.clone(),
    }
}

const BENCH: [&str; 6] = ["bench", "mobile_blocked", "--runs", "5", "--threads", "1"];

#[test]
fn shards_run_apart_merge_into_the_one_machine_report() {
    let dir = temp_dir("apart");
    let whole = dir.join("whole.json");
    ok(&[&BENCH[..], &["--json", s(&whole)]].concat());
    let mut parts = Vec::new();
    for i in 0..3 {
        let part = dir.join(format!("shard{i}.json"));
        let shard = format!("{i}/3");
        let out = ok(&[&BENCH[..], &["--shard", &shard, "--json", s(&part)]].concat());
        assert!(
            out.contains(&format!("shard {i}/3 of seeds 1..=5")),
            "{out}"
        );
        let seeds: Vec<u64> = read(&part)["records"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["seed"].as_u64().unwrap())
            .collect();
        // Every third seed from the shard's own.
        let share: Vec<u64> = (1..=5).filter(|s| (s - 1) % 3 == i).collect();
        assert_eq!(seeds, share);
        parts.push(part);
    }
    let merged = dir.join("merged.json");
    // In any order.
    let out = ok(&[
        "report",
        "merge",
        s(&parts[2]),
        s(&parts[0]),
        s(&parts[1]),
        "--out",
        s(&merged),
    ]);
    assert!(out.contains("5 runs, seeds 1..=5"), "{out}");
    let (m, w) = (read(&merged), read(&whole));
    assert!(m.get("shard").is_none());
    assert_eq!(timeless(&m), timeless(&w));
    assert!(m["records"][0]["figures"]["total_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn the_merge_of_a_report_cut_into_shards_is_that_report_byte_for_byte() {
    let dir = temp_dir("cut");
    let whole = dir.join("whole.json");
    ok(&[&BENCH[..], &["--json", s(&whole)]].concat());
    let w = read(&whole);
    let mut parts = Vec::new();
    for i in 0..2u64 {
        let mut part = w.clone();
        let records: Vec<Value> = w["records"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| (r["seed"].as_u64().unwrap() - 1) % 2 == i)
            .cloned()
            .collect();
        part["runs"] = records.len().into();
        part["records"] = Value::Array(records);
        part["shard"] = serde_json::json!({"index": i, "count": 2, "campaign_runs": 5});
        let path = dir.join(format!("cut{i}.json"));
        std::fs::write(&path, serde_json::to_string_pretty(&part).unwrap()).unwrap();
        parts.push(path);
    }
    let merged = dir.join("merged.json");
    ok(&[
        "report",
        "merge",
        s(&parts[1]),
        s(&parts[0]),
        "--out",
        s(&merged),
    ]);
    assert_eq!(
        std::fs::read_to_string(&merged).unwrap(),
        std::fs::read_to_string(&whole).unwrap()
    );
}

#[test]
fn incomplete_or_mismatched_shards_are_refused_naming_the_file() {
    let dir = temp_dir("refused");
    let shard = |i: u64, n: u64, scenario: &str| {
        let path = dir.join(format!("{scenario}-{i}of{n}.json"));
        let spec = format!("{i}/{n}");
        ok(&[
            "bench",
            scenario,
            "--runs",
            "2",
            "--threads",
            "1",
            "--shard",
            &spec,
            "--json",
            s(&path),
        ]);
        path
    };
    let (a0, a1) = (shard(0, 2, "mobile_blocked"), shard(1, 2, "mobile_blocked"));
    let e = refused(&["report", "merge", s(&a0)]);
    assert!(e.contains("missing: 1"), "{e}");
    let e = refused(&["report", "merge", s(&a0), s(&a0), s(&a1)]);
    assert!(e.contains("given twice"), "{e}");
    let other = shard(1, 2, "mobile_blocked_3");
    let e = refused(&["report", "merge", s(&a0), s(&other)]);
    assert!(
        e.contains(s(&other)) && e.contains("scenario mobile_blocked_3"),
        "{e}"
    );
    let whole = dir.join("whole.json");
    ok(&[&BENCH[..], &["--json", s(&whole)]].concat());
    let e = refused(&["report", "merge", s(&whole)]);
    assert!(e.contains("made without --shard"), "{e}");
    let e = refused(&["bench", "mobile_blocked", "--runs", "2", "--shard", "2/2"]);
    assert!(e.contains("0 ≤ I < N"), "{e}");
    let e = refused(&["bench", "mobile_blocked", "--runs", "1", "--shard", "1/2"]);
    assert!(e.contains("holds no run"), "{e}");
    std::fs::write(dir.join("bad.json"), "{\"scenario\": 3}").unwrap();
    let e = refused(&["report", "merge", s(&dir.join("bad.json"))]);
    assert!(
        e.contains("bad.json:1:") && e.contains("not a `mopl bench --json` report"),
        "{e}"
    );
}
