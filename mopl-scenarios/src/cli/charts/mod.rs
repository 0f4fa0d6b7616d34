//! Charts as SVG for benchmark figures, drawn by plotters: line charts (`line`), box plots
//! (`boxes`) and the three-panel picture of `mopl bench --svg` (`bench`), with what they share:
//! sizes, fonts, colours, axis ranges fitted to data, tick labels and the legend.
//!
//! Only plotters' SVG backend and no font feature: text goes into the file as `<text>` for the
//! viewer to set, and layout uses plotters' built-in estimate of text size, so neither building
//! nor drawing needs a font file or a system library. The same input always gives the same
//! bytes.

mod bench;
mod boxes;
mod line;

pub use bench::{RunFigures, picture as bench_picture};
pub use boxes::{BoxChart, BoxSeries, Five};
pub use line::{Axis, Chart, Series};
pub use plotters::style::RGBColor;

use std::ops::Range;

use plotters::chart::{ChartBuilder, SeriesLabelPosition};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::data::float::pretty_print_float;
use plotters::element::DashedPathElement;
use plotters::prelude::{
    Circle, DrawingArea, DrawingAreaErrorKind, EmptyElement, IntoDrawingArea, PathElement,
    Rectangle, SVGBackend,
};
use plotters::style::{Color, FontStyle, TextStyle, WHITE};

use super::svg::escape;

/// Width of a chart (px).
const WIDTH: u32 = 640;
/// Height of a chart whose legend has at most `BASE_ROWS` rows (px); each further row makes
/// the picture taller, so the plot keeps its height.
const HEIGHT: u32 = 400;
const BASE_ROWS: usize = 2;
/// Space around the chart, outside its labels (px).
const MARGIN: u32 = 10;
/// Height of the x tick labels and the x axis title (px).
const X_AREA: u32 = 48;
/// Width of the y tick labels and the y axis title (px).
const Y_AREA: u32 = 64;
/// Padding inside the legend box (px).
const LEGEND_PAD: u32 = 4;
/// Line height of plotters' series labels, as a multiple of the font size.
const LINE_HEIGHT: f64 = 1.25;
/// Radius of the point markers (px).
const MARKER: i32 = 3;
/// Dash and gap of right-axis lines (px).
const DASH: (u32, u32) = (6, 3);
/// The median's colour, red as in the paper's figures.
const MEDIAN: RGBColor = RGBColor(0xd6, 0x27, 0x28);
/// Opacity of a box's fill.
const FILL: f64 = 0.25;

/// plotters' SVG backend writes a font size `s` as `s / 1.24` px, so sizes are given times that
/// (`12.0 * EM` is written as exactly 12).
const EM: f64 = 1.24;
/// Tick labels, axis titles and the legend.
const TEXT: f64 = 12.0 * EM;
/// Chart titles.
const TITLE: f64 = 14.0 * EM;

/// Axes, ticks and text.
const INK: RGBColor = RGBColor(0x33, 0x33, 0x33);
/// Gridlines at labelled ticks.
const GRID: RGBColor = RGBColor(0xdd, 0xdd, 0xdd);
/// Gridlines between them (minor decades on a log axis).
const FAINT: RGBColor = RGBColor(0xf0, 0xf0, 0xf0);

/// Magnitudes beyond this are treated like infinities: plotters' tick arithmetic needs room to
/// pad a range and to divide its span.
const LIMIT: f64 = 1e300;

/// Where plotters draws.
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// What drawing can fail with; drawing into a string has no failure of its own.
type Error = DrawingAreaErrorKind<std::io::Error>;
/// What drawing gives back.
type Drawn = Result<(), Error>;

/// A `size` picture drawn by `draw` on white, as a standalone SVG document named `name`.
fn document(size: (u32, u32), name: &str, draw: impl FnOnce(&Area) -> Drawn) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        // plotters' errors come from files, fonts and a backend shared between threads, none of
        // which are here; should one still come, the picture keeps what was drawn (the backend
        // closes its elements when dropped) rather than the command failing over a figure.
        let _ = root
            .fill(&WHITE)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present());
    }
    // The name viewers show and screen readers read; plotters writes no `<title>`, so it goes
    // right after the root element's opening tag (its first line).
    let name = format!("<title>{}</title>\n", escape(name));
    match svg.find('\n') {
        Some(i) => svg.insert_str(i + 1, &name),
        None => svg.push_str(&name),
    }
    svg
}

