//! `Pull`: a holonomic base drives to the side of an object it wants the object to move towards,
//! stands `stand_off` from its centre, takes hold of it and backs away in a straight line,
//! dragging it along on its support. What a push cannot do: move an object out of a dead end
//! that the robot can never get behind.

use mopl_core::primitive::Approach;
use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{
    Config, Contact, ObjectPose, ParamError, Point3, Primitive, PrimitiveKind, Problem,
    PropagateCtx, Propagation, Segment,
};
use serde::Deserialize;

use crate::KIND;

fn unlimited() -> f64 {
    f64::INFINITY
}

/// Parameters of [`Pull`], as a scenario file writes them: `(stand_off: 0.41, max_length: 2.0)`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PullParams {
    /// Horizontal distance from the tool frame (the base's centre) to the object's centre while
    /// pulling, ahead of the object along its motion (m).
    pub stand_off: f64,
    /// Height of the tool frame above the object's centre while pulling (m).
    #[serde(default)]
    pub height_offset: f64,
    /// Longest pull one application makes (m); longer pulls are partial.
    #[serde(default = "unlimited")]
    pub max_length: f64,
}

/// Pulls one object in a straight line on its support.
#[derive(Debug, Clone)]
pub struct Pull {
    name: String,
    params: PullParams,
}

/// Shortest pull worth making (m): below this, pulling is numerical noise.
const MIN_PULL: f64 = 1e-6;

impl Pull {
    /// The primitive, registered as `name`.
    pub fn new(name: impl Into<String>, params: PullParams) -> Result<Self, ParamError> {
        ParamError::positive("stand_off", params.stand_off)?;
        ParamError::positive("max_length", params.max_length)?;
        if !params.height_offset.is_finite() {
            return Err(ParamError::new(
                "height_offset",
                "height_offset must be a finite number",
            ));
        }
        Ok(Pull {
            name: name.into(),
            params,
        })
    }

    /// Can the object be pulled from `from` to `to`? A pull keeps height and yaw and stays on
    /// one support.
    fn pullable(&self, from: &ObjectPose, to: &ObjectPose, problem: &Problem) -> bool {
        let tol = problem.tolerance;
        (from.z - to.z).abs() <= tol
            && mopl_core::space::angle_diff(from.yaw, to.yaw).abs() <= tol
            && problem
                .supports
                .iter()
                .any(|s| s.holds(from, tol) && s.holds(to, tol))
    }

    /// The tool at `stand_off` ahead of an object at `at` along `dir`.
    fn tool_goal(&self, at: &ObjectPose, dir: (f64, f64)) -> IkGoal {
        IkGoal {
            position: Point3::new(
                at.x + self.params.stand_off * dir.0,
                at.y + self.params.stand_off * dir.1,
                at.z + self.params.height_offset,
            ),
            orientation: Orientation::Free,
        }
    }
}

/// The label of the drive to the pulling pose: a transit primitive of the problem that moves
/// along straight joint-space lines (the rule for a nested drive: it is labelled with a
/// transit primitive of the scenario, so the plan can be replayed and validated).
fn transit_label(problem: &Problem) -> Option<&str> {
    problem
        .primitives
        .iter()
        .find(|p| p.kind() == PrimitiveKind::Transit && p.straight_line_shortcuts())
        .map(|p| p.name())
}

impl Primitive for Pull {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transport
    }

    fn contact_kinds(&self) -> Vec<&str> {
        vec![KIND]
    }

    /// The tool stands `stand_off` ahead of the object along the pull.
    fn approach(&self) -> Option<Approach> {
        Some(Approach {
            ahead: self.params.stand_off,
        })
    }

    /// Useful when every object rests on a support and some object must slide to another point
    /// of its support.
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        from.objects.iter().all(|o| problem.support_of(o).is_some())
            && from
                .moved_objects(towards, problem.tolerance)
                .any(|i| self.pullable(&from.objects[i], &towards.objects[i], problem))
    }

    /// Pulls the pullable object nearest to the tool towards its pose in `towards`: a straight
    /// drive to `stand_off` ahead of it (labelled as the problem's transit), then one straight
    /// line of the base with the object in tow.
    fn propagate(&self, from: &Config, towards: &Config, ctx: &mut PropagateCtx) -> Propagation {
        let problem = ctx.problem;
        let tool = Point3::from(problem.robot.tool_pose(&from.robot).translation.vector);
        let nearest = from.nearest_moved_object(towards, problem.tolerance, &tool, |i| {
            self.pullable(&from.objects[i], &towards.objects[i], problem)
        });
        let (Some(i), Some(kind), Some(transit)) = (
            nearest,
            problem.contact_kinds.id(KIND),
            transit_label(problem),
        ) else {
            return Propagation::default();
        };
        let (a, b) = (from.objects[i], towards.objects[i]);
        let full = (b.x - a.x).hypot(b.y - a.y);
        if full < MIN_PULL {
            return Propagation::default();
        }
        let dir = ((b.x - a.x) / full, (b.y - a.y) / full);
        let length = full.min(self.params.max_length);
        let end = if length >= full {
            b
        } else {
            ObjectPose {
                x: a.x + dir.0 * length,
                y: a.y + dir.1 * length,
                ..a
            }
        };
        let Some(q_stand) = ctx.solve_ik(&self.tool_goal(&a, dir), &from.robot) else {
            return Propagation::default();
        };
        let Some(q_end) = ctx.solve_ik(&self.tool_goal(&end, dir), &q_stand) else {
            return Propagation::default();
        };
        let at = |q: Vec<f64>| Config {
            robot: q,
            objects: from.objects.clone(),
        };
        let mut segments = Vec::new();
        if from.robot != q_stand {
            segments.push(Segment::line(
                transit,
                Contact::FREE,
                from.clone(),
                at(q_stand.clone()),
            ));
        }
        let mut pulled = at(q_end);
        pulled.objects[i] = end;
        let reached = pulled.approx_eq(towards, 0.0);
        segments.push(Segment::line(
            &self.name,
            Contact::with(kind, i),
            at(q_stand),
            pulled,
        ));
        Propagation { segments, reached }
    }
}
