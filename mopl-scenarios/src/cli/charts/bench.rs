//! `mopl bench --svg`: one picture of a benchmark under its headline, three charts side by
//! side: box plots of the solved runs' search time and path length, and the share of all runs
//! solved against time.

use plotters::prelude::RGBColor;

use super::super::stats::Summary;
use super::{Axis, BoxChart, BoxSeries, Chart, Five, HEIGHT, Series, WIDTH, clean, document};

/// One run of the benchmark as the picture needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunFigures {
    /// Solved with a valid plan.
    pub solved: bool,
    /// Planning time (s).
    pub time_s: f64,
    /// The tool's path length (m), for solved runs.
    pub length_m: f64,
}

const COLOUR: RGBColor = RGBColor(0x1f, 0x5f, 0xbf);
/// Height of the headline above the three charts (px).
const HEADLINE: u32 = 30;

fn five(values: &[f64]) -> Option<Five> {
    if values.is_empty() {
        return None;
    }
    let s = Summary::of(values);
    Some(Five {
        min: s.min,
        q1: s.q1,
        median: s.median,
        q3: s.q3,
        max: s.max,
    })
}

/// Box plot of `values` (the solved runs' figure) for `scenario`.
fn boxes(scenario: &str, planner: &str, title: &str, y_label: &str, values: &[f64]) -> BoxChart {
    BoxChart {
        title: title.into(),
        x_label: "scenario".into(),
        y_label: y_label.into(),
        groups: vec![scenario.into()],
        series: vec![BoxSeries {
            label: planner.into(),
            colour: COLOUR,
            boxes: vec![five(values)],
        }],
    }
}

/// The share of runs solved by each time: a step up at each solved run's time, from 0 at the
/// start to the final rate, held to the budget's end (`timeout_s`) when some runs were not
/// solved, else a little past the last one.
fn success_curve(runs: &[RunFigures], timeout_s: f64) -> Vec<(f64, f64)> {
    let mut times: Vec<f64> = runs.iter().filter(|r| r.solved).map(|r| r.time_s).collect();
    times.sort_by(f64::total_cmp);
    let n = runs.len().max(1) as f64;
    let mut points = vec![(0.0, 0.0)];
    for (i, &t) in times.iter().enumerate() {
        points.push((t, 100.0 * i as f64 / n));
        points.push((t, 100.0 * (i + 1) as f64 / n));
    }
    let last = times.last().copied().unwrap_or(0.0);
    let end = if times.len() < runs.len() {
        timeout_s.max(last)
    } else {
        1.05 * last
    };
    points.push((end, 100.0 * times.len() as f64 / n));
    points
}

/// The picture of a benchmark of `planner` on `scenario` with a budget of `timeout_s` per run:
/// three 640 × 400 px charts under a headline.
pub fn picture(scenario: &str, planner: &str, runs: &[RunFigures], timeout_s: f64) -> String {
    let solved: Vec<&RunFigures> = runs.iter().filter(|r| r.solved).collect();
    let times: Vec<f64> = solved.iter().map(|r| r.time_s).collect();
    let lengths: Vec<f64> = solved.iter().map(|r| r.length_m).collect();
    let headline = format!(
        "{scenario}: {} of {} runs solved by {planner}",
        solved.len(),
        runs.len()
    );
    let time = boxes(scenario, planner, "search time", "time [s]", &times);
    let length = boxes(scenario, planner, "path length", "tool path [m]", &lengths);
    let success = Chart {
        title: "success over time".into(),
        x_label: "time [s]".into(),
        left_label: "runs solved [%]".into(),
        series: vec![Series {
            label: planner.into(),
            points: success_curve(runs, timeout_s),
            colour: COLOUR,
            axis: Axis::Left,
        }],
        ..Chart::default()
    };
    document((3 * WIDTH, HEIGHT + HEADLINE), &headline, |root| {
        let (top, charts) = root.split_vertically(HEADLINE);
        top.titled(&clean(&headline), super::title())?;
        let panels = charts.split_evenly((1, 3));
        time.draw(&panels[0])?;
        length.draw(&panels[1])?;
        success.draw(&panels[2])
    })
}

#[cfg(test)]
mod tests {
    use super::super::tests::{assert_balanced, has_text};
    use super::*;

    fn runs() -> Vec<RunFigures> {
        (0..10)
            .map(|i| RunFigures {
                solved: i % 5 != 4,
                time_s: 0.1 * (i + 1) as f64,
                length_m: 2.0 + i as f64,
            })
            .collect()
    }

    #[test]
    fn the_success_curve_steps_up_at_each_solved_run_to_the_final_rate() {
        let c = success_curve(&runs(), 3.0);
        assert_eq!(c.first(), Some(&(0.0, 0.0)));
        assert_eq!(c.last(), Some(&(3.0, 80.0)));
        let all: Vec<RunFigures> = runs().into_iter().filter(|r| r.solved).collect();
        let last = *success_curve(&all, 3.0).last().expect("points");
        assert!((last.0 - 1.05 * 0.9).abs() < 1e-12 && last.1 == 100.0);
        assert!(c.windows(2).all(|w| w[0].0 <= w[1].0 && w[0].1 <= w[1].1));
        assert_eq!(c.len(), 2 + 2 * 8);
    }

    #[test]
    fn the_picture_holds_three_charts_under_a_headline_and_is_deterministic() {
        let svg = picture("a <b>", "mopl_rrt", &runs(), 3.0);
        assert_eq!(svg, picture("a <b>", "mopl_rrt", &runs(), 3.0));
        assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("viewBox=\"0 0 1920 430\""));
        assert_balanced(&svg);
        assert!(has_text(
            &svg,
            "a &lt;b&gt;: 8 of 10 runs solved by mopl_rrt"
        ));
        assert!(svg.contains("<title>a &lt;b&gt;: 8 of 10 runs solved by mopl_rrt</title>"));
        for t in [
            "search time",
            "path length",
            "success over time",
            "runs solved [%]",
        ] {
            assert!(has_text(&svg, t), "{t}");
        }
        // Two boxes and their legend swatches.
        assert_eq!(svg.matches("opacity=\"0.25\"").count(), 4);
    }

    #[test]
    fn no_solved_run_draws_empty_boxes_and_a_flat_curve() {
        let none: Vec<RunFigures> = runs()
            .into_iter()
            .map(|r| RunFigures { solved: false, ..r })
            .collect();
        let svg = picture("s", "p", &none, 1.0);
        assert_balanced(&svg);
        // Only the legend swatches.
        assert_eq!(svg.matches("opacity=\"0.25\"").count(), 2);
        assert_eq!(success_curve(&none, 1.0), vec![(0.0, 0.0), (1.0, 0.0)]);
        assert!(has_text(&svg, "s: 0 of 10 runs solved by p"));
    }
}
