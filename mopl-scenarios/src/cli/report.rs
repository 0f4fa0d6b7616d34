//! Benchmark results: the text table and the JSON report, both built from the `PlanStats` of
//! the solved runs. The figures every planner reports come first, then the planner's own
//! extras, the applications of each contact kind and the segments of each primitive, by name.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

use mopl_core::{OutcomeKind, PlanStats};
use serde::{Deserialize, Serialize};

use super::stats::Summary;

/// The rows of Table I of the MOPL paper that count contacts, by the kind mopl ships that each
/// counts: a transit is an application of `free`, a push of `push`, a transfer of `hold`. The
/// JSON report keeps these keys for every planner, beside its per-kind `contacts`.
pub const TABLE_I_CONTACTS: [(&str, &str); 3] = [
    ("transits", "free"),
    ("pushes", "push"),
    ("transfers", "hold"),
];

/// How a row reads its figure from one run.
#[derive(Debug, Clone)]
enum Figure {
    /// A field every planner reports.
    Common(fn(&PlanStats) -> f64),
    /// A planner's extra, by name.
    Extra(String),
    /// Applications of a contact kind, by name.
    Contact(String),
    /// Segments of a primitive, by label.
    Primitive(String),
    /// The claimed cost.
    Cost,
}

impl Figure {
    fn of(&self, s: &PlanStats) -> f64 {
        match self {
            Figure::Common(get) => get(s),
            Figure::Extra(name) => s.extra(name),
            Figure::Contact(name) => s.contact_count(name) as f64,
            Figure::Primitive(name) => s.primitives.get(name).copied().unwrap_or(0) as f64,
            Figure::Cost => s.cost.unwrap_or(0.0),
        }
    }
}

/// One row of the table: its label, its key in the JSON report, its figure, and whether it is a
/// count (printed without decimals) or optional (left out of the table when every run's is 0).
#[derive(Debug, Clone)]
pub struct Row {
    /// Printed label.
    pub label: String,
    /// Key in the JSON report's `stats` (or in its `contacts` or `primitives`).
    pub key: String,
    figure: Figure,
    /// Counts print as integers where exact.
    pub count: bool,
    /// Left out of the text table when every run's is 0.
    pub optional: bool,
}

fn common(label: &str, key: &str, get: fn(&PlanStats) -> f64, count: bool) -> Row {
    Row {
        label: label.into(),
        key: key.into(),
        figure: Figure::Common(get),
        count,
        optional: false,
    }
}

/// The keys of the figures every run has, as [`RunRecord::figures`] holds them (the
/// planners' extras are the others).
pub const COMMON_KEYS: [&str; 10] = [
    "total_s",
    "ik_s",
    "iterations",
    "edges",
    "vertices",
    "collision_checks",
    "collision_checks_free",
    "path_vertices",
    "path_length_m",
    "cost",
];

/// The rows for a set of runs: the common figures, the Table I contact keys, every extra,
/// contact kind and primitive any of `runs` reports, and the cost when one is claimed.
pub fn rows(runs: &[&PlanStats]) -> Vec<Row> {
    let extras: BTreeSet<&String> = runs.iter().flat_map(|s| s.extras.keys()).collect();
    let contacts: BTreeSet<&String> = runs.iter().flat_map(|s| s.contacts.keys()).collect();
    let primitives: BTreeSet<&String> = runs.iter().flat_map(|s| s.primitives.keys()).collect();
    rows_from(&extras, &contacts, &primitives)
}

