//! The conformance kit (feature `testing`): the laws every robot, sampler, metric, primitive and
//! planner must obey, checked on a built problem, so that one test can run every registered
//! plugin through them and a new plugin is covered without a test of its own.
//!
//! Each check takes the plugin as a trait object, the problem it was built for and a generator,
//! and returns the first violated law, with the offending values, as `Err(String)`. A violation
//! never panics, so a caller running many plugins can report which one failed and go on.
//! The laws are the ones the traits document; where a law needs a tolerance, the constant
//! below says why.

use std::time::Duration;

use rand::RngExt;

use crate::metric::{Direction, Metric, Query, ToolBox, VertexView};
use crate::planner::{PlanContext, Planner};
use crate::primitive::{Primitive, PrimitiveKind, PropagateCtx, Propagation};
use crate::problem::Problem;
use crate::robot::{IkGoal, Orientation, Robot};
use crate::sampler::Sampler;
use crate::space::{Config, ObjectPose, Sample};
use crate::termination::Termination;
use crate::trajectory::Contact;
use crate::validate::{ValidationOptions, validate, validate_motion};
use crate::{Iso3, Point3, Rng, Vec3};

/// Tolerance of the joint-limit laws, the one `Problem::new` and the validator use.
const LIMIT_TOLERANCE: f64 = 1e-9;

/// Relative slack of the laws that compare a bound with what it bounds: both sides are sums of
/// a few rounded terms, so they may differ by rounding where the bound is tight.
pub const BOUND_SLACK: f64 = 1e-9;

/// Largest position error (m) of an IK solution. The trait asks for the tool "at" the goal;
/// numerical solvers meet it to within their own tolerance, far below this.
pub const IK_POSITION_TOLERANCE: f64 = 1e-3;

/// Largest orientation error (rad) of an IK solution, for the same reason.
pub const IK_ANGLE_TOLERANCE: f64 = 1e-2;

/// Steps along a straight joint-space motion at which link points are measured for the
/// displacement law; the travel summed over steps never exceeds the true path length, so a
/// sum above the bound is a real violation.
pub const DISPLACEMENT_STEPS: usize = 32;

/// How many attempts per requested case [`check_primitive`] may make: from most start-like
/// configurations towards most targets a given primitive is not useful.
pub const ATTEMPTS_PER_CASE: usize = 25;

/// The most configurations [`check_primitive`] keeps to start propagations from.
const POOL_CAPACITY: usize = 64;

/// `a ≤ b` up to [`BOUND_SLACK`].
fn at_most(a: f64, b: f64) -> bool {
    a <= b + BOUND_SLACK * b.abs().max(1.0)
}

/// Every coordinate of `c` is finite.
fn finite_config(c: &Config) -> bool {
    c.robot.iter().all(|v| v.is_finite()) && c.objects.iter().all(finite_pose)
}

/// Every coordinate of `p` is finite.
fn finite_pose(p: &ObjectPose) -> bool {
    [p.x, p.y, p.z, p.yaw].iter().all(|v| v.is_finite())
}

/// Translation and rotation of `t` are finite.
fn finite_iso(t: &Iso3) -> bool {
    t.translation.vector.iter().all(|v| v.is_finite())
        && t.rotation.coords.iter().all(|v| v.is_finite())
}

/// `q` has the robot's dimension and lies within its limits; the first joint outside if not.
fn joints_within(robot: &dyn Robot, q: &[f64]) -> Result<(), String> {
    if q.len() != robot.dof() {
        return Err(format!("{} joints, the robot has {}", q.len(), robot.dof()));
    }
    for (j, (l, v)) in robot.limits().iter().zip(q).enumerate() {
        if !v.is_finite() || !l.contains(*v, LIMIT_TOLERANCE) {
            return Err(format!("joint {j} = {v} outside [{}, {}]", l.min, l.max));
        }
    }
    Ok(())
}

/// The tool pose of `c`, as a tree caches it for a vertex.
fn tool_of(problem: &Problem, c: &Config) -> Iso3 {
    problem.robot.tool_pose(&c.robot)
}

/// The query a tree would make for sample `s`: the tool pose of its robot part when defined.
fn query(problem: &Problem, s: Sample, direction: Direction) -> Query {
    let tool = s.robot.as_ref().map(|q| problem.robot.tool_pose(q));
    Query {
        sample: s,
        tool,
        direction,
    }
}

