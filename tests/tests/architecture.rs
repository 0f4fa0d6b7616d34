//! The architecture invariants of ARCHITECTURE.md, checked from the manifests and sources: the crate
//! graph (core depends on no mopl crate, plugin crates on core only), RON only in
//! mopl-scenarios, no file IO in mopl-core; and two repository hygiene rules: every Rust file
//! of the workspace opens with a `//!` line, and no file names an absolute path of a machine.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use mopl_tests::{files_under, repo_root};
use toml::{Table, Value};

const CRATES: [&str; 5] = [
    "mopl-core",
    "mopl-robots",
    "mopl-primitives",
    "mopl-planners",
    "mopl-scenarios",
];

fn manifest(path: &Path) -> Table {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    text.parse::<Table>()
        .unwrap_or_else(|e| panic!("{} is not TOML: {e}", path.display()))
}

fn crate_manifest(name: &str) -> Table {
    manifest(&repo_root().join(name).join("Cargo.toml"))
}

/// The packages a manifest depends on in its normal `[dependencies]`, also those of
/// `[target.'…'.dependencies]` (dev-dependencies may differ): the package names, which differ
/// from the keys when a dependency is renamed with `package = "…"`.
fn dependencies(m: &Table) -> BTreeSet<String> {
    let mut tables: Vec<&Table> = m
        .get("dependencies")
        .and_then(Value::as_table)
        .into_iter()
        .collect();
    if let Some(targets) = m.get("target").and_then(Value::as_table) {
        for t in targets.values().filter_map(Value::as_table) {
            tables.extend(t.get("dependencies").and_then(Value::as_table));
        }
    }
    let mut out = BTreeSet::new();
    for t in tables {
        for (key, spec) in t {
            let package = spec.get("package").and_then(Value::as_str).unwrap_or(key);
            out.insert(package.to_string());
        }
    }
    out
}

fn mopl_dependencies(name: &str) -> BTreeSet<String> {
    dependencies(&crate_manifest(name))
        .into_iter()
        .filter(|d| d.starts_with("mopl"))
        .collect()
}

#[test]
fn the_workspace_has_the_crates_of_the_design() {
    let root = manifest(&repo_root().join("Cargo.toml"));
    let members: BTreeSet<&str> = root["workspace"]["members"]
        .as_array()
        .expect("workspace.members is a list")
        .iter()
        .map(|v| v.as_str().expect("member paths are strings"))
        .collect();
    let expected: BTreeSet<&str> = CRATES.iter().copied().chain(["tests"]).collect();
    assert_eq!(members, expected);
    // Every crate takes its edition and lints from the workspace, so `edition = "2024"` and
    // the lint set hold everywhere.
    for name in CRATES.iter().copied().chain(["tests"]) {
        let m = manifest(&repo_root().join(name).join("Cargo.toml"));
        let package = m["package"].as_table().unwrap();
        assert!(
            package
                .get("description")
                .and_then(Value::as_str)
                .is_some_and(|d| !d.trim().is_empty()),
            "{name} has no description"
        );
        assert_eq!(
            package.get("edition").and_then(|e| e.get("workspace")),
            Some(&Value::Boolean(true)),
            "{name}: edition.workspace = true"
        );
        assert_eq!(
            m.get("lints").and_then(|l| l.get("workspace")),
            Some(&Value::Boolean(true)),
            "{name}: [lints] workspace = true"
        );
    }
    assert_eq!(
        root["workspace"]["package"]["edition"].as_str(),
        Some("2024")
    );
}

#[test]
fn mopl_core_depends_on_no_mopl_crate() {
    assert_eq!(mopl_dependencies("mopl-core"), BTreeSet::new());
}

#[test]
fn plugin_crates_depend_on_mopl_core_only() {
    let core: BTreeSet<String> = ["mopl-core".to_string()].into();
    for name in ["mopl-robots", "mopl-primitives", "mopl-planners"] {
        assert_eq!(mopl_dependencies(name), core, "{name}");
    }
}

#[test]
fn the_dependency_reader_sees_renamed_and_target_dependencies() {
    // So that the two tests above cannot pass by reading nothing.
    let m: Table = r#"
        [dependencies]
        core = { package = "mopl-core", path = "../mopl-core" }
        serde = "1"
        [dev-dependencies]
        mopl-scenarios = { path = "../mopl-scenarios" }
        [target.'cfg(unix)'.dependencies]
        mopl-robots = { path = "../mopl-robots" }
    "#
    .parse()
    .unwrap();
    let d = dependencies(&m);
    let expected: BTreeSet<String> = ["mopl-core", "mopl-robots", "serde"]
        .map(String::from)
        .into();
    assert_eq!(d, expected);
    assert_eq!(
        mopl_dependencies("mopl-scenarios"),
        CRATES[..4].iter().map(|s| s.to_string()).collect(),
        "mopl-scenarios puts everything together"
    );
}

