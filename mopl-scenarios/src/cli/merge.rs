//! `mopl report merge`: the `--json` reports of a campaign's shards (`mopl bench --shard I/N`)
//! joined into the report the whole campaign writes on one machine: the records in seed
//! order, the rows and summaries recomputed from them as `mopl bench` computes its own, so
//! the joined file is the one-machine file, figure for figure.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde::Deserialize;

use super::commands::Failure;
use super::report::{
    BenchReport, COMMON_KEYS, RunRecord, Shard, TABLE_I_CONTACTS, complete, failures, rows_from,
    summaries, table,
};
use crate::cli::say;

/// What the merge reads of a shard's report; its summaries are recomputed, not read.
#[derive(Debug, Deserialize)]
pub(crate) struct ShardReport {
    scenario: String,
    objects: usize,
    planner: String,
    timeout_s: f64,
    threads: usize,
    jobs: usize,
    seed0: u64,
    shard: Option<Shard>,
    records: Vec<RunRecord>,
}

/// `mopl report merge A.json B.json … [--out OUT.json]`: prints the joined table and writes
/// the joined report.
pub fn merge_files(paths: &[PathBuf], out: Option<&Path>) -> Result<ExitCode, Failure> {
    let mut shards = Vec::with_capacity(paths.len());
    for path in paths {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the report: {e}", path.display()))?;
        let report: ShardReport = serde_json::from_str(&text).map_err(|e| {
            format!(
                "{}:{}:{}: not a `mopl bench --json` report: {e}",
                path.display(),
                e.line(),
                e.column()
            )
        })?;
        shards.push((path.display().to_string(), report));
    }
    let report = merge(shards)?;
    say!("{}", table(&report, &failures(&report.records)).trim_end());
    if let Some(path) = out {
        let mut text = serde_json::to_string_pretty(&report).expect("report serialises");
        text.push('\n');
        std::fs::write(path, text)
            .map_err(|e| format!("{}: cannot write the report: {e}", path.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Joins the shards (each with the file it came from, for messages). Every shard of one
/// campaign must be there once: the same scenario, planner, budget, seeds and shard count,
/// each holding exactly its share of the runs. Threads and jobs are the first shard's.
pub(crate) fn merge(shards: Vec<(String, ShardReport)>) -> Result<BenchReport, Failure> {
    let Some((origin0, first)) = shards.first() else {
        return Err("no report to merge".into());
    };
    let campaign = |origin: &str, r: &ShardReport| {
        r.shard.ok_or_else(|| {
            format!("{origin}: the report of a whole run, not of a shard (made without --shard)")
        })
    };
    let s0 = campaign(origin0, first)?;
    let mut seen: Vec<Option<&str>> = vec![None; s0.count as usize];
    for (origin, r) in &shards {
        let s = campaign(origin, r)?;
        let differs = |what: &str, a: String, b: String| {
            (a != b).then(|| format!("{origin}: {what} {b}, where {origin0} has {a}"))
        };
        let mismatch = differs("scenario", first.scenario.clone(), r.scenario.clone())
            .or_else(|| differs("planner", first.planner.clone(), r.planner.clone()))
            .or_else(|| differs("objects", first.objects.to_string(), r.objects.to_string()))
            .or_else(|| {
                differs(
                    "timeout",
                    format!("{} s", first.timeout_s),
                    format!("{} s", r.timeout_s),
                )
            })
            .or_else(|| differs("first seed", first.seed0.to_string(), r.seed0.to_string()))
            .or_else(|| {
                differs(
                    "a campaign of",
                    format!("{} runs in {} shards", s0.campaign_runs, s0.count),
                    format!("{} runs in {} shards", s.campaign_runs, s.count),
                )
            });
        if let Some(m) = mismatch {
            return Err(m);
        }
        if let Some(other) = seen[s.index as usize].replace(origin) {
            return Err(format!(
                "shard {} of {} is given twice: {other} and {origin}",
                s.index, s.count
            ));
        }
        let share: Vec<u64> = (0..s.campaign_runs)
            .filter(|&k| s.holds(k))
            .map(|k| r.seed0 + k)
            .collect();
        let seeds: Vec<u64> = r.records.iter().map(|x| x.seed).collect();
        if seeds != share {
            return Err(format!(
                "{origin}: shard {} of {} holds the runs of seeds {}, where its share is {} runs \
                 from seed {} (an interrupted or edited run?)",
                s.index,
                s.count,
                list(&seeds),
                share.len(),
                share.first().copied().unwrap_or(r.seed0)
            ));
        }
    }
    let missing: Vec<String> = (0..s0.count)
        .filter(|&i| seen[i as usize].is_none())
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "the campaign has {} shards; missing: {}",
            s0.count,
            missing.join(", ")
        ));
    }
    let (threads, jobs, scenario, planner, objects, timeout_s, seed0) = (
        first.threads,
        first.jobs,
        first.scenario.clone(),
        first.planner.clone(),
        first.objects,
        first.timeout_s,
        first.seed0,
    );
    let mut records: Vec<RunRecord> = shards.into_iter().flat_map(|(_, r)| r.records).collect();
    records.sort_by_key(|r| r.seed);
    // The rows every run's figures name, as the one-machine run finds them in its stats: a
    // planner's extras are the figures that are neither common nor Table I's.
    let table_i: Vec<&str> = TABLE_I_CONTACTS.iter().map(|(k, _)| *k).collect();
    let extras: BTreeSet<&String> = records
        .iter()
        .flat_map(|r| r.figures.keys())
        .filter(|k| !COMMON_KEYS.contains(&k.as_str()) && !table_i.contains(&k.as_str()))
        .collect();
    let contacts: BTreeSet<&String> = records.iter().flat_map(|r| r.contacts.keys()).collect();
    let primitives: BTreeSet<&String> = records.iter().flat_map(|r| r.primitives.keys()).collect();
    let rows = rows_from(&extras, &contacts, &primitives);
    // A shard none of whose runs reported a figure wrote no key for it; the one-machine run
    // writes its 0.
    for r in &mut records {
        complete(&rows, r);
    }
    let solved: Vec<&RunRecord> = records.iter().filter(|r| r.valid).collect();
    let runs = records.len();
    Ok(BenchReport {
        scenario,
        objects,
        planner,
        runs,
        solved: solved.len(),
        success_rate: solved.len() as f64 / runs as f64,
        invalid: records.iter().filter(|r| r.violation.is_some()).count(),
        timeout_s,
        threads,
        jobs,
        seed0,
        shard: None,
        stats: summaries(&rows, &solved),
        records,
        rows,
    })
}

/// A few seeds of a list, for a message.
fn list(seeds: &[u64]) -> String {
    let shown: Vec<String> = seeds.iter().take(6).map(u64::to_string).collect();
    match seeds.len() {
        0 => "none".into(),
        n if n > 6 => format!("{}, … ({n} runs)", shown.join(", ")),
        _ => shown.join(", "),
    }
}