/// A random direction, so samplers and metrics are tried for both trees.
fn direction(rng: &mut Rng) -> Direction {
    if rng.random_bool(0.5) {
        Direction::Forward
    } else {
        Direction::Backward
    }
}

/// Checks the robot's contract on `cases` pairs of joint vectors drawn by `sampler.robot`:
/// limits well formed (`min ≤ max`, one per degree of freedom); tool links and self-collision
/// pairs name existing links; `link_poses` and `tool_pose` finite; `max_displacement` never
/// below the distance travelled by points on every collision shape's bounding sphere along
/// the straight joint-space motion (measured in [`DISPLACEMENT_STEPS`] steps, for short and
/// long motions); and, where the robot offers IK, every solution `solve` or `solve_near` finds
/// for a reachable pose lies within the limits and puts the tool at the goal (to within
/// [`IK_POSITION_TOLERANCE`] and [`IK_ANGLE_TOLERANCE`]).
pub fn check_robot(
    robot: &dyn Robot,
    problem: &Problem,
    sampler: &dyn Sampler,
    rng: &mut Rng,
    cases: usize,
) -> Result<(), String> {
    let name = robot.name();
    let fail = |law: String| Err(format!("robot `{name}`: {law}"));
    let links = robot.links().len();
    if robot.dof() != robot.limits().len() {
        return fail(format!(
            "dof() is {}, limits() has {}",
            robot.dof(),
            robot.limits().len()
        ));
    }
    for (j, l) in robot.limits().iter().enumerate() {
        // NaN limits are not ordered at all.
        if l.min.partial_cmp(&l.max).is_none_or(|o| o.is_gt()) {
            return fail(format!("joint {j} has limits [{}, {}]", l.min, l.max));
        }
    }
    if let Some(l) = robot.tool_links().iter().find(|&&l| l >= links) {
        return fail(format!("tool link {l} does not exist ({links} links)"));
    }
    if let Some(p) = robot
        .self_collision_pairs()
        .iter()
        .find(|(a, b)| *a >= links || *b >= links || a == b)
    {
        return fail(format!(
            "self-collision pair {p:?} is not two links of {links}"
        ));
    }
    // Points on every shape's bounding sphere, in link frames: the displacement bound must
    // cover each of them.
    let mut points: Vec<(usize, Point3)> = Vec::new();
    for (i, l) in robot.links().iter().enumerate() {
        for (pose, shape) in &l.shapes {
            let c = pose.translation.vector;
            let r = shape.bounding_radius();
            points.push((i, Point3::from(c)));
            for o in [
                Vec3::x(),
                -Vec3::x(),
                Vec3::y(),
                -Vec3::y(),
                Vec3::z(),
                -Vec3::z(),
            ] {
                points.push((i, Point3::from(c + o * r)));
            }
        }
    }
    let mut prev = vec![Iso3::identity(); links];
    let mut cur = prev.clone();
    for _ in 0..cases {
        let a = sampler.robot(problem, rng);
        let far = sampler.robot(problem, rng);
        if a.len() != robot.dof() || far.len() != robot.dof() {
            return fail(format!(
                "the sampler's joint vectors have {} and {} joints, the robot has {}",
                a.len(),
                far.len(),
                robot.dof()
            ));
        }
        // Short motions as well as long ones.
        let s: f64 = rng.random_range(0.01..=1.0);
        let b: Vec<f64> = a.iter().zip(&far).map(|(x, y)| x + (y - x) * s).collect();
        robot.link_poses(&a, &mut prev);
        if let Some(i) = prev.iter().position(|t| !finite_iso(t)) {
            return fail(format!(
                "link_poses({a:?}) gives link {i} a pose that is not finite"
            ));
        }
        let tool = robot.tool_pose(&a);
        if !finite_iso(&tool) {
            return fail(format!("tool_pose({a:?}) is not finite"));
        }
        let bound = robot.max_displacement(&a, &b);
        if !(bound.is_finite() && bound >= 0.0) {
            return fail(format!("max_displacement({a:?}, {b:?}) = {bound}"));
        }
        let mut travelled = vec![0.0; points.len()];
        for k in 1..=DISPLACEMENT_STEPS {
            let t = k as f64 / DISPLACEMENT_STEPS as f64;
            let m: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + (y - x) * t).collect();
            robot.link_poses(&m, &mut cur);
            for (d, (i, p)) in travelled.iter_mut().zip(&points) {
                *d += (cur[*i] * p - prev[*i] * p).norm();
            }
            std::mem::swap(&mut prev, &mut cur);
        }
        if let Some((d, (i, p))) = travelled
            .iter()
            .zip(&points)
            .find(|(d, _)| !at_most(**d, bound))
        {
            return fail(format!(
                "max_displacement({a:?}, {b:?}) = {bound} underestimates: point {p} of link \
                 `{}` travels {d}",
                robot.links()[*i].name
            ));
        }
        if let Some(ik) = robot.ik() {
            // A pose the robot reaches, so a solver may fail but never be wrong.
            let target = sampler.robot(problem, rng);
            let t = robot.tool_pose(&target);
            let goal = IkGoal {
                position: Point3::from(t.translation.vector),
                orientation: Orientation::Fixed(t.rotation),
            };
            let seed = sampler.robot(problem, rng);
            // `solve_near` searches near its seed only, so it gets one close to the target.
            let near: Vec<f64> = target
                .iter()
                .zip(robot.limits())
                .map(|(v, l)| (v + rng.random_range(-0.05..=0.05)).clamp(l.min, l.max))
                .collect();
            let solutions = [
                ("solve", ik.solve(&goal, &seed, rng)),
                ("solve_near", ik.solve_near(&goal, &near, rng)),
            ];
            for (how, q) in solutions {
                if let Some(q) = q {
                    check_ik_solution(robot, &goal, &q).or_else(|e| {
                        fail(format!("IK {how} for the tool pose of {target:?}: {e}"))
                    })?;
                }
            }
        }
    }
    Ok(())
}

