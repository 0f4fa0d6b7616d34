//! Line charts as SVG for benchmark figures: series against a shared x axis, each scaled on a
//! left or a right y axis (e.g. mean planning time and success rate against the number of
//! objects).
//!
//! Pure string building, like `svg`: a fixed 640 × 400 px picture and numbers with few decimals,
//! so the same chart always gives the same bytes.

use std::fmt::Write;

/// Width of the picture (px).
pub(super) const WIDTH: f64 = 640.0;
/// Height of the picture (px).
pub(super) const HEIGHT: f64 = 400.0;
/// Space left and right of the plot, for tick labels and the rotated axis titles (px).
pub(super) const SIDE: f64 = 72.0;
/// Space above the plot, for the title (px).
pub(super) const TOP: f64 = 40.0;
/// Space under the plot for the x tick labels and the x title, before the legend (px).
const UNDER: f64 = 52.0;
/// Height of one legend row (px).
const ROW: f64 = 18.0;
/// The plot keeps at least this height however many legend rows there are (px).
const MIN_PLOT_H: f64 = 120.0;
pub(super) const GRID: &str = "#e3e3e3";
pub(super) const INK: &str = "#333333";
const MARKER_R: f64 = 3.0;
/// Up to this many distinct x values get a tick each; more get "nice" ticks.
const MAX_DATA_TICKS: usize = 12;
/// Pixel coordinates are clamped to ± this, so that a value far outside a fixed range cannot
/// blow up the file (the clip path hides it anyway).
const PX_LIMIT: f64 = 1e5;

/// Which y axis a series is scaled on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The left axis: `Chart::left_label`, logarithmic when `Chart::left_log`.
    Left,
    /// The right axis: `Chart::right_label`, over `Chart::right_range` when given. Its series
    /// are drawn dashed, so a reader can tell which axis a line belongs to.
    Right,
}

/// One series of points (x, y), drawn as a polyline with a small circle at each point.
#[derive(Clone, Debug)]
pub struct Series {
    /// Its name in the legend.
    pub label: String,
    /// The points, in any order: they are drawn sorted by x. Points with a NaN or infinite
    /// coordinate are skipped, and so are y ≤ 0 on a logarithmic axis.
    pub points: Vec<(f64, f64)>,
    /// A CSS colour for the line, the markers and the legend entry.
    pub colour: &'static str,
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

/// A labelled tick, at a position in axis units (the decimal exponent on a log axis).
#[derive(Debug)]
pub(super) struct Tick {
    pub(super) at: f64,
    pub(super) label: String,
}

/// One axis: its range and ticks in axis units (values, or decimal exponents when `log`).
#[derive(Debug)]
pub(super) struct Scale {
    lo: f64,
    hi: f64,
    log: bool,
    pub(super) ticks: Vec<Tick>,
    /// Unlabelled short ticks: 2 … 9 × 10^k on a log axis.
    minor: Vec<f64>,
}

impl Scale {
    /// Where axis position `at` falls, 0 at `lo` and 1 at `hi`.
    pub(super) fn frac_at(&self, at: f64) -> f64 {
        (at - self.lo) / (self.hi - self.lo)
    }

    /// Where value `v` falls, 0 at `lo` and 1 at `hi`.
    pub(super) fn frac(&self, v: f64) -> f64 {
        self.frac_at(if self.log { v.log10() } else { v })
    }
}

/// The plot area in pixels; y grows downwards as in SVG.
struct Plot {
    x0: f64,
    x1: f64,
    top: f64,
    bottom: f64,
}

impl Plot {
    fn x(&self, frac: f64) -> f64 {
        px(self.x0 + frac * (self.x1 - self.x0))
    }

    fn y(&self, frac: f64) -> f64 {
        px(self.bottom - frac * (self.bottom - self.top))
    }
}

/// A pixel coordinate safe to print: clamped, and 0 rather than NaN on a degenerate scale.
pub(super) fn px(c: f64) -> f64 {
    if c.is_nan() {
        0.0
    } else {
        c.clamp(-PX_LIMIT, PX_LIMIT)
    }
}

/// Text for XML content and attribute values. Control characters other than tab and newlines
/// are dropped: XML 1.0 has no way to write them, and one would make the whole file invalid.
pub(super) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if c.is_control() => {}
            c => out.push(c),
        }
    }
    out
}

