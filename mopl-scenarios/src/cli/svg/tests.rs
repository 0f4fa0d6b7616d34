//! Tests of the plan pictures: every part drawn, paths coloured by whether an object moves,
//! names escaped, the side view of arm scenes.

use std::sync::Arc;

use mopl_core::goal::{Goal, ObjectGoal};
use mopl_core::problem::ProblemParts;
use mopl_core::{
    Config, ContactKind, ContactKinds, Object, ObjectPose, Segment, Shape, Support, Vec3,
};
use mopl_robots::planar::{PlanarBase, PlanarBaseParams};

use super::*;

fn problem() -> Problem {
    let robot = PlanarBase::new(PlanarBaseParams {
        x: (-2.5, 2.5),
        y: (-2.5, 2.5),
        yaw: None,
        z: 0.5,
        body: Shape::Sphere { radius: 0.2 },
    })
    .unwrap();
    let cyl = Shape::Cylinder {
        radius: 0.2,
        half_height: 0.25,
    };
    Problem::new(ProblemParts {
        name: "a <small> & test".into(),
        robot: Arc::new(robot),
        obstacles: vec![(
            "box".into(),
            Iso3::new(Vec3::new(-1.0, 0.0, 0.5), Vec3::new(0.0, 0.0, 0.3)),
            Shape::Cuboid {
                half_extents: [0.5, 0.5, 0.5],
            },
        )],
        objects: vec![
            Object {
                name: "a".into(),
                shape: cyl.clone(),
            },
            Object {
                name: "b".into(),
                shape: cyl,
            },
        ],
        supports: vec![Support {
            name: "floor".into(),
            x: (-2.5, 2.5),
            y: (-2.5, 2.5),
            z: 0.5,
        }],
        sampling_box: None,
        primitives: vec![],
        contact_kinds: ContactKinds::new([ContactKind::push()]).unwrap(),
        labels: vec!["transit".into(), "push".into()],
        start: Config {
            robot: vec![1.9, 1.9],
            objects: vec![
                ObjectPose::new(0.8, -0.1, 0.5, 0.0),
                ObjectPose::new(-1.5, -1.5, 0.5, 0.0),
            ],
        },
        goal: Goal {
            robot: vec![CoordGoal::Fixed(0.0), CoordGoal::Fixed(0.0)],
            objects: vec![ObjectGoal::FREE, ObjectGoal::at(-0.9, -0.9, 0.5)],
            tolerance: 1e-3,
        },
        resolution: 0.05,
    })
    .unwrap()
}

fn plan(p: &Problem) -> Trajectory {
    let a = p.start.clone();
    let mut b = a.clone();
    b.robot = vec![0.8, 0.31];
    let mut c = b.clone();
    c.robot = vec![0.8, 0.0];
    c.objects[0] = ObjectPose::new(0.8, -0.41, 0.5, 0.0);
    let mut d = c.clone();
    d.robot = vec![0.0, 0.0];
    Trajectory {
        segments: vec![
            Segment::line("transit", Contact::FREE, a, b.clone()),
            Segment::line(
                "push",
                Contact::with(p.contact_kinds.id("push").unwrap(), 0),
                b.clone(),
                c.clone(),
            ),
            Segment {
                primitive: "transit".into(),
                contact: Contact::FREE,
                waypoints: vec![c, b, d],
            },
        ],
    }
}

#[test]
fn escaping() {
    assert_eq!(
        escape("a<b & \"c\" > 'd'\u{0}\te"),
        "a&lt;b &amp; &quot;c&quot; &gt; &apos;d&apos;\te"
    );
}

#[test]
fn svg_is_well_formed_ish_with_one_path_per_segment() {
    let p = problem();
    let t = plan(&p);
    let svg = render(&p, Some(&t));
    assert!(svg.starts_with("<svg"), "{svg}");
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<path ").count(), t.segments.len());
    assert_eq!(
        svg.matches(TRANSPORT).count(),
        2,
        "one push path and its legend line"
    );
    // Every vertex of the path is a black dot (plus the legend's).
    let dots = svg.matches("fill=\"black\"/>").count();
    assert_eq!(dots, t.vertex_count() + 1);
    assert!(svg.contains("a &lt;small&gt; &amp; test"));
    assert!(
        svg.contains("stroke-dasharray"),
        "the fixed goal is drawn dashed"
    );
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}

#[test]
fn without_a_plan_there_is_no_path() {
    let p = problem();
    let svg = render(&p, None);
    assert_eq!(svg.matches("<path ").count(), 0);
    assert!(svg.contains("<polygon"), "the obstacle is drawn");
}

#[test]
fn the_side_view_shows_heights_and_leaves_the_goals_out() {
    let p = problem();
    let t = plan(&p);
    let side = render_side(&p, Some(&t));
    assert!(side.starts_with("<svg") && side.trim_end().ends_with("</svg>"));
    assert_eq!(side.matches("<path ").count(), t.segments.len());
    let dashes = |svg: &str| svg.matches("stroke-dasharray").count();
    let top = render(&p, Some(&t));
    assert_eq!(
        dashes(&side),
        dashes(&top) - 1,
        "the one goal outline is left out"
    );
    assert!(side.contains("(seen from the side): 5 path vertices"));
    // The planar robot's tool stays at its body's height, 0.5 m: every path vertex is on
    // one SVG row, that of the floor's support line at the same height.
    let rows: std::collections::BTreeSet<&str> = side
        .match_indices("<circle cx=\"")
        .filter(|(at, _)| side[*at..].contains("fill=\"black\"/>"))
        .filter_map(|(at, _)| side[at..].split("cy=\"").nth(1)?.split('"').next())
        .collect();
    assert_eq!(
        rows.len(),
        2,
        "the vertices' row and the legend dot's: {rows:?}"
    );
    assert_ne!(side, top);
}

#[test]
fn y_axis_points_up() {
    let v = View {
        min_x: -1.0,
        max_y: 1.0,
        scale: 10.0,
    };
    assert!(v.y(1.0) < v.y(-1.0));
    assert!(v.x(1.0) > v.x(-1.0));
}

#[test]
fn scale_bar_is_round() {
    assert_eq!(scale_bar_length(5.6), 1.0);
    assert_eq!(scale_bar_length(12.0), 2.0);
    assert_eq!(scale_bar_length(0.6), 0.1);
}