/// An IK solution `q` for `goal` lies within the limits and puts the tool at the goal.
fn check_ik_solution(robot: &dyn Robot, goal: &IkGoal, q: &[f64]) -> Result<(), String> {
    joints_within(robot, q).map_err(|e| format!("solution {q:?}: {e}"))?;
    let t = robot.tool_pose(q);
    let dp = (t.translation.vector - goal.position.coords).norm();
    let angle = match goal.orientation {
        Orientation::Fixed(r) => t.rotation.angle_to(&r),
        Orientation::Free | Orientation::FreeAbout { .. } => 0.0,
    };
    if !(dp <= IK_POSITION_TOLERANCE && angle <= IK_ANGLE_TOLERANCE) {
        return Err(format!(
            "solution {q:?} puts the tool {dp:.3e} m and {angle:.3e} rad from the goal"
        ));
    }
    Ok(())
}

/// Checks the sampler's contract on `cases` draws of each kind: `sample` (for both directions)
/// has one entry per object and a robot part, when defined, of the robot's dimension within
/// its limits; every defined object pose is finite and rests on a support
/// ([`Support::holds`](crate::Support::holds) within `problem.tolerance`) or lies in the
/// sampling box (a held object); `robot` lies within the limits; `object_pose` rests on a
/// support.
pub fn check_sampler(
    sampler: &dyn Sampler,
    problem: &Problem,
    rng: &mut Rng,
    cases: usize,
) -> Result<(), String> {
    let name = sampler.name();
    let fail = |law: String| Err(format!("sampler `{name}`: {law}"));
    let robot = &*problem.robot;
    let n = problem.objects.len();
    let on_support = |p: &ObjectPose| finite_pose(p) && problem.support_of(p).is_some();
    let in_box = |p: &ObjectPose| {
        problem.sampling_box.is_some_and(|b| {
            let c = [p.x, p.y, p.z];
            (0..3).all(|k| {
                c[k] >= b.min[k] - problem.tolerance && c[k] <= b.max[k] + problem.tolerance
            })
        })
    };
    for _ in 0..cases {
        for dir in [Direction::Forward, Direction::Backward] {
            let s = sampler.sample(problem, dir, rng);
            if s.objects.len() != n {
                return fail(format!(
                    "a {dir:?} sample has {} object entries, the problem has {n} objects",
                    s.objects.len()
                ));
            }
            if let Some(q) = &s.robot {
                joints_within(robot, q)
                    .or_else(|e| fail(format!("a {dir:?} sample's robot {q:?}: {e}")))?;
            }
            for (i, p) in s.objects.iter().enumerate() {
                if let Some(p) = p
                    && !(on_support(p) || (finite_pose(p) && in_box(p)))
                {
                    return fail(format!(
                        "a {dir:?} sample puts `{}` at {p:?}, on no support and outside the \
                         sampling box {:?}",
                        problem.objects[i].name, problem.sampling_box
                    ));
                }
            }
        }
        let q = sampler.robot(problem, rng);
        joints_within(robot, &q).or_else(|e| fail(format!("robot() gave {q:?}: {e}")))?;
        if n > 0 {
            let i = rng.random_range(0..n);
            let p = sampler.object_pose(problem, i, rng);
            if !on_support(&p) {
                return fail(format!(
                    "object_pose({i}) puts `{}` at {p:?}, on no support",
                    problem.objects[i].name
                ));
            }
        }
    }
    Ok(())
}

