//! The 3-D player: one self-contained HTML page that shows a scenario's scene and plays a plan.
//!
//! The page holds its data as JSON (each mesh once, then per frame only the poses of the bodies
//! that move) and the project's own JavaScript (`player.js`, canvas 2-D, no library), so it
//! needs nothing but a browser: no network, no files beside it.

use mopl_core::{Config, Contact, Iso3, Problem, Shape, Trajectory};
use serde::Serialize;

use super::svg::escape;

/// The page's markup and style, with `{{TITLE}}`, `{{DATA}}` and `{{SCRIPT}}` to fill.
const TEMPLATE: &str = include_str!("player.html");
/// The player itself.
const SCRIPT: &str = include_str!("player.js");

/// Frames are this far apart along the motion: the most any point of the robot moves (m).
const STEP: f64 = 0.02;
/// Playback speed at 1×: metres of the robot's largest displacement per second.
const SPEED: f64 = 0.25;
/// Most frames a page holds; longer plans are sampled more coarsely.
const MAX_FRAMES: usize = 4000;
/// Segments around the axis of round shapes.
const ROUND: u32 = 20;

/// A triangle mesh, stored once: vertices (x, y, z flat) and triangles (index triples, flat).
#[derive(Serialize)]
pub(crate) struct Mesh {
    pub(crate) v: Vec<f64>,
    pub(crate) f: Vec<u32>,
}

/// A body drawn: a mesh, a colour, and either a fixed pose or a track (its pose per frame).
#[derive(Serialize)]
pub(crate) struct Body {
    pub(crate) name: String,
    pub(crate) kind: &'static str,
    pub(crate) mesh: usize,
    pub(crate) color: &'static str,
    /// Fixed bodies: x, y, z, qx, qy, qz, qw.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) pose: Option<[f64; 7]>,
    /// Moving bodies: the index of their pose within each frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) track: Option<usize>,
}

/// A support region of object centres: x and y ranges at height z.
#[derive(Serialize)]
pub(crate) struct Region {
    pub(crate) name: String,
    pub(crate) x: [f64; 2],
    pub(crate) y: [f64; 2],
    pub(crate) z: f64,
}

/// What a segment of the plan is, for the label and the path's colour.
#[derive(Serialize)]
pub(crate) struct SegmentInfo {
    pub(crate) primitive: String,
    pub(crate) kind: &'static str,
    pub(crate) contact: String,
}

/// The frames: time (s at 1×), segment, the tracked bodies' poses (7 numbers each, flat), the
/// tool's position (flat) and the robot's joint values (one per joint, flat).
#[derive(Serialize, Default)]
pub(crate) struct Frames {
    pub(crate) t: Vec<f64>,
    pub(crate) segment: Vec<usize>,
    pub(crate) poses: Vec<f64>,
    pub(crate) tool: Vec<f64>,
    pub(crate) q: Vec<f64>,
}

/// A joint of the robot, for the readout of its values.
#[derive(Serialize)]
pub(crate) struct Joint {
    pub(crate) name: String,
    /// Its values are angles (rad; the page shows degrees too).
    pub(crate) turns: bool,
}

/// Everything the page shows.
#[derive(Serialize)]
pub(crate) struct Data {
    pub(crate) title: String,
    pub(crate) meshes: Vec<Mesh>,
    pub(crate) bodies: Vec<Body>,
    pub(crate) tracks: usize,
    pub(crate) supports: Vec<Region>,
    pub(crate) segments: Vec<SegmentInfo>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) frames: Frames,
}

const OBSTACLE: &str = "#9a9a9a";
const OBJECT: &str = "#e69b00";
const ROBOT: &str = "#5b8fd9";

/// Rounds to 0.1 mm (and 1e-4 in quaternions): plenty for a picture, and short in the file.
fn r4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

fn pose7(iso: &Iso3) -> [f64; 7] {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w].map(r4)
}

