//! Shared helpers of the workspace-level integration tests in `tests/tests/`: building bundled
//! scenarios (the one fixture of each), the cube tasks with another planner or size, planning
//! one run with a fixed budget, and finding the repository's files.

use std::path::{Path, PathBuf};
use std::time::Duration;

use mopl_core::{Outcome, Termination, Trajectory};
use mopl_planners::rmr::{RmrStar, RmrStarParams};
use mopl_scenarios::{Built, Registry};

/// Per-run time budget. Generous on purpose: the seeds the tests use solve in well under a
/// second today, and the budget only has to keep planner tuning from making them flaky.
pub const TIME_LIMIT: Duration = Duration::from_secs(30);

/// The vertex cap of every run (the `mopl` program's own).
pub const MAX_VERTICES: u64 = 5_000_000;

/// A bundled scenario (or a scenario file) built with the default registry; a fresh build
/// starts its collision counters at zero.
pub fn build(scenario: &str) -> Built {
    mopl_scenarios::load(scenario)
        .and_then(|s| s.build(&Registry::with_defaults()))
        .unwrap_or_else(|e| panic!("{scenario} does not build: {e}"))
}

/// The bundled cube task `k` (`rmr_cube_k`) with `planner` (RON: `(kind: "…", params: (…))`)
/// in place of its planner entry.
pub fn cube_task(k: usize, planner: &str) -> Built {
    let name = format!("rmr_cube_{k}");
    let text = mopl_scenarios::bundled::get(&name).expect("a bundled cube task");
    let entry = text
        .lines()
        .find(|l| l.trim_start().starts_with("planner:"))
        .unwrap_or_else(|| panic!("{name} has a planner entry"));
    build_str(
        &text.replacen(entry, &format!("    planner: {planner},"), 1),
        &name,
    )
}

/// The cube tasks' RMR* settings with the size step `n` instead of their 25: small roadmaps
/// solve the single-grasp tasks in a fraction of a second.
pub fn rmr_params(n: usize) -> RmrStarParams {
    RmrStarParams {
        n,
        placements: vec!["upper".into(), "box".into()],
        ..RmrStarParams::default()
    }
}

/// Bundled cube task `k` planned by RMR* with size step `n`.
pub fn rmr_cube(k: usize, n: usize) -> Built {
    cube_task(
        k,
        &format!(
            r#"(kind: "rmr_star", params: (n: {n}, transition_cost: 3.0, placements: ["upper", "box"]))"#
        ),
    )
}

/// RMR* as [`rmr_cube`] configures it.
pub fn rmr_star(n: usize) -> RmrStar {
    RmrStar::new("rmr_star", rmr_params(n)).expect("valid parameters")
}

/// Scenario text built with the default registry; `origin` names it in errors.
pub fn build_str(text: &str, origin: &str) -> Built {
    mopl_scenarios::load_str(text, origin, None)
        .and_then(|s| s.build(&Registry::with_defaults()))
        .unwrap_or_else(|e| panic!("{origin} does not build: {e}"))
}

/// One planning run of `built` with `seed` under [`TIME_LIMIT`].
pub fn run(built: &Built, seed: u64) -> Outcome {
    built.plan(
        Termination {
            time_limit: Some(TIME_LIMIT),
            max_iterations: None,
            max_vertices: Some(MAX_VERTICES),
        },
        seed,
    )
}

/// The plan of a run that must solve; panics with the outcome otherwise.
pub fn solved(outcome: &Outcome, what: &str) -> Trajectory {
    match (&outcome.trajectory, outcome.solved()) {
        (Some(t), true) => t.clone(),
        _ => panic!(
            "{what}: expected a plan, got {:?} after {} iterations ({:.2} s)",
            outcome.kind, outcome.stats.iterations, outcome.stats.total_s
        ),
    }
}

/// The plan of run `seed` of `built`, which must solve and pass the independent validator;
/// panics naming `what` otherwise.
pub fn solved_valid(built: &Built, seed: u64, what: &str) -> Trajectory {
    let plan = solved(&run(built, seed), what);
    mopl_core::validate(
        &built.problem,
        &plan,
        &mopl_core::ValidationOptions::default(),
    )
    .unwrap_or_else(|v| panic!("{what}: {v}"));
    plan
}

/// The repository's root directory (this package lives in its `tests/` folder).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests package sits inside the repository")
        .to_path_buf()
}

/// Every file under `dir`, recursively, skipping build output (`target/`) and `.git/`;
/// sorted, so failures list files in a stable order.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries =
            std::fs::read_dir(&d).unwrap_or_else(|e| panic!("cannot list {}: {e}", d.display()));
        for entry in entries {
            let entry = entry.expect("directory entry");
            let path = entry.path();
            let file_type = entry.file_type().expect("file type");
            if file_type.is_dir() {
                let name = entry.file_name();
                if name != "target" && name != ".git" {
                    stack.push(path);
                }
            } else if file_type.is_file() {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}