/// Checks the metric's contract on `cases` vertices (samples completed with the problem's
/// start), each against a sample for either direction: the distance is finite and ≥ 0; a
/// vertex is at distance 0 from itself and from every sample that agrees with it where the
/// sample is defined (undefined subspaces take the vertex's value); `group_lower_bound` over
/// the vertex's object poses is at most its distance, for a box holding its tool alone and
/// for a box holding the tools of several vertices with those poses (at most the distance of
/// each of them); `tool_lower_bound_factor` β is finite,
/// ≥ 0, and β · ‖tool(v) − tool(q)‖ ≤ ρ(v, q) whenever the query's tool is defined. Bounds
/// may exceed distances by [`BOUND_SLACK`]. Symmetry is not asked: the trait allows a
/// directional metric.
pub fn check_metric(
    metric: &dyn Metric,
    problem: &Problem,
    sampler: &dyn Sampler,
    rng: &mut Rng,
    cases: usize,
) -> Result<(), String> {
    let name = metric.name();
    let fail = |law: String| Err(format!("metric `{name}`: {law}"));
    let beta = metric.tool_lower_bound_factor();
    if !(beta.is_finite() && beta >= 0.0) {
        return fail(format!("tool_lower_bound_factor() = {beta}"));
    }
    let distance = |v: &Config, q: &Query| {
        let tool = tool_of(problem, v);
        metric.distance(
            VertexView {
                config: v,
                tool: &tool,
            },
            q,
        )
    };
    for _ in 0..cases {
        let dir = direction(rng);
        let v = sampler.sample(problem, dir, rng).complete(&problem.start);
        let tv = tool_of(problem, &v);
        let itself = query(problem, Sample::full(&v), dir);
        let d = distance(&v, &itself);
        if d != 0.0 {
            return fail(format!("ρ(v, v) = {d:e}, not 0, for v = {v:?} ({dir:?})"));
        }
        let q = query(problem, sampler.sample(problem, dir, rng), dir);
        let d = distance(&v, &q);
        if !(d.is_finite() && d >= 0.0) {
            return fail(format!("ρ(v, q) = {d} for v = {v:?}, q = {q:?}"));
        }
        let agreeing = q.sample.complete(&v);
        let d0 = distance(&agreeing, &q);
        if d0 != 0.0 {
            return fail(format!(
                "ρ(v, q) = {d0:e}, not 0, for a vertex v = {agreeing:?} that agrees with q = \
                 {q:?} where q is defined"
            ));
        }
        let t = tv.translation.vector;
        let alone = ToolBox::point([t.x, t.y, t.z]);
        let lb = metric.group_lower_bound(&v.objects, &alone, &q);
        if !at_most(lb, d) {
            return fail(format!(
                "group_lower_bound = {lb} exceeds ρ(v, q) = {d} for v = {v:?} alone in its \
                 tool box, q = {q:?}"
            ));
        }
        // A group: vertices with v's object poses and other robot configurations.
        let mut group = vec![v.clone()];
        for _ in 0..3 {
            group.push(Config {
                robot: sampler.robot(problem, rng),
                objects: v.objects.clone(),
            });
        }
        let mut tools = alone;
        for w in &group[1..] {
            let t = tool_of(problem, w).translation.vector;
            tools.include([t.x, t.y, t.z]);
        }
        let lb = metric.group_lower_bound(&v.objects, &tools, &q);
        for w in &group {
            let d = distance(w, &q);
            if !at_most(lb, d) {
                return fail(format!(
                    "group_lower_bound = {lb} exceeds ρ(v, q) = {d} for v = {w:?} in the \
                     group's tool box {tools:?}, q = {q:?}"
                ));
            }
            if let Some(tq) = &q.tool {
                let gap = (tool_of(problem, w).translation.vector - tq.translation.vector).norm();
                if !at_most(beta * gap, d) {
                    return fail(format!(
                        "tool_lower_bound_factor {beta} × tool gap {gap} = {} exceeds ρ(v, q) = \
                         {d} for v = {w:?}, q = {q:?}",
                        beta * gap
                    ));
                }
            }
        }
    }
    Ok(())
}