/// The height of a chart with `rows` legend rows (px).
fn height(rows: usize) -> u32 {
    HEIGHT + legend_height(rows) - legend_height(0)
}

/// The room kept under the x axis title for a legend of `rows` rows, at least `BASE_ROWS` so
/// that charts side by side keep their plots level (px).
fn legend_height(rows: usize) -> u32 {
    (rows.max(BASE_ROWS) as f64 * TEXT * LINE_HEIGHT).ceil() as u32 + 2 * LEGEND_PAD
}

fn text() -> TextStyle<'static> {
    TextStyle::from(("sans-serif", TEXT)).color(&INK)
}

fn title() -> TextStyle<'static> {
    TextStyle::from(("sans-serif", TITLE, FontStyle::Bold)).color(&INK)
}

/// Text as plotters may write it: plotters escapes markup, but XML 1.0 has no way at all to
/// write control characters other than tab and newlines, and one would make the file invalid.
fn clean(s: &str) -> String {
    s.chars()
        .filter(|c| !c.is_control() || matches!(c, '\t' | '\n' | '\r'))
        .collect()
}

/// A tick label: the shortest decimal that names the tick, or "2.5e-6" when shorter for
/// magnitudes beyond 1e-4..1e6.
fn tick(v: &f64) -> String {
    if *v == 0.0 {
        // Not "-0".
        return "0".into();
    }
    let far = !(1e-4..1e6).contains(&v.abs());
    pretty_print_float(*v, far)
}

/// Whether `v` can be placed on an axis.
fn finite(v: f64) -> bool {
    v.is_finite() && v.abs() <= LIMIT
}

fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| finite(*v)).fold(None, |acc, v| {
        Some(match acc {
            None => (v, v),
            Some((lo, hi)) => (lo.min(v), hi.max(v)),
        })
    })
}

/// A linear range over the finite `values` with 5 % of room on each side, never empty: 0..1
/// without any, and a band around them when they are all equal (or equal but for rounding),
/// so that their line sits at mid-height.
fn fit(values: impl Iterator<Item = f64>) -> Range<f64> {
    match min_max(values) {
        None => 0.0..1.0,
        Some((lo, hi)) if hi - lo <= (lo.abs().max(hi.abs()) * 1e-9).max(1e-200) => {
            // A relative pad, at least one that keeps the span a normal float.
            let pad = if lo == 0.0 {
                1.0
            } else {
                (0.1 * lo.abs()).max(1e-200)
            };
            lo - pad..lo + pad
        }
        Some((lo, hi)) => {
            let pad = 0.05 * (hi - lo);
            lo - pad..hi + pad
        }
    }
}

/// A logarithmic range from the decade at or under the least positive finite value to the
/// decade at or above the greatest, at least one decade; 1..10 without any. Values under
/// 1e-300 count as zero. Widened by a hair so that plotters' ticks include both end decades.
/// Also the number of decades.
fn decades(values: impl Iterator<Item = f64>) -> (Range<f64>, usize) {
    let (e0, e1) = match min_max(values.filter(|v| *v >= 1.0 / LIMIT)) {
        Some((lo, hi)) => (
            lo.log10().floor().clamp(-300.0, 299.0) as i32,
            hi.log10().ceil().clamp(-300.0, 300.0) as i32,
        ),
        None => (0, 1),
    };
    let e1 = e1.max(e0 + 1);
    let range = 10f64.powi(e0) * (1.0 - 1e-9)..10f64.powi(e1) * (1.0 + 1e-9);
    (range, (e1 - e0) as usize)
}

/// The number of bold ticks to ask plotters for on a log axis of `decades`: one per decade up
/// to ten, every n-th beyond (plotters adds minor ticks between decades when asked for more).
fn decade_labels(decades: usize) -> usize {
    decades.min(10) + 1
}

/// Whether `v` lies in `r` (both ends included).
fn within(r: &Range<f64>, v: f64) -> bool {
    r.start <= v && v <= r.end
}

