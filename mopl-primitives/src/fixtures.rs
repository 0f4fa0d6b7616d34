//! Small problems for the primitives' unit tests: a round base on a floor with one can to
//! push, and the KUKA-like arm at a table with one can to pick up. Primitives plan in empty
//! space, so neither has an obstacle to avoid.

use std::sync::Arc;

use mopl_core::problem::ProblemParts;
use mopl_core::{
    Config, ContactKind, ContactKinds, CoordGoal, Goal, Iso3, Object, ObjectGoal, ObjectPose,
    Primitive, Problem, Rng, Shape, Support,
};
use mopl_robots::{DlsParams, PlanarBase, PlanarBaseParams, SerialChain};
use rand::SeedableRng;

use crate::{
    CartesianParams, GraspParams, Pickup, PickupParams, TransferRigid, TransferRigidParams,
    Transit, TransitParams,
};

/// The can both problems move: radius 3 cm for the arm's fingers, 20 cm for the base.
fn can(radius: f64, half_height: f64) -> Object {
    Object {
        name: "can".into(),
        shape: Shape::Cylinder {
            radius,
            half_height,
        },
    }
}

/// A base of radius 0.2 driving in x, y ∈ [−2, 2] at height 0.5, starting at (1.5, 1.5); a can
/// of radius 0.2 at the origin on the floor, whose goal is anywhere.
pub(crate) fn floor(primitives: Vec<Box<dyn Primitive>>) -> Problem {
    let robot = PlanarBase::new(PlanarBaseParams {
        x: (-2.0, 2.0),
        y: (-2.0, 2.0),
        yaw: None,
        z: 0.5,
        body: Shape::Sphere { radius: 0.2 },
    })
    .expect("a valid base");
    Problem::new(ProblemParts {
        name: "floor".into(),
        robot: Arc::new(robot),
        obstacles: Vec::new(),
        objects: vec![can(0.2, 0.25)],
        supports: vec![Support {
            name: "floor".into(),
            x: (-2.0, 2.0),
            y: (-2.0, 2.0),
            z: 0.5,
        }],
        sampling_box: None,
        primitives,
        contact_kinds: ContactKinds::new([ContactKind::push()]).expect("valid kinds"),
        labels: Vec::new(),
        start: Config {
            robot: vec![1.5, 1.5],
            objects: vec![ObjectPose::new(0.0, 0.0, 0.5, 0.0)],
        },
        goal: Goal {
            robot: vec![CoordGoal::Free; 2],
            objects: vec![ObjectGoal::FREE],
            tolerance: 1e-6,
        },
        resolution: 0.05,
    })
    .expect("a valid problem")
}

/// The can's resting height on the arm's table.
pub(crate) const TABLE_Z: f64 = 0.481;

/// The KUKA LWR4-like arm at rest, a can of radius 3 cm standing at (0.6, 0.1) on a table
/// top whose support spans x ∈ [0.25, 0.75], y ∈ [−0.25, 0.25].
pub(crate) fn table(primitives: Vec<Box<dyn Primitive>>) -> Problem {
    let robot = SerialChain::kuka_lwr4(DlsParams {
        position_tolerance: 1e-6,
        orientation_tolerance: 1e-6,
        restarts: 3,
        ..DlsParams::default()
    });
    Problem::new(ProblemParts {
        name: "table".into(),
        robot: Arc::new(robot),
        obstacles: vec![(
            "top".into(),
            Iso3::translation(0.5, 0.0, 0.405),
            Shape::Cuboid {
                half_extents: [0.27, 0.27, 0.025],
            },
        )],
        objects: vec![can(0.03, 0.05)],
        supports: vec![Support {
            name: "top".into(),
            x: (0.25, 0.75),
            y: (-0.25, 0.25),
            z: TABLE_Z,
        }],
        sampling_box: None,
        primitives,
        contact_kinds: ContactKinds::new([ContactKind::push(), ContactKind::hold()])
            .expect("valid kinds"),
        labels: Vec::new(),
        start: Config {
            robot: vec![0.0; 7],
            objects: vec![ObjectPose::new(0.6, 0.1, TABLE_Z, 0.0)],
        },
        goal: Goal {
            robot: vec![CoordGoal::Free; 7],
            objects: vec![ObjectGoal::FREE],
            tolerance: 1e-6,
        },
        resolution: 0.0349066,
    })
    .expect("a valid problem")
}

/// The grasp of the bundled arm tasks: from above at 45°, 2 cm up the can.
pub(crate) fn grasp() -> GraspParams {
    GraspParams {
        height: 0.02,
        rpy: [0.0, 2.356_194_5, 0.0],
        approach: 0.08,
        lift: 0.12,
        cartesian: CartesianParams {
            step: 0.02,
            max_joint_step: 0.04,
            ..CartesianParams::default()
        },
    }
}

/// A transit.
pub(crate) fn transit() -> Transit {
    Transit::new("transit", TransitParams::default())
}

/// A pickup with [`grasp`].
pub(crate) fn pickup() -> Pickup {
    Pickup::new("pickup", PickupParams { grasp: grasp() }, transit()).expect("valid parameters")
}

/// A rigid transfer with [`grasp`].
pub(crate) fn transfer() -> TransferRigid {
    TransferRigid::new("transfer_rigid", TransferRigidParams { grasp: grasp() })
        .expect("valid parameters")
}

/// The table with the arm's three primitives.
pub(crate) fn table_with_primitives() -> Problem {
    table(vec![
        Box::new(transit()),
        Box::new(pickup()),
        Box::new(transfer()),
    ])
}

/// `from` with the can moved to (x, y) at height z.
pub(crate) fn can_at(from: &Config, x: f64, y: f64, z: f64) -> Config {
    let mut c = from.clone();
    c.objects[0] = ObjectPose::new(x, y, z, 0.0);
    c
}

/// A generator for one test.
pub(crate) fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}
