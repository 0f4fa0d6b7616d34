//! `mopl bench`: seeds run in parallel on a rayon pool (`--jobs` at a time), every plan
//! validated, then the Table-I figures over the solved runs as a text table and optionally as
//! JSON and as a picture (`charts::bench_picture`).

use crate::cli::say;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

use indicatif::{ProgressBar, ProgressStyle};
use mopl_core::validate::{ValidationOptions, validate};
use mopl_core::{OutcomeKind, PlanStats};
use rayon::prelude::*;

use super::charts::{self, RunFigures};
use super::commands::{Failure, Limits, Loaded, run};
use super::report::{BenchReport, RunRecord, Shard, failures, rows, summaries, table};
use crate::Registry;
use crate::planfile::PlanFile;

/// What `mopl bench` was asked.
pub struct BenchArgs {
    /// Scenario name or path.
    pub scenario: String,
    /// Number of runs.
    pub runs: u64,
    /// Time, iteration and vertex limits per run.
    pub limits: Limits,
    /// First seed.
    pub seed0: u64,
    /// Worker threads; all cores when `None`.
    pub threads: Option<usize>,
    /// Runs at a time; one per thread when `None`.
    pub jobs: Option<usize>,
    /// JSON report to write.
    pub json: Option<PathBuf>,
    /// Directory for the plan files.
    pub plans: Option<PathBuf>,
    /// Picture of the figures to write (SVG).
    pub svg: Option<PathBuf>,
    /// An RMR* roadmap file every run queries.
    pub roadmap: Option<PathBuf>,
    /// Run only this share of the runs: (index from 0, count).
    pub shard: Option<(u64, u64)>,
}

/// The result of one seed.
struct RunResult {
    seed: u64,
    kind: OutcomeKind,
    stats: PlanStats,
    /// A trajectory came back.
    has_plan: bool,
    /// The validator's complaint about the returned plan, if any.
    violation: Option<String>,
}

impl RunResult {
    /// Solved, with a plan the validator accepted.
    fn counts(&self) -> bool {
        self.kind == OutcomeKind::Solved && self.has_plan && self.violation.is_none()
    }
}