/// The rows of runs that report the extras, contact kinds and primitives named, in table
/// order.
pub fn rows_from(
    extras: &BTreeSet<&String>,
    contacts: &BTreeSet<&String>,
    primitives: &BTreeSet<&String>,
) -> Vec<Row> {
    let mut rows = vec![common("Total time [s]", "total_s", |s| s.total_s, false)];
    let extra = |name: &String| Row {
        label: format!("  {name}"),
        key: name.clone(),
        figure: Figure::Extra(name.clone()),
        count: !name.ends_with("_s"),
        optional: false,
    };
    // The planner's time split under the total; its other extras after the counts.
    rows.extend(
        extras
            .iter()
            .filter(|n| n.ends_with("_s"))
            .map(|n| extra(n)),
    );
    rows.extend([
        common("Inverse kinematics [s]", "ik_s", |s| s.ik_s, false),
        common("Iterations", "iterations", |s| s.iterations as f64, true),
        common("Edges", "edges", |s| s.edges as f64, true),
        common("Vertices", "vertices", |s| s.vertices as f64, true),
        common(
            "Collision checks, thereof",
            "collision_checks",
            |s| s.collision_checks as f64,
            true,
        ),
        common(
            "  in free space",
            "collision_checks_free",
            |s| s.collision_checks_free as f64,
            true,
        ),
        common(
            "Path vertices",
            "path_vertices",
            |s| s.path_vertices as f64,
            true,
        ),
        common(
            "Path length [m]",
            "path_length_m",
            |s| s.path_length_m,
            false,
        ),
    ]);
    rows.extend(contacts.iter().map(|&k| Row {
        label: format!("Contacts `{k}`"),
        key: k.clone(),
        figure: Figure::Contact(k.clone()),
        count: true,
        optional: false,
    }));
    rows.extend(primitives.iter().map(|&k| Row {
        label: format!("Segments of `{k}`"),
        key: k.clone(),
        figure: Figure::Primitive(k.clone()),
        count: true,
        optional: false,
    }));
    rows.extend(
        extras
            .iter()
            .filter(|n| !n.ends_with("_s"))
            .map(|n| extra(n)),
    );
    rows.push(Row {
        label: "Cost".into(),
        key: "cost".into(),
        figure: Figure::Cost,
        count: false,
        optional: true,
    });
    rows
}

/// The `stats` object of the JSON report: one summary per figure, in table order, flat for
/// the common figures, extras, the Table I contact keys and the cost; nested under `contacts`
/// and `primitives` for those.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StatsSummaries {
    /// Flat figures, in table order.
    pub flat: Vec<(String, Summary)>,
    /// Per contact kind.
    pub contacts: Vec<(String, Summary)>,
    /// Per primitive label.
    pub primitives: Vec<(String, Summary)>,
}

/// A list of (key, summary) as a JSON object in list order.
struct Ordered<'a>(&'a [(String, Summary)]);

impl Serialize for Ordered<'_> {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl Serialize for StatsSummaries {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        // A map rather than serde_json's own (sorted) one, so the file reads in table order.
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(self.flat.len() + 2))?;
        for (k, v) in &self.flat {
            m.serialize_entry(k, v)?;
        }
        m.serialize_entry("contacts", &Ordered(&self.contacts))?;
        m.serialize_entry("primitives", &Ordered(&self.primitives))?;
        m.end()
    }
}

/// Summaries of every row of `rows` over the solved runs' records (the Table I contact keys
/// included), in the order given.
pub fn summaries(rows: &[Row], solved: &[&RunRecord]) -> StatsSummaries {
    let summary = |f: &dyn Fn(&RunRecord) -> f64| {
        let values: Vec<f64> = solved.iter().map(|r| f(r)).collect();
        Summary::of(&values)
    };
    let get = |m: &BTreeMap<String, f64>, k: &str| m.get(k).copied().unwrap_or(0.0);
    let mut out = StatsSummaries::default();
    for r in rows {
        match r.figure {
            Figure::Contact(_) => out
                .contacts
                .push((r.key.clone(), summary(&|x| get(&x.contacts, &r.key)))),
            Figure::Primitive(_) => out
                .primitives
                .push((r.key.clone(), summary(&|x| get(&x.primitives, &r.key)))),
            _ => out
                .flat
                .push((r.key.clone(), summary(&|x| get(&x.figures, &r.key)))),
        }
    }
    for (key, _) in TABLE_I_CONTACTS {
        out.flat
            .push((key.into(), summary(&|x| get(&x.figures, key))));
    }
    out
}

