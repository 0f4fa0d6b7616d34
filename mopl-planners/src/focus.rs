//! The sampler of Section III-B.2: focus an object (on a support) or the robot, and set every
//! other subspace to its start, its goal, or leave it undefined.

use mopl_core::{
    ObjectPose, ParamError, Problem, PropagateCtx, Rng, Sample, Sampler, TreeRoot, TreeSampler,
};
use rand::RngExt;
use serde::Deserialize;

/// Probabilities of [`FocusSampler`]; defaults follow the original settings (the original MOPL task files).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FocusSamplerParams {
    /// Probability of focusing an object rather than the robot.
    pub object_focus: f64,
    /// When focusing the robot: probability of its goal configuration (if the goal fixes it).
    pub robot_goal: f64,
    /// When focusing an object: probability of setting the robot to its goal configuration (if
    /// the goal fixes it) instead of leaving it undefined — a goal bias: the extension then
    /// pushes the object and heads for the goal. (The original code always did this, unstated.)
    pub focus_robot_goal: f64,
    /// Other objects with a goal: probability of leaving them undefined.
    pub goal_object_undefined: f64,
    /// Other objects with a goal: probability of their goal pose (else their start pose).
    pub goal_object_goal: f64,
    /// Other objects with a free goal: probability of leaving them undefined (else start pose).
    pub free_object_undefined: f64,
    /// For the backward tree, exchange the roles of start and goal in the probabilities above:
    /// the backward tree grows from the goal towards the start, so it is drawn towards the
    /// start as the forward tree is drawn towards the goal.
    pub mirror_backward: bool,
}

impl Default for FocusSamplerParams {
    fn default() -> Self {
        FocusSamplerParams {
            object_focus: 0.6,
            robot_goal: 0.2,
            focus_robot_goal: 0.0,
            goal_object_undefined: 0.4,
            goal_object_goal: 0.3,
            free_object_undefined: 0.55,
            mirror_backward: false,
        }
    }
}

/// The sampler.
#[derive(Debug, Clone)]
pub struct FocusSampler {
    name: String,
    p: FocusSamplerParams,
}

impl FocusSampler {
    /// Checks the probabilities and builds the sampler, registered as `name`.
    pub fn new(name: impl Into<String>, p: FocusSamplerParams) -> Result<Self, ParamError> {
        let probs = [
            ("object_focus", p.object_focus),
            ("robot_goal", p.robot_goal),
            ("focus_robot_goal", p.focus_robot_goal),
            ("goal_object_undefined", p.goal_object_undefined),
            ("goal_object_goal", p.goal_object_goal),
            ("free_object_undefined", p.free_object_undefined),
        ];
        for (n, v) in probs {
            if !(0.0..=1.0).contains(&v) {
                return Err(ParamError::new(
                    n,
                    format!("{n} must be a probability in [0, 1], got {v}"),
                ));
            }
        }
        if p.goal_object_undefined + p.goal_object_goal > 1.0 + 1e-12 {
            return Err(ParamError::new(
                "goal_object_goal",
                format!(
                    "goal_object_undefined + goal_object_goal must not exceed 1, got {}",
                    p.goal_object_undefined + p.goal_object_goal
                ),
            ));
        }
        Ok(FocusSampler {
            name: name.into(),
            p,
        })
    }
}

impl FocusSampler {
    /// With probability 1 / (S + 1), S the number of supports, object `i` held somewhere in the
    /// free-space box and the robot grasping it there (by a primitive that can hold objects,
    /// solving IK from a random configuration); `None` otherwise, or when IK fails.
    fn held_in_free_space(
        &self,
        problem: &Problem,
        i: usize,
        rng: &mut Rng,
    ) -> Option<(ObjectPose, Vec<f64>)> {
        let bx = problem.sampling_box?;
        if !rng.random_bool(1.0 / (problem.supports.len() + 1) as f64) {
            return None;
        }
        let mut c = [0.0; 3];
        for (k, v) in c.iter_mut().enumerate() {
            let (lo, hi) = (bx.min[k], bx.max[k]);
            *v = if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            };
        }
        let pose = ObjectPose {
            x: c[0],
            y: c[1],
            z: c[2],
            ..problem.start.objects[i]
        };
        let seed = self.robot(problem, rng);
        let mut ctx = PropagateCtx::new(problem, rng);
        problem
            .primitives
            .iter()
            .find_map(|p| p.hold_config(i, &pose, &seed, &mut ctx))
            .map(|q| (pose, q))
    }

    /// A non-focused object: its start pose, its goal pose, or undefined.
    fn other_object(
        &self,
        problem: &Problem,
        j: usize,
        mirror: bool,
        rng: &mut Rng,
    ) -> Option<ObjectPose> {
        let start = problem.start.objects[j];
        let goal = &problem.goal.objects[j];
        let u: f64 = rng.random();
        if goal.is_free() {
            (u >= self.p.free_object_undefined).then_some(start)
        } else if u < self.p.goal_object_undefined {
            None
        } else {
            let towards_goal = u < self.p.goal_object_undefined + self.p.goal_object_goal;
            Some(if towards_goal != mirror {
                goal.project(&start)
            } else {
                start
            })
        }
    }
}