/// Drops trailing zeros of a decimal: "2.500" → "2.5", "20.0" → "20".
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A number with at most `dec` decimals, trailing zeros dropped; very large and very small
/// magnitudes as "2.5e-6", so a label never runs wide. Never "-0".
fn num(v: f64, dec: usize) -> String {
    let a = v.abs();
    let s = if a != 0.0 && !(1e-4..1e6).contains(&a) {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        }
    } else {
        trim_zeros(&format!("{v:.dec$}")).to_owned()
    };
    if s == "-0" { "0".to_owned() } else { s }
}

/// Decimals enough to tell ticks `step` apart (`num` drops the ones that turn out zero).
fn decimals(step: f64) -> usize {
    (-step.log10().floor()).clamp(0.0, 12.0) as usize
}

/// A "nice" tick step for `span`: 1, 2 or 5 × 10^k, about a fifth of it. Not finite or 0 for a
/// span that is.
fn nice_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    // The tolerance keeps 2.0000000000000004 (rounding) from jumping to 5.
    let f = if m <= 1.0 + 1e-9 {
        1.0
    } else if m <= 2.0 + 1e-9 {
        2.0
    } else if m <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    f * p
}

/// A linear axis over `lo..hi` (lo < hi) with ticks at multiples of a nice step. With `expand`
/// the range grows to the nearest ticks around it (axes fitted to data); without, it is kept
/// as given and ticked inside (fixed ranges).
fn linear(lo: f64, hi: f64, expand: bool) -> Scale {
    let step = nice_step(hi - lo);
    let (k0, k1) = if expand {
        ((lo / step).floor(), (hi / step).ceil())
    } else {
        ((lo / step).ceil(), (hi / step).floor())
    };
    let (a, b) = if expand {
        (k0 * step, k1 * step)
    } else {
        (lo, hi)
    };
    let ok = step.is_finite()
        && step > 0.0
        && (k1 - k0).is_finite()
        && k1 - k0 <= 100.0
        && a.is_finite()
        && b.is_finite()
        && a < b;
    if !ok {
        // A range too wide or too fine for steps of its own size: tick its ends only.
        return Scale {
            lo,
            hi,
            log: false,
            ticks: [lo, hi]
                .map(|v| Tick {
                    at: v,
                    label: num(v, 3),
                })
                .into(),
            minor: Vec::new(),
        };
    }
    let dec = decimals(step);
    // Each tick is k × step rather than a running sum, so rounding does not accumulate.
    let ticks = (0..=(k1 - k0) as i64)
        .map(|i| {
            let v = (k0 + i as f64) * step;
            Tick {
                at: v,
                label: num(v, dec),
            }
        })
        .collect();
    Scale {
        lo: a,
        hi: b,
        log: false,
        ticks,
        minor: Vec::new(),
    }
}

fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| {
        Some(match acc {
            None => (v, v),
            Some((lo, hi)) => (lo.min(v), hi.max(v)),
        })
    })
}

/// A band around `v` for data without a spread, so its line sits at mid-height.
fn band(v: f64) -> (f64, f64) {
    let pad = if v == 0.0 { 1.0 } else { v.abs() * 0.1 };
    ((v - pad).max(f64::MIN), (v + pad).min(f64::MAX))
}

/// A linear axis fitted to finite `values`; 0..1 without any.
pub(super) fn auto_linear(values: impl Iterator<Item = f64>) -> Scale {
    match min_max(values) {
        None => linear(0.0, 1.0, true),
        // All equal, or equal but for rounding: ticks that fine would read the same.
        Some((lo, hi)) if hi - lo <= (lo.abs().max(hi.abs()) * 1e-9).max(1e-200) => {
            let (a, b) = band(lo);
            linear(a, b, true)
        }
        Some((lo, hi)) => linear(lo, hi, true),
    }
}