/// A linear axis with the ticks it is given (the data's x values, the groups of a box plot) and
/// no minor ones.
struct Ticked {
    range: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.range.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.range()
    }
}

impl Ticked {
    /// An axis over `range` ticked at `ticks`, or at plotters' own ticks without any.
    fn new(range: Range<f64>, ticks: Option<Vec<f64>>) -> Ticked {
        let range = RangedCoordf64::from(range);
        let ticks = ticks.unwrap_or_else(|| range.key_points(10));
        Ticked { range, ticks }
    }
}

/// How a legend entry shows its series.
#[derive(Clone, Copy, Debug)]
enum Key {
    /// A solid line with a marker: a left-axis series.
    Line(RGBColor),
    /// A dashed line with a marker: a right-axis series.
    Dashed(RGBColor),
    /// A filled box: a box plot's series.
    Swatch(RGBColor),
    /// The median's mark.
    Median,
}

/// A legend entry: its text and its key.
type Entry = (String, Key);

/// Width of the key before an entry's text (px).
const KEY_W: u32 = 30;
/// Gap between legend columns (px).
const COLUMN_GAP: u32 = 16;

/// The legend's columns and rows for `entries` in a strip `width` px wide: as many columns of
/// the widest entry as fit, filled top to bottom.
fn legend_grid(entries: &[Entry], width: u32) -> (usize, usize) {
    let font = text().font;
    let widest = entries
        .iter()
        .map(|(label, _)| font.box_size(label).map_or(0, |(w, _)| w))
        .max()
        .unwrap_or(0);
    let column = widest + KEY_W + 2 * LEGEND_PAD + COLUMN_GAP;
    let columns = ((width / column.max(1)) as usize).clamp(1, entries.len().max(1));
    (columns, entries.len().div_ceil(columns))
}

/// The width of the legend strip of a chart `width` px wide: under the plot, from its left edge.
fn legend_width(width: u32) -> u32 {
    width.saturating_sub(2 * MARGIN + Y_AREA)
}

/// The height of a chart `WIDTH` px wide with `entries` under its plot (px).
fn height_for(entries: &[Entry]) -> u32 {
    height(legend_grid(entries, legend_width(WIDTH)).1)
}

