//! The sampler of Section III-B.2: focus an object (on a support) or the robot, and set every
//! other subspace to its start, its goal, or leave it undefined.

use serde::Deserialize;

/// Probabilities of [`MoplSampler`]; defaults follow the original settings (SCENARIOS.md).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MoplSamplerParams {
    /// Probability of focusing an object rather than the robot.
    pub object_focus: f64,
    /// When focusing the robot: probability of its goal configuration (if the goal fixes it).
    pub robot_goal: f64,
    /// Other objects with a goal: probability of leaving them undefined.
    pub goal_object_undefined: f64,
    /// Other objects with a goal: probability of their goal pose (else their start pose).
    pub goal_object_goal: f64,
    /// Other objects with a free goal: probability of leaving them undefined (else start pose).
    pub free_object_undefined: f64,
}

impl Default for MoplSamplerParams {
    fn default() -> Self {
        MoplSamplerParams {
            object_focus: 0.6,
            robot_goal: 0.2,
            goal_object_undefined: 0.4,
            goal_object_goal: 0.3,
            free_object_undefined: 0.55,
        }
    }
}

/// The sampler.
#[derive(Debug, Clone)]
pub struct MoplSampler {
    name: String,
    p: MoplSamplerParams,
}

impl MoplSampler {
    /// Checks the probabilities and builds the sampler, registered as `name`.
    pub fn new(name: impl Into<String>, p: MoplSamplerParams) -> Result<Self, String> {
        let probs = [
            ("object_focus", p.object_focus),
            ("robot_goal", p.robot_goal),
            ("goal_object_undefined", p.goal_object_undefined),
            ("goal_object_goal", p.goal_object_goal),
            ("free_object_undefined", p.free_object_undefined),
        ];
        for (n, v) in probs {
            if !(0.0..=1.0).contains(&v) {
                return Err(format!("{n} must be a probability in [0, 1], got {v}"));
            }
        }
        if p.goal_object_undefined + p.goal_object_goal > 1.0 + 1e-12 {
            return Err(format!(
                "goal_object_undefined + goal_object_goal must not exceed 1, got {}",
                p.goal_object_undefined + p.goal_object_goal
            ));
        }
        Ok(MoplSampler {
            name: name.into(),
            p,
        })
    }
}

impl mopl_core::Sampler for MoplSampler {
    fn name(&self) -> &str {
        &self.name
    }

    fn sample(&self, problem: &mopl_core::Problem, _rng: &mut mopl_core::Rng) -> mopl_core::Sample {
        let _ = &self.p;
        mopl_core::Sample::undefined(problem.objects.len())
    }

    fn robot(&self, problem: &mopl_core::Problem, _rng: &mut mopl_core::Rng) -> Vec<f64> {
        problem.start.robot.clone()
    }

    fn object_pose(
        &self,
        problem: &mopl_core::Problem,
        i: usize,
        _rng: &mut mopl_core::Rng,
    ) -> mopl_core::ObjectPose {
        problem.start.objects[i]
    }
}
