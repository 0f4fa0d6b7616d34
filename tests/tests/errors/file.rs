//! Mistakes in the scenario's own fields: syntax, unknown and missing fields, wrong types,
//! shapes and vectors, positions counted from one.

use mopl_scenarios::{ScenarioError, bundled, load};

use super::*;

#[test]
fn positions_are_counted_from_one() {
    let text = "Scenario(\n  name: \"x\",\n  robot: (kind: 3),\n)";
    let e = error(text);
    assert_starts(
        &e,
        "t.ron:3:17: robot.kind: expected a string in double quotes, found `3`",
    );
    assert_eq!(pos(text, "3)"), "t.ron:3:17");
}

#[test]
fn syntax_error_missing_comma() {
    let text = edited("start: [1.9, 1.9]", "start: [1.9 1.9]");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::Parse { .. }));
    assert_starts(
        &e,
        &format!(
            "{}: start[1]: expected `,` or a closing bracket, found `1.9`",
            pos(&text, "1.9]")
        ),
    );
}

#[test]
fn syntax_error_unclosed_bracket() {
    let text = edited("supports: [", "supports: [[");
    let e = error(&text);
    assert!(e.to_string().starts_with("t.ron:"), "{e}");
    assert!(e.to_string().contains("supports"), "{e}");
}

#[test]
fn unknown_field_suggests_the_nearest() {
    let text = edited("goal: Free),", "start_yw: 0.5, goal: Free),");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::UnknownField { .. }));
    assert_starts(
        &e,
        &format!(
            "{}: objects[0].start_yw: unknown field `start_yw`, expected `name`, `shape`, \
             `start`, `start_yaw` or `goal` (did you mean `start_yaw`?)",
            pos(&text, "start_yw")
        ),
    );
}

#[test]
fn unknown_plugin_parameter_points_into_the_params() {
    let text = edited("stand_off: 0.41", "stand_of: 0.41");
    let e = error(&text);
    assert_starts(
        &e,
        &format!(
            "{}: primitives[1].params.stand_of: unknown field `stand_of`",
            pos(&text, "stand_of")
        ),
    );
    assert!(
        e.to_string().ends_with("(did you mean `stand_off`?)"),
        "{e}"
    );
}

#[test]
fn unknown_plugin_kind_lists_known_ones() {
    let text = edited("(kind: \"push\"", "(kind: \"pushh\"");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::UnknownPlugin { .. }));
    assert_eq!(
        e.to_string(),
        format!(
            "{}: primitives[1].kind: unknown primitive kind `pushh`, expected `pickup`, \
             `push`, `transfer_rigid` or `transit` (did you mean `push`?)",
            pos(&text, "\"pushh\"")
        )
    );
}

#[test]
fn unknown_shape_variant() {
    let text = edited("Cylinder(radius", "Cilinder(radius");
    let e = error(&text);
    assert_starts(
        &e,
        &format!(
            "{}: objects[0].shape: unknown variant `Cilinder`",
            pos(&text, "Cilinder")
        ),
    );
    assert!(e.to_string().ends_with("(did you mean `Cylinder`?)"), "{e}");
}

#[test]
fn wrong_type() {
    let text = edited("resolution: 0.05", "resolution: \"fine\"");
    assert_starts(
        &error(&text),
        &format!(
            "{}: resolution: expected a number, found `\"fine\"`",
            pos(&text, "\"fine\"")
        ),
    );
    // The same inside a plugin's parameters.
    let text = edited("Sphere(radius: 0.2)", "Sphere(radius: true)");
    assert_starts(
        &error(&text),
        &format!(
            "{}: robot.params.body.radius: expected a number, found `true`",
            pos(&text, "true")
        ),
    );
}

#[test]
fn missing_field() {
    let text = edited("    resolution: 0.05,\n", "");
    let e = error(&text);
    let end = text.rfind(')').unwrap();
    assert!(
        e.to_string()
            .contains(": Scenario: expected field `resolution`"),
        "{e}"
    );
    assert_starts(&e, &pos_nth(&text, ")", text[..end].matches(')').count()));
}

#[test]
fn negative_radius() {
    let text = edited_nth("Cylinder(radius: 0.2", "Cylinder(radius: -0.2", 2);
    let e = error(&text);
    assert!(matches!(e, ScenarioError::Invalid { .. }));
    assert_eq!(
        e.to_string(),
        format!(
            "{}: objects[2].shape.radius: expected a finite number > 0, found -0.2",
            pos(&text, "-0.2")
        )
    );
}

#[test]
fn negative_half_extent_of_an_obstacle() {
    let text = edited("(0.5, 0.65, 0.5)", "(0.5, -0.65, 0.5)");
    assert_starts(
        &error(&text),
        &format!(
            "{}: obstacles[6].shape.half_extents[1]: expected a finite number > 0, found -0.65",
            pos(&text, "-0.65")
        ),
    );
}