/// Splits `area` into the chart above and its legend strip, and draws the legend of `entries`
/// there: each column is a chart of its own without axes, so that plotters' series labels lay
/// out the entries (they are drawn only inside a chart's plot).
fn with_legend<'a>(area: &Area<'a>, entries: &[Entry]) -> Result<Area<'a>, Error> {
    let (width, h) = area.dim_in_pixel();
    let (columns, rows) = legend_grid(entries, legend_width(width));
    let (chart, strip) = area.split_vertically(h.saturating_sub(legend_height(rows) + MARGIN));
    if entries.is_empty() {
        return Ok(chart);
    }
    let strip = strip.margin(0, MARGIN, MARGIN + Y_AREA - LEGEND_PAD, MARGIN);
    for (column, part) in strip.split_evenly((1, columns)).iter().enumerate() {
        let mut keys = ChartBuilder::on(part).build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
        for (label, key) in entries.iter().skip(column * rows).take(rows) {
            let anno = keys.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?;
            anno.label(clean(label));
            let stroke = || vec![(0, 0), (24, 0)];
            let swatch = [(2, -5), (18, 5)];
            match *key {
                Key::Line(c) => anno.legend(move |at| {
                    EmptyElement::at(at)
                        + PathElement::new(stroke(), c.stroke_width(2))
                        + Circle::new((12, 0), MARKER, c.filled())
                }),
                Key::Dashed(c) => anno.legend(move |at| {
                    EmptyElement::at(at)
                        + DashedPathElement::new(stroke(), DASH.0, DASH.1, c.stroke_width(2))
                        + Circle::new((12, 0), MARKER, c.filled())
                }),
                Key::Swatch(c) => anno.legend(move |at| {
                    EmptyElement::at(at)
                        + Rectangle::new(swatch, c.mix(FILL).filled())
                        + Rectangle::new(swatch, c.stroke_width(1))
                }),
                Key::Median => anno.legend(move |at| {
                    EmptyElement::at(at) + PathElement::new(stroke(), MEDIAN.stroke_width(2))
                }),
            };
        }
        keys.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .margin(LEGEND_PAD)
            .legend_area_size(KEY_W)
            .label_font(text())
            .draw()?;
    }
    Ok(chart)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A minimal well-formedness check: every element is closed in order, every `&` starts an
    /// entity, attribute values are quoted evenly, and no number is NaN or infinite.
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
            assert!(!tag.contains("NaN") && !tag.contains("inf"), "{tag}");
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
        assert!(!svg.chars().any(|c| c.is_control() && c != '\n'));
    }

    /// The content of every `<text>` element, in order.
    pub(crate) fn texts(svg: &str) -> Vec<&str> {
        svg.split("<text ")
            .skip(1)
            .map(|t| {
                let t = &t[t.find('>').expect("tag") + 1..];
                t[..t.find("</text>").expect("closed")].trim()
            })
            .collect()
    }

    /// Whether some `<text>` element says exactly `text`.
    pub(crate) fn has_text(svg: &str, text: &str) -> bool {
        texts(svg).contains(&text)
    }

    #[test]
    fn fitted_ranges_are_never_empty() {
        assert_eq!(fit([0.0, 10.0].into_iter()), -0.5..10.5);
        assert_eq!(fit(std::iter::empty()), 0.0..1.0);
        assert_eq!(fit([f64::NAN, f64::INFINITY, 1e308].into_iter()), 0.0..1.0);
        assert_eq!(fit([5.0, 5.0].into_iter()), 4.5..5.5);
        assert_eq!(fit([0.0].into_iter()), -1.0..1.0);
        for r in [
            fit([5e-324, 0.0].into_iter()),
            fit([1e-250, 1e-250 * (1.0 + 1e-12)].into_iter()),
            fit([-1e300, 1e300].into_iter()),
        ] {
            assert!(r.start < r.end && (r.end - r.start).is_finite(), "{r:?}");
        }
    }

    #[test]
    fn log_ranges_span_whole_decades() {
        let (r, n) = decades([0.02, 0.15, 1.3, 9.8].into_iter());
        assert!(r.start < 0.01 && r.start > 0.0099 && r.end > 10.0 && r.end < 10.01);
        assert_eq!(n, 3);
        // Nothing positive: a default decade.
        let (r, n) = decades([0.0, -1.0, f64::NAN].into_iter());
        assert!(r.start < 1.0 && r.end > 10.0 && n == 1);
        // A single value on a decade still gets a decade of room.
        assert_eq!(decades([10.0].into_iter()).1, 1);
        let (r, n) = decades([1e-320, 1e-40, 1e40].into_iter());
        assert!(r.start > 0.0 && n == 80, "{r:?}");
        assert_eq!(decade_labels(80), 11);
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick(&2.5), "2.5");
        assert_eq!(tick(&20.0), "20");
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&0.30000000000000004), "0.3");
        assert_eq!(tick(&2.5e7), "2.5e7");
        assert_eq!(tick(&0.01), "0.01");
        assert_eq!(tick(&10000.0), "10000");
        assert_eq!(tick(&1e-5), "1e-5");
    }

    #[test]
    fn plotters_ticks_on_fitted_ranges_read_as_round_numbers() {
        use plotters::coord::ranged1d::BoldPoints;
        for values in [
            [0.1, 0.7],
            [-3.0, 2.0],
            [0.0, 87.0],
            [11.3, 57.0],
            [0.83, 5.7],
        ] {
            let axis = RangedCoordf64::from(fit(values.into_iter()));
            let labels: Vec<String> = axis.key_points(BoldPoints(6)).iter().map(tick).collect();
            assert!(labels.len() >= 3, "{values:?}: {labels:?}");
            assert!(
                labels.iter().all(|l| l.len() <= 4 && !l.contains('e')),
                "{values:?}: {labels:?}"
            );
        }
    }

    #[test]
    fn control_characters_are_dropped() {
        assert_eq!(clean("a\u{0}b\u{1b}c\td"), "abc\td");
    }
}
