//! Each check passes a well-behaved plugin and catches a broken one, on a ball robot in an
//! empty room with one can.

use std::sync::Arc;

use rand::SeedableRng;

use super::*;
use crate::collision::Shape;
use crate::goal::{CoordGoal, Goal, ObjectGoal};
use crate::problem::{Object, ProblemParts, Support};
use crate::stats::{Outcome, OutcomeKind, PlanStats};
use crate::test_ball::Ball;
use crate::trajectory::{Segment, Trajectory};

/// The ways the test plugins can be broken.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fault {
    None,
    /// Sampler: joints beyond the limits. Metric: ρ(v, v) = 1. Primitive: a foreign label.
    /// Planner: a plan that misses the goal.
    First,
    /// Metric: a tool bound factor too large. Primitive: starts off `from`. Planner: never
    /// solves.
    Second,
}

/// Uniform in the limits, objects uniform on the floor.
struct Uniform(Fault);

impl Sampler for Uniform {
    fn name(&self) -> &str {
        "uniform"
    }
    fn sample(&self, problem: &Problem, _direction: Direction, rng: &mut Rng) -> Sample {
        Sample {
            robot: Some(self.robot(problem, rng)),
            objects: (0..problem.objects.len())
                .map(|i| Some(self.object_pose(problem, i, rng)))
                .collect(),
        }
    }
    fn robot(&self, _problem: &Problem, rng: &mut Rng) -> Vec<f64> {
        let r = if self.0 == Fault::First { 3.0 } else { 2.0 };
        vec![rng.random_range(-r..=r), rng.random_range(-r..=r)]
    }
    fn object_pose(&self, _problem: &Problem, _i: usize, rng: &mut Rng) -> ObjectPose {
        ObjectPose::new(
            rng.random_range(-1.5..=1.5),
            rng.random_range(-1.5..=1.5),
            0.5,
            0.0,
        )
    }
}

/// The tool distance, with a tool bound factor of 1.
struct ToolDistance(Fault);

impl Metric for ToolDistance {
    fn name(&self) -> &str {
        "tool"
    }
    fn distance(&self, v: VertexView, q: &Query) -> f64 {
        let d = q.tool.map_or(0.0, |t| {
            (t.translation.vector - v.tool.translation.vector).norm()
        });
        if self.0 == Fault::First { d + 1.0 } else { d }
    }
    fn tool_lower_bound_factor(&self) -> f64 {
        if self.0 == Fault::Second { 10.0 } else { 1.0 }
    }
}

/// A straight joint-space line, objects unchanged.
struct Line(Fault);

impl Primitive for Line {
    fn name(&self) -> &str {
        "line"
    }
    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transit
    }
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        from.robot != towards.robot
            && from
                .moved_objects(towards, problem.tolerance)
                .next()
                .is_none()
    }
    fn propagate(&self, from: &Config, towards: &Config, _ctx: &mut PropagateCtx) -> Propagation {
        let mut a = from.clone();
        if self.0 == Fault::Second {
            a.robot[0] += 1e-3;
        }
        let b = Config {
            robot: towards.robot.clone(),
            objects: from.objects.clone(),
        };
        let label = if self.0 == Fault::First {
            "other"
        } else {
            "line"
        };
        Propagation {
            segments: vec![Segment::line(
                label,
                PrimitiveKind::Transit,
                Contact::Free,
                a,
                b,
            )],
            reached: true,
        }
    }
}

/// Plans the straight line from the start to the goal.
struct Straight(Fault);

impl Planner for Straight {
    fn name(&self) -> &str {
        "straight"
    }
    fn plan(&self, ctx: &PlanContext) -> Outcome {
        let p = ctx.problem;
        let mut end = p.start.clone();
        end.robot = p.goal.robot.iter().map(|g| g.project(0.0)).collect();
        if self.0 == Fault::First {
            end.robot[0] += 0.5;
        }
        let solved = self.0 != Fault::Second;
        Outcome {
            kind: if solved {
                OutcomeKind::Solved
            } else {
                OutcomeKind::TimedOut
            },
            trajectory: solved.then(|| Trajectory {
                segments: vec![Segment::line(
                    "line",
                    PrimitiveKind::Transit,
                    Contact::Free,
                    p.start.clone(),
                    end,
                )],
            }),
            stats: PlanStats::default(),
        }
    }
}

