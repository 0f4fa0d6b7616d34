//! Scenario generators: MOBILE BLOCKED with 1 to 8 movable objects, for studying how planning
//! scales with the number of objects (the MOPL paper's stated limitation), and the sphere-cage
//! families of narrow passages (`cage`).

use std::ops::RangeInclusive;

use crate::bundled;

mod cage;
pub use cage::{CAGE_FAMILIES, cage};

/// The object counts [`mobile_blocked`] can make.
pub const MOBILE_BLOCKED_OBJECTS: RangeInclusive<usize> = 1..=8;

/// One package of the generated scenes.
struct Package {
    name: &'static str,
    start: (f64, f64),
    /// The goal position, for the package to rearrange; the others may end anywhere.
    goal: Option<(f64, f64)>,
    /// Why it stands there, written into the file.
    why: &'static str,
}

/// The packages in the order scenes take them: a scene of n objects has the first n. The first
/// four are the bundled `mobile_blocked`'s, the rest stand in the other ways through the walls
/// and boxes, so that each added object is one more that may have to be pushed aside.
const PACKAGES: [Package; 8] = [
    Package {
        name: "package3",
        start: (-1.5, -1.5),
        goal: Some((-0.9, -0.9)),
        why: "the package to rearrange: into the pocket between the two square boxes",
    },
    Package {
        name: "package4",
        start: (1.2, 1.9),
        goal: None,
        why: "blocks the corridor north of box_northeast, next to the robot's start",
    },
    Package {
        name: "package1",
        start: (-2.0, 0.3),
        goal: None,
        why: "in the corridor west of box_west",
    },
    Package {
        name: "package2",
        start: (0.8, -0.1),
        goal: None,
        why: "in the gap between box_south and box_northeast",
    },
    Package {
        name: "package5",
        start: (1.5, -2.0),
        goal: None,
        why: "in the corridor south of everything, east of box_south",
    },
    Package {
        name: "package6",
        start: (0.0, 1.0),
        goal: None,
        why: "north of the centre, in the way from the north corridor to the goal",
    },
    Package {
        name: "package7",
        start: (-1.0, 1.5),
        goal: None,
        why: "north of box_west, in the way to the west corridor",
    },
    Package {
        name: "package8",
        start: (-2.0, -0.9),
        goal: None,
        why: "in the west corridor, south of package1",
    },
];

/// The text of a MOBILE BLOCKED scenario with `objects` packages: the bundled file's walls,
/// boxes, robot and settings, with the first `objects` packages of this module's list (the bundled
/// scene is the one with 4). Its name is `mobile_blocked_n<objects>`.
pub fn mobile_blocked(objects: usize) -> Result<String, String> {
    if !MOBILE_BLOCKED_OBJECTS.contains(&objects) {
        return Err(format!(
            "mobile_blocked scenes have {} to {} objects, not {objects}",
            MOBILE_BLOCKED_OBJECTS.start(),
            MOBILE_BLOCKED_OBJECTS.end()
        ));
    }
    let base = bundled::get("mobile_blocked").expect("bundled");
    let open = "    objects: [\n";
    let start = base.find(open).expect("the objects list") + open.len();
    let end = start + base[start..].find("    ],\n").expect("its end");
    let mut chosen: Vec<&Package> = PACKAGES[..objects].iter().collect();
    chosen.sort_by_key(|p| p.name);
    let mut list = String::new();
    for p in chosen {
        let goal = p
            .goal
            .map_or("Free".to_owned(), |(x, y)| format!("At({x:?}, {y:?}, 0.5)"));
        list += &format!(
            "        // {}.\n        (name: \"{}\", shape: Cylinder(radius: 0.2, half_height: 0.25), start: ({:?}, {:?}, 0.5), goal: {goal}),\n",
            p.why, p.name, p.start.0, p.start.1
        );
    }
    let text = format!("{}{list}{}", &base[..start], &base[end..]);
    let name_line = "    name: \"mobile_blocked\",\n";
    let descr = format!(
        "    name: \"mobile_blocked_n{objects}\",\n    description: \"MOBILE BLOCKED with {objects} movable object{}, made by `mopl generate mobile_blocked --objects {objects}` for the scaling study\",\n",
        if objects == 1 { "" } else { "s" }
    );
    let text = text.replacen(name_line, "", 1);
    let d0 = text.find("    description: ").expect("a description");
    let d1 = d0 + text[d0..].find('\n').expect("its end") + 1;
    Ok(format!(
        "// Generated: MOBILE BLOCKED with {objects} object(s) (mopl generate). The rest of the\n// file is mobile_blocked.ron's; its comments explain the format.\n{}{descr}{}",
        &text[..d0],
        &text[d1..]
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_objects_are_the_bundled_scene() {
        let g = crate::load_str(&mobile_blocked(4).unwrap(), "g.ron", None).unwrap();
        let b = crate::load("mobile_blocked").unwrap();
        let (g, b) = (g.spec(), b.spec());
        assert_eq!(g.objects.len(), 4);
        for (x, y) in g.objects.iter().zip(&b.objects) {
            assert_eq!((&x.name, x.start), (&y.name, y.start));
        }
        assert_eq!(g.obstacles.len(), b.obstacles.len());
        assert_eq!(g.name, "mobile_blocked_n4");
    }

    #[test]
    fn counts_outside_the_range_are_refused() {
        assert!(mobile_blocked(0).unwrap_err().contains("1 to 8"));
        assert!(mobile_blocked(9).is_err());
    }
}
