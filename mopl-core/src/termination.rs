//! The termination condition: a time budget, an iteration cap and a vertex cap, checked in one
//! place instead of clock reads scattered through a planner's loop.

use std::time::{Duration, Instant};

use crate::stats::OutcomeKind;

/// When a planner must give up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Termination {
    /// Wall-time budget.
    pub time_limit: Option<Duration>,
    /// Iteration cap.
    pub max_iterations: Option<u64>,
    /// Cap on vertices (bounds memory on long runs).
    pub max_vertices: Option<u64>,
}

impl Termination {
    /// A time budget alone.
    pub fn time(limit: Duration) -> Self {
        Termination {
            time_limit: Some(limit),
            max_iterations: None,
            max_vertices: Some(5_000_000),
        }
    }

    /// Starts the clock.
    pub fn start(&self) -> RunningTermination {
        RunningTermination {
            spec: *self,
            started: Instant::now(),
        }
    }
}

/// A termination condition whose clock is running.
#[derive(Debug, Clone, Copy)]
pub struct RunningTermination {
    spec: Termination,
    started: Instant,
}

impl RunningTermination {
    /// `Some(reason)` when the planner must stop now.
    pub fn check(&self, iterations: u64, vertices: u64) -> Option<OutcomeKind> {
        if self.spec.max_iterations.is_some_and(|m| iterations >= m) {
            return Some(OutcomeKind::IterationLimit);
        }
        if self.spec.max_vertices.is_some_and(|m| vertices >= m) {
            return Some(OutcomeKind::VertexLimit);
        }
        if self
            .spec
            .time_limit
            .is_some_and(|t| self.started.elapsed() >= t)
        {
            return Some(OutcomeKind::TimedOut);
        }
        None
    }

    /// When the clock started.
    pub fn started(&self) -> Instant {
        self.started
    }
}