/// An empty 4 × 4 m room; the ball at (−1, −1) must reach (1, 1); a can at (−1, 1), off the
/// straight way.
fn problem(lazy: bool) -> Problem {
    Problem::new(ProblemParts {
        name: "room".into(),
        robot: Arc::new(Ball::with_lazy_bound(lazy)),
        obstacles: Vec::new(),
        objects: vec![Object {
            name: "can".into(),
            shape: Shape::Cylinder {
                radius: 0.2,
                half_height: 0.25,
            },
        }],
        supports: vec![Support {
            name: "floor".into(),
            x: (-1.5, 1.5),
            y: (-1.5, 1.5),
            z: 0.5,
        }],
        sampling_box: None,
        primitives: vec![Box::new(Line(Fault::None))],
        start: Config {
            robot: vec![-1.0, -1.0],
            objects: vec![ObjectPose::new(-1.0, 1.0, 0.5, 0.0)],
        },
        goal: Goal {
            robot: vec![CoordGoal::Fixed(1.0); 2],
            objects: vec![ObjectGoal::FREE],
            tolerance: 1e-6,
        },
        resolution: 0.05,
    })
    .unwrap()
}

fn rng() -> Rng {
    Rng::seed_from_u64(7)
}

#[test]
fn the_robot_check_catches_an_underestimated_displacement() {
    let s = Uniform(Fault::None);
    check_robot(&Ball::new(), &problem(false), &s, &mut rng(), 8).unwrap();
    let p = problem(true);
    let e = check_robot(&*p.robot, &p, &s, &mut rng(), 8).unwrap_err();
    assert!(e.contains("underestimates"), "{e}");
}

#[test]
fn the_sampler_check_catches_joints_beyond_the_limits() {
    let p = problem(false);
    check_sampler(&Uniform(Fault::None), &p, &mut rng(), 8).unwrap();
    let e = check_sampler(&Uniform(Fault::First), &p, &mut rng(), 8).unwrap_err();
    assert!(
        e.starts_with("sampler `uniform`") && e.contains("outside [-2, 2]"),
        "{e}"
    );
}

#[test]
fn the_metric_check_catches_a_distance_to_itself_and_a_bound_too_high() {
    let (p, s) = (problem(false), Uniform(Fault::None));
    check_metric(&ToolDistance(Fault::None), &p, &s, &mut rng(), 8).unwrap();
    let e = check_metric(&ToolDistance(Fault::First), &p, &s, &mut rng(), 8).unwrap_err();
    assert!(e.contains("ρ(v, v) = 1e0, not 0"), "{e}");
    let e = check_metric(&ToolDistance(Fault::Second), &p, &s, &mut rng(), 8).unwrap_err();
    assert!(e.contains("tool_lower_bound_factor 10"), "{e}");
}

#[test]
fn the_primitive_check_catches_a_foreign_label_and_a_gap() {
    let (p, s) = (problem(false), Uniform(Fault::None));
    let r = check_primitive(&Line(Fault::None), &p, &s, &mut rng(), 4).unwrap();
    assert_eq!((r.useful, r.moved, r.reached), (4, 4, 4), "{r:?}");
    let e = check_primitive(&Line(Fault::First), &p, &s, &mut rng(), 4).unwrap_err();
    assert!(e.contains("labelled `other`"), "{e}");
    let e = check_primitive(&Line(Fault::Second), &p, &s, &mut rng(), 4).unwrap_err();
    assert!(e.contains("away from `from`"), "{e}");
}

#[test]
fn the_planner_check_catches_an_invalid_plan_and_a_low_success_rate() {
    let (p, s, m) = (
        problem(false),
        Uniform(Fault::None),
        ToolDistance(Fault::None),
    );
    let check = |planner: &dyn Planner, min: f64| {
        check_planner(planner, &p, &s, &m, &[1, 2], Duration::from_secs(1), min)
    };
    let r = check(&Straight(Fault::None), 1.0).unwrap();
    assert_eq!((r.runs, r.solved), (2, 2));
    let e = check(&Straight(Fault::First), 0.0).unwrap_err();
    assert!(e.contains("seed 1") && e.contains("not in the goal"), "{e}");
    let e = check(&Straight(Fault::Second), 0.5).unwrap_err();
    assert!(
        e.contains("solved 0 of 2 runs") && e.contains("[1, 2]"),
        "{e}"
    );
    assert_eq!(
        check(&Straight(Fault::Second), 0.0).unwrap().unsolved_seeds,
        [1, 2]
    );
}
