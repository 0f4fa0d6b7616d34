//! `mopl report rmr`: the RMR* paper's Section VI from the `mopl bench --json` reports that
//! `scripts/rmr_sweep.sh` writes — success rate, cost and its spread, roadmap and query times
//! against the size step n for every cube task (the paper's Figs. 4, 5 and 7), Table II
//! (RMR* against PTR, with and without post-processing), and box plots of the costs (Figs. 6
//! and 8).
//!
//! The directory holds `n<N>/` per size step and `rmr_raw/`, `ptr/` and `ptr_raw/`, each with
//! `rmr_cube_<k>.json` per task; missing ones are left out.

use std::fmt::Write;
use std::path::Path;

use super::benchmarks::Report;
use super::charts::{Axis, BoxChart, BoxSeries, Chart, Five, RGBColor, Series};
use super::commands::Failure;

const TASKS: usize = 7;
const COLOURS: [RGBColor; 8] = [
    RGBColor(0x1f, 0x5f, 0xbf),
    RGBColor(0xc0, 0x39, 0x2b),
    RGBColor(0x2e, 0x8b, 0x57),
    RGBColor(0x8e, 0x44, 0xad),
    RGBColor(0xd3, 0x54, 0x00),
    RGBColor(0x16, 0xa0, 0x85),
    RGBColor(0x7f, 0x8c, 0x8d),
    RGBColor(0x33, 0x33, 0x33),
];
/// Table II of the paper: mean cost per task for PTR, PTR post-processed, RMR*, RMR*
/// post-processed (N_c = 250, N_i = 2500, N_t = 25; 30 runs).
const PAPER: [(&str, [f64; TASKS]); 4] = [
    ("PTR", [15.2, 64.3, 19.4, 78.1, 15.5, 53.8, 70.2]),
    ("PTR post-p.", [14.6, 56.6, 17.4, 69.7, 14.9, 49.3, 63.6]),
    ("RMR*", [9.8, 23.8, 12.1, 25.3, 10.6, 24.3, 25.8]),
    ("RMR* post-p.", [8.6, 20.3, 10.6, 21.1, 9.1, 20.6, 21.5]),
];

/// One task's figures from one report.
#[derive(Clone, Copy)]
struct Cell {
    runs: f64,
    solved: f64,
    cost: f64,
    cost_std: f64,
    roadmap_s: f64,
    query_s: f64,
    query_max_s: f64,
    /// The cost's distribution over the solved runs (reports without quartiles have none).
    cost_box: Option<Five>,
    /// Worker threads, and runs at a time on them (reports before `--jobs` ran one per
    /// thread).
    threads: f64,
    jobs: f64,
}

/// How the runs shared the machine, in words: "two runs at a time on 2 threads", or each
/// setting seen where reports differ.
fn at_a_time<'a>(cells: impl Iterator<Item = &'a Cell>) -> String {
    let mut seen: Vec<(u64, u64)> = cells.map(|c| (c.jobs as u64, c.threads as u64)).collect();
    seen.sort_unstable();
    seen.dedup();
    let words: Vec<String> = seen
        .iter()
        .map(|&(jobs, threads)| match jobs {
            1 => format!("one run at a time on {threads} threads"),
            2 => format!("two runs at a time on {threads} threads"),
            j => format!("{j} runs at a time on {threads} threads"),
        })
        .collect();
    words.join(" or ")
}

fn cell(path: &Path) -> Result<Option<Cell>, Failure> {
    if !path.exists() {
        return Ok(None);
    }
    let r = Report::read(path)?;
    let solved = r.number("/solved")?;
    let threads = r.number("/threads")?;
    let stat = |key: &str| r.number(&format!("/stats/{key}"));
    Ok(Some(Cell {
        runs: r.number("/runs")?,
        solved,
        cost: stat("cost/mean")?,
        cost_std: stat("cost/std")?,
        roadmap_s: stat("roadmap_s/mean")?,
        query_s: stat("query_s/mean")?,
        query_max_s: stat("query_s/max")?,
        cost_box: (|| {
            Some(Five {
                min: stat("cost/min").ok()?,
                q1: stat("cost/q1").ok()?,
                median: stat("cost/median").ok()?,
                q3: stat("cost/q3").ok()?,
                max: stat("cost/max").ok()?,
            })
        })()
        .filter(|_| solved > 0.0),
        threads,
        jobs: r.number("/jobs").unwrap_or(threads),
    }))
}

