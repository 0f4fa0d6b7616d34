//! Which of a robot's self-collision pairs always touch: found by sampling configurations, as
//! MoveIt's setup assistant does, and left out of the checks.
//!
//! A pair that touches wherever the joints are (a hand and the fingers on it, two links whose
//! meshes overlap at their joint, a torso plate under the shoulder) would put every
//! configuration in collision; checking it says nothing about a plan. The sample is seeded, so
//! a model always gets the same pairs.

use mopl_core::robot::Robot;
use mopl_core::{CollisionWorld, Iso3, Rng};
use rand::{RngExt, SeedableRng};

/// Configurations sampled; a pair is excluded only when it touches in every one.
pub const SAMPLES: usize = 1000;

/// The robot's self-collision pairs that touch in every one of [`SAMPLES`] configurations
/// drawn uniformly within the joint limits, sorted. Shapes the collision world cannot build
/// exclude nothing here: the scenario's checks report them with their link.
pub(crate) fn always_touching(robot: &dyn Robot) -> Vec<(usize, usize)> {
    let mut left: Vec<(usize, usize)> = robot.self_collision_pairs().to_vec();
    if left.is_empty() {
        return left;
    }
    let Ok(world) = CollisionWorld::new(robot, &[], &[]) else {
        return Vec::new();
    };
    let mut rng = Rng::seed_from_u64(0x5e1f);
    let mut q = vec![0.0; robot.dof()];
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    for _ in 0..SAMPLES {
        for (v, l) in q.iter_mut().zip(robot.limits()) {
            *v = rng.random_range(l.min..=l.max);
        }
        robot.link_poses(&q, &mut poses);
        left.retain(|&(a, b)| world.links_touch(a, b, &poses));
        if left.is_empty() {
            break;
        }
    }
    left.sort_unstable();
    left
}