/// Runs the benchmark; exit 0 when it ran, whatever the runs' outcomes.
pub fn bench(registry: &Registry, a: &BenchArgs) -> Result<ExitCode, Failure> {
    let mut loaded = Loaded::new(registry, &a.scenario)?;
    if let Some(path) = &a.roadmap {
        loaded = loaded.with_roadmap(path)?;
    }
    let first = loaded.build()?;
    let budget = a.limits.budget(&first)?;
    let planner = first.planner.name().to_owned();
    let objects = first.problem.objects.len();
    drop(first);
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let jobs = a.jobs.unwrap_or(threads).max(1);
    let last_seed = a
        .seed0
        .checked_add(a.runs - 1)
        .ok_or_else(|| format!("--seed0 {} + --runs {} overflows", a.seed0, a.runs))?;
    if let Some(dir) = &a.plans {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create the directory: {e}", dir.display()))?;
    }
    let shard = a.shard.map(|(index, count)| Shard {
        index,
        count,
        campaign_runs: a.runs,
    });
    // The campaign's seeds, or this shard's share of them: every count-th from seed0 + index,
    // so that each shard gets a like mix of easy and hard seeds.
    let seeds: Vec<u64> = (a.seed0..=last_seed)
        .filter(|s| shard.is_none_or(|sh| sh.holds(s - a.seed0)))
        .collect();
    if seeds.is_empty() {
        return Err(format!(
            "shard {} of {} holds no run of {}: give at least as many --runs as shards",
            shard.map_or(0, |s| s.index),
            shard.map_or(1, |s| s.count),
            a.runs
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} threads: {e}"))?;

    let bar = ProgressBar::new(seeds.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, {msg} (eta {eta})",
        )
        .expect("valid template"),
    );
    bar.set_prefix(loaded.name().to_owned());
    bar.set_message("0 solved");
    let solved_so_far = AtomicUsize::new(0);
    let opts = ValidationOptions::default();

    let one = |seed: u64| -> Result<RunResult, Failure> {
        // A fresh build per run: the collision counters belong to one problem.
        let built = loaded.build()?;
        let outcome = run(&built, &budget, seed);
        let mut violation = None;
        if let Some(t) = &outcome.trajectory {
            if let Some(dir) = &a.plans {
                let path = dir.join(format!("seed-{seed}.json"));
                PlanFile::new(
                    loaded.name(),
                    &planner,
                    seed,
                    t,
                    &built.problem.contact_kinds,
                )
                .with_cost(outcome.stats.cost)
                .with_joints(&*built.problem.robot)
                .write(&path)
                .map_err(|e| format!("{}: cannot write the plan: {e}", path.display()))?;
            }
            if outcome.solved() {
                violation = validate(&built.problem, t, &opts)
                    .err()
                    .map(|v| v.to_string());
                // A planner that claims a cost must claim the plan's.
                violation = match (
                    violation,
                    built.planner.transition_cost(),
                    outcome.stats.cost,
                ) {
                    (None, Some(tc), Some(claimed)) => {
                        mopl_core::cost::check_cost(t, tc, claimed).err()
                    }
                    (None, None, Some(claimed)) => Some(format!(
                        "claims a cost of {claimed} without a transition cost to check it by"
                    )),
                    (v, _, _) => v,
                };
            }
        }
        let solved = outcome.solved();
        let mut stats = outcome.stats;
        // Every run without a plan says what was in its way, whatever its planner reports.
        if !solved && stats.search.is_none() {
            stats.search = Some(mopl_core::SearchReport {
                collisions: built.problem.world.top_collisions(5),
                ..Default::default()
            });
        }
        let r = RunResult {
            seed,
            kind: outcome.kind,
            stats,
            has_plan: outcome.trajectory.is_some(),
            violation,
        };
        if r.counts() {
            let n = solved_so_far.fetch_add(1, Ordering::Relaxed) + 1;
            bar.set_message(format!("{n} solved"));
        }
        bar.inc(1);
        Ok(r)
    };
    // Fewer jobs than threads: batches of `jobs` seeds, each run in parallel, so that a run's
    // own parallel parts have the threads the others leave. Otherwise all seeds in one batch,
    // the threads taking the next seed as soon as they are free. An indexed parallel iterator
    // collects in seed order whatever the thread count.
    let batch = if jobs < threads { jobs } else { seeds.len() };
    let results: Result<Vec<RunResult>, Failure> = pool.install(|| {
        let mut all = Vec::with_capacity(seeds.len());
        for batch in seeds.chunks(batch) {
            let done: Vec<RunResult> = batch
                .par_iter()
                .map(|&s| one(s))
                .collect::<Result<_, _>>()?;
            all.extend(done);
        }
        Ok(all)
    });
    bar.finish_and_clear();
    let results = results?;

    let mut invalid = 0;
    for r in &results {
        if let Some(v) = &r.violation {
            invalid += 1;
            eprintln!("seed {}: INVALID plan: {v}", r.seed);
        } else if r.kind == OutcomeKind::Solved && !r.has_plan {
            eprintln!("seed {}: reported solved but returned no plan", r.seed);
        } else if r.kind != OutcomeKind::Solved {
            // Unsolved seeds are named so they can be rerun with `mopl plan --seed`.
            match &r.stats.timed_out_in {
                Some(phase) => eprintln!(
                    "seed {}: no plan ({:?} in its {phase} phase)",
                    r.seed, r.kind
                ),
                None => eprintln!("seed {}: no plan ({:?})", r.seed, r.kind),
            }
        }
    }
    // Every figure any run reports, so a report of no solved run still has its keys.
    let rows = rows(&results.iter().map(|r| &r.stats).collect::<Vec<_>>());
    let records: Vec<RunRecord> = results
        .iter()
        .map(|r| {
            RunRecord::new(
                r.seed,
                r.kind,
                &r.stats,
                r.counts(),
                r.violation.clone(),
                &rows,
            )
        })
        .collect();
    let solved: Vec<&RunRecord> = records.iter().filter(|r| r.valid).collect();
    let report = BenchReport {
        scenario: loaded.name().to_owned(),
        objects,
        planner,
        runs: results.len(),
        solved: solved.len(),
        success_rate: solved.len() as f64 / results.len() as f64,
        invalid,
        timeout_s: budget.timeout.as_secs_f64(),
        threads,
        jobs,
        seed0: a.seed0,
        shard,
        stats: summaries(&rows, &solved),
        records,
        rows,
    };
    say!("{}", table(&report, &failures(&report.records)).trim_end());
    if let Some(path) = &a.svg {
        let runs: Vec<RunFigures> = results
            .iter()
            .map(|r| RunFigures {
                solved: r.counts(),
                time_s: r.stats.total_s,
                length_m: r.stats.path_length_m,
            })
            .collect();
        let picture =
            charts::bench_picture(&report.scenario, &report.planner, &runs, report.timeout_s);
        std::fs::write(path, picture)
            .map_err(|e| format!("{}: cannot write the picture: {e}", path.display()))?;
        say!("picture written to {}", path.display());
    }
    if let Some(path) = &a.json {
        let mut text = serde_json::to_string_pretty(&report).expect("report serialises");
        text.push('\n');
        std::fs::write(path, text)
            .map_err(|e| format!("{}: cannot write the report: {e}", path.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}