/// The JSON report of a benchmark.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Scenario name.
    pub scenario: String,
    /// Movable objects in the scenario.
    pub objects: usize,
    /// Planner name.
    pub planner: String,
    /// Runs made.
    pub runs: usize,
    /// Runs that returned a plan the validator accepted.
    pub solved: usize,
    /// `solved / runs`.
    pub success_rate: f64,
    /// Plans the validator rejected (a planner bug when not 0).
    pub invalid: usize,
    /// Time budget per run (s).
    pub timeout_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Runs at a time (the times are for so many sharing the threads).
    pub jobs: usize,
    /// First seed.
    pub seed0: u64,
    /// For a report of one shard of a campaign (`mopl bench --shard`): which one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// Summary per figure over the solved runs (all 0 when none was solved).
    pub stats: StatsSummaries,
    /// One record per run, in seed order: to find the slow seeds, rerun one, or join runs.
    pub records: Vec<RunRecord>,
    /// The rows of the text table, for [`table`].
    #[serde(skip)]
    pub rows: Vec<Row>,
}

/// Which share of a campaign's runs a report holds: of the seeds `seed0 + k` for `k` below
/// `campaign_runs`, those with `k % count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard's number, from 0.
    pub index: u64,
    /// Shards in the campaign.
    pub count: u64,
    /// Runs of the whole campaign.
    pub campaign_runs: u64,
}

impl Shard {
    /// Does the campaign's run number `k` (its seed less `seed0`) belong to this shard?
    pub fn holds(&self, k: u64) -> bool {
        k % self.count == self.index
    }
}

/// One run of a benchmark: its seed, how it ended, and every figure it reported.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    /// The run's seed (`mopl plan --seed` reruns it).
    pub seed: u64,
    /// How it ended: `solved`, `timed_out`, `iteration_limit`, `vertex_limit` or
    /// `exhausted`.
    pub outcome: String,
    /// A plan came back and the validator accepted it: the run counts as solved.
    pub valid: bool,
    /// The validator's complaint about the returned plan.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub violation: Option<String>,
    /// For planners whose budget applies per phase: the phase that ran out of time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timed_out_in: Option<String>,
    /// Every figure of the run by the keys of `stats` (RMR*'s `roadmap_s` and `query_s`
    /// apart), whether or not it was solved; the contact kinds and primitives apart.
    pub figures: BTreeMap<String, f64>,
    /// Applications of each contact kind, by the keys of `stats.contacts`.
    pub contacts: BTreeMap<String, f64>,
    /// Segments of each primitive, by the keys of `stats.primitives`.
    pub primitives: BTreeMap<String, f64>,
    /// For a run without a plan: what its search saw (nearest approach to the goal per
    /// object, what each primitive did, the pairs most often in the way).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub search: Option<mopl_core::SearchReport>,
}

impl RunRecord {
    /// The record of a run that ended as `kind` with `stats`, figures read as `rows` read them.
    pub fn new(
        seed: u64,
        kind: OutcomeKind,
        stats: &PlanStats,
        valid: bool,
        violation: Option<String>,
        rows: &[Row],
    ) -> RunRecord {
        let (mut figures, mut contacts, mut primitives) =
            (BTreeMap::new(), BTreeMap::new(), BTreeMap::new());
        for r in rows {
            let into = match r.figure {
                Figure::Contact(_) => &mut contacts,
                Figure::Primitive(_) => &mut primitives,
                _ => &mut figures,
            };
            into.insert(r.key.clone(), r.figure.of(stats));
        }
        for (key, kind) in TABLE_I_CONTACTS {
            figures.insert(key.into(), stats.contact_count(kind) as f64);
        }
        RunRecord {
            seed,
            outcome: OUTCOMES
                .iter()
                .find(|o| o.0 == kind)
                .map_or("unknown", |o| o.1)
                .into(),
            valid,
            violation,
            timed_out_in: stats.timed_out_in.clone(),
            figures,
            contacts,
            primitives,
            search: stats.search.clone(),
        }
    }
}