impl TreeSampler for FocusSampler {
    fn sample_for(&self, problem: &Problem, root: TreeRoot, rng: &mut Rng) -> Sample {
        let mirror = self.p.mirror_backward && root == TreeRoot::Goal;
        let n = problem.objects.len();
        let mut s = Sample::undefined(n);
        let focus = (n > 0 && rng.random_bool(self.p.object_focus)).then(|| rng.random_range(0..n));
        let goal_fixed = problem.goal.robot.iter().all(|g| g.is_fixed()) || mirror;
        let robot_goal = || {
            if mirror {
                problem.start.robot.clone()
            } else {
                problem.goal.robot.iter().map(|g| g.project(0.0)).collect()
            }
        };
        match focus {
            Some(i) => {
                if let Some((pose, q)) = self.held_in_free_space(problem, i, rng) {
                    s.objects[i] = Some(pose);
                    s.robot = Some(q);
                } else {
                    s.objects[i] = Some(self.object_pose(problem, i, rng));
                    if goal_fixed && rng.random_bool(self.p.focus_robot_goal) {
                        s.robot = Some(robot_goal());
                    }
                }
            }
            None => {
                s.robot = Some(if goal_fixed && rng.random_bool(self.p.robot_goal) {
                    robot_goal()
                } else {
                    self.robot(problem, rng)
                });
            }
        }
        for j in (0..n).filter(|&j| Some(j) != focus) {
            s.objects[j] = self.other_object(problem, j, mirror, rng);
        }
        s
    }
}

impl Sampler for FocusSampler {
    fn name(&self) -> &str {
        &self.name
    }

    /// A sample for a tree grown from the start.
    fn sample(&self, problem: &Problem, rng: &mut Rng) -> Sample {
        self.sample_for(problem, TreeRoot::Start, rng)
    }

    fn per_tree(&self) -> Option<&dyn TreeSampler> {
        Some(self)
    }

    fn robot(&self, problem: &Problem, rng: &mut Rng) -> Vec<f64> {
        problem
            .robot
            .limits()
            .iter()
            .map(|l| {
                if l.span() > 0.0 {
                    rng.random_range(l.min..=l.max)
                } else {
                    l.min
                }
            })
            .collect()
    }

    /// Uniform on a support surface chosen uniformly; height from the support, yaw and attitude
    /// kept from the start (pushes cannot turn objects).
    fn object_pose(&self, problem: &Problem, i: usize, rng: &mut Rng) -> ObjectPose {
        let start = problem.start.objects[i];
        if problem.supports.is_empty() {
            return start;
        }
        let sup = &problem.supports[rng.random_range(0..problem.supports.len())];
        let pick = |rng: &mut Rng, (lo, hi): (f64, f64)| {
            if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            }
        };
        let x = pick(rng, sup.x);
        let y = pick(rng, sup.y);
        ObjectPose {
            x,
            y,
            z: sup.z,
            ..start
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probabilities_are_checked() {
        let bad = FocusSamplerParams {
            object_focus: 1.5,
            ..Default::default()
        };
        assert!(
            FocusSampler::new("focus", bad)
                .unwrap_err()
                .param
                .as_deref()
                == Some("object_focus")
        );
        let sum = FocusSamplerParams {
            goal_object_undefined: 0.7,
            goal_object_goal: 0.7,
            ..Default::default()
        };
        assert!(FocusSampler::new("focus", sum).is_err());
    }
}
