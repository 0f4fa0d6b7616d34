//! Benchmark results: the Table-I-style text table and the JSON report, both built from the
//! `PlanStats` of the solved runs.

use std::fmt::Write;

use mopl_core::PlanStats;
use serde::Serialize;

use super::stats::Summary;

/// One row of the table: its label, its key in the JSON report, how to read it from a run's
/// figures, and whether it is a count (printed without decimals).
pub struct Row {
    /// Printed label.
    pub label: &'static str,
    /// Key in the JSON report's `stats`.
    pub key: &'static str,
    /// The figure of one run.
    pub get: fn(&PlanStats) -> f64,
    /// Counts print as integers where exact.
    pub count: bool,
    /// Figures only some planners report (RMR*'s roadmap, query and cost): the table leaves
    /// the row out when every run's is 0.
    pub optional: bool,
}

macro_rules! row {
    ($label:expr, $field:ident, $count:expr) => {
        Row {
            label: $label,
            key: stringify!($field),
            get: |s| s.$field as f64,
            count: $count,
            optional: false,
        }
    };
}

/// The rows, in the order of Table I of the paper.
pub const ROWS: &[Row] = &[
    row!("Total search time [s], thereof", total_s, false),
    row!("  a) sampling [s]", sampling_s, false),
    row!("  b) nearest neighbour [s]", nn_s, false),
    row!("  c) propagate [s]", propagate_s, false),
    row!("  d) connect [s]", connect_s, false),
    row!("Inverse kinematics [s] (in a, c)", ik_s, false),
    row!("Iterations", iterations, true),
    row!("Edges of the trees", edges, true),
    row!("Vertices of the trees", vertices, true),
    row!("Collision checks, thereof", collision_checks, true),
    row!("  in free space", collision_checks_free, true),
    row!("Path vertices", path_vertices, true),
    row!("Path length [m]", path_length_m, false),
    row!("Transits", transits, true),
    row!("Pushes", pushes, true),
    row!("Transfers", transfers, true),
    row!("Restarts", restarts, true),
    Row {
        optional: true,
        ..row!("Roadmap [s] (RMR*)", roadmap_s, false)
    },
    Row {
        optional: true,
        ..row!("Query [s] (RMR*)", query_s, false)
    },
    Row {
        label: "Cost (RMR*, PTR)",
        key: "cost",
        get: |s| s.cost.unwrap_or(0.0),
        count: false,
        optional: true,
    },
];

/// The `stats` object of the JSON report: one summary per row, keyed as the `PlanStats` fields,
/// in table order.
#[derive(Debug, Clone, PartialEq)]
pub struct StatsSummaries(pub Vec<(&'static str, Summary)>);

impl StatsSummaries {
    /// The summary under `key`.
    pub fn get(&self, key: &str) -> Option<&Summary> {
        self.0.iter().find(|(k, _)| *k == key).map(|(_, s)| s)
    }
}

impl Serialize for StatsSummaries {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        // A map rather than serde_json's own (sorted) one, so the file reads in table order.
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// Summaries of every row over the solved runs' figures.
pub fn summaries(solved: &[&PlanStats]) -> StatsSummaries {
    StatsSummaries(
        ROWS.iter()
            .map(|r| {
                let values: Vec<f64> = solved.iter().map(|s| (r.get)(s)).collect();
                (r.key, Summary::of(&values))
            })
            .collect(),
    )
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
    /// Summary per figure over the solved runs (all 0 when none was solved).
    pub stats: StatsSummaries,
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
    let _ = writeln!(
        s,
        "{} ({}): {} runs, seeds {}..={}, timeout {} s, threads {}, {} at a time",
        report.scenario,
        report.planner,
        report.runs,
        report.seed0,
        report.seed0 + report.runs.saturating_sub(1) as u64,
        report.timeout_s,
        report.threads,
        report.jobs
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
    let label_w = ROWS.iter().map(|r| r.label.len()).max().unwrap_or(0);
    let _ = writeln!(
        s,
        "{:label_w$}  {:>12} {:>12} {:>12} {:>12} {:>12}",
        "over solved runs", "mean", "std", "median", "min", "max"
    );
    for r in ROWS {
        let Some(m) = report.stats.get(r.key) else {
            continue;
        };
        if r.optional && m.max == 0.0 && m.min == 0.0 {
            continue;
        }
        // Mean and std of counts are not counts; median, min and max of them are (nearly).
        let _ = writeln!(
            s,
            "{:label_w$}  {:>12} {:>12} {:>12} {:>12} {:>12}",
            r.label,
            number(m.mean, false),
            number(m.std, false),
            number(m.median, r.count),
            number(m.min, r.count),
            number(m.max, r.count),
        );
    }
    s.push_str("IK time is spent inside sampling and propagate; it is not part of the split.\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_the_plan_stats_fields() {
        let v = serde_json::to_value(PlanStats::default()).unwrap();
        let fields: Vec<&String> = v.as_object().unwrap().keys().collect();
        assert_eq!(fields.len(), ROWS.len());
        for r in ROWS {
            assert!(v.get(r.key).is_some(), "{} is not a PlanStats field", r.key);
        }
    }

    #[test]
    fn table_has_every_row() {
        let a = PlanStats {
            total_s: 1.0,
            iterations: 10,
            ..Default::default()
        };
        let b = PlanStats {
            total_s: 3.0,
            iterations: 20,
            ..Default::default()
        };
        let solved = [&a, &b];
        let report = BenchReport {
            scenario: "s".into(),
            objects: 1,
            planner: "p".into(),
            runs: 3,
            solved: 2,
            success_rate: 2.0 / 3.0,
            invalid: 0,
            timeout_s: 60.0,
            threads: 2,
            jobs: 2,
            seed0: 1,
            stats: summaries(&solved),
        };
        let t = table(&report, &[("timed out", 1), ("hit the vertex cap", 0)]);
        for r in ROWS {
            // Rows of figures no run reported (RMR*'s, here) are left out.
            assert_eq!(t.contains(r.label), !r.optional, "{}", r.label);
        }
        let rmr = PlanStats {
            roadmap_s: 2.0,
            cost: Some(12.5),
            ..a.clone()
        };
        let with = BenchReport {
            stats: summaries(&[&rmr, &rmr]),
            ..report.clone()
        };
        let t2 = table(&with, &[]);
        assert!(
            t2.contains("Roadmap [s] (RMR*)") && t2.contains("Cost (RMR*, PTR)"),
            "{t2}"
        );
        assert!(!t2.contains("Query [s]"), "{t2}");
        assert!(t.contains("66.7 % (2 of 3); 1 timed out\n"), "{t}");
        assert!(!t.contains("vertex cap"));
        let json = serde_json::to_value(&report).unwrap();
        assert_eq!(json["stats"]["total_s"]["mean"], 2.0);
        assert_eq!(json["stats"]["iterations"]["median"], 15.0);
        // The file lists the figures in table order, not sorted.
        let text = serde_json::to_string(&report).unwrap();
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
    }
}
