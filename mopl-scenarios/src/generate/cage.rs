//! The sphere-cage families: the bundled `iiwa_cage` and `panda_cage` varied as a user would
//! vary them (the spheres moved and resized a little, the start and goal configurations
//! elsewhere near the bundled ones, the task mirrored or run the other way), so that planner
//! settings are chosen on narrow passages like the bundled one rather than on it alone.

use mopl_core::Severity;
use rand::{RngExt as _, SeedableRng};

use crate::bundled;
use crate::registry::Registry;
use crate::spec::{CoordGoalSpec, ShapeSpec};

/// The bundled scenarios that have a cage family.
pub const CAGE_FAMILIES: [&str; 2] = ["iiwa_cage", "panda_cage"];

/// How far each sphere's centre moves along each horizontal axis (m).
const SHIFT_XY: f64 = 0.03;
/// How far each layer of spheres moves up or down, all its spheres together (m): the passage
/// between the layers, about 0.15 m high for links about 0.14 m thick, is never narrower
/// than the bundled one's.
const SHIFT_Z: f64 = 0.02;
/// The range of the radii (m): never larger than the bundled 0.2, which would seal the
/// passage for the thicker links.
const RADII: (f64, f64) = (0.19, 0.2);
/// How far each joint of the start and of the goal moves from the bundled value (rad).
const JOINT_SPREAD: f64 = 0.25;
/// Draws before giving up on a seed whose instances all collide.
const DRAWS: usize = 200;

/// A sphere of the cage.
struct Sphere {
    name: String,
    centre: [f64; 3],
    radius: f64,
}

/// The text of instance `seed` of `family`'s cage family, checked: its start and goal are free
/// and within limits (`mopl check` finds no error). Instance 0 is the bundled scenario itself.
pub fn cage(family: &str, seed: u64, registry: &Registry) -> Result<String, String> {
    if !CAGE_FAMILIES.contains(&family) {
        return Err(format!(
            "`{family}` has no cage family; expected one of {}",
            CAGE_FAMILIES.join(", ")
        ));
    }
    let base = bundled::get(family).expect("a bundled cage");
    if seed == 0 {
        return Ok(base.to_owned());
    }
    let scenario = crate::load(family).map_err(|e| e.to_string())?;
    let spec = scenario.spec();
    let spheres: Vec<Sphere> = spec
        .obstacles
        .iter()
        .map(|o| Sphere {
            name: o.name.clone(),
            centre: [o.position.0, o.position.1, o.position.2],
            radius: match o.shape {
                ShapeSpec::Sphere { radius } => radius,
                _ => unreachable!("a cage is made of spheres"),
            },
        })
        .collect();
    let start = spec.start.clone();
    let goal: Vec<f64> = spec
        .goal
        .iter()
        .map(|g| match g {
            CoordGoalSpec::Fixed(v) => *v,
            _ => unreachable!("a cage's goal fixes every joint"),
        })
        .collect();
    let limits = scenario
        .build_problem(registry)
        .map_err(|e| e.to_string())?
        .robot
        .limits()
        .to_vec();
    let mut rng = mopl_core::Rng::seed_from_u64(seed);
    for _ in 0..DRAWS {
        // Mirroring in y maps the arm's configuration q to (−q1, q2, −q3, q4, …): the turning
        // joints about vertical-in-zero axes change sign.
        let mirror = rng.random_bool(0.5);
        let reverse = rng.random_bool(0.5);
        let lift = rng.random_range(-SHIFT_Z..=SHIFT_Z);
        let cage: Vec<Sphere> = spheres
            .iter()
            .map(|s| {
                let [x, y, z] = s.centre;
                let y = if mirror { -y } else { y };
                // Both layers move together, so the gap between them keeps its height.
                Sphere {
                    name: s.name.clone(),
                    centre: [
                        x + rng.random_range(-SHIFT_XY..=SHIFT_XY),
                        y + rng.random_range(-SHIFT_XY..=SHIFT_XY),
                        z + lift,
                    ],
                    radius: rng.random_range(RADII.0..=RADII.1),
                }
            })
            .collect();
        let mut draw = |q: &[f64]| -> Vec<f64> {
            q.iter()
                .zip(&limits)
                .enumerate()
                .map(|(i, (&v, l))| {
                    let v = if mirror && i % 2 == 0 { -v } else { v };
                    (v + rng.random_range(-JOINT_SPREAD..=JOINT_SPREAD)).clamp(l.min, l.max)
                })
                .collect()
        };
        let (mut a, mut b) = (draw(&start), draw(&goal));
        if reverse {
            std::mem::swap(&mut a, &mut b);
        }
        let text = instance(base, family, seed, &cage, &a, &b, mirror, reverse);
        let origin = format!("{family}_{seed}.ron");
        let Ok(s) = crate::load_str(&text, &origin, None) else {
            continue;
        };
        // A start in collision fails the build; a goal in collision is a check's error.
        let Ok(built) = s.build(registry) else {
            continue;
        };
        if s.check(&built)
            .iter()
            .all(|f| f.finding.severity != Severity::Error)
        {
            return Ok(text);
        }
    }
    Err(format!(
        "no instance of the {family} family with seed {seed} has a free start and goal in {DRAWS} draws"
    ))
}

