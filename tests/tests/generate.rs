//! The scaling study's scenes (`mopl_scenarios::generate::mobile_blocked`): every object count
//! gives a valid scenario — it builds, so its start is collision-free and its goal lies on a
//! support — whose goal is free of the walls and boxes, and the smallest and largest scenes
//! solve with plans the validator accepts. The cage families' instances solve and validate too.

use mopl_scenarios::Registry;
use mopl_scenarios::generate::{CAGE_FAMILIES, MOBILE_BLOCKED_OBJECTS, cage, mobile_blocked};
use mopl_tests::{build_str, solved_valid};

#[test]
fn every_object_count_gives_a_valid_scene() {
    for n in MOBILE_BLOCKED_OBJECTS {
        let text = mobile_blocked(n).unwrap();
        let b = build_str(&text, &format!("mobile_blocked_n{n}.ron"));
        let p = &b.problem;
        assert_eq!(p.objects.len(), n);
        // The package to rearrange can rest at its goal: no wall or box is there.
        let (i, g) = p
            .goal
            .objects
            .iter()
            .enumerate()
            .find(|(_, g)| g.coords[0].is_fixed())
            .expect("one package has a goal");
        let goal = g.project(&p.start.objects[i]);
        assert_eq!(
            p.world.object_obstacle_collision(i, &goal),
            None,
            "{n} objects"
        );
        // Each added package stands somewhere new.
        for (a, pa) in p.start.objects.iter().enumerate() {
            for pb in &p.start.objects[a + 1..] {
                assert!(pa.distance(pb) > 0.4, "{n} objects: packages overlap");
            }
        }
    }
}

#[test]
fn the_smallest_and_largest_scenes_solve_and_validate() {
    for n in [2, 8] {
        let b = build_str(
            &mobile_blocked(n).unwrap(),
            &format!("mobile_blocked_n{n}.ron"),
        );
        solved_valid(&b, 1, &format!("{n} objects"));
    }
}

#[test]
fn cage_instances_solve_with_their_settings_and_validate() {
    let registry = Registry::with_defaults();
    for family in CAGE_FAMILIES {
        let text = cage(family, 3, &registry).unwrap();
        let b = build_str(&text, &format!("{family}_3.ron"));
        assert_eq!(b.problem.robot.dof(), 7);
        solved_valid(&b, 1, family);
    }
}
