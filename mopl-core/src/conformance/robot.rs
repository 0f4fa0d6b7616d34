//! The robot laws: well-formed limits and links, finite poses, a motion bound that covers every
//! point of every shape, IK answers that reach their goal inside the limits.

use super::*;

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
    let (dp, angle) = goal.error(&robot.tool_pose(q));
    if !(dp <= IK_POSITION_TOLERANCE && angle <= IK_ANGLE_TOLERANCE) {
        return Err(format!(
            "solution {q:?} puts the tool {dp:.3e} m and {angle:.3e} rad from the goal"
        ));
    }
    Ok(())
}
