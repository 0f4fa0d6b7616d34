//! Box plots: groups along the x axis (tasks, size steps), in each a box per series (planners)
//! from the first to the third quartile, the median across it and whiskers to the minimum and
//! maximum, as the RMR* paper's Figs. 6 and 8 draw them.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::{ChartBuilder, Color, PathElement, RGBColor, Rectangle, TRANSPARENT};

use super::{
    Area, Drawn, Entry, FILL, GRID, INK, Key, MARGIN, MEDIAN, Ticked, WIDTH, X_AREA, Y_AREA, clean,
    document, fit, height_for, text, tick, title, with_legend,
};

/// Labelled ticks asked for on the y axis.
const Y_TICKS: usize = 6;
/// The widest box (px).
const MAX_BOX: f64 = 40.0;
/// The legend entry that says how to read a box.
const KEY: &str = "median; box: quartiles; whiskers: min to max";

/// Five figures of one distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Five {
    /// The least value: the lower whisker's end.
    pub min: f64,
    /// The first quartile: the box's lower edge.
    pub q1: f64,
    /// The median: the line across the box.
    pub median: f64,
    /// The third quartile: the box's upper edge.
    pub q3: f64,
    /// The greatest value: the upper whisker's end.
    pub max: f64,
}

impl Five {
    /// Each figure divided by `by` (costs normalised to a reference mean).
    pub fn scaled(self, by: f64) -> Five {
        Five {
            min: self.min / by,
            q1: self.q1 / by,
            median: self.median / by,
            q3: self.q3 / by,
            max: self.max / by,
        }
    }

    fn values(&self) -> [f64; 5] {
        [self.min, self.q1, self.median, self.q3, self.max]
    }

    /// All finite and in order.
    fn drawable(&self) -> bool {
        let v = self.values();
        v.iter().all(|x| super::finite(*x)) && v.windows(2).all(|w| w[0] <= w[1])
    }
}

/// One series: a box per group (`None`: nothing measured there).
#[derive(Clone, Debug)]
pub struct BoxSeries {
    /// Its name in the legend.
    pub label: String,
    /// The colour of its boxes and whiskers.
    pub colour: RGBColor,
    /// Its box in each group, in the order of `BoxChart::groups`.
    pub boxes: Vec<Option<Five>>,
}

/// A box plot: titles, the groups' labels and the series.
#[derive(Clone, Debug, Default)]
pub struct BoxChart {
    /// The title above the plot.
    pub title: String,
    /// The title of the x axis.
    pub x_label: String,
    /// The title of the y axis.
    pub y_label: String,
    /// The groups' labels along the x axis.
    pub groups: Vec<String>,
    /// The series, each with a box in every group where it has one.
    pub series: Vec<BoxSeries>,
}

impl BoxChart {
    /// The chart as a standalone SVG document, 640 × 400 px, taller when its legend needs more
    /// than two rows.
    pub fn svg(&self) -> String {
        let size = (WIDTH, height_for(&self.legend()));
        document(size, &self.title, |root| self.draw(root))
    }

    /// A swatch per series, then how to read a box.
    fn legend(&self) -> Vec<Entry> {
        let mut entries: Vec<Entry> = (self.series.iter())
            .map(|s| (s.label.clone(), Key::Swatch(s.colour)))
            .collect();
        if !entries.is_empty() {
            entries.push((KEY.into(), Key::Median));
        }
        entries
    }

