//! The summed metric of Section III-B.3: the robot term plus, per object to be moved, a penalty,
//! its displacement and the tool's travel to it (nearest first), then the tool's travel to the
//! target robot configuration.

use mopl_core::metric::{Direction, Metric, Query, VertexView};
use mopl_core::{Iso3, ObjectPose, Vec3};
use serde::Deserialize;

/// Weights of [`SummedMetric`]; defaults are the original MOBILE BLOCKED settings.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SummedMetricParams {
    /// Weight of the joint-space distance ‖Δq‖.
    pub joint_weight: f64,
    /// Weight of the tool's Cartesian distance ‖Δp‖.
    pub position_weight: f64,
    /// Weight of the tool's orientation distance 1 − |⟨q1, q2⟩|.
    pub orientation_weight: f64,
    /// Constant added per object that must move.
    pub moving_object_penalty: f64,
    /// Constant added per travel of the tool to an object.
    pub move_to_object_penalty: f64,
    /// Weight of the tool's travel to an object.
    pub move_to_object_factor: f64,
    /// Two object poses closer than this count as the same [m, rad].
    pub same_pose_tolerance: f64,
}

impl Default for SummedMetricParams {
    fn default() -> Self {
        SummedMetricParams {
            joint_weight: 0.5,
            position_weight: 1.0,
            orientation_weight: 2.0,
            moving_object_penalty: 0.6,
            move_to_object_penalty: 0.1,
            move_to_object_factor: 1.0,
            same_pose_tolerance: 1e-6,
        }
    }
}

/// ρ summed over subspaces (not symmetric: moving an object costs the travel to it).
#[derive(Debug, Clone)]
pub struct SummedMetric {
    name: String,
    p: SummedMetricParams,
}

impl SummedMetric {
    /// Checks the weights (finite, ≥ 0) and builds the metric, registered as `name`.
    pub fn new(name: impl Into<String>, p: SummedMetricParams) -> Result<Self, String> {
        let w = [
            ("joint_weight", p.joint_weight),
            ("position_weight", p.position_weight),
            ("orientation_weight", p.orientation_weight),
            ("moving_object_penalty", p.moving_object_penalty),
            ("move_to_object_penalty", p.move_to_object_penalty),
            ("move_to_object_factor", p.move_to_object_factor),
            ("same_pose_tolerance", p.same_pose_tolerance),
        ];
        for (n, v) in w {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{n} must be a finite number >= 0, got {v}"));
            }
        }
        Ok(SummedMetric {
            name: name.into(),
            p,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SummedMetricParams {
        &self.p
    }
}

impl Metric for SummedMetric {
    fn name(&self) -> &str {
        &self.name
    }

    fn distance(&self, v: VertexView, q: &Query) -> f64 {
        // Placeholder while the metric is written.
        let _ = (v, q, Direction::Forward, Iso3::identity(), Vec3::zeros());
        let _: Option<ObjectPose> = None;
        0.0
    }
}
