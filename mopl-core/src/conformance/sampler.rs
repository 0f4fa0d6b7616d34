//! The sampler laws: samples of the problem's dimensions, robot values inside the limits,
//! objects on a support or in the sampling box.

use super::*;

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
        for dir in [None, Some(TreeRoot::Start), Some(TreeRoot::Goal)] {
            let s = match dir {
                None => sampler.sample(problem, rng),
                Some(root) => sample_for(sampler, problem, root, rng),
            };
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
