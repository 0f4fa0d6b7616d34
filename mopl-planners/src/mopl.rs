//! `Mopl`: the bidirectional multi-modal RRT of Algorithm 1.

use serde::Deserialize;

/// Which nearest-neighbour index the trees use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
pub enum NnKind {
    /// The linear-scan reference.
    Linear,
    /// Vertices grouped by object poses, groups pruned by the metric's lower bound.
    #[default]
    Bucketed,
}

/// Parameters of [`Mopl`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MoplParams {
    /// Distance between successive vertices placed along an extension (coordinate units).
    pub extend_step: f64,
    /// Most primitive applications the empty-space planner chains in one extension.
    pub max_chain: usize,
    /// Random shortcut attempts per run of transit segments in post-processing.
    pub shortcut_attempts: usize,
    /// Nearest-neighbour index.
    pub nn: NnKind,
}

impl Default for MoplParams {
    fn default() -> Self {
        MoplParams {
            extend_step: 0.35,
            max_chain: 12,
            shortcut_attempts: 100,
            nn: NnKind::Bucketed,
        }
    }
}

/// The planner.
#[derive(Debug, Clone)]
pub struct Mopl {
    name: String,
    p: MoplParams,
}

impl Mopl {
    /// Checks the parameters and builds the planner, registered as `name`.
    pub fn new(name: impl Into<String>, p: MoplParams) -> Result<Self, String> {
        if !(p.extend_step.is_finite() && p.extend_step > 0.0) {
            return Err(format!(
                "extend_step must be a finite number > 0, got {}",
                p.extend_step
            ));
        }
        if p.max_chain == 0 {
            return Err("max_chain must be at least 1".into());
        }
        Ok(Mopl {
            name: name.into(),
            p,
        })
    }
}

impl mopl_core::Planner for Mopl {
    fn name(&self) -> &str {
        &self.name
    }

    fn plan(&self, _ctx: &mopl_core::PlanContext) -> mopl_core::Outcome {
        // Placeholder while the search is written.
        let _ = &self.p;
        mopl_core::Outcome {
            kind: mopl_core::OutcomeKind::TimedOut,
            trajectory: None,
            stats: Default::default(),
        }
    }
}