#[test]
fn only_mopl_scenarios_depends_on_ron() {
    let with_ron: Vec<&str> = CRATES
        .iter()
        .copied()
        .filter(|c| dependencies(&crate_manifest(c)).contains("ron"))
        .collect();
    assert_eq!(with_ron, ["mopl-scenarios"]);
    // Nor does any source of the other crates name the crate.
    for name in &CRATES[..4] {
        for f in rust_files(&repo_root().join(name)) {
            let text = std::fs::read_to_string(&f).unwrap();
            assert!(!names_path_of(&text, "ron"), "{} uses `ron::`", f.display());
        }
    }
}

/// Whether `text` has a path starting with crate `krate` (`krate::…` not preceded by an
/// identifier character, so `ConvexPolyhedron::` is not `ron::`).
fn names_path_of(text: &str, krate: &str) -> bool {
    let needle = format!("{krate}::");
    text.match_indices(&needle).any(|(i, _)| {
        !text[..i]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '_')
    })
}

#[test]
fn the_path_finder_needs_a_whole_name() {
    assert!(names_path_of("let v: ron::Value;", "ron"));
    assert!(names_path_of("ron::from_str(s)", "ron"));
    assert!(!names_path_of("ConvexPolyhedron::from_convex_hull", "ron"));
    assert!(!names_path_of("my_ron::x", "ron"));
}

#[test]
fn mopl_core_does_no_file_io() {
    let src = repo_root().join("mopl-core").join("src");
    let files = rust_files(&src);
    assert!(
        files.len() >= 10,
        "only {} files in mopl-core/src",
        files.len()
    );
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for needle in ["std::fs", "File::", "OpenOptions", "read_to_string("] {
            assert!(
                !text.contains(needle),
                "{} contains `{needle}`: mopl-core does no file IO",
                f.display()
            );
        }
    }
}

/// The `.rs` files under `dir` (build output and `.git` skipped).
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    files_under(dir)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "rs"))
        .collect()
}

#[test]
fn every_rust_file_of_the_workspace_opens_with_a_module_doc_line() {
    let mut checked = 0;
    let mut missing = Vec::new();
    for name in CRATES.iter().copied().chain(["tests"]) {
        for f in rust_files(&repo_root().join(name)) {
            checked += 1;
            let text = std::fs::read_to_string(&f).unwrap();
            if !text.starts_with("//!") {
                missing.push(f.display().to_string());
            }
        }
    }
    assert!(checked >= 40, "only {checked} .rs files found");
    assert!(missing.is_empty(), "no leading `//!` line: {missing:#?}");
}

/// Extensions of the files scanned for absolute paths.
const TEXT_EXTENSIONS: [&str; 10] = [
    "rs", "md", "toml", "ron", "sh", "yml", "yaml", "txt", "json", "urdf",
];

#[test]
fn no_file_names_an_absolute_path_of_a_machine() {
    // Built at run time, so that this file does not contain what it looks for.
    let needles: Vec<String> = ["root", "work"].iter().map(|d| format!("/{d}/")).collect();
    let mut scanned = 0;
    let mut found = Vec::new();
    let root = repo_root();
    for f in files_under(&root) {
        // Sources, manifests, scenarios, prose and scripts; not fuzz corpora or other data.
        let text_kind = f
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| TEXT_EXTENSIONS.contains(&e));
        if !(text_kind || f.starts_with(root.join(".ci"))) {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        scanned += 1;
        for (i, line) in text.lines().enumerate() {
            if needles.iter().any(|n| line.contains(n.as_str())) {
                found.push(format!("{}:{}: {}", f.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(scanned >= 40, "only {scanned} files scanned");
    assert!(found.is_empty(), "absolute paths: {found:#?}");
}

/// The example plugin crates stand for crates written outside mopl: no workspace crate may
/// name what they add, or the plugin story would hold only because mopl knows the plugin.
#[test]
fn no_workspace_crate_names_an_example_plugin() {
    // Built at run time, so that this file does not contain what it looks for.
    let (pull, sidestep) = (["pu", "ll"].concat(), ["side", "step"].concat());
    let needles = [
        format!("\"{pull}\""),
        format!("\"{sidestep}\""),
        format!("mopl_{pull}"),
        format!("mopl_{sidestep}"),
        format!("{}Params", ["Pu", "ll"].concat()),
        format!("{}Params", ["Side", "step"].concat()),
    ];
    // The needles are what the examples register and export.
    let example = |dir: &str, file: &str| {
        std::fs::read_to_string(repo_root().join("examples").join(dir).join(file)).unwrap()
    };
    for (dir, n) in [(&pull, &needles[0]), (&sidestep, &needles[1])] {
        assert!(
            example(dir, "src/lib.rs").contains(n.as_str()),
            "{dir}: {n}"
        );
    }
    let mut scanned = 0;
    let mut found = Vec::new();
    for name in CRATES.iter().copied().chain(["tests"]) {
        for f in files_under(&repo_root().join(name)) {
            let text_kind = f
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| ["rs", "ron", "toml"].contains(&e));
            if !text_kind {
                continue;
            }
            let text = std::fs::read_to_string(&f).unwrap();
            scanned += 1;
            for n in &needles {
                if text.contains(n.as_str()) {
                    found.push(format!("{} names {n}", f.display()));
                }
            }
        }
    }
    assert!(scanned >= 40, "only {scanned} files scanned");
    assert!(found.is_empty(), "{found:#?}");
}
