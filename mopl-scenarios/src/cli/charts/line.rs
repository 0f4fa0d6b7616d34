//! Line charts: series against a shared x axis, each scaled on a left or a right y axis (e.g.
//! mean planning time on a logarithmic left axis and success rate on a 0–100 % right one,
//! against the number of objects).

use std::ops::Range;

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::{
    ChartBuilder, Circle, Color, DashedLineSeries, IntoLogRange, LineSeries, LogCoord, RGBColor,
    ShapeStyle, TRANSPARENT,
};

use super::{
    Area, DASH, Drawn, Entry, FAINT, GRID, INK, Key, MARGIN, MARKER, Ticked, WIDTH, X_AREA, Y_AREA,
    clean, decade_labels, decades, document, finite, fit, height_for, text, tick, title,
    with_legend, within,
};

/// Up to this many distinct x values get a tick each; more get plotters' own ticks.
const MAX_DATA_TICKS: usize = 12;
/// Labelled ticks asked for on a linear y axis.
const Y_TICKS: usize = 6;

/// Which y axis a series is scaled on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The left axis: `Chart::left_label`, logarithmic when `Chart::left_log`.
    Left,
    /// The right axis: `Chart::right_label`, over `Chart::right_range` when given. Its series
    /// are drawn dashed, so a reader can tell which axis a line belongs to.
    Right,
}

/// One series of points (x, y), drawn as a line with a small circle at each point.
#[derive(Clone, Debug)]
pub struct Series {
    /// Its name in the legend.
    pub label: String,
    /// The points, in any order: they are drawn sorted by x. Points with a NaN or infinite
    /// coordinate are skipped, and so are y ≤ 0 on a logarithmic axis and y outside a fixed
    /// right range.
    pub points: Vec<(f64, f64)>,
    /// The colour of the line, the markers and the legend entry.
    pub colour: RGBColor,
    /// The y axis the series is scaled on.
    pub axis: Axis,
}

/// A line chart: titles, axis options and the series.
#[derive(Clone, Debug, Default)]
pub struct Chart {
    /// The title above the plot.
    pub title: String,
    /// The title of the x axis.
    pub x_label: String,
    /// The title of the left y axis.
    pub left_label: String,
    /// The title of the right y axis (drawn only when a series uses it or `right_range` is set).
    pub right_label: String,
    /// Whether the left axis is logarithmic, with ticks at the decades (0.01, 0.1, 1, 10 …).
    pub left_log: bool,
    /// A fixed range for the right axis, e.g. `(0.0, 100.0)` for a rate in %; from the data
    /// when `None` (or when the range is empty or not finite).
    pub right_range: Option<(f64, f64)>,
    /// The series, drawn in this order (later ones on top) and listed in this order.
    pub series: Vec<Series>,
}

/// The x axis: a tick at each distinct x value (the benchmark's parameter values, e.g. 2, 4, 6,
/// 8 objects) with a little room on both sides, or plotters' ticks when the values are too many
/// or too unevenly spread to label one by one.
fn x_axis(mut xs: Vec<f64>) -> Ticked {
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() <= a.abs().max(b.abs()) * 1e-9);
    let range = fit(xs.iter().copied());
    let (Some(&lo), Some(&hi)) = (xs.first(), xs.last()) else {
        return Ticked::new(range, None);
    };
    let min_gap = xs
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let by_value = xs.len() <= MAX_DATA_TICKS && (xs.len() == 1 || min_gap >= (hi - lo) / 24.0);
    Ticked::new(range, by_value.then_some(xs))
}

impl Chart {
    /// The chart as a standalone SVG document, 640 × 400 px, taller when its legend needs more
    /// than two rows.
    pub fn svg(&self) -> String {
        let size = (WIDTH, height_for(&self.legend()));
        document(size, &self.title, |root| self.draw(root))
    }

    /// An entry per series, keyed as the series is drawn.
    fn legend(&self) -> Vec<Entry> {
        let key = |s: &Series| match s.axis {
            Axis::Left => Key::Line(s.colour),
            Axis::Right => Key::Dashed(s.colour),
        };
        self.series
            .iter()
            .map(|s| (s.label.clone(), key(s)))
            .collect()
    }

    /// The points of `s` that can be drawn, sorted by x.
    fn drawable(&self, s: &Series, fixed_right: Option<&Range<f64>>) -> Vec<(f64, f64)> {
        let log = s.axis == Axis::Left && self.left_log;
        let fixed = match s.axis {
            Axis::Left => None,
            Axis::Right => fixed_right,
        };
        let mut pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            // NaN and infinities have no place on the page, zero and negative values none on a
            // log axis. They are skipped rather than clamped, so the chart never shows a value
            // that was not measured: the marker is missing and the line joins the neighbours.
            .filter(|&(x, y)| finite(x) && finite(y) && (!log || y > 0.0))
            .filter(|&(_, y)| fixed.is_none_or(|r| within(r, y)))
            .collect();
        // Stable, so points with equal x keep their order and the output stays deterministic.
        pts.sort_by(|p, q| p.0.total_cmp(&q.0));
        pts
    }