/// The seven tasks' cells of one directory.
fn row(dir: &Path) -> Result<Vec<Option<Cell>>, Failure> {
    (1..=TASKS)
        .map(|k| cell(&dir.join(format!("rmr_cube_{k}.json"))))
        .collect()
}

fn table_head(s: &mut String, first: &str) {
    let _ = write!(s, "| {first} |");
    for k in 1..=TASKS {
        let _ = write!(s, " {k} |");
    }
    let _ = write!(s, "\n|---|");
    for _ in 0..TASKS {
        s.push_str("---:|");
    }
    s.push('\n');
}

fn table_row(s: &mut String, label: &str, cells: &[Option<Cell>], f: impl Fn(&Cell) -> String) {
    let _ = write!(s, "| {label} |");
    for c in cells {
        let _ = write!(s, " {} |", c.as_ref().map_or_else(|| "–".into(), &f));
    }
    s.push('\n');
}

/// Mean and standard error of the mean, as Table II prints them.
fn mean_sem(c: &Cell) -> String {
    if c.solved == 0.0 {
        return "no plan".into();
    }
    format!("{:.1} [{:.2}]", c.cost, c.cost_std / c.solved.sqrt())
}

/// The Markdown section, with the charts written into `figures`.
pub fn rmr(dir: &Path, figures: &Path) -> Result<String, Failure> {
    let mut sweep: Vec<(f64, Vec<Option<Cell>>)> = Vec::new();
    let entries = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: cannot read the directory: {e}", dir.display()))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(n) = name.strip_prefix('n').and_then(|n| n.parse::<usize>().ok()) {
            sweep.push((n as f64, row(&entry.path())?));
        }
    }
    if sweep.is_empty() {
        return Err(format!("{}: no n<N> directories of reports", dir.display()));
    }
    sweep.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut s = String::new();
    let runs = sweep
        .iter()
        .flat_map(|(_, r)| r.iter().flatten().map(|c| c.runs))
        .fold(0.0, f64::max);
    let ns: Vec<String> = sweep.iter().map(|(n, _)| n.to_string()).collect();
    let _ = writeln!(
        s,
        "Size steps n = {} (N_c = 10n modes, N_i = 100n nodes, N_t = n transition attempts per pair), {runs} runs per task and step, each building its own roadmap; {}.\n",
        ns.join(", "),
        at_a_time(sweep.iter().flat_map(|(_, r)| r.iter().flatten()))
    );
    s.push_str("**Success rate [%]** (the paper's Fig. 4)\n\n");
    table_head(&mut s, "n");
    for (n, cells) in &sweep {
        table_row(&mut s, &n.to_string(), cells, |c| {
            format!("{:.0}", 100.0 * c.solved / c.runs)
        });
    }
    s.push_str("\n**Mean cost ± standard deviation** over the solved runs (Figs. 5 and 6)\n\n");
    table_head(&mut s, "n");
    for (n, cells) in &sweep {
        table_row(&mut s, &n.to_string(), cells, |c| {
            if c.solved == 0.0 {
                "–".into()
            } else {
                format!("{:.2} ± {:.2}", c.cost, c.cost_std)
            }
        });
    }
    s.push_str("\n**Query time: mean (max) [s]**, and the roadmap's build time (Fig. 7)\n\n");
    let _ = write!(s, "| n | roadmap [s] |");
    for k in 1..=TASKS {
        let _ = write!(s, " {k} |");
    }
    s.push_str("\n|---|---:|");
    for _ in 0..TASKS {
        s.push_str("---:|");
    }
    s.push('\n');
    // Over the solved runs of every task (the bench's figures are over solved runs).
    let roadmap_mean = |cells: &[Option<Cell>]| -> Option<f64> {
        let v: Vec<f64> = cells
            .iter()
            .flatten()
            .filter(|c| c.solved > 0.0)
            .map(|c| c.roadmap_s)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    for (n, cells) in &sweep {
        let roadmap = roadmap_mean(cells).map_or_else(|| "–".into(), |r| format!("{r:.2}"));
        let queries: Vec<Option<Cell>> =
            cells.iter().map(|c| c.filter(|c| c.solved > 0.0)).collect();
        table_row(&mut s, &format!("{n} | {roadmap}"), &queries, |c| {
            format!("{:.3} ({:.3})", c.query_s, c.query_max_s)
        });
    }

    // Table II.
    let largest = sweep.last().map(|(_, r)| r.clone()).unwrap_or_default();
    let n_max = sweep.last().map_or(0.0, |(n, _)| *n);
    let ours = [
        ("PTR", row(&dir.join("ptr_raw"))?),
        ("PTR post-p.", row(&dir.join("ptr"))?),
        ("RMR*", row(&dir.join("rmr_raw"))?),
        ("RMR* post-p.", largest.clone()),
    ];
    let most = |cells: &[Option<Cell>]| cells.iter().flatten().fold(0.0f64, |m, c| m.max(c.runs));
    let _ = writeln!(
        s,
        "\n**Table II**: mean cost [standard error of the mean], RMR* at n = {n_max} ({} runs per task), PTR {} runs per task; the paper's figures for comparison (its scene, not mopl's)\n",
        most(&ours[3].1),
        most(&ours[1].1),
    );
    table_head(&mut s, "");
    for (label, cells) in &ours {
        table_row(&mut s, &format!("{label} (mopl)"), cells, mean_sem);
    }
    for (label, costs) in PAPER {
        let _ = write!(s, "| {label} (paper) |");
        for c in costs {
            let _ = write!(s, " {c} |");
        }
        s.push('\n');
    }
    let ratio = |a: &[Option<Cell>], b: &[Option<Cell>]| -> Vec<String> {
        a.iter()
            .zip(b)
            .map(|(x, y)| match (x, y) {
                (Some(x), Some(y)) if x.solved > 0.0 && y.solved > 0.0 => {
                    format!("{:.2}×", x.cost / y.cost)
                }
                _ => "–".into(),
            })
            .collect()
    };
    let _ = write!(s, "| PTR / RMR*, both post-p. (mopl) |");
    for r in ratio(&ours[1].1, &ours[3].1) {
        let _ = write!(s, " {r} |");
    }
    let _ = write!(s, "\n| PTR / RMR*, both post-p. (paper) |");
    for k in 0..TASKS {
        let _ = write!(s, " {:.2}× |", PAPER[1].1[k] / PAPER[3].1[k]);
    }
    s.push_str("\n\n");

    // The charts.
    let per_task = |f: &dyn Fn(&Cell) -> Option<f64>| -> Vec<Series> {
        (0..TASKS)
            .map(|k| Series {
                label: format!("task {}", k + 1),
                points: sweep
                    .iter()
                    .filter_map(|(n, cells)| cells[k].as_ref().and_then(f).map(|v| (*n, v)))
                    .collect(),
                colour: COLOURS[k],
                axis: Axis::Left,
            })
            .collect()
    };
    let solved_cost = |c: &Cell| (c.solved > 0.0).then_some(c.cost);
    let mut times = per_task(&|c: &Cell| (c.solved > 0.0).then_some(c.query_s));
    for t in &mut times {
        t.label = format!("query, {}", t.label);
    }
    times.push(Series {
        label: "roadmap".into(),
        points: sweep
            .iter()
            .filter_map(|(n, c)| roadmap_mean(c).map(|r| (*n, r)))
            .collect(),
        colour: COLOURS[7],
        axis: Axis::Left,
    });
    let charts = [
        (
            "rmr_success.svg",
            Chart {
                title: "RMR*: success rate (the paper's Fig. 4)".into(),
                left_label: "solved [%]".into(),
                series: per_task(&|c: &Cell| Some(100.0 * c.solved / c.runs)),
                ..Chart::default()
            },
        ),
        (
            "rmr_cost.svg",
            Chart {
                title: "RMR*: mean cost (the paper's Fig. 5)".into(),
                left_label: "mean cost".into(),
                series: per_task(&solved_cost),
                ..Chart::default()
            },
        ),
        (
            "rmr_spread.svg",
            Chart {
                title: "RMR*: spread of the cost".into(),
                left_label: "standard deviation of the cost".into(),
                series: per_task(&|c: &Cell| (c.solved > 1.0).then_some(c.cost_std)),
                ..Chart::default()
            },
        ),
        (
            "rmr_times.svg",
            Chart {
                title: "RMR*: query and roadmap times (the paper's Fig. 7)".into(),
                left_label: "mean time [s]".into(),
                left_log: true,
                series: times,
                ..Chart::default()
            },
        ),
    ];
    for (file, mut chart) in charts {
        chart.x_label = "size step n (N_c = 10n, N_i = 100n, N_t = n)".into();
        let path = figures.join(file);
        std::fs::write(&path, chart.svg())
            .map_err(|e| format!("{}: cannot write the chart: {e}", path.display()))?;
        let _ = writeln!(s, "![{}]({})\n", chart.title, path.display());
    }

    // The box plots: PTR against RMR* per task, both without post-processing and over RMR*'s
    // mean (Fig. 8); the hardest task's cost per size step (Fig. 6).
    let normalised = |cells: &[Option<Cell>]| -> Vec<Option<Five>> {
        cells
            .iter()
            .zip(&ours[2].1)
            .map(|(c, r)| Some(c.as_ref()?.cost_box?.scaled(r.as_ref()?.cost)))
            .collect()
    };
    let task7: Vec<Option<Five>> = sweep.iter().map(|(_, c)| c[TASKS - 1]?.cost_box).collect();
    let boxes = [
        (
            "rmr_boxes.svg",
            BoxChart {
                title: "PTR and RMR* without post-processing (the paper's Fig. 8)".into(),
                x_label: "task".into(),
                y_label: format!("cost / RMR*'s mean cost (n = {n_max})"),
                groups: (1..=TASKS).map(|k| k.to_string()).collect(),
                series: vec![
                    BoxSeries {
                        label: "PTR".into(),
                        colour: COLOURS[3],
                        boxes: normalised(&ours[0].1),
                    },
                    BoxSeries {
                        label: "RMR*".into(),
                        colour: COLOURS[0],
                        boxes: normalised(&ours[2].1),
                    },
                ],
            },
        ),
        (
            "rmr_task7.svg",
            BoxChart {
                title: "RMR*: cost of task 7, post-processed (the paper's Fig. 6)".into(),
                x_label: "size step n (N_c = 10n, N_i = 100n, N_t = n)".into(),
                y_label: "cost".into(),
                groups: sweep.iter().map(|(n, _)| n.to_string()).collect(),
                series: vec![BoxSeries {
                    label: "RMR*, task 7".into(),
                    colour: COLOURS[6],
                    boxes: task7,
                }],
            },
        ),
    ];
    for (file, chart) in boxes {
        let path = figures.join(file);
        std::fs::write(&path, chart.svg())
            .map_err(|e| format!("{}: cannot write the chart: {e}", path.display()))?;
        let _ = writeln!(s, "![{}]({})\n", chart.title, path.display());
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bench report of `runs` runs, all solved at cost `cost`, made `jobs` at a time.
    fn report(cost: f64, jobs: Option<u64>) -> String {
        let figure = |v: f64| {
            format!(
                r#"{{"mean": {v}, "std": 0.5, "median": {v}, "q1": {v}, "q3": {v}, "min": {v}, "max": {v}}}"#
            )
        };
        let jobs = jobs.map_or(String::new(), |j| format!(r#""jobs": {j}, "#));
        format!(
            r#"{{"runs": 30, "solved": 30, "threads": 2, {jobs}"stats": {{"cost": {}, "roadmap_s": {}, "query_s": {}}}}}"#,
            figure(cost),
            figure(5.0),
            figure(0.05)
        )
    }

    #[test]
    fn the_section_says_how_the_runs_shared_the_machine() {
        let dir = std::env::temp_dir().join(format!("mopl-rmr-report-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for (n, jobs) in [(10, Some(1)), (25, None)] {
            let d = dir.join(format!("n{n}"));
            std::fs::create_dir_all(&d).unwrap();
            for k in 1..=TASKS {
                let r = report(10.0 + k as f64 + 25.0 / n as f64, jobs);
                std::fs::write(d.join(format!("rmr_cube_{k}.json")), r).unwrap();
            }
        }
        std::fs::create_dir_all(dir.join("figures")).unwrap();
        let md = rmr(&dir, &dir.join("figures")).unwrap();
        assert!(
            md.contains("one run at a time on 2 threads or two runs at a time on 2 threads"),
            "{md}"
        );
        // Task 1's mean cost at n = 25.
        assert!(md.contains("| 25 | 12.00 ± 0.50 |"), "{md}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
