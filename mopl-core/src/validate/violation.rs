//! What the validator reports: the first thing wrong with a plan, where it is (segment and
//! position along it) and what it is, each with a message that names the bodies and figures.

use thiserror::Error;

use crate::contact::Side;

/// The first thing wrong with a plan, in path order.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}", self.message())]
pub struct Violation {
    /// Index of the segment.
    pub segment: usize,
    /// Name of the primitive that made the segment (empty for an empty plan).
    pub primitive: String,
    /// Where along the segment, in [0, 1]: waypoint `k` of `m` sits at `k / (m − 1)` and each
    /// piece between waypoints is parameterised linearly.
    pub t: f64,
    /// What is wrong.
    pub kind: ViolationKind,
}

impl Violation {
    fn message(&self) -> String {
        match self.kind {
            ViolationKind::EmptyPlan => self.kind.to_string(),
            _ => format!(
                "segment {} ({}, t = {:.3}): {}",
                self.segment, self.primitive, self.t, self.kind
            ),
        }
    }
}

/// The ways a plan can be wrong. Object and body names are the problem's; `contact` is the
/// name of the segment's contact kind.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ViolationKind {
    /// The plan has no segments.
    #[error("the plan has no segments")]
    EmptyPlan,
    /// A segment has fewer than two waypoints.
    #[error("has {count} waypoint(s), at least 2 are needed")]
    TooFewWaypoints {
        /// How many it has.
        count: usize,
    },
    /// A waypoint has the wrong number of coordinates.
    #[error("waypoint {waypoint} has {got} {subspace} coordinates, the problem has {expected}")]
    Dimension {
        /// Index of the waypoint in the segment.
        waypoint: usize,
        /// `"robot"` or `"objects"`.
        subspace: &'static str,
        /// What the problem has.
        expected: usize,
        /// What the waypoint has.
        got: usize,
    },
    /// A waypoint has a NaN or infinite coordinate.
    #[error("waypoint {waypoint} has a coordinate that is not finite")]
    NotFinite {
        /// Index of the waypoint in the segment.
        waypoint: usize,
    },
    /// A segment does not start where the previous one ended (or, for the first, at the
    /// problem's start).
    #[error("starts {gap:.3e} away from {}", match after {
        Some(s) => format!("where segment {s} ended"),
        None => "the problem's start".to_owned(),
    })]
    Discontinuity {
        /// Largest coordinate difference.
        gap: f64,
        /// The segment it should continue; `None` for the first, which starts at the start.
        after: Option<usize>,
    },
    /// The segment is labelled with a primitive the problem does not have (nor the planner's
    /// own label).
    #[error("is labelled `{label}`, which names no primitive of the scenario (known: {})",
        known.join(", "))]
    UnknownPrimitive {
        /// The label.
        label: String,
        /// The labels the problem knows.
        known: Vec<String>,
    },
    /// The contact names a kind the problem's table does not have.
    #[error("its contact kind (number {index}) is not one of the problem's {count}")]
    UnknownContactKind {
        /// The kind's index.
        index: usize,
        /// How many kinds the problem has.
        count: usize,
    },
    /// A kind with object rules names no object, or a kind without names one.
    #[error("{}", match object {
        Some(o) => format!("contact `{contact}` involves no object, but object {o} is named"),
        None => format!("contact `{contact}` needs the object it involves"),
    })]
    ContactObject {
        /// The contact kind.
        contact: String,
        /// The object named, if any.
        object: Option<usize>,
    },
    /// The contact names an object the problem does not have.
    #[error("the contact names object {object}, the problem has {objects} object(s)")]
    ObjectOutOfRange {
        /// The index named.
        object: usize,
        /// Number of objects in the problem.
        objects: usize,
    },
    /// A piece is too long to be checked at the resolution.
    #[error("a piece changes a coordinate by {delta:.3e}, too far to check at the resolution")]
    TooLong {
        /// Its largest coordinate change.
        delta: f64,
    },
    /// A joint leaves its limits.
    #[error("joint {joint} = {value:.6} is outside [{min}, {max}]")]
    JointLimit {
        /// Index of the joint.
        joint: usize,
        /// Its value.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// Two bodies that must not touch do.
    #[error("`{a}` collides with `{b}`")]
    Collision {
        /// One body.
        a: String,
        /// The other.
        b: String,
    },
    /// An object that may not move (not in contact, or in a contact that keeps it still)
    /// moves.
    #[error("`{object}` moves by {delta:.3e} though its contact keeps it still")]
    ObjectMoved {
        /// The object.
        object: String,
        /// Largest coordinate change from its pose at the segment's start.
        delta: f64,
    },
    /// A sliding object changes its height or orientation.
    #[error(
        "`{object}` in contact `{contact}` changes height by {dz:.3e} m and turns by {dyaw:.3e} rad"
    )]
    LeftPlane {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
        /// Change of height (m).
        dz: f64,
        /// Turn (rad): of the yaw, or of the attitude where that is larger.
        dyaw: f64,
    },
    /// An object sliding along a straight line leaves the line from its start to its end
    /// position.
    #[error("`{object}` in contact `{contact}` is {deviation:.3e} m off its straight line")]
    OffLine {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
        /// Distance from the line (m).
        deviation: f64,
    },
    /// An object sliding along a straight line moves back along it.
    #[error("`{object}` in contact `{contact}` moves {by:.3e} m back along its line")]
    Backwards {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
        /// How far back from the furthest point reached (m).
        by: f64,
    },
    /// A sliding object does not rest on one and the same support surface throughout.
    #[error("`{object}` in contact `{contact}` does not stay on one support surface")]
    OffSupport {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
    },
    /// The robot's tool links are too far from the object they must touch.
    #[error("the tool lost contact `{contact}` with `{object}` (gap {gap:.4} m)")]
    LostContact {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
        /// Gap between the object and the nearest tool link (m).
        gap: f64,
    },
    /// The tool touches the object on the wrong side: the nearest point of its tool links is
    /// not where the contact kind's [`Side`] puts it along the object's motion.
    #[error("the tool is not {} `{object}` in contact `{contact}` (object leads by {lead:.4} m)",
        match side { Side::Behind => "behind", Side::Ahead => "ahead of", Side::Any => "at" })]
    WrongSide {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
        /// Where the tool must be.
        side: Side,
        /// How far the object's centre is ahead of that point along the motion (m).
        lead: f64,
    },
    /// A segment whose contact needs the tool at the object at its start starts out of reach.
    #[error("`{object}` is out of the tool's reach for contact `{contact}` (gap {gap:.4} m)")]
    OutOfReach {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
        /// Gap between the object and the nearest tool link (m).
        gap: f64,
    },
    /// An attached object moves relative to the tool.
    #[error(
        "`{object}` in contact `{contact}` slips in the grasp by {offset:.3e} m and {angle:.3e} rad"
    )]
    Slipped {
        /// The object.
        object: String,
        /// The contact kind.
        contact: String,
        /// Drift of its position in the tool frame (m).
        offset: f64,
        /// Change of its orientation relative to the tool (rad).
        angle: f64,
    },
    /// At the end of a segment an object that is not attached rests on no support surface.
    #[error("`{object}` is left resting on no support surface")]
    NotSupported {
        /// The object.
        object: String,
    },
    /// The final configuration is not in the goal set.
    #[error("the final configuration is not in the goal: {what}")]
    GoalNotReached {
        /// The first coordinate that misses, in words.
        what: String,
    },
}
