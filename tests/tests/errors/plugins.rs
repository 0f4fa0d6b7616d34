//! Mistakes inside the plugins' entries: a file on disk gives its path, line, column and spec
//! path as a structured `Location`; the sampler's, metric's and planner's parameters, goal
//! variants and plugin kinds point at the right place and say what was expected.

use mopl_scenarios::{Location, Registry, ScenarioError, bundled, load};

use super::*;

#[test]
fn a_file_on_disk_gives_path_line_column_and_spec_path() {
    let dir = std::env::temp_dir().join(format!("mopl-tests-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.ron");
    let text = edited("move_to_object_factor: 1.0", "move_to_object_factor: [1.0]");
    std::fs::write(&path, &text).unwrap();
    let origin = path.display().to_string();

    let e = match load(path.to_str().unwrap()).and_then(|s| s.build(&Registry::with_defaults())) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    };
    std::fs::remove_dir_all(&dir).unwrap();
    let (line, column) = line_col(&text, "[1.0]", "[1.0]");
    assert_eq!(
        e.location(),
        Some(&Location {
            origin: origin.clone(),
            line,
            column,
            path: "metric.params.move_to_object_factor".into(),
        }),
        "{e}"
    );
    assert!(
        message(&e).starts_with(&format!(
            "{origin}:{line}:{column}: metric.params.move_to_object_factor: expected a number"
        )),
        "{e}"
    );
}

#[test]
fn wrong_type_in_the_metric_parameters() {
    let text = edited(
        "moving_object_penalty: 0.6",
        "moving_object_penalty: \"high\"",
    );
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: metric.params.moving_object_penalty: expected a number, found `\"high\"`",
            pos(&text, "\"high\"")
        )
    );
}

#[test]
fn unknown_planner_parameter_suggests_the_nearest() {
    let text = edited("extend_step: 0.35", "extend_stp: 0.35");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::UnknownField { .. }), "{e}");
    let m = message(&e);
    assert!(
        m.starts_with(&format!(
            "{}: planner.params.extend_stp: unknown field `extend_stp`, expected `extend_step`",
            pos(&text, "extend_stp")
        )),
        "{m}"
    );
    assert!(m.ends_with("(did you mean `extend_step`?)"), "{m}");
}

#[test]
fn unknown_enum_variant_in_the_metric_parameters() {
    let text = edited("approach: FromPrimitives", "approach: Behnd(0.41)");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::UnknownVariant { .. }), "{e}");
    let m = message(&e);
    assert!(
        m.starts_with(&format!(
            "{}: metric.params.approach: unknown variant `Behnd`",
            pos(&text, "Behnd")
        )),
        "{m}"
    );
    assert!(m.ends_with("(did you mean `Behind`?)"), "{m}");
}

#[test]
fn planner_refusing_its_parameter_points_at_it() {
    let text = edited("extend_step: 0.35", "extend_step: 0.0");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::Plugin { .. }), "{e}");
    assert!(
        message(&e).starts_with(&format!(
            "{}: planner.params.extend_step: planner `mopl_rrt`: extend_step must be",
            pos_in(&text, "extend_step: 0.0", "0.0")
        )),
        "{e}"
    );
}

#[test]
fn sampler_probability_out_of_range() {
    let text = edited("object_focus: 0.6", "object_focus: 1.6");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::Plugin { .. }), "{e}");
    let m = message(&e);
    assert!(
        m.starts_with(&format!(
            "{}: sampler.params.object_focus: sampler `focus`: object_focus",
            pos(&text, "1.6")
        )),
        "{m}"
    );
    assert!(m.contains("1.6"), "says what it found: {m}");
}

#[test]
fn field_given_twice_in_a_plugin_shape() {
    let text = edited(
        "body: Sphere(radius: 0.2)",
        "body: Sphere(radius: 0.2, radius: 0.3)",
    );
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: robot.params.body.radius: expected field `radius` once, found it twice",
            pos(&text, "radius: 0.3")
        )
    );
}

#[test]
fn unknown_field_in_a_plugin_shape() {
    let text = edited(
        "body: Sphere(radius: 0.2)",
        "body: Sphere(radius: 0.2, colour: 3)",
    );
    let e = error(&text);
    assert!(
        message(&e).starts_with(&format!(
            "{}: robot.params.body.colour: unknown field `colour`",
            pos(&text, "colour")
        )),
        "{e}"
    );
}