/// Gives `record` a 0 for every figure of `rows` it lacks, as [`RunRecord::new`] writes one for
/// a figure its run did not report.
pub fn complete(rows: &[Row], record: &mut RunRecord) {
    for r in rows {
        let into = match r.figure {
            Figure::Contact(_) => &mut record.contacts,
            Figure::Primitive(_) => &mut record.primitives,
            _ => &mut record.figures,
        };
        into.entry(r.key.clone()).or_insert(0.0);
    }
}

/// How runs end, by their name in a record and in the text table's tally of the runs without
/// a plan.
const OUTCOMES: [(OutcomeKind, &str, &str); 5] = [
    (OutcomeKind::Solved, "solved", "solved"),
    (OutcomeKind::TimedOut, "timed_out", "timed out"),
    (
        OutcomeKind::IterationLimit,
        "iteration_limit",
        "hit the iteration cap",
    ),
    (
        OutcomeKind::VertexLimit,
        "vertex_limit",
        "hit the vertex cap",
    ),
    (
        OutcomeKind::Exhausted,
        "exhausted",
        "found no path in its roadmap",
    ),
];

/// How the runs of `records` that found no plan ended, for [`table`]: what, how many.
pub fn failures(records: &[RunRecord]) -> Vec<(&'static str, usize)> {
    OUTCOMES[1..]
        .iter()
        .map(|&(_, key, what)| (what, records.iter().filter(|r| r.outcome == key).count()))
        .collect()
}

fn number(v: f64, count: bool) -> String {
    if count && v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else if count {
        format!("{v:.1}")
    } else if v.abs() >= 100.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.4}")
    }
}

