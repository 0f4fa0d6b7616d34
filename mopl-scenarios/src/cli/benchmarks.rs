//! `mopl report`: BENCHMARKS.md sections from `mopl bench --json` reports — Table I of the MOPL
//! paper with the paper's figures beside mopl's, and the scaling study over object counts.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::charts::{Axis, Chart, RGBColor, Series};
use super::commands::Failure;

/// Table I of the MOPL paper for one scenario: timeout (s), success rate (%), and per row key
/// (as in the JSON reports) the mean and standard deviation over 200 runs.
struct Paper {
    scenario: &'static str,
    title: &'static str,
    timeout_s: f64,
    success: f64,
    rows: [(&'static str, f64, f64); 16],
}

const PAPER: [Paper; 4] = [
    Paper {
        scenario: "meka_cleanup",
        title: "MEKA CLEAN-UP",
        timeout_s: 600.0,
        success: 100.0,
        rows: [
            ("total_s", 152.367, 81.054),
            ("sampling_s", 4.303, 1.646),
            ("nn_s", 75.270, 56.188),
            ("propagate_s", 53.958, 18.190),
            ("connect_s", 14.253, 5.759),
            ("ik_s", 57.828, 19.635),
            ("iterations", 3505.0, 1295.0),
            ("edges", 7893.0, 3095.0),
            ("vertices", 7896.0, 3095.0),
            ("collision_checks", 188_770.0, 56_460.0),
            ("collision_checks_free", 184_466.0, 54_912.0),
            ("path_vertices", 104.330, 10.315),
            ("path_length_m", 6.171, 0.447),
            ("transits", 5.910, 0.816),
            ("pushes", 1.710, 0.747),
            ("transfers", 4.165, 1.115),
        ],
    },
    Paper {
        scenario: "kuka_table",
        title: "KUKA TABLE",
        timeout_s: 60.0,
        success: 100.0,
        rows: [
            ("total_s", 4.955, 2.329),
            ("sampling_s", 0.159, 0.087),
            ("nn_s", 0.617, 0.584),
            ("propagate_s", 2.985, 1.472),
            ("connect_s", 0.417, 0.202),
            ("ik_s", 3.125, 1.538),
            ("iterations", 225.0, 117.0),
            ("edges", 1387.0, 639.0),
            ("vertices", 1391.0, 640.0),
            ("collision_checks", 20_234.0, 4_709.0),
            ("collision_checks_free", 19_906.0, 4_616.0),
            ("path_vertices", 74.720, 16.400),
            ("path_length_m", 8.112, 1.535),
            ("transits", 4.515, 0.885),
            ("pushes", 0.290, 0.692),
            ("transfers", 3.460, 0.912),
        ],
    },
    Paper {
        scenario: "kuka_cabinet",
        title: "KUKA CABINET",
        timeout_s: 180.0,
        success: 96.5,
        rows: [
            ("total_s", 59.766, 39.969),
            ("sampling_s", 1.209, 0.588),
            ("nn_s", 28.208, 25.624),
            ("propagate_s", 25.747, 12.486),
            ("connect_s", 3.038, 1.642),
            ("ik_s", 26.759, 12.949),
            ("iterations", 1693.0, 823.0),
            ("edges", 9065.0, 4369.0),
            ("vertices", 9070.0, 4369.0),
            ("collision_checks", 71_377.0, 24_258.0),
            ("collision_checks_free", 69_245.0, 23_313.0),
            ("path_vertices", 142.860, 24.571),
            ("path_length_m", 11.071, 1.928),
            ("transits", 12.150, 2.067),
            ("pushes", 7.187, 1.881),
            ("transfers", 4.415, 1.340),
        ],
    },
    Paper {
        scenario: "mobile_blocked",
        title: "MOBILE BLOCKED",
        timeout_s: 60.0,
        success: 97.5,
        rows: [
            ("total_s", 10.966, 9.676),
            ("sampling_s", 0.031, 0.015),
            ("nn_s", 9.052, 8.232),
            ("propagate_s", 0.031, 0.015),
            ("connect_s", 0.273, 0.168),
            ("ik_s", 0.0, 0.0),
            ("iterations", 4132.0, 1959.0),
            ("edges", 4820.0, 2205.0),
            ("vertices", 5304.0, 2409.0),
            ("collision_checks", 55_445.0, 20_570.0),
            ("collision_checks_free", 44_127.0, 15_416.0),
            ("path_vertices", 63.703, 8.214),
            ("path_length_m", 17.389, 2.202),
            ("transits", 6.462, 1.374),
            ("pushes", 5.462, 1.374),
            ("transfers", 0.0, 0.0),
        ],
    },
];

/// Row labels in Table I's words, by key.
const LABELS: [(&str, &str); 16] = [
    ("total_s", "Total search time [s], thereof"),
    ("sampling_s", "a) sample generation [s]"),
    ("nn_s", "b) nearest neighbour search [s]"),
    ("propagate_s", "c) PROPAGATE step [s]"),
    ("connect_s", "d) CONNECT step [s]"),
    ("ik_s", "Inverse kinematics [s] (within a and c)"),
    ("iterations", "Iterations of the algorithm"),
    ("edges", "Edges of the search trees"),
    ("vertices", "Vertices of the search trees"),
    ("collision_checks", "Collision checking queries, thereof"),
    ("collision_checks_free", "collision checks in free space"),
    ("path_vertices", "Vertices of the path"),
    ("path_length_m", "Cartesian length of the path [m]"),
    ("transits", "Number of transits"),
    ("pushes", "Number of pushes and variants"),
    ("transfers", "Number of transfers"),
];

/// A bench report read back from its JSON file.
pub(super) struct Report {
    path: PathBuf,
    json: Value,
}

impl Report {
    pub(super) fn read(path: &Path) -> Result<Report, Failure> {
        let max = crate::limits::MAX_REPORT_BYTES;
        let text = crate::limits::read_text(path, max, "report").map_err(|e| match e {
            Ok(limit) => limit.to_string(),
            Err(e) => format!("{}: cannot read the report: {e}", path.display()),
        })?;
        let json: Value = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a `mopl bench --json` report: {e}", path.display()))?;
        Ok(Report {
            path: path.to_path_buf(),
            json,
        })
    }

    pub(super) fn number(&self, pointer: &str) -> Result<f64, Failure> {
        self.json
            .pointer(pointer)
            .and_then(Value::as_f64)
            .ok_or_else(|| format!("{}: no number at `{pointer}`", self.path.display()))
    }

    fn text(&self, pointer: &str) -> Result<&str, Failure> {
        self.json
            .pointer(pointer)
            .and_then(Value::as_str)
            .ok_or_else(|| format!("{}: no text at `{pointer}`", self.path.display()))
    }
}

/// A figure as the tables print it: counts without decimals, times with three significant
/// places or more.
fn figure(v: f64, key: &str) -> String {
    let count = !key.ends_with("_s") && key != "path_length_m" && key != "path_vertices";
    if count && v.abs() >= 100.0 {
        format!("{v:.0}")
    } else if v == 0.0 {
        "0".into()
    } else if v.abs() >= 100.0 {
        format!("{v:.1}")
    } else if v.abs() >= 1.0 {
        format!("{v:.3}")
    } else {
        format!("{v:.4}")
    }
}

/// Table I, one section per report: the paper's mean and standard deviation beside mopl's
/// for every row, and mopl's success rate, runs and timeout beside the paper's.
pub fn table1(paths: &[PathBuf]) -> Result<String, Failure> {
    let mut s = String::new();
    for path in paths {
        let r = Report::read(path)?;
        let name = r.text("/scenario")?;
        let paper = PAPER
            .iter()
            .find(|p| p.scenario == name)
            .ok_or_else(|| format!("{}: Table I has no scenario `{name}`", path.display()))?;
        let runs = r.number("/runs")?;
        let solved = r.number("/solved")?;
        let _ = writeln!(s, "### {} (`{name}`)\n", paper.title);
        let _ = writeln!(
            s,
            "| | paper mean | paper std | mopl mean | mopl std | paper / mopl |\n|---|---:|---:|---:|---:|---:|"
        );
        let _ = writeln!(
            s,
            "| Timeout | {} min | | {} min | | |",
            paper.timeout_s / 60.0,
            r.number("/timeout_s")? / 60.0
        );
        let _ = writeln!(
            s,
            "| Success rate | {} % (200 runs) | | {:.1} % ({solved} of {runs} runs) | | |",
            paper.success,
            100.0 * r.number("/success_rate")?
        );
        for (key, mean, std) in paper.rows {
            let label = LABELS.iter().find(|(k, _)| *k == key).map_or(key, |l| l.1);
            let ours = r.number(&format!("/stats/{key}/mean"))?;
            let ours_std = r.number(&format!("/stats/{key}/std"))?;
            let ratio = if ours > 0.0 && mean > 0.0 && key.ends_with("_s") {
                format!("{:.1}×", mean / ours)
            } else {
                String::new()
            };
            let _ = writeln!(
                s,
                "| {label} | {} | {} | {} | {} | {ratio} |",
                figure(mean, key),
                figure(std, key),
                figure(ours, key),
                figure(ours_std, key)
            );
        }
        let _ = writeln!(
            s,
            "| Restarts | | | {} | {} | |",
            figure(r.number("/stats/restarts/mean")?, "restarts"),
            figure(r.number("/stats/restarts/std")?, "restarts")
        );
        s.push('\n');
    }
    Ok(s)
}

/// The scaling study: a table of success rate and time per object count, and the chart of
/// both written to `svg`. Each report must record its scenario's object count.
pub fn scaling(paths: &[PathBuf], svg: &Path) -> Result<String, Failure> {
    let mut rows = Vec::new();
    for path in paths {
        let r = Report::read(path)?;
        rows.push((
            r.number("/objects")?,
            r.number("/runs")?,
            r.number("/solved")?,
            100.0 * r.number("/success_rate")?,
            r.number("/stats/total_s/mean")?,
            r.number("/stats/total_s/median")?,
            r.number("/stats/total_s/max")?,
            r.number("/timeout_s")?,
        ));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut s = String::from(
        "| objects | runs | solved | mean time [s] | median [s] | max [s] | timeout [s] |\n|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for (n, runs, solved, rate, mean, median, max, timeout) in &rows {
        let _ = writeln!(
            s,
            "| {n} | {runs} | {rate:.1} % ({solved}) | {mean:.4} | {median:.4} | {max:.4} | {timeout} |"
        );
    }
    let chart = Chart {
        title: "MOBILE BLOCKED with more objects".into(),
        x_label: "movable objects".into(),
        left_label: "mean planning time [s]".into(),
        right_label: "solved [%]".into(),
        left_log: true,
        right_range: Some((0.0, 100.0)),
        series: vec![
            Series {
                label: "mean planning time (left)".into(),
                points: rows.iter().map(|r| (r.0, r.4)).collect(),
                colour: RGBColor(0x1f, 0x5f, 0xbf),
                axis: Axis::Left,
            },
            Series {
                label: "solved within the timeout (right)".into(),
                points: rows.iter().map(|r| (r.0, r.3)).collect(),
                colour: RGBColor(0xc0, 0x39, 0x2b),
                axis: Axis::Right,
            },
        ],
    };
    std::fs::write(svg, chart.svg())
        .map_err(|e| format!("{}: cannot write the chart: {e}", svg.display()))?;
    Ok(s)
}
