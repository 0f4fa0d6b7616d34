//! `Push` for a mobile robot: stand behind the object at a stand-off along the push direction,
//! reach that pose by a nested `Transit`, then push straight; the object slides on its support.

use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{
    Config, Contact, ObjectPose, Point3, Primitive, PrimitiveKind, Problem, PropagateCtx,
    Propagation, Segment,
};
use serde::Deserialize;

use crate::Transit;

fn default_max_length() -> f64 {
    f64::INFINITY
}

/// Parameters of [`Push`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushParams {
    /// Horizontal distance from the tool frame to the object's centre while pushing (m).
    pub stand_off: f64,
    /// Height of the tool frame above the object's centre while pushing (m).
    #[serde(default)]
    pub height_offset: f64,
    /// Longest push one application makes (m); longer pushes are partial.
    #[serde(default = "default_max_length")]
    pub max_length: f64,
}

/// Pushes one object in a straight line on its support.
#[derive(Debug, Clone)]
pub struct Push {
    name: String,
    params: PushParams,
    transit: Transit,
}

/// Shortest push worth making (m): below this, pushing is numerical noise.
const MIN_PUSH: f64 = 1e-6;

impl Push {
    /// The primitive, registered as `name`; `transit` reaches the pushing pose.
    pub fn new(
        name: impl Into<String>,
        params: PushParams,
        transit: Transit,
    ) -> Result<Self, String> {
        if !(params.stand_off.is_finite() && params.stand_off > 0.0) {
            return Err(format!(
                "stand_off must be a finite number > 0, got {}",
                params.stand_off
            ));
        }
        if params.max_length.is_nan() || params.max_length <= 0.0 {
            return Err(format!("max_length must be > 0, got {}", params.max_length));
        }
        if !params.height_offset.is_finite() {
            return Err("height_offset must be finite".into());
        }
        Ok(Push {
            name: name.into(),
            params,
            transit,
        })
    }

    /// Can object `i` be pushed from its pose in `from` to its pose in `towards`? Pushing keeps
    /// height and yaw and stays on one support.
    fn pushable(&self, from: &ObjectPose, to: &ObjectPose, problem: &Problem) -> bool {
        let tol = problem.tolerance;
        (from.z - to.z).abs() <= tol
            && (mopl_core::space::angle_diff(from.yaw, to.yaw)).abs() <= tol
            && problem
                .supports
                .iter()
                .any(|s| s.holds(from, tol) && s.holds(to, tol))
    }

    fn tool_goal(&self, at: &ObjectPose, dir: (f64, f64)) -> IkGoal {
        IkGoal {
            position: Point3::new(
                at.x - self.params.stand_off * dir.0,
                at.y - self.params.stand_off * dir.1,
                at.z + self.params.height_offset,
            ),
            orientation: Orientation::Free,
        }
    }
}

impl Primitive for Push {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transfer
    }

    /// Useful when every object rests on a support and some object must slide to another point
    /// of its support.
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        from.objects.iter().all(|o| problem.support_of(o).is_some())
            && from
                .moved_objects(towards, problem.tolerance)
                .any(|i| self.pushable(&from.objects[i], &towards.objects[i], problem))
    }

    /// Pushes the pushable object nearest to the tool towards its pose in `towards`.
    fn propagate(&self, from: &Config, towards: &Config, ctx: &mut PropagateCtx) -> Propagation {
        let problem = ctx.problem;
        let tool = problem.robot.tool_pose(&from.robot).translation.vector;
        let nearest = from
            .moved_objects(towards, problem.tolerance)
            .filter(|&i| self.pushable(&from.objects[i], &towards.objects[i], problem))
            .map(|i| {
                let o = &from.objects[i];
                let d = (o.x - tool.x).powi(2) + (o.y - tool.y).powi(2) + (o.z - tool.z).powi(2);
                (i, d)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        let Some((i, _)) = nearest else {
            return Propagation::default();
        };
        let (a, b) = (from.objects[i], towards.objects[i]);
        let full = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
        if full < MIN_PUSH {
            return Propagation::default();
        }
        let dir = ((b.x - a.x) / full, (b.y - a.y) / full);
        let length = full.min(self.params.max_length);
        let end = if length >= full {
            b
        } else {
            ObjectPose::new(a.x + dir.0 * length, a.y + dir.1 * length, a.z, a.yaw)
        };
        let Some(q_stand) = ctx.solve_ik(&self.tool_goal(&a, dir), &from.robot) else {
            return Propagation::default();
        };
        let Some(q_end) = ctx.solve_ik(&self.tool_goal(&end, dir), &q_stand) else {
            return Propagation::default();
        };
        let mut segments: Vec<Segment> = self.transit.line_to(from, &q_stand).into_iter().collect();
        let stand = Config {
            robot: q_stand,
            objects: from.objects.clone(),
        };
        let mut pushed = Config {
            robot: q_end,
            objects: from.objects.clone(),
        };
        pushed.objects[i] = end;
        let reached = pushed.approx_eq(towards, 0.0);
        segments.push(Segment::line(
            &self.name,
            PrimitiveKind::Transfer,
            Contact::Push { object: i },
            stand,
            pushed,
        ));
        Propagation { segments, reached }
    }
}