/// The meshes of `shapes` placed in one body's frame, as one mesh.
fn mesh(shapes: &[(Iso3, Shape)]) -> Mesh {
    let mut m = Mesh {
        v: Vec::new(),
        f: Vec::new(),
    };
    for (at, shape) in shapes {
        let (points, triangles) = shape.to_trimesh(ROUND);
        let base = (m.v.len() / 3) as u32;
        for p in &points {
            let w = at * mopl_core::Point3::new(p[0], p[1], p[2]);
            m.v.extend([w.x, w.y, w.z].map(r4));
        }
        m.f.extend(triangles.iter().flatten().map(|i| base + i));
    }
    m
}

/// The contact in words: its kind's name and the object's (`free`, `push package3`).
fn describe(problem: &Problem, contact: &Contact) -> String {
    let names: Vec<String> = problem.objects.iter().map(|o| o.name.clone()).collect();
    contact.describe(&problem.contact_kinds, &names).to_string()
}

/// The configurations shown, with their time and segment: each segment's waypoints joined by
/// steps of at most `step` (the robot's largest displacement).
fn sample(plan: &Trajectory, problem: &Problem, step: f64) -> Vec<(f64, usize, Config)> {
    let robot = &problem.robot;
    let mut out: Vec<(f64, usize, Config)> = Vec::new();
    let mut t = 0.0;
    for (i, segment) in plan.segments.iter().enumerate() {
        for w in segment.waypoints.windows(2) {
            let d = robot.max_displacement(&w[0].robot, &w[1].robot);
            let n = ((d / step).ceil() as usize).max(1);
            // Each waypoint after the first ends the step before it.
            let first = usize::from(!out.is_empty());
            for s in first..=n {
                let f = s as f64 / n as f64;
                out.push((t + d * f / SPEED, i, w[0].lerp(&w[1], f)));
            }
            t += d / SPEED;
        }
    }
    out
}

/// The player page for `problem` and, when there is one, `plan`; `title` heads it.
pub fn render(problem: &Problem, plan: Option<&Trajectory>, title: &str) -> String {
    let data = scene(problem, plan, title);
    // Inside a script element only "</" could end it early.
    let json = serde_json::to_string(&data)
        .expect("the player's data are plain numbers and strings")
        .replace("</", "<\\/");
    TEMPLATE
        .replace("{{TITLE}}", &escape(title))
        .replace("{{SCRIPT}}", SCRIPT)
        .replace("{{DATA}}", &json)
}

