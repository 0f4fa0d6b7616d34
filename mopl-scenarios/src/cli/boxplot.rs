//! Box plots as SVG for benchmark figures: groups along the x axis (tasks, size steps), in each
//! a box per series (planners) from the first to the third quartile, the median across it and
//! whiskers to the minimum and maximum, as the RMR* paper's Figs. 6 and 8 draw them.
//!
//! Pure string building, like `chart`, whose axes and text helpers it shares: the same input
//! always gives the same bytes.

use std::fmt::Write;

use super::chart::{GRID, HEIGHT, INK, SIDE, Scale, TOP, WIDTH, auto_linear, document, escape, px};

/// Space under the plot for the group labels, the x title and the legend (px).
const UNDER: f64 = 80.0;
/// The median's colour, red as in the paper's figures.
const MEDIAN: &str = "#d62728";

/// Five figures of one distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Five {
    pub min: f64,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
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
        v.iter().all(|x| x.is_finite()) && v.windows(2).all(|w| w[0] <= w[1])
    }
}

/// One series: a box per group (`None`: nothing measured there).
#[derive(Clone, Debug)]
pub struct BoxSeries {
    pub label: String,
    pub colour: &'static str,
    pub boxes: Vec<Option<Five>>,
}

/// A box plot: titles, the groups' labels and the series.
#[derive(Clone, Debug, Default)]
pub struct BoxChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub groups: Vec<String>,
    pub series: Vec<BoxSeries>,
}

