//! Each check passes a well-behaved plugin and catches a broken one, on a ball robot in an
//! empty room with one can.

use std::sync::Arc;

use rand::SeedableRng;

use super::*;
use crate::contact::Contact;
use crate::goal::{CoordGoal, Goal, ObjectGoal};
use crate::metric::MetricBounds;
use crate::problem::{Object, ProblemParts, Support};
use crate::shape::Shape;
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
    /// solves. Index: answers with the newest vertex.
    Second,
    /// Planner: another plan every run.
    Third,
    /// Planner: claims a cost above its plan's.
    Fourth,
}

/// Uniform in the limits, objects uniform on the floor.
struct Uniform(Fault);

impl Sampler for Uniform {
    fn name(&self) -> &str {
        "uniform"
    }
    fn sample(&self, problem: &Problem, rng: &mut Rng) -> Sample {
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
    fn bounds(&self) -> Option<&dyn MetricBounds> {
        Some(self)
    }
}

impl MetricBounds for ToolDistance {
    fn group_lower_bound(&self, _objects: &[ObjectPose], tools: &ToolBox, q: &Query) -> f64 {
        q.tool
            .map_or(0.0, |t| tools.distance_to(&t.translation.vector))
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
            segments: vec![Segment::line(label, Contact::FREE, a, b)],
            reached: true,
        }
    }
}

/// Plans the straight line from the start to the goal.
struct Straight(Fault);

/// Runs of [`Straight`] with [`Fault::Third`] so far: its plans change from run to run.
static RUNS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

impl Planner for Straight {
    fn name(&self) -> &str {
        "straight"
    }
    fn transition_cost(&self) -> Option<f64> {
        Some(1.0)
    }
    fn plan(&self, ctx: &PlanContext) -> Outcome {
        let p = ctx.problem;
        let mut end = p.start.clone();
        end.robot = p.goal.robot.iter().map(|g| g.project(0.0)).collect();
        if self.0 == Fault::First {
            end.robot[0] += 0.5;
        }
        let mut via = p.start.clone();
        if self.0 == Fault::Third {
            let n = RUNS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            via.robot[1] += 0.01 * (n % 7) as f64;
        }
        let solved = self.0 != Fault::Second;
        let plan = Trajectory {
            segments: vec![
                Segment::line("line", Contact::FREE, p.start.clone(), via.clone()),
                Segment::line("line", Contact::FREE, via, end),
            ],
        };
        let cost = crate::cost::path_cost(&plan, 1.0);
        Outcome {
            kind: if solved {
                OutcomeKind::Solved
            } else {
                OutcomeKind::TimedOut
            },
            trajectory: solved.then_some(plan),
            stats: PlanStats {
                cost: Some(if self.0 == Fault::Fourth {
                    cost + 1.0
                } else {
                    cost
                }),
                ..PlanStats::default()
            },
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
        contact_kinds: crate::contact::ContactKinds::default(),
        labels: Vec::new(),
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
    let inputs = PlanInputs {
        problem: &p,
        sampler: Some(&s),
        metric: Some(&m),
        index: None,
    };
    let check = |planner: &dyn Planner, min: f64| {
        check_planner(planner, inputs, &[1, 2], Duration::from_secs(1), min)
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
    let e = check(&Straight(Fault::Third), 1.0).unwrap_err();
    assert!(e.contains("the same seed gave another outcome"), "{e}");
    let e = check(&Straight(Fault::Fourth), 1.0).unwrap_err();
    assert!(e.contains("but the planner claims"), "{e}");
}

/// A linear scan, or with [`Fault::Second`] one that answers with the newest vertex.
struct Scan(Fault);

struct ScanIndex(Fault, LinearScan);

impl NearestIndex for ScanIndex {
    fn insert(&mut self, id: usize, config: &Config, tool: &Iso3) {
        self.1.insert(id, config, tool);
    }
    fn nearest(
        &self,
        q: &Query,
        metric: &dyn Metric,
        configs: &[Config],
        tools: &[Iso3],
    ) -> Option<(usize, f64)> {
        let best = self.1.nearest(q, metric, configs, tools);
        match (self.0, self.1.len()) {
            (Fault::Second, n) if n > 1 => {
                let v = VertexView {
                    config: &configs[n - 1],
                    tool: &tools[n - 1],
                };
                Some((n - 1, metric.distance(v, q)))
            }
            _ => best,
        }
    }
    fn len(&self) -> usize {
        self.1.len()
    }
}

impl IndexBuilder for Scan {
    fn name(&self) -> &str {
        "scan"
    }
    fn build(&self) -> Box<dyn NearestIndex> {
        Box::new(ScanIndex(self.0, LinearScan::default()))
    }
}

#[test]
fn the_index_check_catches_an_index_that_answers_otherwise() {
    let (p, s, m) = (
        problem(false),
        Uniform(Fault::None),
        ToolDistance(Fault::None),
    );
    check_index(&Scan(Fault::None), &p, &s, &m, &mut rng(), 30).unwrap();
    let e = check_index(&Scan(Fault::Second), &p, &s, &m, &mut rng(), 30).unwrap_err();
    assert!(
        e.starts_with("index `scan`") && e.contains("the linear scan says"),
        "{e}"
    );
}