/// What [`check_primitive`] tried.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PrimitiveReport {
    /// Pairs (from, towards) tried.
    pub attempts: usize,
    /// Pairs the primitive called useful, each propagated and checked.
    pub useful: usize,
    /// Propagations that returned a motion.
    pub moved: usize,
    /// Propagations that reached their target.
    pub reached: usize,
}

/// Checks the primitive's contract: from start-like configurations (the problem's start and
/// the ends of earlier propagations of the problem's primitives, so that a primitive useful
/// only after another, such as a carry after a pickup, is reached) towards random targets
/// (the sampler's samples completed with the start-like configuration, and that configuration
/// with the robot or one object redrawn), propagates wherever the primitive is useful until
/// `cases` useful pairs are checked or [`ATTEMPTS_PER_CASE`] × `cases` pairs were tried. Every
/// motion it returns starts exactly at `from`; its segments join exactly; each is labelled
/// with the primitive's name, or is a free segment labelled with a transit primitive the
/// problem has (a nested transit), so the plan can be replayed; a transit primitive makes only
/// free segments; the validator accepts the motion with collisions off (primitives plan in
/// empty space) and without start or goal conditions ([`validate_motion`]); `reached` means
/// the motion ends at the target (within `problem.tolerance`; with no motion, that `from` is
/// the target); and propagating again from the same generator state gives the same result.
///
/// The report says how often the primitive was useful and moved; a caller that wants the
/// primitive exercised checks `moved > 0`.
pub fn check_primitive(
    primitive: &dyn Primitive,
    problem: &Problem,
    sampler: &dyn Sampler,
    rng: &mut Rng,
    cases: usize,
) -> Result<PrimitiveReport, String> {
    let name = primitive.name();
    let mut report = PrimitiveReport::default();
    let mut pool = vec![problem.start.clone()];
    let empty_space = ValidationOptions {
        check_collisions: false,
        ..ValidationOptions::default()
    };
    while report.useful < cases && report.attempts < cases * ATTEMPTS_PER_CASE {
        report.attempts += 1;
        let from = pool[rng.random_range(0..pool.len())].clone();
        let towards = target(problem, sampler, &from, rng);
        let end = if primitive.is_useful(&from, &towards, problem) {
            report.useful += 1;
            let mut replay = rng.clone();
            let p = primitive.propagate(&from, &towards, &mut PropagateCtx::new(problem, rng));
            check_propagation(primitive, problem, &from, &towards, &p, &empty_space).map_err(
                |e| format!("primitive `{name}`: {e}, from {from:?} towards {towards:?}"),
            )?;
            let again = primitive.propagate(
                &from,
                &towards,
                &mut PropagateCtx::new(problem, &mut replay),
            );
            if again != p {
                return Err(format!(
                    "primitive `{name}`: propagating twice from the same generator state gives \
                     different motions, from {from:?} towards {towards:?}"
                ));
            }
            report.moved += usize::from(!p.segments.is_empty());
            report.reached += usize::from(p.reached);
            p.segments.last().map(|s| s.end().clone())
        } else {
            // Grow the pool through another primitive; its own check judges its output, here
            // only a valid one is kept.
            let mut order: Vec<&dyn Primitive> = problem.primitives.iter().map(|p| &**p).collect();
            for k in (1..order.len()).rev() {
                order.swap(k, rng.random_range(0..=k));
            }
            order
                .into_iter()
                .find(|p| p.is_useful(&from, &towards, problem))
                .and_then(|other| {
                    let p = other.propagate(&from, &towards, &mut PropagateCtx::new(problem, rng));
                    check_propagation(other, problem, &from, &towards, &p, &empty_space)
                        .ok()
                        .and_then(|()| p.segments.last().map(|s| s.end().clone()))
                })
        };
        if let Some(end) = end {
            if pool.len() < POOL_CAPACITY {
                pool.push(end);
            } else {
                let k = rng.random_range(0..POOL_CAPACITY);
                pool[k] = end;
            }
        }
    }
    Ok(report)
}