/// The text table: a header with the success rate and how the other runs ended (`failures`:
/// what, how many), then one line per row with mean, std, median, min and max over the solved
/// runs.
pub fn table(report: &BenchReport, failures: &[(&str, usize)]) -> String {
    let mut s = String::new();
    let seeds = match report.shard {
        None => format!(
            "seeds {}..={}",
            report.seed0,
            report.seed0 + report.runs.saturating_sub(1) as u64
        ),
        Some(sh) => format!(
            "shard {}/{} of seeds {}..={} (every {}th from {})",
            sh.index,
            sh.count,
            report.seed0,
            report.seed0 + sh.campaign_runs.saturating_sub(1),
            sh.count,
            report.seed0 + sh.index
        ),
    };
    let _ = writeln!(
        s,
        "{} ({}): {} runs, {seeds}, timeout {} s, threads {}, {} at a time",
        report.scenario, report.planner, report.runs, report.timeout_s, report.threads, report.jobs
    );
    let mut rest: Vec<String> = failures
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|(what, n)| format!("{n} {what}"))
        .collect();
    if report.invalid > 0 {
        rest.push(format!("{} INVALID plans", report.invalid));
    }
    let _ = writeln!(
        s,
        "Success rate: {:.1} % ({} of {}){}{}",
        100.0 * report.success_rate,
        report.solved,
        report.runs,
        if rest.is_empty() { "" } else { "; " },
        rest.join(", ")
    );
    if report.solved == 0 {
        s.push_str("No run was solved, so there are no figures.\n");
        return s;
    }
    let label_w = report
        .rows
        .iter()
        .map(|r| r.label.chars().count())
        .max()
        .unwrap_or(0);
    let _ = writeln!(
        s,
        "{:label_w$}  {:>12} {:>12} {:>12} {:>12} {:>12}",
        "over solved runs", "mean", "std", "median", "min", "max"
    );
    let find = |r: &Row| {
        let list = match r.figure {
            Figure::Contact(_) => &report.stats.contacts,
            Figure::Primitive(_) => &report.stats.primitives,
            _ => &report.stats.flat,
        };
        list.iter().find(|(k, _)| *k == r.key).map(|(_, s)| s)
    };
    for r in &report.rows {
        let Some(m) = find(r) else {
            continue;
        };
        if r.optional && m.max == 0.0 && m.min == 0.0 {
            continue;
        }
        let pad = label_w - r.label.chars().count();
        // Mean and std of counts are not counts; median, min and max of them are (nearly).
        let _ = writeln!(
            s,
            "{}{:pad$}  {:>12} {:>12} {:>12} {:>12} {:>12}",
            r.label,
            "",
            number(m.mean, false),
            number(m.std, false),
            number(m.median, r.count),
            number(m.min, r.count),
            number(m.max, r.count),
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(total: f64, iterations: u64, contacts: &[(&str, u64)]) -> PlanStats {
        PlanStats {
            total_s: total,
            iterations,
            contacts: contacts.iter().map(|(k, n)| (k.to_string(), *n)).collect(),
            primitives: [("push".to_string(), 2)].into(),
            extras: [("nn_s".to_string(), 0.5), ("restarts".to_string(), 1.0)].into(),
            ..Default::default()
        }
    }

    fn report(solved: &[&PlanStats]) -> BenchReport {
        let rows = rows(solved);
        let records: Vec<RunRecord> = solved
            .iter()
            .enumerate()
            .map(|(k, s)| RunRecord::new(k as u64 + 1, OutcomeKind::Solved, s, true, None, &rows))
            .collect();
        BenchReport {
            scenario: "s".into(),
            objects: 1,
            planner: "p".into(),
            runs: 3,
            solved: solved.len(),
            success_rate: solved.len() as f64 / 3.0,
            invalid: 0,
            timeout_s: 60.0,
            threads: 2,
            jobs: 2,
            seed0: 1,
            shard: None,
            stats: summaries(&rows, &records.iter().collect::<Vec<_>>()),
            records,
            rows,
        }
    }

    #[test]
    fn every_figure_has_a_row_and_a_key() {
        let (a, b) = (
            stats(1.0, 10, &[("free", 2), ("tow", 1)]),
            stats(3.0, 20, &[("free", 4), ("push", 3)]),
        );
        let r = report(&[&a, &b]);
        let t = table(&r, &[("timed out", 1), ("hit the vertex cap", 0)]);
        for row in &r.rows {
            // The cost is left out where no run claims one.
            assert_eq!(t.contains(&row.label), !row.optional, "{}", row.label);
        }
        assert!(
            t.contains("Contacts `tow`") && t.contains("  nn_s") && t.contains("restarts"),
            "{t}"
        );
        assert!(t.contains("66.7 % (2 of 3); 1 timed out\n"), "{t}");
        assert!(!t.contains("vertex cap"));
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json["stats"]["total_s"]["mean"], 2.0);
        assert_eq!(json["stats"]["iterations"]["median"], 15.0);
        assert_eq!(json["stats"]["nn_s"]["mean"], 0.5);
        // The Table I keys, from the kinds they count.
        assert_eq!(json["stats"]["transits"]["mean"], 3.0);
        assert_eq!(json["stats"]["pushes"]["mean"], 1.5);
        assert_eq!(json["stats"]["transfers"]["mean"], 0.0);
        assert_eq!(json["stats"]["contacts"]["tow"]["mean"], 0.5);
        assert_eq!(json["stats"]["primitives"]["push"]["max"], 2.0);
        // The file lists the figures in table order, not sorted.
        let text = serde_json::to_string(&r).unwrap();
        assert!(text.find("\"total_s\"").unwrap() < text.find("\"collision_checks\"").unwrap());
        for k in [
            "scenario",
            "objects",
            "planner",
            "runs",
            "solved",
            "success_rate",
            "invalid",
            "timeout_s",
            "threads",
            "jobs",
            "seed0",
            "stats",
        ] {
            assert!(json.get(k).is_some(), "{k}");
        }
        let with_cost = PlanStats {
            cost: Some(12.5),
            ..a.clone()
        };
        let t2 = table(&report(&[&with_cost, &with_cost]), &[]);
        assert!(t2.contains("Cost"), "{t2}");
    }
}