/// A logarithmic axis from the decade at or under the least of the positive finite `values` to
/// the decade at or above the greatest, ticked at the decades (every n-th when there are more
/// than about ten); 1..10 without any.
fn log_decades(values: impl Iterator<Item = f64>) -> Scale {
    let (e0, e1) = match min_max(values.filter(|v| v.is_finite() && *v > 0.0)) {
        // Kept within ±300 so that every 10^e stays a normal float.
        Some((lo, hi)) => (
            lo.log10().floor().clamp(-300.0, 299.0) as i64,
            hi.log10().ceil().clamp(-300.0, 300.0) as i64,
        ),
        None => (0, 1),
    };
    // A single value on a decade still gets one decade of room.
    let e1 = e1.max(e0 + 1);
    let stride = ((e1 - e0 + 9) / 10).max(1) as usize;
    let ticks = (e0..=e1)
        .step_by(stride)
        .map(|e| Tick {
            at: e as f64,
            label: num(10f64.powi(e as i32), (-e).max(0) as usize),
        })
        .collect();
    // Minor ticks only while they stay apart.
    let minor = if e1 - e0 <= 6 {
        (e0..e1)
            .flat_map(|e| (2..=9).map(move |m| e as f64 + f64::from(m).log10()))
            .collect()
    } else {
        Vec::new()
    };
    Scale {
        lo: e0 as f64,
        hi: e1 as f64,
        log: true,
        ticks,
        minor,
    }
}

/// The x axis: a tick at each distinct x value (the benchmark's parameter values, e.g. 2, 4, 6,
/// 8 objects) with a little room on both sides, or nice ticks when the values are too many or
/// too unevenly spread to label one by one.
fn x_scale(mut xs: Vec<f64>) -> Scale {
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() <= a.abs().max(b.abs()) * 1e-9);
    let (Some(&lo), Some(&hi)) = (xs.first(), xs.last()) else {
        return linear(0.0, 1.0, true);
    };
    let span = hi - lo;
    let min_gap = xs
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let (a, b) = if xs.len() == 1 {
        band(lo)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let by_value = xs.len() <= MAX_DATA_TICKS
        && (xs.len() == 1 || min_gap >= span / 24.0)
        && a.is_finite()
        && b.is_finite();
    if !by_value {
        return linear(lo, hi, true);
    }
    Scale {
        lo: a,
        hi: b,
        log: false,
        ticks: xs
            .iter()
            .map(|&x| Tick {
                at: x,
                label: num(x, 3),
            })
            .collect(),
        minor: Vec::new(),
    }
}

/// The points of `s` that can be drawn, sorted by x.
fn drawable(chart: &Chart, s: &Series) -> Vec<(f64, f64)> {
    let log = s.axis == Axis::Left && chart.left_log;
    let mut pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .copied()
        // NaN and infinities have no place on the page; zero and negative values have none on a
        // log axis. They are skipped rather than clamped, so the chart never shows a value that
        // was not measured: the marker is missing and the line joins the neighbours.
        .filter(|&(x, y)| x.is_finite() && y.is_finite() && (!log || y > 0.0))
        .collect();
    // Stable, so points with equal x keep their order and the output stays deterministic.
    pts.sort_by(|p, q| p.0.total_cmp(&q.0));
    pts
}

/// The legend's rows: for each series, its row and its x offset from the plot's left edge.
/// Widths are estimated from the label length (about 7 px a character at 12 px).
fn legend_layout(series: &[Series], width: f64) -> (Vec<(usize, f64)>, usize) {
    let mut at = Vec::with_capacity(series.len());
    let (mut row, mut x) = (0, 0.0);
    for s in series {
        let w = 30.0 + 7.0 * s.label.chars().count() as f64 + 18.0;
        if x > 0.0 && x + w > width {
            row += 1;
            x = 0.0;
        }
        at.push((row, x));
        x += w;
    }
    let rows = if series.is_empty() { 0 } else { row + 1 };
    (at, rows)
}

/// The start of a chart's SVG document: the root element (640 × 400 px, with a `viewBox`),
/// the title, a white background.
pub(super) fn document(title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH:.0}\" height=\"{HEIGHT:.0}\" \
         viewBox=\"0 0 {WIDTH:.0} {HEIGHT:.0}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<title>{}</title>", escape(title));
    s.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    s
}