/// A random target from `from`: a sample completed with `from`, or `from` with the robot or
/// one object redrawn by the sampler.
fn target(problem: &Problem, sampler: &dyn Sampler, from: &Config, rng: &mut Rng) -> Config {
    let n = problem.objects.len();
    match rng.random_range(0..3) {
        0 => {
            let dir = direction(rng);
            sampler.sample(problem, dir, rng).complete(from)
        }
        1 if n > 0 => {
            let mut c = from.clone();
            let i = rng.random_range(0..n);
            c.objects[i] = sampler.object_pose(problem, i, rng);
            c
        }
        _ => Config {
            robot: sampler.robot(problem, rng),
            objects: from.objects.clone(),
        },
    }
}

/// The laws of one propagation of `primitive` from `from` towards `towards`.
fn check_propagation(
    primitive: &dyn Primitive,
    problem: &Problem,
    from: &Config,
    towards: &Config,
    p: &Propagation,
    opts: &ValidationOptions,
) -> Result<(), String> {
    let Some(first) = p.segments.first() else {
        if p.reached && !from.approx_eq(towards, problem.tolerance) {
            return Err(format!(
                "reports the target reached with no motion, {:e} away from it",
                from.max_delta(towards)
            ));
        }
        return Ok(());
    };
    let name = primitive.name();
    let transit_named = |label: &str| {
        problem
            .primitive(label)
            .is_some_and(|q| q.kind() == PrimitiveKind::Transit)
    };
    for (k, s) in p.segments.iter().enumerate() {
        let own = s.primitive == name;
        let nested_transit = s.contact == Contact::Free && transit_named(&s.primitive);
        if !(own || nested_transit) {
            return Err(format!(
                "segment {k} is labelled `{}` ({:?}), neither its own name nor a transit \
                 primitive of the problem",
                s.primitive, s.contact
            ));
        }
        if primitive.kind() == PrimitiveKind::Transit && s.contact != Contact::Free {
            return Err(format!(
                "a transit primitive made segment {k} with contact {:?}",
                s.contact
            ));
        }
        if s.waypoints.is_empty() {
            return Err(format!("segment {k} has no waypoints"));
        }
    }
    if first.start() != from {
        return Err(format!(
            "the motion starts {:e} away from `from`, at {:?}",
            first.start().max_delta(from),
            first.start()
        ));
    }
    if let Some(k) = (1..p.segments.len())
        .find(|&k| p.segments[k - 1].waypoints.last() != p.segments[k].waypoints.first())
    {
        let (a, b) = (p.segments[k - 1].end(), p.segments[k].start());
        return Err(format!(
            "segment {k} starts {:e} away from where segment {} ended ({a:?} ≠ {b:?})",
            a.max_delta(b),
            k - 1
        ));
    }
    if let Some((k, w)) = p.segments.iter().enumerate().find_map(|(k, s)| {
        s.waypoints
            .iter()
            .find(|w| !finite_config(w))
            .map(|w| (k, w))
    }) {
        return Err(format!(
            "segment {k} has a waypoint that is not finite: {w:?}"
        ));
    }
    validate_motion(problem, &p.segments, opts)
        .map_err(|v| format!("the validator rejects the motion (collisions aside): {v}"))?;
    let end = p.segments.last().map_or(from, |s| s.end());
    if p.reached && !end.approx_eq(towards, problem.tolerance) {
        return Err(format!(
            "reports the target reached, but the motion ends {:e} away from it, at {end:?}",
            end.max_delta(towards)
        ));
    }
    Ok(())
}

/// What [`check_planner`] measured.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlannerReport {
    /// Runs made, one per seed.
    pub runs: usize,
    /// Runs that returned a plan (each one valid).
    pub solved: usize,
    /// Seeds of the runs that did not solve.
    pub unsolved_seeds: Vec<u64>,
    /// Planning time of every run (s), from its statistics.
    pub total_s: f64,
    /// The slowest run (s).
    pub max_s: f64,
}

impl PlannerReport {
    /// Solved runs over runs (1 for no runs).
    pub fn success_rate(&self) -> f64 {
        if self.runs == 0 {
            1.0
        } else {
            self.solved as f64 / self.runs as f64
        }
    }
}