    /// Draws the chart on `area`, its legend under the plot.
    pub(super) fn draw(&self, area: &Area) -> Drawn {
        let area = with_legend(area, &self.legend())?;
        let boxes = |s: &BoxSeries| -> Vec<Option<Five>> {
            (0..self.groups.len())
                .map(|g| s.boxes.get(g).copied().flatten().filter(Five::drawable))
                .collect()
        };
        let data: Vec<Vec<Option<Five>>> = self.series.iter().map(boxes).collect();
        let y = fit(data.iter().flatten().flatten().flat_map(|f| [f.min, f.max]));
        let groups = self.groups.len().max(1) as f64;
        // Each group is one unit wide, labelled at its middle.
        let centres = (0..self.groups.len()).map(|g| g as f64 + 0.5).collect();
        let x = Ticked::new(0.0..groups, Some(centres));

        let mut builder = ChartBuilder::on(&area);
        builder
            .margin(MARGIN)
            .margin_bottom(0)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA)
            .margin_right(2 * MARGIN);
        if !self.title.is_empty() {
            builder.caption(clean(&self.title), title());
        }
        let mut chart = builder.build_cartesian_2d(x, RangedCoordf64::from(y))?;
        let group = |v: &f64| {
            let g = (v - 0.5).round();
            match self.groups.get(g.max(0.0) as usize) {
                Some(label) if g >= 0.0 => clean(label),
                _ => String::new(),
            }
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_label_formatter(&group)
            .y_label_formatter(&tick)
            .y_labels(Y_TICKS)
            .label_style(text())
            .axis_desc_style(text())
            .axis_style(INK)
            .bold_line_style(GRID)
            .light_line_style(TRANSPARENT)
            .disable_x_mesh();
        if !self.x_label.is_empty() {
            mesh.x_desc(clean(&self.x_label));
        }
        if !self.y_label.is_empty() {
            mesh.y_desc(clean(&self.y_label));
        }
        mesh.draw()?;

        let (plot_w, _) = chart.plotting_area().dim_in_pixel();
        let per = self.series.len().max(1) as f64;
        let median = MEDIAN.stroke_width(2);
        // Each group's boxes share 70 % of its width.
        let width = (0.7 / per).min(MAX_BOX * groups / f64::from(plot_w.max(1)));
        for (k, (s, boxes)) in self.series.iter().zip(&data).enumerate() {
            let offset = width * (k as f64 - (per - 1.0) / 2.0);
            let fill = s.colour.mix(FILL).filled();
            let edge = s.colour.stroke_width(1);
            let mut whiskers = Vec::new();
            let mut bodies = Vec::new();
            let mut medians = Vec::new();
            for (g, f) in boxes.iter().enumerate() {
                let Some(f) = f else { continue };
                let c = g as f64 + 0.5 + offset;
                let (l, r) = (c - 0.4 * width, c + 0.4 * width);
                let (cl, cr) = (c - 0.2 * width, c + 0.2 * width);
                whiskers.extend([
                    vec![(c, f.max), (c, f.q3)],
                    vec![(c, f.q1), (c, f.min)],
                    vec![(cl, f.max), (cr, f.max)],
                    vec![(cl, f.min), (cr, f.min)],
                ]);
                bodies.push([(l, f.q3), (r, f.q1)]);
                medians.push(vec![(l, f.median), (r, f.median)]);
            }
            chart.draw_series(whiskers.into_iter().map(|p| PathElement::new(p, edge)))?;
            chart.draw_series(bodies.iter().map(|&b| Rectangle::new(b, fill)))?;
            chart.draw_series(bodies.iter().map(|&b| Rectangle::new(b, edge)))?;
            chart.draw_series(medians.into_iter().map(|p| PathElement::new(p, median)))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{assert_balanced, has_text};
    use super::*;

    const GREY: RGBColor = RGBColor(0x7f, 0x8c, 0x8d);
    const BLUE: RGBColor = RGBColor(0x1f, 0x5f, 0xbf);

    fn five(v: [f64; 5]) -> Five {
        Five {
            min: v[0],
            q1: v[1],
            median: v[2],
            q3: v[3],
            max: v[4],
        }
    }

    fn example() -> BoxChart {
        BoxChart {
            title: "PTR & RMR* <costs>".into(),
            x_label: "task".into(),
            y_label: "cost / RMR*'s mean".into(),
            groups: (1..=3).map(|k| k.to_string()).collect(),
            series: vec![
                BoxSeries {
                    label: "PTR".into(),
                    colour: GREY,
                    boxes: vec![
                        Some(five([1.2, 1.5, 1.8, 2.2, 3.9])),
                        None,
                        Some(five([1.0, 1.1, 1.3, 1.6, 2.0])),
                    ],
                },
                BoxSeries {
                    label: "RMR*".into(),
                    colour: BLUE,
                    boxes: vec![Some(five([0.9, 0.97, 1.0, 1.02, 1.1])); 3],
                },
            ],
        }
    }

    /// The filled boxes and legend swatches.
    fn fills(svg: &str) -> usize {
        svg.matches("opacity=\"0.25\"").count()
    }

    /// The lines drawn in the median's colour.
    fn medians(svg: &str) -> usize {
        svg.matches("stroke=\"#D62728\"").count()
    }

    /// The numbers in the attribute `name` of each `element` drawn in `colour` (as plotters
    /// writes it, e.g. `#D62728`).
    fn numbers(svg: &str, element: &str, colour: &str, name: &str) -> Vec<Vec<f64>> {
        let key = format!(" {name}=\"");
        svg.lines()
            .filter(|l| l.starts_with(&format!("<{element} ")) && l.contains(colour))
            .filter_map(|l| {
                let v = &l[l.find(&key)? + key.len()..];
                let v = &v[..v.find('"')?];
                Some(v.split([' ', ',']).filter_map(|t| t.parse().ok()).collect())
            })
            .collect()
    }

    #[test]
    fn a_box_per_measured_group_and_series_with_its_median() {
        let chart = example();
        let svg = chart.svg();
        assert_balanced(&svg);
        assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"));
        assert!(has_text(&svg, "PTR &amp; RMR* &lt;costs&gt;"));
        for t in [
            "PTR",
            "RMR*",
            "1",
            "2",
            "3",
            "task",
            "cost / RMR*&apos;s mean",
            KEY,
        ] {
            assert!(has_text(&svg, t), "{t}");
        }
        // Five boxes (one PTR box missing) and two legend swatches; a median per box and the
        // legend's.
        assert_eq!(fills(&svg), 5 + 2);
        assert_eq!(medians(&svg), 5 + 1);
        assert_eq!(chart.svg(), svg, "the same chart gives the same bytes");
        // `MOPL_BOX_EXAMPLE=box.svg cargo test …` writes the figure out.
        if let Some(path) = std::env::var_os("MOPL_BOX_EXAMPLE") {
            std::fs::write(path, &svg).unwrap();
        }
    }

    #[test]
    fn the_median_lies_inside_its_box_and_whiskers_reach_the_extremes() {
        let svg = BoxChart {
            series: vec![BoxSeries {
                label: "one".into(),
                colour: RGBColor(0, 0, 0),
                boxes: vec![Some(five([0.0, 1.0, 2.0, 3.0, 10.0]))],
            }],
            groups: vec!["a".into()],
            ..BoxChart::default()
        }
        .svg();
        // The filled body, taller than the legend's swatch; y grows downwards.
        let rect = |name| numbers(&svg, "rect", "opacity=\"0.25\"", name);
        let (height, i) = rect("height")
            .iter()
            .enumerate()
            .map(|(i, h)| (h[0], i))
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
        let (x, y, w) = (rect("x")[i][0], rect("y")[i][0], rect("width")[i][0]);
        let (top, bottom) = (y, y + height);
        // The whiskers and caps.
        let ys: Vec<f64> = numbers(&svg, "polyline", "stroke=\"#000000\"", "points")
            .iter()
            .flat_map(|p| p.iter().skip(1).step_by(2).copied().collect::<Vec<_>>())
            .collect();
        let max = ys.iter().copied().fold(f64::INFINITY, f64::min);
        let min = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            ys.len() == 8 && max < top && bottom < min,
            "{ys:?} {top} {bottom}"
        );
        assert!(
            ys.contains(&top) && ys.contains(&bottom),
            "{ys:?} {top} {bottom}"
        );
        // The median across the box (the legend has one too, elsewhere).
        let median = numbers(&svg, "polyline", "stroke=\"#D62728\"", "points")
            .into_iter()
            .find(|p| p[0] == x && p[2] == x + w)
            .expect("the median");
        assert!(top < median[1] && median[1] < bottom, "{median:?}");
    }

    #[test]
    fn nothing_to_draw_or_bad_figures_still_give_a_document() {
        let bad = BoxChart {
            groups: vec!["x".into(), "y".into()],
            series: vec![BoxSeries {
                label: "bad".into(),
                colour: RGBColor(255, 0, 0),
                boxes: vec![
                    Some(five([f64::NAN, 1.0, 2.0, 3.0, 4.0])),
                    Some(five([5.0, 4.0, 3.0, 2.0, 1.0])),
                    Some(five([1.0; 5])),
                ],
            }],
            ..BoxChart::default()
        };
        let flat = BoxChart {
            groups: vec!["x".into()],
            series: vec![BoxSeries {
                label: "flat".into(),
                colour: RGBColor(255, 0, 0),
                boxes: vec![Some(five([1.0; 5]))],
            }],
            ..BoxChart::default()
        };
        for (chart, boxes) in [(BoxChart::default(), 0), (bad, 0), (flat, 1)] {
            let svg = chart.svg();
            assert_balanced(&svg);
            // The legend swatch of each series, and the boxes drawn.
            assert_eq!(fills(&svg), chart.series.len() + boxes);
            assert_eq!(svg, chart.svg());
        }
    }
}
