//! A top view of a scenario and its plan as SVG: supports, obstacles, objects at the start and at
//! the end, object goals, and the tool's path coloured by contact state (as Fig. 7 of the paper);
//! and the same seen from the side (from −y: x to the right, z up), for arm scenes.
//!
//! Pure string building: world x to the right, world y up (the SVG y axis is flipped by hand).
//! The side view is the top view of the world turned a quarter about x.

use std::fmt::Write;

use mopl_core::goal::CoordGoal;
use mopl_core::{Contact, Iso3, Problem, Trajectory};

use super::footprint::Footprint;

/// Width and height of the drawing area in pixels, before the legend.
const CANVAS: f64 = 720.0;
/// Space around the drawing (px).
const PAD: f64 = 30.0;
/// Width of the legend column (px).
const LEGEND_W: f64 = 190.0;
const TRANSIT: &str = "#1f5fd6";
const TRANSPORT: &str = "#d62728";
const OBSTACLE: &str = "#6b6b6b";
const OBJECT: &str = "#e69b00";
const ROBOT: &str = "#2ca02c";
/// Darker than the objects, so a dashed goal shows on an object that reached it.
const GOAL: &str = "#5a3d00";

/// Maps world metres to SVG pixels, y flipped.
struct View {
    min_x: f64,
    max_y: f64,
    scale: f64,
}

impl View {
    fn x(&self, x: f64) -> f64 {
        PAD + (x - self.min_x) * self.scale
    }

    fn y(&self, y: f64) -> f64 {
        PAD + (self.max_y - y) * self.scale
    }

    fn point(&self, (x, y): (f64, f64)) -> String {
        format!("{:.2},{:.2}", self.x(x), self.y(y))
    }