/// The chart as a standalone SVG document (640 × 400 px, with a `viewBox`), ending in a
/// newline.
pub fn render(chart: &Chart) -> String {
    let data: Vec<Vec<(f64, f64)>> = chart.series.iter().map(|s| drawable(chart, s)).collect();
    let ys = |axis: Axis| {
        chart
            .series
            .iter()
            .zip(&data)
            .filter(move |(s, _)| s.axis == axis)
            .flat_map(|(_, p)| p.iter().map(|p| p.1))
    };
    let uses = |axis: Axis| chart.series.iter().any(|s| s.axis == axis);
    let show_right = chart.right_range.is_some() || uses(Axis::Right);
    // The left axis is left out only when everything is on the right.
    let show_left = uses(Axis::Left) || !show_right;

    let x = x_scale(data.iter().flatten().map(|p| p.0).collect());
    let left = if chart.left_log {
        log_decades(ys(Axis::Left))
    } else {
        auto_linear(ys(Axis::Left))
    };
    let right = match chart.right_range {
        Some((lo, hi)) if lo.is_finite() && hi.is_finite() && lo < hi => linear(lo, hi, false),
        _ => auto_linear(ys(Axis::Right)),
    };

    let (legend_at, rows) = legend_layout(&chart.series, WIDTH - 2.0 * SIDE);
    let bottom = (HEIGHT - UNDER - 10.0 - ROW * rows as f64).max(TOP + MIN_PLOT_H);
    let plot = Plot {
        x0: SIDE,
        x1: WIDTH - SIDE,
        top: TOP,
        bottom,
    };
    let (pw, ph) = (plot.x1 - plot.x0, plot.bottom - plot.top);

    let mut s = document(&chart.title);
    // Markers on the plot's edges (100 % on a 0..100 axis) must show whole, so the clip is a
    // little larger than the plot.
    let m = MARKER_R + 1.0;
    let _ = writeln!(
        s,
        "<defs><clipPath id=\"plot-area\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" \
         height=\"{:.1}\"/></clipPath></defs>",
        plot.x0 - m,
        plot.top - m,
        pw + 2.0 * m,
        ph + 2.0 * m
    );

    // Gridlines follow the left axis, or the right one when it is alone.
    let grid = if show_left { &left } else { &right };
    let _ = writeln!(s, "<g stroke=\"{GRID}\" stroke-width=\"1\">");
    for t in &grid.ticks {
        let y = plot.y(grid.frac_at(t.at));
        let _ = writeln!(
            s,
            "<line x1=\"{:.2}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\"/>",
            plot.x0, plot.x1
        );
    }
    for t in &x.ticks {
        let xp = plot.x(x.frac_at(t.at));
        let _ = writeln!(
            s,
            "<line x1=\"{xp:.2}\" y1=\"{:.2}\" x2=\"{xp:.2}\" y2=\"{:.2}\"/>",
            plot.top, plot.bottom
        );
    }
    s.push_str("</g>\n");
    let _ = writeln!(
        s,
        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{pw:.1}\" height=\"{ph:.1}\" fill=\"none\" \
         stroke=\"{INK}\" stroke-width=\"1\"/>",
        plot.x0, plot.top
    );

    // Tick marks point outwards; labels sit beyond them.
    let mut marks = String::new();
    let mut labels = String::new();
    for t in &x.ticks {
        let xp = plot.x(x.frac_at(t.at));
        let _ = writeln!(
            marks,
            "<line x1=\"{xp:.2}\" y1=\"{:.2}\" x2=\"{xp:.2}\" y2=\"{:.2}\"/>",
            plot.bottom,
            plot.bottom + 5.0
        );
        let _ = writeln!(
            labels,
            "<text x=\"{xp:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>",
            plot.bottom + 18.0,
            escape(&t.label)
        );
    }
    let sides = [
        (show_left, &left, plot.x0, -1.0, "end"),
        (show_right, &right, plot.x1, 1.0, "start"),
    ];
    for (show, scale, edge, out, anchor) in sides {
        if !show {
            continue;
        }
        for t in &scale.ticks {
            let y = plot.y(scale.frac_at(t.at));
            let _ = writeln!(
                marks,
                "<line x1=\"{edge:.2}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\"/>",
                edge + 5.0 * out
            );
            let _ = writeln!(
                labels,
                "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"{anchor}\">{}</text>",
                edge + 8.0 * out,
                y + 4.0,
                escape(&t.label)
            );
        }
        for &at in &scale.minor {
            let y = plot.y(scale.frac_at(at));
            let _ = writeln!(
                marks,
                "<line x1=\"{edge:.2}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\"/>",
                edge + 3.0 * out
            );
        }
    }
    let _ = write!(
        s,
        "<g stroke=\"{INK}\" stroke-width=\"1\">\n{marks}</g>\n<g fill=\"{INK}\">\n{labels}</g>\n"
    );

    // Axis titles: the y ones rotated to read along their axes.
    let mid = (plot.top + plot.bottom) / 2.0;
    let mut title = |text: &str, attrs: String| {
        if !text.is_empty() {
            let _ = writeln!(
                s,
                "<text {attrs} text-anchor=\"middle\">{}</text>",
                escape(text)
            );
        }
    };
    title(
        &chart.x_label,
        format!(
            "x=\"{:.1}\" y=\"{:.1}\"",
            (plot.x0 + plot.x1) / 2.0,
            plot.bottom + 38.0
        ),
    );
    if show_left {
        title(
            &chart.left_label,
            format!("transform=\"translate(18,{mid:.1}) rotate(-90)\""),
        );
    }
    if show_right {
        title(
            &chart.right_label,
            format!(
                "transform=\"translate({:.0},{mid:.1}) rotate(90)\"",
                WIDTH - 18.0
            ),
        );
    }
    title(
        &chart.title,
        format!(
            "x=\"{:.1}\" y=\"24\" font-size=\"15\" font-weight=\"bold\"",
            WIDTH / 2.0
        ),
    );

    // The series, clipped to the plot: a value outside a fixed range must not spill over the
    // labels.
    s.push_str("<g clip-path=\"url(#plot-area)\">\n");
    for (series, pts) in chart.series.iter().zip(&data) {
        if pts.is_empty() {
            continue;
        }
        let scale = match series.axis {
            Axis::Left => &left,
            Axis::Right => &right,
        };
        let colour = escape(series.colour);
        let xy: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(px, py)| (plot.x(x.frac(px)), plot.y(scale.frac(py))))
            .collect();
        let points: Vec<String> = xy.iter().map(|(a, b)| format!("{a:.2},{b:.2}")).collect();
        let _ = writeln!(
            s,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" \
             stroke-linejoin=\"round\"{}/>",
            points.join(" "),
            dash(series.axis)
        );
        for (a, b) in xy {
            let _ = writeln!(
                s,
                "<circle cx=\"{a:.2}\" cy=\"{b:.2}\" r=\"{MARKER_R}\" fill=\"{colour}\" \
                 stroke=\"white\" stroke-width=\"1\"/>"
            );
        }
    }
    s.push_str("</g>\n");

    // The legend, in rows under the x axis title.
    for (series, &(row, dx)) in chart.series.iter().zip(&legend_at) {
        let lx = plot.x0 + dx;
        let ly = plot.bottom + UNDER + 8.0 + ROW * row as f64;
        let colour = escape(series.colour);
        let _ = writeln!(
            s,
            "<line x1=\"{lx:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"{colour}\" \
             stroke-width=\"2\"{}/>\n<circle cx=\"{:.1}\" cy=\"{ly:.1}\" r=\"{MARKER_R}\" \
             fill=\"{colour}\" stroke=\"white\" stroke-width=\"1\"/>\n<text x=\"{:.1}\" \
             y=\"{:.1}\">{}</text>",
            lx + 24.0,
            dash(series.axis),
            lx + 12.0,
            lx + 30.0,
            ly + 4.0,
            escape(&series.label)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The stroke pattern of a series on `axis`: right-axis lines are dashed.
fn dash(axis: Axis) -> &'static str {
    match axis {
        Axis::Left => "",
        Axis::Right => " stroke-dasharray=\"6 3\"",
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn series(label: &str, points: &[(f64, f64)], axis: Axis) -> Series {
        Series {
            label: label.into(),
            points: points.to_vec(),
            colour: "#1f5fd6",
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
                    colour: "#1f5fd6",
                    axis: Axis::Left,
                },
                Series {
                    label: "success rate".into(),
                    points: zip([100.0, 100.0, 97.5, 92.0]),
                    colour: "#d62728",
                    axis: Axis::Right,
                },
            ],
        }
    }

    /// A minimal well-formedness check: every element is closed in order, every `&` starts an
    /// entity, and attribute values are quoted evenly.
    pub(crate) fn assert_balanced(svg: &str) {
        let mut open: Vec<&str> = Vec::new();
        let mut rest = svg;
        while let Some(i) = rest.find('<') {
            let text = &rest[..i];
            assert!(!text.contains('>'), "stray '>' in {text:?}");
            let end = rest[i..].find('>').expect("unclosed tag") + i;
            let tag = &rest[i + 1..end];
            assert!(!tag.contains('<'), "'<' inside tag {tag:?}");
            assert_eq!(tag.matches('"').count() % 2, 0, "odd quotes in {tag:?}");
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(open.pop(), Some(name), "mismatched </{name}>");
            } else if !tag.ends_with('/') {
                open.push(tag.split_whitespace().next().expect("empty tag"));
            }
            rest = &rest[end + 1..];
        }
        assert!(open.is_empty(), "unclosed elements {open:?}");
        for (i, _) in svg.match_indices('&') {
            let e = &svg[i..];
            assert!(
                ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"]
                    .iter()
                    .any(|x| e.starts_with(x)),
                "bare & at {i}"
            );
        }
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
    }

    fn labels(s: &Scale) -> Vec<&str> {
        s.ticks.iter().map(|t| t.label.as_str()).collect()
    }

    #[test]
    fn example_is_a_document_with_legend_and_one_polyline_per_series() {
        let chart = example();
        let svg = render(&chart);
        assert!(svg.starts_with("<svg"));
        assert!(svg.ends_with("</svg>\n"));
        assert!(svg.contains("viewBox=\"0 0 640 400\""));
        assert_balanced(&svg);
        assert!(svg.contains(">mean time</text>"));
        assert!(svg.contains(">success rate</text>"));
        assert_eq!(svg.matches("<polyline ").count(), 2);
        // Four markers per series, plus one per legend entry.
        assert_eq!(svg.matches("<circle ").count(), 8 + 2);
        for t in [
            "2", "4", "6", "8", "0.01", "0.1", "1", "10", "0", "20", "100",
        ] {
            assert!(svg.contains(&format!(">{t}</text>")), "tick {t}");
        }
        assert!(svg.contains("rotate(90)") && svg.contains("rotate(-90)"));
        assert_eq!(svg, render(&chart), "deterministic");
        // `MOPL_CHART_EXAMPLE=/tmp/chart-example.svg cargo test …` writes the figure out.
        if let Some(path) = std::env::var_os("MOPL_CHART_EXAMPLE") {
            std::fs::write(path, &svg).unwrap();
        }
    }

    #[test]
    fn log_axis_ticks_are_decades() {
        let s = log_decades([0.02, 0.15, 1.3, 9.8].into_iter());
        assert_eq!(labels(&s), ["0.01", "0.1", "1", "10"]);
        assert_eq!((s.lo, s.hi), (-2.0, 1.0));
        let s = log_decades([3.0, 4500.0].into_iter());
        assert_eq!(labels(&s), ["1", "10", "100", "1000", "10000"]);
        // Nothing positive: a default decade, no panic.
        let s = log_decades([0.0, -1.0, f64::NAN].into_iter());
        assert_eq!(labels(&s), ["1", "10"]);
        // Very many decades: every n-th labelled.
        let s = log_decades([1e-40, 1e40].into_iter());
        assert!(s.ticks.len() <= 11, "{:?}", labels(&s));
    }

    #[test]
    fn linear_ticks_are_nice() {
        let s = auto_linear([0.0, 87.0].into_iter());
        assert_eq!(labels(&s), ["0", "20", "40", "60", "80", "100"]);
        let s = linear(0.0, 87.0, false);
        assert_eq!(labels(&s), ["0", "20", "40", "60", "80"]);
        assert_eq!((s.lo, s.hi), (0.0, 87.0));
        let s = linear(0.0, 100.0, false);
        assert_eq!(labels(&s), ["0", "20", "40", "60", "80", "100"]);
        let s = auto_linear([0.1, 0.7].into_iter());
        assert_eq!(labels(&s), ["0", "0.2", "0.4", "0.6", "0.8"]);
        let s = auto_linear([-3.0, 2.0].into_iter());
        assert_eq!(labels(&s), ["-3", "-2", "-1", "0", "1", "2"]);
        assert_eq!(nice_step(87.0), 20.0);
        assert_eq!(nice_step(10.0), 2.0);
        assert_eq!(nice_step(23.0), 5.0);
    }

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(2.5, 3), "2.5");
        assert_eq!(num(20.0, 0), "20");
        assert_eq!(num(-0.0, 1), "0");
        assert_eq!(num(-1e-9, 2), "-1e-9");
        assert_eq!(num(0.30000000000000004, 1), "0.3");
        assert_eq!(num(2.5e7, 0), "2.5e7");
    }

    #[test]
    fn x_ticks_are_the_data_values_unless_crowded() {
        let s = x_scale(vec![8.0, 2.0, 4.0, 6.0, 4.0]);
        assert_eq!(labels(&s), ["2", "4", "6", "8"]);
        assert!(s.lo < 2.0 && s.hi > 8.0);
        let s = x_scale(vec![1.0, 2.0, 100.0]);
        assert_eq!(labels(&s), ["0", "20", "40", "60", "80", "100"]);
        let s = x_scale((0..50).map(f64::from).collect());
        assert!(s.ticks.len() < 12);
        let s = x_scale(vec![3.0]);
        assert_eq!(labels(&s), ["3"]);
        assert!(s.lo < 3.0 && s.hi > 3.0);
    }

    #[test]
    fn escaping() {
        assert_eq!(
            escape("a<b & \"c\" > 'd'\u{0}"),
            "a&lt;b &amp; &quot;c&quot; &gt; &apos;d&apos;"
        );
        let mut chart = example();
        chart.title = "<b>&\"x\"".into();
        chart.series[0].label = "t < 1 & u > 2".into();
        let svg = render(&chart);
        assert_balanced(&svg);
        assert!(svg.contains("&lt;b&gt;&amp;&quot;x&quot;"));
        assert!(svg.contains(">t &lt; 1 &amp; u &gt; 2</text>"));
    }

    #[test]
    fn edge_cases_give_valid_svg() {
        let nan = f64::NAN;
        let inf = f64::INFINITY;
        let cases: Vec<(Chart, usize)> = vec![
            (Chart::default(), 0),
            (
                Chart {
                    series: vec![series("empty", &[], Axis::Left)],
                    ..Chart::default()
                },
                0,
            ),
            (
                Chart {
                    series: vec![series("one", &[(3.0, 0.5)], Axis::Left)],
                    left_log: true,
                    ..Chart::default()
                },
                1,
            ),
            (
                Chart {
                    series: vec![series("flat", &[(1.0, 5.0), (2.0, 5.0)], Axis::Right)],
                    ..Chart::default()
                },
                1,
            ),
            (
                Chart {
                    series: vec![series("zeros", &[(1.0, 0.0), (1.0, 0.0)], Axis::Left)],
                    ..Chart::default()
                },
                1,
            ),
            (
                Chart {
                    // Only the (3, 2) point can go on a log axis.
                    series: vec![series(
                        "log",
                        &[(1.0, 0.0), (2.0, -4.0), (3.0, 2.0), (nan, 1.0)],
                        Axis::Left,
                    )],
                    left_log: true,
                    ..Chart::default()
                },
                1,
            ),
            (
                Chart {
                    series: vec![
                        series(
                            "all bad",
                            &[(nan, 1.0), (1.0, inf), (-inf, 0.0)],
                            Axis::Left,
                        ),
                        series("out of range", &[(0.0, -50.0), (1.0, 1e300)], Axis::Right),
                    ],
                    right_range: Some((0.0, 100.0)),
                    ..Chart::default()
                },
                1,
            ),
            (
                Chart {
                    series: vec![series(
                        "huge",
                        &[(-1e308, 1e308), (1e308, -1e308)],
                        Axis::Left,
                    )],
                    right_range: Some((5.0, 5.0)),
                    ..Chart::default()
                },
                1,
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
                1,
            ),
        ];
        for (chart, lines) in cases {
            let svg = render(&chart);
            assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
            assert_balanced(&svg);
            assert_eq!(svg.matches("<polyline ").count(), lines, "{svg}");
            for s in &chart.series {
                assert!(svg.contains(&format!(">{}</text>", escape(&s.label))));
            }
        }
    }

    #[test]
    fn many_series_wrap_the_legend() {
        let chart = Chart {
            series: (0..12)
                .map(|i| series(&format!("planner number {i}"), &[(1.0, 1.0)], Axis::Left))
                .collect(),
            ..Chart::default()
        };
        let (_, rows) = legend_layout(&chart.series, WIDTH - 2.0 * SIDE);
        assert!(rows > 1);
        assert_balanced(&render(&chart));
    }
}