/// Runs `planner` once per seed with a budget of `time_limit` and checks its contract: a
/// solved outcome carries a plan; the validator accepts every plan (start, collisions,
/// contacts, goal: [`validate`] with default options); every segment names a primitive the
/// problem has; and the planner solves at least the fraction `min_success` (in [0, 1]) of
/// the seeds. Unsolved runs are no violation by themselves: failing to plan is an outcome.
pub fn check_planner(
    planner: &dyn Planner,
    problem: &Problem,
    sampler: &dyn Sampler,
    metric: &dyn Metric,
    seeds: &[u64],
    time_limit: Duration,
    min_success: f64,
) -> Result<PlannerReport, String> {
    let name = planner.name();
    if !(0.0..=1.0).contains(&min_success) {
        return Err(format!(
            "planner `{name}`: min_success must be in [0, 1], got {min_success}"
        ));
    }
    let mut report = PlannerReport::default();
    for &seed in seeds {
        let outcome = planner.plan(&PlanContext {
            problem,
            sampler,
            metric,
            termination: Termination::time(time_limit),
            seed,
        });
        report.runs += 1;
        report.total_s += outcome.stats.total_s;
        report.max_s = report.max_s.max(outcome.stats.total_s);
        let fail = |law: String| Err(format!("planner `{name}`, seed {seed}: {law}"));
        if !outcome.solved() {
            report.unsolved_seeds.push(seed);
            continue;
        }
        let Some(plan) = &outcome.trajectory else {
            return fail("solved, but the outcome carries no plan".into());
        };
        if let Err(v) = validate(problem, plan, &ValidationOptions::default()) {
            return fail(format!("the validator rejects the plan: {v}"));
        }
        if let Some((k, s)) = plan
            .segments
            .iter()
            .enumerate()
            .find(|(_, s)| problem.primitive(&s.primitive).is_none())
        {
            return fail(format!(
                "segment {k} names `{}`, a primitive the problem does not have",
                s.primitive
            ));
        }
        report.solved += 1;
    }
    if report.success_rate() < min_success {
        return Err(format!(
            "planner `{name}` solved {} of {} runs ({:.0} %), fewer than {:.0} %, within {:?} \
             each; unsolved seeds {:?}",
            report.solved,
            report.runs,
            100.0 * report.success_rate(),
            100.0 * min_success,
            time_limit,
            report.unsolved_seeds
        ));
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    //! Each check passes a well-behaved plugin and catches a broken one, on a ball robot in an
    //! empty room with one can.

    use std::sync::Arc;

    use rand::SeedableRng;

    use super::*;
    use crate::collision::Shape;
    use crate::goal::{CoordGoal, Goal, ObjectGoal};
    use crate::problem::{Object, ProblemParts, Support};
    use crate::robot::{JointLimit, Link};
    use crate::stats::{Outcome, OutcomeKind, PlanStats};
    use crate::trajectory::{Segment, Trajectory};

    /// A ball of radius 0.2 at height 0.5 moved by joints x and y; `lazy` halves its
    /// displacement bound.
    #[derive(Debug)]
    struct Ball {
        limits: Vec<JointLimit>,
        links: Vec<Link>,
        lazy: bool,
    }

    impl Ball {
        fn new(lazy: bool) -> Ball {
            Ball {
                limits: vec![
                    JointLimit {
                        min: -2.0,
                        max: 2.0
                    };
                    2
                ],
                links: vec![Link {
                    name: "ball".into(),
                    shapes: vec![(Iso3::identity(), Shape::Sphere { radius: 0.2 })],
                }],
                lazy,
            }
        }
    }

    impl Robot for Ball {
        fn name(&self) -> &str {
            "ball"
        }
        fn limits(&self) -> &[JointLimit] {
            &self.limits
        }
        fn links(&self) -> &[Link] {
            &self.links
        }
        fn link_poses(&self, q: &[f64], out: &mut [Iso3]) {
            out[0] = self.tool_pose(q);
        }
        fn tool_pose(&self, q: &[f64]) -> Iso3 {
            Iso3::translation(q[0], q[1], 0.5)
        }
        fn tool_links(&self) -> &[usize] {
            &[0]
        }
        fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64 {
            let d = crate::space::joint_distance(a, b);
            if self.lazy { d / 2.0 } else { d }
        }
    }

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
        fn propagate(
            &self,
            from: &Config,
            towards: &Config,
            _ctx: &mut PropagateCtx,
        ) -> Propagation {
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
            robot: Arc::new(Ball::new(lazy)),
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
        check_robot(&Ball::new(false), &problem(false), &s, &mut rng(), 8).unwrap();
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
}
