//! `Sidestep`: a transit primitive that moves the robot one joint at a time — for a planar base
//! an L-shaped path, x first and then y (or the other way round) — with every object left where
//! it is.

use mopl_core::{
    Config, Contact, Primitive, PrimitiveKind, Problem, PropagateCtx, Propagation, Segment,
};
use rand::seq::SliceRandom;
use serde::Deserialize;

/// The order in which [`Sidestep`] moves the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum LegOrder {
    /// Joint 0 first, then joint 1, … (x, then y for a planar base).
    #[default]
    Ascending,
    /// The last joint first.
    Descending,
    /// A new order at every application, drawn from the planner's generator: when one corner
    /// is blocked, a later attempt may take the other.
    Random,
}

/// Parameters of [`Sidestep`], as a scenario file writes them: `(order: Random)`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SidestepParams {
    /// Which joint moves first; `Ascending` when left out.
    #[serde(default)]
    pub order: LegOrder,
}

/// Moves the robot along one joint axis at a time; objects unchanged.
///
/// It plans in empty space like every primitive: the planner checks the legs for collisions and
/// truncates them, so an L whose corner is blocked yields only its free part.
#[derive(Debug, Clone)]
pub struct Sidestep {
    name: String,
    params: SidestepParams,
}

impl Sidestep {
    /// The primitive, registered as `name`.
    pub fn new(name: impl Into<String>, params: SidestepParams) -> Self {
        Sidestep {
            name: name.into(),
            params,
        }
    }

    /// The joints in the order they move, for a robot with `dof` joints.
    fn order(&self, dof: usize, ctx: &mut PropagateCtx) -> Vec<usize> {
        let mut joints: Vec<usize> = (0..dof).collect();
        match self.params.order {
            LegOrder::Ascending => {}
            LegOrder::Descending => joints.reverse(),
            LegOrder::Random => joints.shuffle(ctx.rng),
        }
        joints
    }
}

impl Primitive for Sidestep {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transit
    }

    /// Useful when only the robot differs, as for a straight transit.
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        from.robot != towards.robot
            && from
                .moved_objects(towards, problem.tolerance)
                .next()
                .is_none()
    }

    /// One segment whose waypoints are the corners: each leg sets one more joint to its target
    /// value. Joints already at their target make no leg, so a move along one axis is a single
    /// straight piece.
    fn propagate(&self, from: &Config, towards: &Config, ctx: &mut PropagateCtx) -> Propagation {
        let mut waypoints = vec![from.clone()];
        let mut corner = from.clone();
        for j in self.order(from.robot.len(), ctx) {
            if corner.robot[j] != towards.robot[j] {
                corner.robot[j] = towards.robot[j];
                waypoints.push(corner.clone());
            }
        }
        if waypoints.len() < 2 {
            // Already there: nothing to do, and an empty propagation says so.
            return Propagation {
                segments: Vec::new(),
                reached: true,
            };
        }
        Propagation {
            segments: vec![Segment {
                primitive: self.name.clone(),
                contact: Contact::FREE,
                waypoints,
            }],
            reached: true,
        }
    }
}