/// The bundled text with the cage, start and goal replaced.
#[allow(clippy::too_many_arguments)]
fn instance(
    base: &str,
    family: &str,
    seed: u64,
    cage: &[Sphere],
    start: &[f64],
    goal: &[f64],
    mirror: bool,
    reverse: bool,
) -> String {
    let mut out = format!(
        "// Generated: instance {seed} of the {family} family (`mopl generate {family} --seed {seed}`):\n\
         // {}{}; each sphere moved up to {SHIFT_XY} m across, the cage up to {SHIFT_Z} m up\n\
         // or down, radii {}–{} m, start and goal joints within {JOINT_SPREAD} rad of the bundled ones.\n",
        if mirror {
            "mirrored in y"
        } else {
            "not mirrored"
        },
        if reverse {
            ", run from goal to start"
        } else {
            ""
        },
        RADII.0,
        RADII.1,
    );
    let list = |q: &[f64]| {
        q.iter()
            .map(|v| format!("{:.4}", v))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let fixed = |q: &[f64]| {
        q.iter()
            .map(|v| format!("Fixed({:.4})", v))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut in_obstacles = false;
    for line in base.lines() {
        let t = line.trim_start();
        if t.starts_with("name: \"") && line.starts_with("    name") {
            out += &format!("    name: \"{family}_{seed}\",\n");
        } else if t.starts_with("description: ") && line.starts_with("    description") {
            out += &format!(
                "    description: \"Instance {seed} of the {family} family, made by `mopl generate`\",\n"
            );
        } else if t.starts_with("obstacles: [") {
            in_obstacles = true;
            out += "    obstacles: [\n";
            for s in cage {
                out += &format!(
                    "        (name: \"{}\", shape: Sphere(radius: {:.4}), position: ({:.4}, {:.4}, {:.4})),\n",
                    s.name, s.radius, s.centre[0], s.centre[1], s.centre[2]
                );
            }
        } else if in_obstacles {
            if t.starts_with("],") {
                in_obstacles = false;
                out += "    ],\n";
            }
        } else if t.starts_with("start: [") {
            out += &format!("    start: [{}],\n", list(start));
        } else if t.starts_with("goal: [") {
            out += &format!("    goal: [{}],\n", fixed(goal));
        } else {
            out += line;
            out += "\n";
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instances_are_checked_free_reproducible_and_differ() {
        let r = Registry::with_defaults();
        for family in CAGE_FAMILIES {
            let a = cage(family, 1, &r).unwrap();
            assert_eq!(a, cage(family, 1, &r).unwrap(), "a seed makes one instance");
            let b = cage(family, 2, &r).unwrap();
            assert_ne!(a, b);
            let s = crate::load_str(&a, "a.ron", None).unwrap();
            let built = s.build(&r).unwrap();
            assert!(s.check(&built).is_empty(), "{family} 1");
            assert_eq!(s.spec().obstacles.len(), 14);
            assert_eq!(cage(family, 0, &r).unwrap(), bundled::get(family).unwrap());
        }
    }

    #[test]
    fn other_scenarios_have_no_cage_family() {
        let e = cage("kuka_table", 1, &Registry::with_defaults()).unwrap_err();
        assert!(e.contains("iiwa_cage, panda_cage"), "{e}");
    }
}
