//! Static checks of a problem that a planner cannot make quickly: a robot goal in collision,
//! an object goal inside an obstacle, a primitive that can never act or reach. Each
//! finding names what it is about, so the scenario layer can point into the file.
//!
//! A run that would end at its timeout because of one of these ends before it starts instead:
//! the checks look at the goal alone, not at the way there, so what they call an error is
//! one for certain, and what they cannot be sure of is a warning.

use std::fmt;

use crate::robot::Robot;
use crate::{BodyId, CoordGoal, Iso3, ObjectPose, Problem, Rng};

/// What a finding is about: the part of the scenario to point at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subject {
    /// The robot's goal configuration.
    RobotGoal,
    /// Object `i`'s start.
    ObjectStart(usize),
    /// Object `i`'s goal.
    ObjectGoal(usize),
    /// Primitive `i` of the problem.
    Primitive(usize),
}

/// How sure a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// No plan can exist: planning would run to its timeout.
    Error,
    /// Planning may fail or be slow for this reason; the check could not be sure.
    Warning,
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        })
    }
}

/// One thing a static check found.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// What it is about.
    pub subject: Subject,
    /// How sure it is.
    pub severity: Severity,
    /// What is wrong, in a sentence.
    pub message: String,
    /// The bodies involved (an obstacle a goal collides with), for pointing at their
    /// declarations.
    pub bodies: Vec<BodyId>,
}

impl Finding {
    /// An error about `subject`.
    pub fn error(subject: Subject, message: impl Into<String>) -> Finding {
        Finding {
            subject,
            severity: Severity::Error,
            message: message.into(),
            bodies: Vec::new(),
        }
    }

    /// A warning about `subject`.
    pub fn warning(subject: Subject, message: impl Into<String>) -> Finding {
        Finding {
            severity: Severity::Warning,
            ..Finding::error(subject, message)
        }
    }
}

/// Yaws tried for an object goal whose yaw is free: a box may fit a pocket turned only.
const FREE_YAWS: usize = 24;

/// Every static finding about `problem`: the goals', then each primitive's own
/// ([`crate::Primitive::diagnose`]), in order.
pub fn diagnose(problem: &Problem, rng: &mut Rng) -> Vec<Finding> {
    let mut out = robot_goal(problem);
    for i in 0..problem.objects.len() {
        out.extend(object_goal(problem, i));
    }
    for (i, p) in problem.primitives.iter().enumerate() {
        out.extend(p.diagnose(problem, rng).into_iter().map(|mut f| {
            if f.subject == Subject::Primitive(usize::MAX) {
                f.subject = Subject::Primitive(i);
            }
            f
        }));
    }
    out
}

/// The robot's goal, when it fixes every joint: free of the obstacles and of itself.
fn robot_goal(problem: &Problem) -> Vec<Finding> {
    let robot = &*problem.robot;
    let Some(q) = problem
        .goal
        .robot
        .iter()
        .map(|g| match g {
            CoordGoal::Fixed(v) => Some(*v),
            _ => None,
        })
        .collect::<Option<Vec<f64>>>()
    else {
        return Vec::new();
    };
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(&q, &mut poses);
    let world = &problem.world;
    if let Some((a, b)) = world.robot_obstacle_collision(&poses) {
        let mut f = Finding::error(
            Subject::RobotGoal,
            format!(
                "the goal configuration is in collision: `{}` and `{}`",
                world.name(a),
                world.name(b)
            ),
        );
        f.bodies = vec![a, b];
        return vec![f];
    }
    self_collision(robot, world, &poses)
        .map(|(a, b)| {
            Finding::error(
                Subject::RobotGoal,
                format!(
                    "the goal configuration collides with itself: `{}` and `{}`",
                    robot.links()[a].name,
                    robot.links()[b].name
                ),
            )
        })
        .into_iter()
        .collect()
}

fn self_collision(
    robot: &dyn Robot,
    world: &crate::CollisionWorld,
    poses: &[Iso3],
) -> Option<(usize, usize)> {
    robot
        .self_collision_pairs()
        .iter()
        .copied()
        .find(|&(a, b)| world.links_touch(a, b, poses))
}

/// Object `i`'s goal, when it fixes the position: free of the obstacles at some allowed yaw.
/// (Whether it rests on a support, or may be held there, the problem's construction checks.)
fn object_goal(problem: &Problem, i: usize) -> Vec<Finding> {
    let goal = &problem.goal.objects[i];
    let [
        CoordGoal::Fixed(x),
        CoordGoal::Fixed(y),
        CoordGoal::Fixed(z),
        yaw,
    ] = goal.coords
    else {
        return Vec::new();
    };
    let start = problem.start.objects[i];
    let name = &problem.objects[i].name;
    let at = goal.project(&ObjectPose { x, y, z, ..start });
    let mut out = Vec::new();
    let yaws: Vec<f64> = match yaw {
        CoordGoal::Fixed(v) => vec![v],
        _ if problem.objects[i].shape.is_round() => vec![at.yaw],
        CoordGoal::Range(lo, hi) => (0..FREE_YAWS)
            .map(|k| lo + (hi - lo) * k as f64 / (FREE_YAWS - 1) as f64)
            .collect(),
        CoordGoal::Free => (0..FREE_YAWS)
            .map(|k| std::f64::consts::TAU * k as f64 / FREE_YAWS as f64)
            .collect(),
    };
    let hits: Vec<Option<BodyId>> = yaws
        .iter()
        .map(|&yaw| {
            problem
                .world
                .object_obstacle_collision(i, &ObjectPose { yaw, ..at })
        })
        .collect();
    if hits.iter().all(Option::is_some)
        && let Some(&Some(obstacle)) = hits.first()
    {
        let turned = if yaws.len() > 1 { " at every yaw" } else { "" };
        let mut f = Finding::error(
            Subject::ObjectGoal(i),
            format!(
                "the goal of `{name}` is inside obstacle `{}`{turned}",
                problem.world.name(obstacle)
            ),
        );
        f.bodies = vec![obstacle];
        out.push(f);
    }
    out
}
