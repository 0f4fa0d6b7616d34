//! The `roadmap` subcommand: builds an RMR* roadmap for a scenario's scene and writes it to a
//! file, which `mopl plan` and `mopl bench` then query with `--roadmap`.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use mopl_core::Planner;

use super::commands::{Failure, Loaded};
use crate::Registry;
use crate::cli::say;
use crate::roadmap_file::write_roadmap;

/// `mopl roadmap SCENARIO --seed N --out FILE`.
pub fn build(
    registry: &Registry,
    scenario: &str,
    seed: u64,
    out: &Path,
) -> Result<ExitCode, Failure> {
    let loaded = Loaded::new(registry, scenario)?;
    let rmr = loaded.rmr_star()?;
    let built = loaded.build()?;
    rmr.check(&built.problem)
        .map_err(|e| format!("{}: planner: {e}", loaded.scenario.origin()))?;
    let started = Instant::now();
    let roadmap = rmr
        .build_roadmap(&built.problem, seed)
        .map_err(|e| format!("{}: planner: {e}", loaded.scenario.origin()))?;
    let took = started.elapsed().as_secs_f64();
    let edges: usize = roadmap.neighbours.iter().map(Vec::len).sum::<usize>() / 2;
    say!(
        "{}: roadmap built in {took:.3} s (seed {seed}, n = {}): {} nodes, {edges} edges, {} modes, {} transitions",
        loaded.name(),
        rmr.params().n,
        roadmap.len(),
        roadmap.modes.len(),
        roadmap.transitions.len()
    );
    write_roadmap(&roadmap, out)?;
    let size = std::fs::metadata(out).map(|m| m.len()).unwrap_or(0);
    say!(
        "roadmap written to {} ({:.1} MB)",
        out.display(),
        size as f64 / 1e6
    );
    Ok(ExitCode::SUCCESS)
}
