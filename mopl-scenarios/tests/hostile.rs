//! Hostile input through the `mopl` program, one case per reader: a scenario, a URDF, a
//! collision mesh, a plan file, a roadmap file and a benchmark report that are nested too deep
//! or too large are refused with exit 2 and a message naming the file and the limit; nothing
//! overflows the stack or exits otherwise.

use std::path::{Path, PathBuf};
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
        let d = std::env::temp_dir().join(format!("mopl-hostile-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }

    fn write(&self, name: &str, text: &str) -> String {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_owned()
    }

    /// A file of `len` bytes that takes no disk (a hole).
    fn sparse(&self, name: &str, len: u64) -> String {
        let p = self.0.join(name);
        std::fs::File::create(&p).unwrap().set_len(len).unwrap();
        p.to_str().unwrap().to_owned()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Exit 2 with a message on stderr that contains every one of `says`.
fn refused(o: &Output, says: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr:\n{err}");
    for s in says {
        assert!(err.contains(s), "`{s}` not in:\n{err}");
    }
}

fn nested(open: &str, close: &str, n: usize) -> String {
    format!("{}{}", open.repeat(n), close.repeat(n))
}

#[test]
fn a_scenario_nested_200_000_deep_or_too_large_is_refused() {
    let tmp = TempDir::new("scenario");
    let deep = tmp.write(
        "deep.ron",
        &format!(
            "Scenario(name: \"x\", description: {})",
            nested("[", "]", 200_000)
        ),
    );
    for cmd in ["plan", "bench", "validate"] {
        let mut args = vec![cmd, deep.as_str()];
        match cmd {
            "bench" => args.extend(["--runs", "1"]),
            "validate" => args.push("plan.json"),
            _ => {}
        }
        refused(&mopl(&args), &["deep.ron:1:", "64 levels"]);
    }
    let big = tmp.sparse("big.ron", (16 << 20) + 1);
    refused(&mopl(&["plan", &big]), &["big.ron", "16777216 bytes"]);
}

#[test]
fn a_urdf_nested_too_deep_and_a_mesh_too_large_are_refused() {
    let tmp = TempDir::new("urdf");
    let kuka = bundled::get("kuka_table").unwrap();
    let deep = tmp.write(
        "deep.urdf",
        &format!(
            "<robot name=\"r\">{}</robot>",
            nested("<a>", "</a>", 200_000)
        ),
    );
    let s = tmp.write(
        "deep.ron",
        &kuka.replace("urdf: \"kuka_lwr4\"", &format!("urdf: {deep:?}")),
    );
    refused(&mopl(&["plan", &s]), &["deep.urdf", "64 levels"]);

    let mesh = tmp.sparse("huge.stl", (256 << 20) + 1);
    let urdf = format!(
        "<robot name=\"r\"><link name=\"base\"/><link name=\"arm\"><collision><geometry>\
         <mesh filename={mesh:?}/></geometry></collision></link>\
         <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>"
    );
    let urdf = tmp.write("mesh.urdf", &urdf);
    let s = tmp.write(
        "mesh.ron",
        &kuka.replace("urdf: \"kuka_lwr4\"", &format!("urdf: {urdf:?}")),
    );
    refused(&mopl(&["plan", &s]), &["huge.stl", "268435456 bytes"]);
}

#[test]
fn a_plan_file_nested_too_deep_or_too_large_is_refused() {
    let tmp = TempDir::new("plan");
    let deep = tmp.write(
        "deep.json",
        &format!(
            "{{\"format\": \"mopl-plan/2\", \"segments\": {}}}",
            nested("[", "]", 200_000)
        ),
    );
    refused(
        &mopl(&["validate", "mobile_blocked", &deep]),
        &["deep.json:1:"],
    );
    refused(
        &mopl(&["view", "mobile_blocked", &deep, "--svg", "x.svg"]),
        &["deep.json:1:"],
    );
    let big = tmp.sparse("big.json", (256 << 20) + 1);
    refused(
        &mopl(&["validate", "mobile_blocked", &big]),
        &["big.json", "268435456"],
    );
}

#[test]
fn a_roadmap_file_nested_too_deep_or_too_large_is_refused() {
    let tmp = TempDir::new("roadmap");
    let deep = tmp.write(
        "deep.json",
        &format!(
            "{{\"format\": \"mopl-rmr-roadmap\", \"roadmap\": {}}}",
            nested("[", "]", 200_000)
        ),
    );
    refused(
        &mopl(&["plan", "rmr_cube_1", "--roadmap", &deep]),
        &["deep.json:1:"],
    );
    let big = tmp.sparse("big.json", (1 << 30) + 1);
    refused(
        &mopl(&["plan", "rmr_cube_1", "--roadmap", &big]),
        &["big.json", "1073741824 bytes"],
    );
}

#[test]
fn a_report_nested_too_deep_or_too_large_is_refused() {
    let tmp = TempDir::new("report");
    let deep = tmp.write("deep.json", &nested("[", "]", 200_000));
    refused(
        &mopl(&["report", "table1", &deep]),
        &["deep.json", "recursion limit"],
    );
    let big = tmp.sparse("big.json", (64 << 20) + 1);
    refused(
        &mopl(&["report", "table1", &big]),
        &["big.json", "67108864 bytes"],
    );
    assert!(!Path::new("x.svg").exists());
}
