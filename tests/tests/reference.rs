//! docs/SCENARIOS.md against the program: every table of fields or variants lists exactly what
//! the scenario loader and the built-in plugins accept, every registered plugin has its table,
//! and the worked examples are the files in docs/examples/, which load and build.
//!
//! What the program accepts is learnt from the program itself: a field `zzz_probe` put into
//! each struct (or a variant `Zzz_probe` into each enum) makes the loader refuse it with the
//! list of fields (or variants) that struct has, exactly as a user's typo would.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use mopl_scenarios::{PluginKind, Registry, ScenarioError, load_path, load_str};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn doc() -> String {
    std::fs::read_to_string(repo().join("docs/SCENARIOS.md")).expect("docs/SCENARIOS.md exists")
}

/// The names in the first column of the table after each `<!-- fields: KEY -->` or
/// `<!-- variants: KEY -->` marker, by key (`fields robot push`, `variants shape`).
fn documented(doc: &str) -> BTreeMap<String, BTreeSet<String>> {
    let mut out = BTreeMap::new();
    let mut lines = doc.lines().peekable();
    while let Some(line) = lines.next() {
        let Some(key) = line
            .strip_prefix("<!-- ")
            .and_then(|l| l.strip_suffix(" -->"))
            .filter(|k| k.starts_with("fields: ") || k.starts_with("variants: "))
        else {
            continue;
        };
        let key = key.replacen(": ", " ", 1);
        let mut names = BTreeSet::new();
        // The header and the separator, then one row per name.
        for row in lines.by_ref().skip(2) {
            let Some(cell) = row.strip_prefix("| ") else {
                break;
            };
            let first = cell.split(" |").next().unwrap_or_default();
            let name = first.trim().trim_matches('`');
            assert!(
                first.trim().starts_with('`') && !name.is_empty(),
                "{key}: the first cell of `{row}` is not a name in backticks"
            );
            assert!(names.insert(name.to_owned()), "{key}: `{name}` twice");
        }
        assert!(
            out.insert(key.clone(), names).is_none(),
            "two tables for `{key}`"
        );
    }
    out
}

/// A scenario that builds, whose parts the probes replace one at a time.
const TEMPLATE: &str = r#"Scenario(
    name: "probe",
    robot: ROBOT,
    obstacles: [OBSTACLE],
    objects: [OBJECT],
    supports: [SUPPORT],
    sampling_box: BOX,
    start: [0.0, 0.0],
    goal: [GOAL, Free],
    resolution: 0.05,
    primitives: [(kind: "transit"), PRIMITIVE],
    contacts: [CONTACTS],
    sampler: SAMPLER,
    metric: METRIC,
    index: INDEX,
    planner: PLANNER,
    timeout: 1.0,
)"#;