#[test]
fn wrong_length_start() {
    let text = edited("start: [1.9, 1.9]", "start: [1.9, 1.9, 0.0]");
    assert_eq!(
        error(&text).to_string(),
        format!(
            "{}: start: expected 2 joint values (robot `planar_base` has 2 degrees of freedom), \
             found 3 values",
            pos(&text, "[1.9, 1.9, 0.0]")
        )
    );
}

#[test]
fn start_outside_the_joint_limits() {
    let text = edited("start: [1.9, 1.9]", "start: [3.0, 1.9]");
    assert_starts(
        &error(&text),
        &format!(
            "{}: start[0]: expected a value within the limits [-2.5, 2.5] of joint `x` (0), found 3",
            pos(&text, "3.0")
        ),
    );
}

#[test]
fn arm_joints_are_named_and_degrees_recognised() {
    let base = bundled::get("kuka_table").unwrap();
    let from = "start: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]";
    assert!(base.contains(from));
    let text = base.replace(from, "start: [0.0, -45.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
    let e = error(&text).to_string();
    assert!(
        e.starts_with(&format!(
            "{}: start[1]: expected a value within the limits",
            pos(&text, "-45.0")
        )),
        "{e}"
    );
    assert!(e.contains("of joint `a2` (1), found -45"), "{e}");
    assert!(
        e.ends_with("(the value looks like degrees: -45° is -0.7854 rad)"),
        "{e}"
    );
    // A value out of range in radians and in degrees too gets no hint.
    let text = base.replace(from, "start: [0.0, -4500.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
    assert!(!error(&text).to_string().contains("degrees"));
}

#[test]
fn robot_start_in_collision() {
    // On top of package4.
    let text = edited("start: [1.9, 1.9]", "start: [1.3, 1.9]");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::Problem { .. }));
    assert_eq!(
        e.to_string(),
        format!(
            "{}: start: the start configuration is in collision: `base` and `package4`",
            pos(&text, "[1.3, 1.9]")
        )
    );
}

#[test]
fn object_start_in_collision() {
    // package1 inside the west wall.
    let text = edited("start: (-2.0, 0.3, 0.5)", "start: (-2.45, 0.3, 0.5)");
    assert_starts(
        &error(&text),
        &format!(
            "{}: objects[0].start: the start configuration is in collision",
            pos(&text, "(-2.45")
        ),
    );
}

#[test]
fn object_off_its_support() {
    let text = edited("start: (0.8, -0.1, 0.5)", "start: (0.8, -0.1, 0.7)");
    let e = error(&text);
    assert_starts(
        &e,
        &format!("{}: objects[1].start: ", pos(&text, "(0.8, -0.1, 0.7)")),
    );
    assert!(e.to_string().contains("support"), "{e}");
}

#[test]
fn invalid_plugin_parameter_value() {
    let text = edited("stand_off: 0.41", "stand_off: -1.25");
    let e = error(&text);
    assert!(matches!(e, ScenarioError::Plugin { .. }));
    assert_starts(
        &e,
        &format!(
            "{}: primitives[1].params.stand_off: primitive `push`: stand_off must be",
            pos(&text, "-1.25")
        ),
    );
}

#[test]
fn duplicate_names() {
    let text = edited("name: \"box_south\"", "name: \"box_west\"");
    assert_eq!(
        error(&text).to_string(),
        format!(
            "{}: obstacles[5].name: expected a name not used before, found `box_west`, already \
             used by obstacles[4]",
            pos_nth(&text, "\"box_west\"", 1)
        )
    );
}

#[test]
fn interval_upside_down() {
    let text = edited(
        "x: (-2.5, 2.5), y: (-2.5, 2.5), z: 0.5)",
        "x: (2.5, -2.5), y: (-2.5, 2.5), z: 0.5)",
    );
    assert_starts(
        &error(&text),
        &format!(
            "{}: supports[0].x: expected an interval (lo, hi) with lo ≤ hi, found (2.5, -2.5)",
            pos(&text, "(2.5, -2.5)")
        ),
    );
}

#[test]
fn missing_file_lists_bundled_scenarios() {
    let e = load("no/such/scenario.ron").unwrap_err();
    assert!(matches!(e, ScenarioError::NotFound { .. }));
    assert_eq!(
        e.to_string(),
        "`no/such/scenario.ron` is neither a bundled scenario nor an existing file; bundled \
         scenarios: `mobile_blocked`, `mobile_blocked_3`, `kuka_table`, `kuka_cabinet`, \
         `meka_cleanup`, `rmr_cube_1`, `rmr_cube_2`, `rmr_cube_3`, `rmr_cube_4`, `rmr_cube_5`, \
         `rmr_cube_6`, `rmr_cube_7`, `ptr_cube_2`, `panda_cage` or `iiwa_cage`"
    );
    assert!(e.location().is_none());
}