    /// Draws the chart on `area`, its legend under the plot.
    pub(super) fn draw(&self, area: &Area) -> Drawn {
        let area = with_legend(area, &self.legend())?;
        let fixed_right = self
            .right_range
            .filter(|&(lo, hi)| finite(lo) && finite(hi) && lo < hi)
            .map(|(lo, hi)| lo..hi);
        let data: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|s| self.drawable(s, fixed_right.as_ref()))
            .collect();
        let ys = |axis: Axis| {
            self.series
                .iter()
                .zip(&data)
                .filter(move |(s, _)| s.axis == axis)
                .flat_map(|(_, p)| p.iter().map(|p| p.1))
        };
        let x = x_axis(data.iter().flatten().map(|p| p.0).collect());
        let right = fixed_right.unwrap_or_else(|| fit(ys(Axis::Right)));
        if self.left_log {
            let (range, n) = decades(ys(Axis::Left));
            let left = LogCoord::from(range.log_scale());
            self.plot(&area, &data, x, left, decade_labels(n), right)
        } else {
            let left = RangedCoordf64::from(fit(ys(Axis::Left)));
            self.plot(&area, &data, x, left, Y_TICKS, right)
        }
    }

    /// Draws the chart but its legend, with its axes made: `left_ticks` is the number of
    /// labelled ticks asked for on the left axis.
    fn plot<L>(
        &self,
        area: &Area,
        data: &[Vec<(f64, f64)>],
        x: Ticked,
        left: L,
        left_ticks: usize,
        right: Range<f64>,
    ) -> Drawn
    where
        L: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let uses = |axis: Axis| self.series.iter().any(|s| s.axis == axis);
        let show_right = self.right_range.is_some() || uses(Axis::Right);
        // The left axis is left out only when everything is on the right.
        let show_left = uses(Axis::Left) || !show_right;
        let (x_range, left_range) = (x.range(), left.range());

        let mut builder = ChartBuilder::on(area);
        builder
            .margin(MARGIN)
            .margin_bottom(0)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA);
        if show_right {
            builder.right_y_label_area_size(Y_AREA);
        } else {
            builder.margin_right(2 * MARGIN);
        }
        if !self.title.is_empty() {
            builder.caption(clean(&self.title), title());
        }
        let mut chart = builder
            .build_cartesian_2d(x, left)?
            .set_secondary_coord(x_range.clone(), right.clone());

        let mut mesh = chart.configure_mesh();
        mesh.x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .y_labels(left_ticks)
            .label_style(text())
            .axis_desc_style(text())
            .axis_style(INK)
            .bold_line_style(GRID)
            // Minor gridlines only between the decades of a log axis, as plotters' log axis
            // makes them; a linear axis's would only crowd the plot.
            .light_line_style(if self.left_log {
                FAINT.into()
            } else {
                ShapeStyle::from(TRANSPARENT)
            });
        if !self.x_label.is_empty() {
            mesh.x_desc(clean(&self.x_label));
        }
        if !show_left {
            // Gridlines of an unused axis would mark nothing.
            mesh.disable_y_axis().disable_y_mesh();
        } else if !self.left_label.is_empty() {
            mesh.y_desc(clean(&self.left_label));
        }
        mesh.draw()?;
        if show_right {
            let mut axis = chart.configure_secondary_axes();
            axis.y_label_formatter(&tick)
                .y_labels(Y_TICKS)
                .label_style(text())
                .axis_desc_style(text())
                .axis_style(INK);
            if !self.right_label.is_empty() {
                axis.y_desc(clean(&self.right_label));
            }
            axis.draw()?;
        }

        for (s, pts) in self.series.iter().zip(data) {
            // Only what lies on the axes: plotters does not clip, and a point far outside
            // would overflow its pixel arithmetic.
            let y_range = match s.axis {
                Axis::Left => &left_range,
                Axis::Right => &right,
            };
            let pts: Vec<(f64, f64)> = pts
                .iter()
                .copied()
                .filter(|&(x, y)| within(&x_range, x) && within(y_range, y))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let line = s.colour.stroke_width(2);
            let dot = s.colour.filled();
            let markers = pts.iter().map(|&p| Circle::new(p, MARKER, dot));
            match s.axis {
                Axis::Left => {
                    chart.draw_series(LineSeries::new(pts.iter().copied(), line))?;
                    chart.draw_series(markers)?;
                }
                Axis::Right => {
                    let dashes = DashedLineSeries::new(pts.iter().copied(), DASH.0, DASH.1, line);
                    chart.draw_secondary_series(dashes)?;
                    chart.draw_secondary_series(markers)?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use plotters::coord::ranged1d::BoldPoints;

    use super::super::tests::{assert_balanced, has_text, texts};
    use super::*;

    const BLUE: RGBColor = RGBColor(0x1f, 0x5f, 0xbf);
    const RED: RGBColor = RGBColor(0xc0, 0x39, 0x2b);

    fn series(label: &str, points: &[(f64, f64)], axis: Axis) -> Series {
        Series {
            label: label.into(),
            points: points.to_vec(),
            colour: BLUE,
            axis,
        }
    }

    /// The figure of the scaling study: mean time (log, left) and success rate (right).
    fn example() -> Chart {
        let xs = [2.0, 4.0, 6.0, 8.0];
        let zip = |ys: [f64; 4]| xs.iter().copied().zip(ys).collect::<Vec<_>>();
        Chart {
            title: "Planning time and success rate against the number of objects".into(),
            x_label: "number of objects".into(),
            left_label: "mean planning time (s)".into(),
            right_label: "success rate (%)".into(),
            left_log: true,
            right_range: Some((0.0, 100.0)),
            series: vec![
                Series {
                    label: "mean time".into(),
                    points: zip([0.02, 0.15, 1.3, 9.8]),
                    colour: BLUE,
                    axis: Axis::Left,
                },
                Series {
                    label: "success rate".into(),
                    points: zip([100.0, 100.0, 97.5, 92.0]),
                    colour: RED,
                    axis: Axis::Right,
                },
            ],
        }
    }

    /// The polylines drawn in `colour` (lines, dashes and legend strokes).
    fn polylines(svg: &str, colour: RGBColor) -> usize {
        let stroke = format!(
            "stroke=\"#{:02X}{:02X}{:02X}\"",
            colour.0, colour.1, colour.2
        );
        svg.lines()
            .filter(|l| l.starts_with("<polyline ") && l.contains(&stroke))
            .count()
    }

    /// The markers drawn in `colour`, legend ones included.
    fn circles(svg: &str, colour: RGBColor) -> usize {
        let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", colour.0, colour.1, colour.2);
        svg.lines()
            .filter(|l| l.starts_with("<circle ") && l.contains(&fill))
            .count()
    }

    #[test]
    fn example_is_a_document_with_legend_ticks_and_dashed_right_series() {
        let chart = example();
        let svg = chart.svg();
        assert!(svg.starts_with("<svg "));
        assert!(svg.ends_with("</svg>\n"));
        assert!(svg.contains("viewBox=\"0 0 640 400\""));
        assert_balanced(&svg);
        for t in [
            "mean time",
            "success rate",
            "number of objects",
            "mean planning time (s)",
            "success rate (%)",
            "Planning time and success rate against the number of objects",
        ] {
            assert!(has_text(&svg, t), "{t}: {:?}", texts(&svg));
        }
        // Decades on the left, 0–100 on the right, the data's x values.
        for t in [
            "2", "4", "6", "8", "0.01", "0.1", "1", "10", "0", "20", "100",
        ] {
            assert!(has_text(&svg, t), "tick {t}: {:?}", texts(&svg));
        }
        assert!(!has_text(&svg, "3") && !has_text(&svg, "0.05"));
        // The left series is one line and its legend stroke; the right one is dashed.
        assert_eq!(polylines(&svg, BLUE), 2);
        assert!(polylines(&svg, RED) > 4);
        // Four markers per series, plus one per legend entry.
        assert_eq!(circles(&svg, BLUE), 5);
        assert_eq!(circles(&svg, RED), 5);
        assert_eq!(svg, chart.svg(), "deterministic");
        // `MOPL_CHART_EXAMPLE=chart.svg cargo test …` writes the figure out.
        if let Some(path) = std::env::var_os("MOPL_CHART_EXAMPLE") {
            std::fs::write(path, &svg).unwrap();
        }
    }

    #[test]
    fn log_axis_skips_nonpositive_values_and_ticks_decades() {
        let chart = Chart {
            left_log: true,
            series: vec![series(
                "log",
                &[(1.0, 0.0), (2.0, -4.0), (3.0, 2.0), (4.0, 4500.0)],
                Axis::Left,
            )],
            ..Chart::default()
        };
        let svg = chart.svg();
        assert_balanced(&svg);
        // Two points left, and the legend's marker.
        assert_eq!(circles(&svg, BLUE), 3);
        for t in ["1", "10", "100", "1000", "10000"] {
            assert!(has_text(&svg, t), "tick {t}: {:?}", texts(&svg));
        }
        assert!(!has_text(&svg, "0") && !has_text(&svg, "20"));
    }

    #[test]
    fn x_ticks_are_the_data_values_unless_crowded() {
        let ticks = |xs: Vec<f64>| x_axis(xs).key_points(BoldPoints(10));
        assert_eq!(ticks(vec![8.0, 2.0, 4.0, 6.0, 4.0]), [2.0, 4.0, 6.0, 8.0]);
        let a = x_axis(vec![2.0, 8.0]).range();
        assert!(a.start < 2.0 && a.end > 8.0);
        // Too uneven: plotters' ticks.
        let t = ticks(vec![1.0, 2.0, 100.0]);
        assert!(t.len() >= 3 && !t.contains(&2.0), "{t:?}");
        assert!(ticks((0..50).map(f64::from).collect()).len() <= 10);
        assert_eq!(ticks(vec![3.0]), [3.0]);
        let a = x_axis(vec![3.0]).range();
        assert!(a.start < 3.0 && a.end > 3.0);
    }

    #[test]
    fn text_is_escaped_and_control_characters_dropped() {
        let mut chart = example();
        chart.title = "<b>&\"x\"\u{0}".into();
        chart.series[0].label = "t < 1 & u > 2".into();
        let svg = chart.svg();
        assert_balanced(&svg);
        assert!(has_text(&svg, "&lt;b&gt;&amp;&quot;x&quot;"), "{svg}");
        assert!(svg.contains("<title>&lt;b&gt;&amp;&quot;x&quot;</title>"));
        assert!(has_text(&svg, "t &lt; 1 &amp; u &gt; 2"));
    }

    #[test]
    fn degenerate_input_gives_valid_svg_with_every_legend_entry() {
        let nan = f64::NAN;
        let inf = f64::INFINITY;
        // Each chart and the number of markers it draws, legend ones included.
        let cases: Vec<(Chart, usize)> = vec![
            (Chart::default(), 0),
            (
                Chart {
                    series: vec![series("empty", &[], Axis::Left)],
                    ..Chart::default()
                },
                1,
            ),
            (
                Chart {
                    series: vec![series("one", &[(3.0, 0.5)], Axis::Left)],
                    left_log: true,
                    ..Chart::default()
                },
                2,
            ),
            (
                Chart {
                    series: vec![series("flat", &[(1.0, 5.0), (2.0, 5.0)], Axis::Right)],
                    ..Chart::default()
                },
                3,
            ),
            (
                Chart {
                    series: vec![series("zeros", &[(1.0, 0.0), (1.0, 0.0)], Axis::Left)],
                    ..Chart::default()
                },
                3,
            ),
            (
                Chart {
                    series: vec![
                        series(
                            "all bad",
                            &[(nan, 1.0), (1.0, inf), (-inf, 0.0)],
                            Axis::Left,
                        ),
                        // Only (1, 50) lies in the fixed range.
                        series(
                            "out of range",
                            &[(0.0, -50.0), (1.0, 50.0), (2.0, 1e300)],
                            Axis::Right,
                        ),
                    ],
                    right_range: Some((0.0, 100.0)),
                    ..Chart::default()
                },
                3,
            ),
            (
                Chart {
                    series: vec![series(
                        "huge",
                        &[
                            (-1e308, 1e308),
                            (1e308, -1e308),
                            (-1e300, 1e300),
                            (1e300, -1e300),
                        ],
                        Axis::Left,
                    )],
                    right_range: Some((5.0, 5.0)),
                    ..Chart::default()
                },
                3,
            ),
            (
                Chart {
                    series: vec![series(
                        "tiny",
                        &[(0.0, 0.0), (5e-324, 5e-324), (f64::MAX, f64::MAX)],
                        Axis::Right,
                    )],
                    right_range: Some((nan, 1.0)),
                    ..Chart::default()
                },
                3,
            ),
            (
                Chart {
                    series: vec![series("subnormal", &[(1.0, 5e-324)], Axis::Left)],
                    left_log: true,
                    ..Chart::default()
                },
                1,
            ),
        ];
        for (chart, markers) in cases {
            let svg = chart.svg();
            assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"));
            assert_balanced(&svg);
            assert_eq!(circles(&svg, BLUE), markers, "{svg}");
            for s in &chart.series {
                assert!(has_text(&svg, &s.label), "{}: {svg}", s.label);
            }
            assert_eq!(svg, chart.svg());
        }
    }

    #[test]
    fn many_series_make_the_picture_taller_and_list_them_all() {
        let chart = Chart {
            series: (0..12)
                .map(|i| series(&format!("planner number {i}"), &[(1.0, 1.0)], Axis::Left))
                .collect(),
            ..Chart::default()
        };
        let svg = chart.svg();
        assert_balanced(&svg);
        assert!(!svg.contains("height=\"400\""));
        for i in 0..12 {
            assert!(has_text(&svg, &format!("planner number {i}")));
        }
    }
}