const PARTS: [(&str, &str); 12] = [
    (
        "ROBOT",
        r#"(kind: "planar_base", params: (x: (-2.0, 2.0), y: (-2.0, 2.0), z: 0.5, body: Sphere(radius: 0.2)))"#,
    ),
    (
        "OBSTACLE",
        r#"(name: "wall", shape: Cuboid(half_extents: (0.1, 1.0, 0.5)), position: (1.5, 0.0, 0.5))"#,
    ),
    (
        "OBJECT",
        r#"(name: "can", shape: Cylinder(radius: 0.2, half_height: 0.25), start: (-1.0, 0.0, 0.5), goal: Free)"#,
    ),
    (
        "SUPPORT",
        r#"(name: "floor", x: (-2.0, 2.0), y: (-2.0, 2.0), z: 0.5)"#,
    ),
    ("BOX", "None"),
    ("GOAL", "Free"),
    ("PRIMITIVE", r#"(kind: "push", params: (stand_off: 0.41))"#),
    ("CONTACTS", ""),
    ("SAMPLER", r#"(kind: "focus")"#),
    ("METRIC", r#"(kind: "summed")"#),
    ("INDEX", r#"(kind: "linear")"#),
    ("PLANNER", r#"(kind: "mopl_rrt")"#),
];

/// The template with `part` replaced by `with`.
fn scenario(part: &str, with: &str) -> String {
    let mut text = TEMPLATE.to_owned();
    assert!(
        part.is_empty() || PARTS.iter().any(|(p, _)| *p == part),
        "{part}"
    );
    for (p, default) in PARTS {
        text = text.replace(p, if p == part { with } else { default });
    }
    text
}

fn build(text: &str) -> Result<(), ScenarioError> {
    load_str(text, "t.ron", None)
        .and_then(|s| s.build(&Registry::with_defaults()))
        .map(|_| ())
}

/// What the loader lists when `part` is `with`: the fields of the struct or the variants of
/// the enum the probe went into. A plugin without parameters refuses any; its list is empty.
fn accepted(part: &str, with: &str) -> BTreeSet<String> {
    let text = scenario(part, with);
    match build(&text) {
        Err(ScenarioError::UnknownField {
            found, expected, ..
        })
        | Err(ScenarioError::UnknownVariant {
            found, expected, ..
        }) => {
            assert_eq!(found.to_lowercase(), "zzz_probe", "{part} = {with}");
            expected.into_iter().collect()
        }
        Err(e) if e.to_string().contains("expected unit") => BTreeSet::new(),
        other => panic!("{part} = {with}: the probe was not refused as unknown: {other:?}"),
    }
}

/// For each table's key, the probes that say what the program accepts there.
fn probes() -> Vec<(&'static str, &'static str, String)> {
    let prim = |kind: &str, params: &str| format!(r#"(kind: "{kind}", params: {params})"#);
    let robot = |kind: &str, params: &str| format!(r#"(kind: "{kind}", params: {params})"#);
    let obstacle =
        |shape: &str| format!(r#"(name: "w", shape: {shape}, position: (1.5, 0.0, 0.5))"#);
    let object = |goal: &str| {
        format!(r#"(name: "c", shape: Sphere(radius: 0.1), start: (-1.0, 0.0, 0.5), goal: {goal})"#)
    };
    let planar = |body: &str| {
        robot(
            "planar_base",
            &format!("(x: (-2.0, 2.0), y: (-2.0, 2.0), z: 0.5, body: {body})"),
        )
    };
    let contact = |object: &str| format!(r#"(name: "c", object: {object})"#);
    let mut p: Vec<(&'static str, &'static str, String)> = vec![
        ("fields scenario", "", String::new()),
        (
            "fields plugin",
            "ROBOT",
            r#"(kind: "planar_base", zzz_probe: 0)"#.into(),
        ),
        ("fields obstacle", "OBSTACLE", "(zzz_probe: 0)".into()),
        ("fields object", "OBJECT", "(zzz_probe: 0)".into()),
        ("fields support", "SUPPORT", "(zzz_probe: 0)".into()),
        ("fields sampling_box", "BOX", "Some((zzz_probe: 0))".into()),
        (
            "variants shape",
            "OBSTACLE",
            obstacle("Zzz_probe(radius: 1.0)"),
        ),
        ("variants shape", "ROBOT", planar("Zzz_probe(radius: 1.0)")),
        ("variants object_goal", "OBJECT", object("Zzz_probe")),
        (
            "fields object_goal Pose",
            "OBJECT",
            object("Pose(zzz_probe: 0)"),
        ),
        ("variants coord_goal", "GOAL", "Zzz_probe".into()),
        ("fields contact", "CONTACTS", "(zzz_probe: 0)".into()),
        (
            "fields contact object",
            "CONTACTS",
            contact("(zzz_probe: 0)"),
        ),
        (
            "variants motion",
            "CONTACTS",
            contact("(motion: Zzz_probe)"),
        ),
        (
            "fields motion Slides",
            "CONTACTS",
            contact("(motion: Slides(zzz_probe: true))"),
        ),
        (
            "fields motion Attached",
            "CONTACTS",
            contact("(motion: Attached(zzz_probe: true))"),
        ),
        (
            "fields touch",
            "CONTACTS",
            contact("(motion: Still, touch: (zzz_probe: 0))"),
        ),
        (
            "variants when",
            "CONTACTS",
            contact("(motion: Still, touch: (when: Zzz_probe))"),
        ),
        (
            "variants side",
            "CONTACTS",
            contact("(motion: Still, touch: (when: Throughout, side: Zzz_probe))"),
        ),
        (
            "fields robot serial_chain chain",
            "ROBOT",
            robot("serial_chain", "(chain: (zzz_probe: 0))"),
        ),
        (
            "fields robot serial_chain chain ik",
            "ROBOT",
            robot("serial_chain", "(chain: (ik: (zzz_probe: 0)))"),
        ),
        (
            "fields robot serial_chain chain meshes",
            "ROBOT",
            robot("serial_chain", "(chain: (meshes: (zzz_probe: 0)))"),
        ),
        (
            "fields primitive push hand",
            "PRIMITIVE",
            prim("push", "(hand: (zzz_probe: 0))"),
        ),
        (
            "fields cartesian",
            "PRIMITIVE",
            prim("push", "(cartesian: (zzz_probe: 0))"),
        ),
        (
            "fields cartesian",
            "PRIMITIVE",
            prim("pickup", "(grasp: (cartesian: (zzz_probe: 0)))"),
        ),
        (
            "fields grasp",
            "PRIMITIVE",
            prim("pickup", "(grasp: (zzz_probe: 0))"),
        ),
        (
            "fields grasp",
            "PRIMITIVE",
            prim("transfer_rigid", "(grasp: (zzz_probe: 0))"),
        ),
        (
            "variants approach",
            "METRIC",
            r#"(kind: "summed", params: (approach: Zzz_probe))"#.into(),
        ),
        (
            "fields gripper",
            "PLANNER",
            prim("rmr_star", "(gripper: (zzz_probe: 0))"),
        ),
        (
            "fields gripper",
            "PLANNER",
            prim("ptr", "(gripper: (zzz_probe: 0))"),
        ),
    ];
    for shape in ["Sphere", "Cuboid", "Cylinder", "Capsule", "Convex"] {
        let key: &'static str = format!("fields shape {shape}").leak();
        p.push((key, "OBSTACLE", obstacle(&format!("{shape}(zzz_probe: 0)"))));
        p.push((key, "ROBOT", planar(&format!("{shape}(zzz_probe: 0)"))));
    }
    // Every registered plugin's own parameters.
    let registry = Registry::with_defaults();
    for (kind, word, part) in [
        (PluginKind::Robot, "robot", "ROBOT"),
        (PluginKind::Primitive, "primitive", "PRIMITIVE"),
        (PluginKind::Sampler, "sampler", "SAMPLER"),
        (PluginKind::Metric, "metric", "METRIC"),
        (PluginKind::Index, "index", "INDEX"),
        (PluginKind::Planner, "planner", "PLANNER"),
    ] {
        for name in registry.names(kind) {
            let key: &'static str = format!("fields {word} {name}").leak();
            // An instance name of its own: the template has a `transit` already.
            let entry = format!(r#"(kind: "{name}", name: "probe", params: (zzz_probe: 0))"#);
            p.push((key, part, entry));
        }
    }
    p
}

#[test]
fn the_template_builds() {
    build(&scenario("", "")).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn every_table_lists_what_the_program_accepts() {
    let doc = documented(&doc());
    let mut probed = BTreeSet::new();
    let mut wrong = Vec::new();
    for (key, part, with) in probes() {
        let accepted = if key == "fields scenario" {
            let text =
                scenario("", "").replacen("name: \"probe\",", "name: \"probe\", zzz_probe: 0,", 1);
            match build(&text) {
                Err(ScenarioError::UnknownField { expected, .. }) => expected.into_iter().collect(),
                other => panic!("the scenario probe was not refused: {other:?}"),
            }
        } else {
            accepted(part, &with)
        };
        probed.insert(key);
        match doc.get(key) {
            None => wrong.push(format!(
                "no table `<!-- {} -->`",
                key.replacen(' ', ": ", 1)
            )),
            Some(listed) if *listed != accepted => wrong.push(format!(
                "`{key}` lists {listed:?}; the program accepts {accepted:?}"
            )),
            Some(_) => {}
        }
    }
    for key in doc.keys() {
        if !probed.contains(key.as_str()) {
            wrong.push(format!(
                "`{key}` documents something the program does not have"
            ));
        }
    }
    assert!(wrong.is_empty(), "docs/SCENARIOS.md:\n{}", wrong.join("\n"));
}

#[test]
fn the_check_catches_a_missing_and_an_extra_field() {
    let text = doc().replacen(
        "| `yaw` | number | `0` | turn about the world z axis (rad) |\n",
        "| `yaw_typo` | number | `0` | turn about the world z axis (rad) |\n",
        1,
    );
    let listed = &documented(&text)["fields obstacle"];
    let accepted = accepted("OBSTACLE", "(zzz_probe: 0)");
    assert!(listed.contains("yaw_typo") && accepted.contains("yaw") && *listed != accepted);
}

#[test]
fn the_worked_examples_are_the_files_and_build() {
    let doc = doc();
    let mut seen = 0;
    for (at, _) in doc.match_indices("<!-- example: ") {
        let rest = &doc[at + "<!-- example: ".len()..];
        let (file, rest) = rest.split_once(" -->").expect("the marker closes");
        let body = rest
            .split_once("```ron\n")
            .and_then(|(_, b)| b.split_once("```\n"))
            .map(|(b, _)| b)
            .expect("a ron block follows the marker");
        let path = repo().join(file);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(
            body, text,
            "{file} differs from its copy in docs/SCENARIOS.md"
        );
        load_path(&path)
            .and_then(|s| s.build(&Registry::with_defaults()))
            .unwrap_or_else(|e| panic!("{e}"));
        seen += 1;
    }
    assert_eq!(seen, 2, "the transit-only and the pick-and-place examples");
}