/// What the player shows of `problem` and `plan`: the meshes once, the bodies, and the frames.
pub(crate) fn scene(problem: &Problem, plan: Option<&Trajectory>, title: &str) -> Data {
    let robot = &problem.robot;
    let mut meshes = Vec::new();
    let mut bodies = Vec::new();
    for (name, at, shape) in problem.world.obstacles() {
        meshes.push(mesh(&[(Iso3::identity(), shape.clone())]));
        bodies.push(Body {
            name: name.into(),
            kind: "obstacle",
            mesh: meshes.len() - 1,
            color: OBSTACLE,
            pose: Some(pose7(at)),
            track: None,
        });
    }
    // Tracked: the links that have shapes, then the objects.
    let links: Vec<usize> = (0..robot.links().len())
        .filter(|&l| !robot.links()[l].shapes.is_empty())
        .collect();
    for (track, &l) in links.iter().enumerate() {
        meshes.push(mesh(&robot.links()[l].shapes));
        bodies.push(Body {
            name: robot.links()[l].name.clone(),
            kind: "link",
            mesh: meshes.len() - 1,
            color: ROBOT,
            pose: None,
            track: Some(track),
        });
    }
    for (i, o) in problem.objects.iter().enumerate() {
        meshes.push(mesh(&[(Iso3::identity(), o.shape.clone())]));
        bodies.push(Body {
            name: o.name.clone(),
            kind: "object",
            mesh: meshes.len() - 1,
            color: OBJECT,
            pose: None,
            track: Some(links.len() + i),
        });
    }
    // Frames, at most MAX_FRAMES: the step grows for long plans, down to one frame per
    // waypoint, which a plan of more waypoints than that keeps.
    let shown = match plan.filter(|p| !p.segments.is_empty()) {
        Some(p) => {
            let pairs: usize = p
                .segments
                .iter()
                .map(|s| s.waypoints.len().saturating_sub(1))
                .sum();
            let mut step = if pairs >= MAX_FRAMES {
                f64::INFINITY
            } else {
                STEP
            };
            loop {
                let s = sample(p, problem, step);
                if s.len() <= MAX_FRAMES || step.is_infinite() {
                    break s;
                }
                step *= s.len() as f64 / MAX_FRAMES as f64 * 1.05;
            }
        }
        None => vec![(0.0, 0, problem.start.clone())],
    };
    let mut frames = Frames::default();
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    for (t, segment, config) in &shown {
        robot.link_poses(&config.robot, &mut poses);
        frames.t.push((t * 1e3).round() / 1e3);
        frames.segment.push(*segment);
        for &l in &links {
            frames.poses.extend(pose7(&poses[l]));
        }
        for o in &config.objects {
            frames.poses.extend(pose7(&o.isometry()));
        }
        let tool = robot.tool_pose(&config.robot).translation.vector;
        frames.tool.extend([tool.x, tool.y, tool.z].map(r4));
        frames.q.extend(config.robot.iter().map(|&v| r4(v)));
    }
    // Joints the robot does not name go by their index, as messages call them.
    let joints = (0..robot.dof())
        .map(|i| Joint {
            name: robot
                .joint_name(i)
                .map_or_else(|| format!("joint {i}"), str::to_owned),
            turns: robot.joint_turns(i),
        })
        .collect();
    let segments = plan.map_or_else(Vec::new, |p| {
        p.segments
            .iter()
            .map(|s| SegmentInfo {
                primitive: s.primitive.clone(),
                // An object moving or not decides the path's colour.
                kind: match problem.contact_kinds.get(s.contact.kind) {
                    Some(k) if k.moves_object() => "transport",
                    _ => "transit",
                },
                contact: describe(problem, &s.contact),
            })
            .collect()
    });
    Data {
        title: title.into(),
        meshes,
        bodies,
        tracks: links.len() + problem.objects.len(),
        supports: problem
            .supports
            .iter()
            .map(|s| Region {
                name: s.name.clone(),
                x: [s.x.0, s.x.1],
                y: [s.y.0, s.y.1],
                z: s.z,
            })
            .collect(),
        segments,
        joints,
        frames,
    }
}

#[cfg(test)]
mod tests {
    use crate::{Registry, load};
    use mopl_core::{Segment, Trajectory};
    use serde_json::Value;

    use super::*;

    fn problem(name: &str) -> Problem {
        load(name)
            .and_then(|s| s.build(&Registry::with_defaults()))
            .expect("a bundled scenario")
            .problem
    }

    /// The page's data, parsed back.
    fn data(page: &str) -> Value {
        let open = "<script type=\"application/json\" id=\"mopl-data\">";
        let at = page.find(open).expect("the data element") + open.len();
        let end = at + page[at..].find("</script>").expect("its end");
        serde_json::from_str(&page[at..end].replace("<\\/", "</")).expect("JSON")
    }

    /// A transit from the start to `q` and back, `n` times.
    fn back_and_forth(problem: &Problem, q: Vec<f64>, n: usize) -> Trajectory {
        let a = problem.start.clone();
        let b = Config {
            robot: q,
            objects: a.objects.clone(),
        };
        let segments = (0..n)
            .map(|i| {
                let (from, to) = if i % 2 == 0 { (&a, &b) } else { (&b, &a) };
                Segment::line("transit", Contact::FREE, from.clone(), to.clone())
            })
            .collect();
        Trajectory { segments }
    }

    fn numbers(v: &Value) -> Vec<f64> {
        v.as_array()
            .expect("an array")
            .iter()
            .map(|x| x.as_f64().expect("a number"))
            .collect()
    }

    #[test]
    fn the_page_refers_to_nothing_outside_itself() {
        let page = render(&problem("kuka_table"), None, "kuka_table <test> & more");
        for outside in [
            "http:", "https:", "<link", " src=", "url(", "@import", "//cdn",
        ] {
            assert!(!page.contains(outside), "the page holds `{outside}`");
        }
        assert!(page.contains("<title>kuka_table &lt;test&gt; &amp; more</title>"));
        assert_eq!(page.matches("<script").count(), 3, "errors, data, player");
    }

