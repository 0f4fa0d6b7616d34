//! Small tasks for the planners' unit tests, smaller than any bundled scenario so that a test
//! plans in a fraction of a second: a round base that must push a can past a wall, and the
//! KUKA-like arm that must move a cube across one table.

use std::sync::Arc;
use std::time::Duration;

use mopl_core::problem::ProblemParts;
use mopl_core::{
    Config, ContactKind, ContactKinds, CoordGoal, Goal, Iso3, LinearScanBuilder, Object,
    ObjectGoal, ObjectPose, Outcome, PlanContext, Planner, Problem, Shape, Support, Termination,
};
use mopl_primitives::{Push, PushParams, Transit, TransitParams};
use mopl_robots::{DlsParams, PlanarBase, PlanarBaseParams, SerialChain};

use crate::{ApproachParams, FocusSampler, FocusSamplerParams, SummedMetric, SummedMetricParams};

/// How far behind the can the base stands to push it (its radius plus the can's, and 1 cm).
pub(crate) const STAND_OFF: f64 = 0.41;

/// A base of radius 0.2 in a 4 m × 4 m room (x, y ∈ [−2, 2]), starting at (1.5, 1.5) behind
/// a wall from (0.9, −0.6) to (1.1, 2); a can of radius 0.2 at the origin that must end at
/// (−0.8, 0), and the base anywhere.
pub(crate) fn room() -> Problem {
    let robot = PlanarBase::new(PlanarBaseParams {
        x: (-2.0, 2.0),
        y: (-2.0, 2.0),
        yaw: None,
        z: 0.5,
        body: Shape::Sphere { radius: 0.2 },
    })
    .expect("a valid base");
    let transit = Transit::new("transit", TransitParams::default());
    let push = Push::new("push", PushParams::new(STAND_OFF), transit.clone()).expect("a push");
    Problem::new(ProblemParts {
        name: "room".into(),
        robot: Arc::new(robot),
        obstacles: vec![(
            "wall".into(),
            Iso3::translation(1.0, 0.7, 0.5),
            Shape::Cuboid {
                half_extents: [0.1, 1.3, 0.5],
            },
        )],
        objects: vec![Object {
            name: "can".into(),
            shape: Shape::Cylinder {
                radius: 0.2,
                half_height: 0.25,
            },
        }],
        supports: vec![Support {
            name: "floor".into(),
            x: (-2.0, 2.0),
            y: (-2.0, 2.0),
            z: 0.5,
        }],
        sampling_box: None,
        primitives: vec![Box::new(transit), Box::new(push)],
        contact_kinds: ContactKinds::new([ContactKind::push()]).expect("valid kinds"),
        labels: Vec::new(),
        start: Config {
            robot: vec![1.5, 1.5],
            objects: vec![ObjectPose::new(0.0, 0.0, 0.5, 0.0)],
        },
        goal: Goal {
            robot: vec![CoordGoal::Free; 2],
            objects: vec![ObjectGoal::at(-0.8, 0.0, 0.5)],
            tolerance: 1e-6,
        },
        resolution: 0.05,
    })
    .expect("a valid problem")
}

/// One run of `planner` on `problem` with the room's sampler and metric, a linear index and
/// an iteration cap (the time limit only guards against a hang).
pub(crate) fn plan(planner: &dyn Planner, problem: &Problem, seed: u64) -> Outcome {
    let sampler = FocusSampler::new("focus", FocusSamplerParams::default()).expect("a sampler");
    let metric = SummedMetric::new(
        "summed",
        SummedMetricParams {
            joint_weight: 0.0,
            orientation_weight: 0.0,
            approach: ApproachParams::Behind(STAND_OFF),
            ..SummedMetricParams::default()
        },
    )
    .expect("a metric");
    planner.plan(&PlanContext {
        problem,
        sampler: Some(&sampler),
        metric: Some(&metric),
        index: Some(&LinearScanBuilder::new("linear")),
        termination: Termination {
            time_limit: Some(Duration::from_secs(120)),
            max_iterations: Some(20_000),
            max_vertices: None,
        },
        seed,
    })
}

/// The cube's resting height on the arm's table, 1 mm above the top.
pub(crate) const TABLE_Z: f64 = 0.456;

/// The KUKA LWR4-like arm over a table top (x ∈ [0.23, 0.77], y ∈ [−0.27, 0.27]); a 6 cm cube
/// on its `left` region at (0.5, 0.15) that must rest on its `right` region, about y = −0.15.
pub(crate) fn table() -> Problem {
    let robot = SerialChain::kuka_lwr4(DlsParams {
        position_tolerance: 1e-6,
        orientation_tolerance: 1e-6,
        restarts: 3,
        ..DlsParams::default()
    });
    let region = |name: &str, y: (f64, f64)| Support {
        name: name.into(),
        x: (0.42, 0.58),
        y,
        z: TABLE_Z,
    };
    Problem::new(ProblemParts {
        name: "table".into(),
        robot: Arc::new(robot),
        obstacles: vec![(
            "top".into(),
            Iso3::translation(0.5, 0.0, 0.4),
            Shape::Cuboid {
                half_extents: [0.27, 0.27, 0.025],
            },
        )],
        objects: vec![Object {
            name: "cube".into(),
            shape: Shape::Cuboid {
                half_extents: [0.03, 0.03, 0.03],
            },
        }],
        supports: vec![
            region("left", (0.08, 0.22)),
            region("right", (-0.22, -0.08)),
        ],
        sampling_box: None,
        primitives: Vec::new(),
        contact_kinds: ContactKinds::new([ContactKind::hold()]).expect("valid kinds"),
        // The labels of the planners that move without primitives.
        labels: vec!["rmr_star".into(), "ptr".into()],
        start: Config {
            robot: vec![0.0; 7],
            objects: vec![ObjectPose::new(0.5, 0.15, TABLE_Z, 0.0)],
        },
        goal: Goal {
            robot: vec![CoordGoal::Free; 7],
            objects: vec![ObjectGoal {
                coords: [
                    CoordGoal::Range(0.42, 0.58),
                    CoordGoal::Range(-0.22, -0.08),
                    CoordGoal::Fixed(TABLE_Z),
                    CoordGoal::Free,
                ],
                ..ObjectGoal::FREE
            }],
            tolerance: 1e-6,
        },
        resolution: 0.0349066,
    })
    .expect("a valid problem")
}