#[test]
fn unknown_plugin_kinds_list_the_registered_ones() {
    let text = edited("kind: \"summed\"", "kind: \"sumed\"");
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: metric.kind: unknown metric kind `sumed`, expected `summed` (did you mean \
             `summed`?)",
            pos(&text, "\"sumed\"")
        )
    );
    let text = edited("kind: \"planar_base\"", "kind: \"holonomic\"");
    let e = error(&text);
    assert!(
        matches!(&e, ScenarioError::UnknownPlugin { name, known, .. }
            if name == "holonomic" && known.iter().any(|k| k == "planar_base")),
        "{e}"
    );
    assert!(
        message(&e).starts_with(&format!(
            "{}: robot.kind: unknown robot kind `holonomic`, expected `planar_base`",
            pos(&text, "\"holonomic\"")
        )),
        "{e}"
    );
    // The planner is resolved by name too.
    let text = edited(
        "kind: \"mopl_rrt\",\n        params: (extend_step",
        "kind: \"rrt\",\n        params: (extend_step",
    );
    let e = error(&text);
    assert!(
        message(&e).starts_with(&format!(
            "{}: planner.kind: unknown planner kind `rrt`, expected ",
            pos(&text, "\"rrt\"")
        )),
        "{e}"
    );
}

#[test]
fn kinds_that_were_renamed_are_refused_with_their_new_name() {
    let text = edited(
        "kind: \"mopl_rrt\",\n        params: (extend_step",
        "kind: \"mopl\",\n        params: (extend_step",
    );
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: planner.kind: the planner kind `mopl` is now called `mopl_rrt`: write `kind: \"mopl_rrt\"`",
            pos_in(
                &text,
                "kind: \"mopl\",\n        params: (extend_step",
                "\"mopl\""
            )
        )
    );
    let text = edited("kind: \"focus\"", "kind: \"mopl\"");
    assert!(
        message(&error(&text))
            .ends_with("the sampler kind `mopl` is now called `focus`: write `kind: \"focus\"`"),
        "{}",
        message(&error(&text))
    );
}

#[test]
fn object_goal_variants() {
    let text = edited("goal: At(-0.9, -0.9, 0.5)", "goal: Anywhere");
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: objects[2].goal: unknown variant `Anywhere`, expected `Free`, `At` or `Pose`",
            pos(&text, "Anywhere")
        )
    );
    // Two coordinates where three are needed; the message names the file's variant, not the
    // Rust type behind it.
    let text = edited("goal: At(-0.9, -0.9, 0.5)", "goal: At(-0.9, -0.9)");
    // It points where the third coordinate should be.
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: objects[2].goal: expected tuple variant ObjectGoal::At with 3 elements, found \
             2 elements",
            pos_in(&text, "At(-0.9, -0.9)", ")")
        )
    );
}

#[test]
fn robot_goal_variant_typo_suggests_the_nearest() {
    let text = edited(
        "goal: [Fixed(0.0), Fixed(0.0)]",
        "goal: [Fixed(0.0), Fix(0.0)]",
    );
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: goal[1]: unknown variant `Fix`, expected `Fixed`, `Free` or `Range` (did you \
             mean `Fixed`?)",
            pos(&text, "Fix(")
        )
    );
}

#[test]
fn negative_timeout() {
    let text = edited("timeout: 60.0", "timeout: -1.0");
    assert_eq!(
        message(&error(&text)),
        format!(
            "{}: timeout: expected a finite number > 0, found -1",
            pos_in(&text, "timeout: -1.0", "-1.0")
        )
    );
}

#[test]
fn a_sampler_or_metric_the_planner_does_not_use_is_refused() {
    let rmr = bundled::get("rmr_cube_1").unwrap();
    let planner = "    planner: (kind: \"rmr_star\"";
    let text = rmr.replacen(
        planner,
        &format!("    sampler: (kind: \"focus\"),\n{planner}"),
        1,
    );
    let m = message(&error(&text));
    assert!(
        m.starts_with(&format!(
            "{}: sampler: sampler `focus`",
            pos(&text, "(kind: \"focus\")")
        )),
        "{m}"
    );
    assert!(
        m.ends_with("planner `rmr_star` uses no sampler; leave `sampler` out of the scenario"),
        "{m}"
    );
    let text = rmr.replacen(
        planner,
        &format!("    metric: (kind: \"summed\"),\n{planner}"),
        1,
    );
    assert!(message(&error(&text)).contains("planner `rmr_star` uses no metric"));
}

#[test]
fn a_sampler_or_metric_the_planner_needs_is_asked_for() {
    let base = bundled::get("kuka_table").unwrap();
    let line = base
        .lines()
        .find(|l| l.trim_start().starts_with("sampler:"))
        .unwrap();
    let text = base.replacen(line, "", 1);
    let m = message(&error(&text));
    assert!(
        m.starts_with(&format!(
            "{}: planner: planner `mopl_rrt`",
            pos_in(&text, "planner: (kind", "(kind")
        )),
        "{m}"
    );
    assert!(
        m.ends_with("it draws samples, so the scenario needs `sampler: (kind: …)`; registered sampler kinds: focus"),
        "{m}"
    );
}

#[test]
fn an_unknown_index_kind_lists_the_registered_ones() {
    let text = edited("index: (kind: \"bucketed\")", "index: (kind: \"buckets\")");
    let m = message(&error(&text));
    assert!(
        m.contains("index.kind: unknown index kind `buckets`, expected `bucketed` or `linear` (did you mean `bucketed`?)"),
        "{m}"
    );
}