    #[test]
    fn meshes_are_stored_once_and_frames_hold_only_poses() {
        let p = problem("kuka_table");
        let mut q = p.start.robot.clone();
        q[1] += 0.5;
        q[3] -= 0.4;
        let plan = back_and_forth(&p, q.clone(), 3);
        let d = data(&render(&p, Some(&plan), "t"));
        let bodies = d["bodies"].as_array().expect("bodies");
        let links = p.robot.links().iter().filter(|l| !l.shapes.is_empty());
        assert_eq!(d["tracks"], links.count() + p.objects.len());
        assert_eq!(d["meshes"].as_array().expect("meshes").len(), bodies.len());
        let frames = &d["frames"];
        let t = numbers(&frames["t"]);
        let tracks = d["tracks"].as_u64().expect("a count") as usize;
        assert_eq!(numbers(&frames["poses"]).len(), t.len() * tracks * 7);
        assert_eq!(numbers(&frames["tool"]).len(), t.len() * 3);
        assert!(t.windows(2).all(|w| w[0] <= w[1]), "time runs forward");
        let segment = numbers(&frames["segment"]);
        assert_eq!(segment.first(), Some(&0.0));
        assert_eq!(segment.last(), Some(&2.0));
        // The first and last frames are the plan's ends.
        let tool = numbers(&frames["tool"]);
        let at = |q: &[f64]| p.robot.tool_pose(q).translation.vector;
        let (start, end) = (at(&p.start.robot), at(&q));
        for k in 0..3 {
            assert!((tool[k] - start[k]).abs() <= 1e-4);
            assert!((tool[tool.len() - 3 + k] - end[k]).abs() <= 1e-4);
        }
        // Fixed bodies have a pose, moving ones a track.
        for b in bodies {
            assert!(b["pose"].is_null() != b["track"].is_null(), "{b}");
        }
        // The joints by their URDF names, and their values at every frame, ending at the
        // plan's end.
        let joints: Vec<&str> = d["joints"]
            .as_array()
            .expect("joints")
            .iter()
            .map(|j| j["name"].as_str().expect("a name"))
            .collect();
        assert_eq!(joints, ["a1", "a2", "a3", "a4", "a5", "a6", "a7"]);
        assert_eq!(d["joints"][0]["turns"], true);
        let values = numbers(&frames["q"]);
        assert_eq!(values.len(), t.len() * 7);
        for (v, w) in values[values.len() - 7..].iter().zip(&q) {
            assert!((v - w).abs() <= 1e-4);
        }
    }

    #[test]
    fn long_plans_are_sampled_within_the_frame_cap() {
        let p = problem("kuka_table");
        let q: Vec<f64> = p.robot.limits().iter().map(|l| l.max.min(2.0)).collect();
        let plan = back_and_forth(&p, q, 60);
        let d = data(&render(&p, Some(&plan), "t"));
        let n = numbers(&d["frames"]["t"]).len();
        assert!((2..=MAX_FRAMES).contains(&n), "{n} frames");
    }

    #[test]
    fn a_plan_of_more_waypoints_than_frames_keeps_one_frame_per_waypoint() {
        let p = problem("kuka_table");
        let mut q = p.start.robot.clone();
        q[0] += 0.01;
        let plan = back_and_forth(&p, q, MAX_FRAMES + 10);
        let d = data(&render(&p, Some(&plan), "t"));
        assert_eq!(numbers(&d["frames"]["t"]).len(), MAX_FRAMES + 11);
        let empty = Trajectory { segments: vec![] };
        let d = data(&render(&p, Some(&empty), "t"));
        assert_eq!(numbers(&d["frames"]["t"]), vec![0.0]);
    }

    #[test]
    fn a_scene_without_a_plan_is_one_frame_at_the_start() {
        let p = problem("mobile_blocked");
        let d = data(&render(&p, None, "t"));
        assert_eq!(numbers(&d["frames"]["t"]), vec![0.0]);
        assert_eq!(d["segments"].as_array().map(Vec::len), Some(0));
        assert_eq!(
            d["supports"].as_array().map(Vec::len),
            Some(p.supports.len())
        );
    }
}