    /// An SVG element for a footprint with the given style attributes.
    fn footprint(&self, f: &Footprint, style: &str) -> String {
        match f {
            Footprint::Circle { x, y, r } => format!(
                "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" {style}/>\n",
                self.x(*x),
                self.y(*y),
                r * self.scale
            ),
            Footprint::Polygon(pts) => {
                let pts: Vec<String> = pts.iter().map(|&p| self.point(p)).collect();
                format!("<polygon points=\"{}\" {style}/>\n", pts.join(" "))
            }
        }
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

/// The tool's (x, y) along every segment; each piece is subdivided a little so that curved tool
/// paths of arms look curved, while straight ones stay light.
fn tool_paths(
    problem: &Problem,
    plan: &Trajectory,
    turn: &Iso3,
) -> Vec<(Contact, Vec<(f64, f64)>)> {
    let robot = &*problem.robot;
    let xy = |q: &[f64]| {
        let t = turn * robot.tool_pose(q).translation.vector;
        (t.x, t.y)
    };
    plan.segments
        .iter()
        .map(|s| {
            let mut pts = vec![xy(&s.start().robot)];
            for w in s.waypoints.windows(2) {
                let n = (w[0].max_delta(&w[1]) / (4.0 * problem.resolution))
                    .ceil()
                    .clamp(1.0, 16.0) as usize;
                for k in 1..=n {
                    pts.push(xy(&w[0].lerp(&w[1], k as f64 / n as f64).robot));
                }
            }
            (s.contact, pts)
        })
        .collect()
}

/// The footprints of an object's goal: a dashed outline where x and y are fixed, a dashed
/// rectangle where both are ranges, nothing where either is free.
fn goal_footprint(problem: &Problem, i: usize) -> Option<Footprint> {
    let g = problem.goal.objects.get(i)?;
    let shape = &problem.objects[i].shape;
    match (g.coords[0], g.coords[1]) {
        (CoordGoal::Fixed(x), CoordGoal::Fixed(y)) => {
            let yaw = match g.coords[3] {
                CoordGoal::Fixed(a) => a,
                _ => 0.0,
            };
            let pose = mopl_core::ObjectPose::new(x, y, 0.0, yaw).isometry();
            Some(Footprint::of(shape, &pose))
        }
        (CoordGoal::Range(x0, x1), CoordGoal::Range(y0, y1)) => Some(Footprint::Polygon(vec![
            (x0, y0),
            (x1, y0),
            (x1, y1),
            (x0, y1),
        ])),
        _ => None,
    }
}

/// A "nice" scale-bar length: 1, 2 or 5 × 10^k metres, about a fifth of `span`.
fn scale_bar_length(span: f64) -> f64 {
    let target = (span / 5.0).max(1e-9);
    let p = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&l| l <= target)
        .unwrap_or(p)
}

/// The picture of `problem` and, when given, of `plan`, seen from above, as an SVG document.
pub fn render(problem: &Problem, plan: Option<&Trajectory>) -> String {
    draw(problem, plan, None)
}

/// The same seen from the side: from −y, x to the right and z up. Object goals are left out
/// (they are regions of x and y).
pub fn render_side(problem: &Problem, plan: Option<&Trajectory>) -> String {
    let turn = Iso3::rotation(mopl_core::Vec3::new(-std::f64::consts::FRAC_PI_2, 0.0, 0.0));
    draw(problem, plan, Some(turn))
}

/// The top view of the world turned by `turn` (none: the top view itself).
fn draw(problem: &Problem, plan: Option<&Trajectory>, turn: Option<Iso3>) -> String {
    let side = turn.is_some();
    let turn = turn.unwrap_or_else(Iso3::identity);
    let obstacles: Vec<(String, Footprint)> = problem
        .world
        .obstacles()
        .map(|(n, p, s)| (n.to_owned(), Footprint::of(s, &(turn * p))))
        .collect();
    let object_at = |poses: &[mopl_core::ObjectPose]| -> Vec<Footprint> {
        problem
            .objects
            .iter()
            .zip(poses)
            .map(|(o, p)| Footprint::of(&o.shape, &(turn * p.isometry())))
            .collect()
    };
    let starts = object_at(&problem.start.objects);
    let ends = plan
        .and_then(Trajectory::end)
        .map(|c| object_at(&c.objects))
        .unwrap_or_default();
    let goals: Vec<Footprint> = if side {
        Vec::new()
    } else {
        (0..problem.objects.len())
            .filter_map(|i| goal_footprint(problem, i))
            .collect()
    };
    let mut link_poses = vec![Iso3::identity(); problem.robot.links().len()];
    problem
        .robot
        .link_poses(&problem.start.robot, &mut link_poses);
    let robot_start: Vec<Footprint> = problem
        .robot
        .links()
        .iter()
        .zip(&link_poses)
        .flat_map(|(l, lp)| {
            l.shapes
                .iter()
                .map(move |(p, s)| Footprint::of(s, &(turn * lp * p)))
        })
        .collect();
    let paths = plan
        .map(|p| tool_paths(problem, p, &turn))
        .unwrap_or_default();
    // From the side a support is its x range at the height of the centres it holds.
    let supports: Vec<Footprint> = problem
        .supports
        .iter()
        .map(|s| {
            let (y0, y1) = if side {
                (s.z - 0.004, s.z + 0.004)
            } else {
                s.y
            };
            Footprint::Polygon(vec![(s.x.0, y0), (s.x.1, y0), (s.x.1, y1), (s.x.0, y1)])
        })
        .collect();

    // The view holds everything drawn.
    let mut b = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    let mut grow = |(x0, y0, x1, y1): (f64, f64, f64, f64)| {
        b = (b.0.min(x0), b.1.min(y0), b.2.max(x1), b.3.max(y1));
    };
    let all_fp = supports
        .iter()
        .chain(obstacles.iter().map(|(_, f)| f))
        .chain(&starts)
        .chain(&ends)
        .chain(&goals)
        .chain(&robot_start);
    all_fp.for_each(|f| grow(f.bounds()));
    paths
        .iter()
        .flat_map(|(_, p)| p)
        .for_each(|&(x, y)| grow((x, y, x, y)));
    if !(b.0.is_finite() && b.1.is_finite() && b.2 > b.0 && b.3 > b.1) {
        b = (-1.0, -1.0, 1.0, 1.0);
    }
    let (w, h) = (b.2 - b.0, b.3 - b.1);
    let view = View {
        min_x: b.0,
        max_y: b.3,
        scale: CANVAS / w.max(h),
    };
    let (draw_w, draw_h) = (w * view.scale, h * view.scale);
    let width = draw_w + 2.0 * PAD + LEGEND_W;
    let height = (draw_h + 2.0 * PAD + 56.0).max(300.0);

    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<title>{}</title>", escape(&problem.name));
    s.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    for f in &supports {
        s += &view.footprint(f, "fill=\"#f4f4f4\" stroke=\"#b0b0b0\" stroke-width=\"1\"");
    }
    for (name, f) in &obstacles {
        s += &view.footprint(f, &format!("fill=\"{OBSTACLE}\" fill-opacity=\"0.8\""));
        let _ = writeln!(s, "<!-- obstacle {} -->", escape(name).replace("--", "- -"));
    }
    for f in &starts {
        s += &view.footprint(
            f,
            &format!("fill=\"{OBJECT}\" fill-opacity=\"0.25\" stroke=\"none\""),
        );
    }
    for f in &ends {
        s += &view.footprint(
            f,
            &format!("fill=\"{OBJECT}\" stroke=\"#7a5200\" stroke-width=\"1\""),
        );
    }
    for f in &robot_start {
        s += &view.footprint(
            f,
            &format!("fill=\"{ROBOT}\" fill-opacity=\"0.3\" stroke=\"{ROBOT}\""),
        );
    }
    // Goals over the objects, so a goal that is reached still shows.
    for f in &goals {
        s += &view.footprint(
            f,
            &format!(
                "fill=\"none\" stroke=\"{GOAL}\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\""
            ),
        );
    }
    // One <path> per segment: the test and readers count on it. Transits first, so a transit
    // that retraces a push does not hide it.
    let (transits, contacts): (Vec<_>, Vec<_>) =
        paths.iter().partition(|(c, _)| c.object.is_none());
    for (contact, pts) in transits.into_iter().chain(contacts) {
        let colour = if contact.object.is_none() {
            TRANSIT
        } else {
            TRANSPORT
        };
        let d: Vec<String> = pts.iter().map(|&p| view.point(p)).collect();
        let _ = writeln!(
            s,
            "<path d=\"M{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" \
             stroke-linejoin=\"round\"/>",
            d.join(" L")
        );
    }
    if let Some(plan) = plan {
        let robot = &*problem.robot;
        let vertices = plan
            .start()
            .into_iter()
            .chain(plan.segments.iter().flat_map(|s| &s.waypoints[1..]));
        for c in vertices {
            let t = turn * robot.tool_pose(&c.robot).translation.vector;
            let _ = writeln!(
                s,
                "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"2.5\" fill=\"black\"/>",
                view.x(t.x),
                view.y(t.y)
            );
        }
    }
    legend(&mut s, &view, draw_w, draw_h, w.max(h));
    // A caption as under Fig. 7 of the paper, a line under the scale bar so that a narrow
    // drawing does not put one over the other.
    let seen = if side { " (seen from the side)" } else { "" };
    let caption = match plan {
        Some(p) => format!(
            "{}{seen}: {} path vertices, tool path {:.2} m",
            problem.name,
            p.vertex_count(),
            p.tool_length(&*problem.robot, problem.resolution)
        ),
        None => format!("{}{seen}: no plan", problem.name),
    };
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
        PAD + draw_w,
        draw_h + PAD + 45.0,
        escape(&caption)
    );
    s.push_str("</svg>\n");
    s
}