/// The chart as a standalone SVG document (640 × 400 px, with a `viewBox`), ending in a
/// newline.
pub fn render(chart: &BoxChart) -> String {
    let boxes = |s: &BoxSeries| -> Vec<Option<Five>> {
        (0..chart.groups.len())
            .map(|g| s.boxes.get(g).copied().flatten().filter(Five::drawable))
            .collect()
    };
    let data: Vec<Vec<Option<Five>>> = chart.series.iter().map(boxes).collect();
    let y: Scale = auto_linear(data.iter().flatten().flatten().flat_map(|f| [f.min, f.max]));
    let (x0, x1, top, bottom) = (SIDE, WIDTH - SIDE, TOP, HEIGHT - UNDER);
    let ypx = |v: f64| px(bottom - y.frac(v) * (bottom - top));
    let groups = chart.groups.len().max(1) as f64;
    let slot = (x1 - x0) / groups;
    let per = chart.series.len().max(1) as f64;
    // Each group's boxes share 70 % of its slot.
    let width = (0.7 * slot / per).min(40.0);
    let centre =
        |g: usize, k: usize| x0 + slot * (g as f64 + 0.5) + width * (k as f64 - (per - 1.0) / 2.0);

    let mut s = document(&chart.title);
    let _ = writeln!(s, "<g stroke=\"{GRID}\" stroke-width=\"1\">");
    for t in &y.ticks {
        let yp = px(bottom - y.frac_at(t.at) * (bottom - top));
        let _ = writeln!(
            s,
            "<line x1=\"{x0:.2}\" y1=\"{yp:.2}\" x2=\"{x1:.2}\" y2=\"{yp:.2}\"/>"
        );
    }
    s.push_str("</g>\n");
    let _ = writeln!(
        s,
        "<rect x=\"{x0:.1}\" y=\"{top:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" \
         stroke=\"{INK}\" stroke-width=\"1\"/>",
        x1 - x0,
        bottom - top
    );
    let _ = writeln!(s, "<g fill=\"{INK}\">");
    for t in &y.ticks {
        let yp = px(bottom - y.frac_at(t.at) * (bottom - top));
        let _ = writeln!(
            s,
            "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"end\">{}</text>",
            x0 - 8.0,
            yp + 4.0,
            escape(&t.label)
        );
    }
    for (g, label) in chart.groups.iter().enumerate() {
        let _ = writeln!(
            s,
            "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>",
            x0 + slot * (g as f64 + 0.5),
            bottom + 18.0,
            escape(label)
        );
    }
    s.push_str("</g>\n");
    let mid = (top + bottom) / 2.0;
    for (text, attrs) in [
        (
            &chart.x_label,
            format!("x=\"{:.1}\" y=\"{:.1}\"", (x0 + x1) / 2.0, bottom + 38.0),
        ),
        (
            &chart.y_label,
            format!("transform=\"translate(18,{mid:.1}) rotate(-90)\""),
        ),
        (
            &chart.title,
            format!(
                "x=\"{:.1}\" y=\"24\" font-size=\"15\" font-weight=\"bold\"",
                WIDTH / 2.0
            ),
        ),
    ] {
        if !text.is_empty() {
            let _ = writeln!(
                s,
                "<text {attrs} text-anchor=\"middle\">{}</text>",
                escape(text)
            );
        }
    }

    for (k, (series, boxes)) in chart.series.iter().zip(&data).enumerate() {
        let colour = escape(series.colour);
        let _ = writeln!(s, "<g stroke=\"{colour}\" stroke-width=\"1.5\">");
        for (g, f) in boxes.iter().enumerate() {
            let Some(f) = f else { continue };
            let c = centre(g, k);
            let (l, r) = (c - 0.4 * width, c + 0.4 * width);
            let [min, q1, median, q3, max] = f.values().map(ypx);
            let _ = writeln!(
                s,
                "<line x1=\"{c:.2}\" y1=\"{max:.2}\" x2=\"{c:.2}\" y2=\"{q3:.2}\"/>\n\
                 <line x1=\"{c:.2}\" y1=\"{q1:.2}\" x2=\"{c:.2}\" y2=\"{min:.2}\"/>\n\
                 <line x1=\"{:.2}\" y1=\"{max:.2}\" x2=\"{:.2}\" y2=\"{max:.2}\"/>\n\
                 <line x1=\"{:.2}\" y1=\"{min:.2}\" x2=\"{:.2}\" y2=\"{min:.2}\"/>\n\
                 <rect x=\"{l:.2}\" y=\"{q3:.2}\" width=\"{:.2}\" height=\"{:.2}\" \
                 fill=\"{colour}\" fill-opacity=\"0.25\"/>\n\
                 <line x1=\"{l:.2}\" y1=\"{median:.2}\" x2=\"{r:.2}\" y2=\"{median:.2}\" \
                 stroke=\"{MEDIAN}\" stroke-width=\"2\"/>",
                c - 0.2 * width,
                c + 0.2 * width,
                c - 0.2 * width,
                c + 0.2 * width,
                r - l,
                (q1 - q3).max(0.0),
            );
        }
        s.push_str("</g>\n");
    }

    // The legend: a swatch per series, then the median's mark.
    let ly = bottom + UNDER - 16.0;
    let mut lx = x0;
    for series in &chart.series {
        let _ = writeln!(
            s,
            "<rect x=\"{lx:.1}\" y=\"{:.1}\" width=\"14\" height=\"10\" fill=\"{c}\" \
             fill-opacity=\"0.25\" stroke=\"{c}\"/>\n<text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            ly - 5.0,
            lx + 20.0,
            ly + 4.0,
            escape(&series.label),
            c = escape(series.colour),
        );
        lx += 40.0 + 7.0 * series.label.chars().count() as f64;
    }
    let _ = writeln!(
        s,
        "<line x1=\"{lx:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"{MEDIAN}\" \
         stroke-width=\"2\"/>\n<text x=\"{:.1}\" y=\"{:.1}\">median; box: quartiles; \
         whiskers: min to max</text>",
        lx + 14.0,
        lx + 20.0,
        ly + 4.0,
    );
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::chart::tests::assert_balanced;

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
                    colour: "#7f8c8d",
                    boxes: vec![
                        Some(five([1.2, 1.5, 1.8, 2.2, 3.9])),
                        None,
                        Some(five([1.0, 1.1, 1.3, 1.6, 2.0])),
                    ],
                },
                BoxSeries {
                    label: "RMR*".into(),
                    colour: "#1f5fbf",
                    boxes: vec![Some(five([0.9, 0.97, 1.0, 1.02, 1.1])); 3],
                },
            ],
        }
    }

    #[test]
    fn a_box_per_measured_group_and_series_with_its_median() {
        let svg = render(&example());
        assert_balanced(&svg);
        assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("PTR &amp; RMR* &lt;costs&gt;"));
        // Five boxes (one PTR box missing) and two legend swatches.
        assert_eq!(svg.matches("fill-opacity=\"0.25\"/>").count(), 5);
        assert_eq!(svg.matches(&format!("stroke=\"{MEDIAN}\"")).count(), 6);
        assert_eq!(
            render(&example()),
            svg,
            "the same chart gives the same bytes"
        );
    }

    #[test]
    fn the_median_lies_inside_its_box_and_whiskers_reach_the_extremes() {
        let svg = render(&BoxChart {
            series: vec![BoxSeries {
                label: "one".into(),
                colour: "#000",
                boxes: vec![Some(five([0.0, 1.0, 2.0, 3.0, 10.0]))],
            }],
            groups: vec!["a".into()],
            ..BoxChart::default()
        });
        let block = &svg[svg.find("<g stroke=\"#000\"").expect("the series")..];
        let block = &block[..block.find("</g>").expect("closed")];
        // Every number in the block, in order: the stroke width, the two whiskers, the two
        // caps, the box (x, y, width, height, opacity), the median.
        let v: Vec<f64> = block
            .split('"')
            .filter_map(|t| t.parse::<f64>().ok())
            .collect();
        let (max, q3_w, q1_w, min) = (v[2], v[4], v[6], v[8]);
        let (box_y, box_h, median) = (v[18], v[20], v[23]);
        assert!(
            max < q3_w && q3_w < median && median < q1_w && q1_w < min,
            "{v:?}"
        );
        assert!((box_y - q3_w).abs() < 1e-9 && (box_y + box_h - q1_w).abs() < 0.02);
        assert!(max >= TOP && min <= HEIGHT - UNDER);
    }

    #[test]
    fn nothing_to_draw_or_bad_figures_still_give_a_document() {
        let bad = BoxChart {
            groups: vec!["x".into(), "y".into()],
            series: vec![BoxSeries {
                label: "bad".into(),
                colour: "red",
                boxes: vec![
                    Some(five([f64::NAN, 1.0, 2.0, 3.0, 4.0])),
                    Some(five([5.0, 4.0, 3.0, 2.0, 1.0])),
                ],
            }],
            ..BoxChart::default()
        };
        for chart in [BoxChart::default(), bad] {
            let svg = render(&chart);
            assert_balanced(&svg);
            assert_eq!(svg.matches("fill-opacity=\"0.25\"/>").count(), 0);
        }
    }
}