/// The legend to the right of the drawing and a scale bar under it.
fn legend(s: &mut String, view: &View, draw_w: f64, draw_h: f64, span: f64) {
    enum Symbol {
        Line(&'static str),
        Dot,
        Square(String),
    }
    let entries = [
        (Symbol::Line(TRANSIT), "transit"),
        (Symbol::Line(TRANSPORT), "transport (an object moves)"),
        (Symbol::Dot, "path vertex"),
        (Symbol::Square(format!("fill=\"{OBSTACLE}\"")), "obstacle"),
        (
            Symbol::Square(format!("fill=\"{OBJECT}\" fill-opacity=\"0.25\"")),
            "object at start",
        ),
        (
            Symbol::Square(format!("fill=\"{OBJECT}\" stroke=\"#7a5200\"")),
            "object at end",
        ),
        (
            Symbol::Square(format!(
                "fill=\"none\" stroke=\"{GOAL}\" stroke-dasharray=\"5 3\""
            )),
            "object goal",
        ),
        (
            Symbol::Square(format!("fill=\"{ROBOT}\" fill-opacity=\"0.3\"")),
            "robot at start",
        ),
        (
            Symbol::Square("fill=\"#f4f4f4\" stroke=\"#b0b0b0\"".into()),
            "support",
        ),
    ];
    let x = draw_w + 2.0 * PAD;
    for (k, (symbol, label)) in entries.iter().enumerate() {
        let y = PAD + 10.0 + 22.0 * k as f64;
        let _ = match symbol {
            Symbol::Line(colour) => writeln!(
                s,
                "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" \
                 stroke=\"{colour}\" stroke-width=\"2\"/>",
                x + 24.0
            ),
            Symbol::Dot => writeln!(
                s,
                "<circle cx=\"{:.1}\" cy=\"{y:.1}\" r=\"2.5\" fill=\"black\"/>",
                x + 12.0
            ),
            Symbol::Square(style) => writeln!(
                s,
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"14\" height=\"14\" {style}/>",
                x + 5.0,
                y - 7.0
            ),
        };
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\">{label}</text>",
            x + 34.0,
            y + 4.0
        );
    }
    let len = scale_bar_length(span);
    let (x0, y0) = (PAD, draw_h + PAD + 25.0);
    let x1 = x0 + len * view.scale;
    let _ = writeln!(
        s,
        "<line x1=\"{x0:.1}\" y1=\"{y0:.1}\" x2=\"{x1:.1}\" y2=\"{y0:.1}\" \
         stroke=\"black\" stroke-width=\"2\"/>\n<text x=\"{:.1}\" y=\"{:.1}\">{len} m</text>",
        x1 + 6.0,
        y0 + 4.0
    );
}

#[cfg(test)]
mod tests;
