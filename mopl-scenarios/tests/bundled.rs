//! The bundled scenarios load by name and build with the default registry, and say what
//! the MOPL and RMR* papers and the original task files say they should.

use std::time::Duration;

use mopl_core::{CoordGoal, ObjectGoal};
use mopl_scenarios::{Registry, bundled, load, load_path};

#[test]
fn every_bundled_scenario_loads_and_builds() {
    let registry = Registry::with_defaults();
    let names: Vec<_> = bundled::names().collect();
    assert_eq!(
        names,
        [
            "mobile_blocked",
            "mobile_blocked_3",
            "kuka_table",
            "kuka_cabinet",
            "meka_cleanup",
            "rmr_cube_1",
            "rmr_cube_2",
            "rmr_cube_3",
            "rmr_cube_4",
            "rmr_cube_5",
            "rmr_cube_6",
            "rmr_cube_7",
            "ptr_cube_2",
            "panda_cage",
            "iiwa_cage",
        ]
    );
    for name in names {
        let s = load(name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            s.name(),
            name,
            "the file's name field matches its bundled name"
        );
        s.build(&registry).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn mobile_scenarios_say_what_scenarios_md_says() {
    let registry = Registry::with_defaults();
    for name in ["mobile_blocked", "mobile_blocked_3"] {
        let s = load(name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            s.name(),
            name,
            "the file's name field matches its bundled name"
        );
        assert_eq!(s.origin(), format!("{name}.ron"));
        assert!(s.base_dir().is_none());
        assert!(!s.description().is_empty());
        let b = s.build(&registry).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(b.timeout, Duration::from_secs(60));
        assert_eq!(b.problem.robot.dof(), 2);
        assert_eq!(b.problem.world.obstacle_count(), 7);
        assert_eq!(b.problem.resolution, 0.05);
        assert_eq!(b.problem.start.robot, [1.9, 1.9]);
        assert_eq!(b.problem.goal.robot, [CoordGoal::Fixed(0.0); 2]);
        assert_eq!(b.problem.goal.objects[2], ObjectGoal::at(-0.9, -0.9, 0.5));
        assert!(b.problem.primitive("transit").is_some());
        assert!(b.problem.primitive("push").is_some());
        assert_eq!(b.sampler.as_ref().map(|s| s.name()), Some("focus"));
        assert_eq!(b.metric.as_ref().map(|m| m.name()), Some("summed"));
        assert_eq!(b.index.as_ref().map(|i| i.name()), Some("bucketed"));
        assert_eq!(b.planner.name(), "mopl_rrt");
    }
}

/// KUKA TABLE and KUKA CABINET as the original task files give them: the 7-DoF arm at all zeros, three
/// cylinders on the front table, goals on the side table (inside the cabinet for the latter).
#[test]
fn kuka_scenarios_say_what_scenarios_md_says() {
    let registry = Registry::with_defaults();
    for (name, goal_y, timeout) in [("kuka_table", -0.5, 60), ("kuka_cabinet", -0.68, 180)] {
        let b = load(name).unwrap().build(&registry).unwrap();
        let p = &b.problem;
        assert_eq!(b.timeout, Duration::from_secs(timeout));
        assert_eq!(p.robot.dof(), 7);
        assert_eq!(p.start.robot, [0.0; 7]);
        assert_eq!(p.goal.robot, [CoordGoal::Fixed(0.0); 7]);
        assert!((p.resolution - 2f64.to_radians()).abs() < 1e-6);
        let starts: Vec<(f64, f64)> = p.start.objects.iter().map(|o| (o.x, o.y)).collect();
        assert_eq!(starts, [(0.6, 0.12), (0.61, 0.0), (0.45, -0.1)]);
        for (g, x) in p.goal.objects.iter().zip([0.18, 0.03, 0.33]) {
            assert_eq!(*g, ObjectGoal::at(x, goal_y, 0.481));
        }
        for prim in [
            "transit",
            "pickup",
            "transfer_rigid",
            "push_frontal",
            "push_interior",
            "push_exterior",
        ] {
            assert!(p.primitive(prim).is_some(), "{name} has {prim}");
        }
        assert!(p.sampling_box.is_some());
        assert_eq!(p.supports.len(), 2);
    }
}

#[test]
fn object_counts_and_goals() {
    let registry = Registry::with_defaults();
    let four = load("mobile_blocked").unwrap().build(&registry).unwrap();
    let three = load("mobile_blocked_3").unwrap().build(&registry).unwrap();
    assert_eq!(four.problem.objects.len(), 4);
    assert_eq!(three.problem.objects.len(), 3);
    for b in [&four, &three] {
        let free: Vec<bool> = b.problem.goal.objects.iter().map(|g| g.is_free()).collect();
        let mut expected = vec![true; b.problem.objects.len()];
        expected[2] = false;
        assert_eq!(free, expected);
    }
}

#[test]
fn a_scenario_file_loads_from_a_path() {
    let dir = std::env::temp_dir().join(format!("mopl-scenarios-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("copy.ron");
    std::fs::write(&path, bundled::get("mobile_blocked_3").unwrap()).unwrap();
    let s = load_path(&path).unwrap();
    assert_eq!(s.base_dir(), Some(dir.as_path()));
    assert_eq!(s.origin(), path.display().to_string());
    s.build(&Registry::with_defaults()).unwrap();
    let by_arg = load(path.to_str().unwrap()).unwrap();
    assert_eq!(by_arg.name(), "mobile_blocked_3");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cube_tasks_are_the_seven_of_the_rmr_star_paper() {
    // Table I of the RMR* paper (Schmitt et al., ICRA 2017): start, goal region, goal orientation.
    let tasks = [
        ("lower", "upper", false),
        ("lower", "upper", true),
        ("lower", "box", false),
        ("lower", "box", true),
        ("box", "upper", false),
        ("box", "upper", true),
        ("box", "box", true),
    ];
    let registry = Registry::with_defaults();
    for (k, (from, to, bottom_up)) in tasks.into_iter().enumerate() {
        let name = format!("rmr_cube_{}", k + 1);
        let b = load(&name).unwrap().build(&registry).unwrap();
        let p = &b.problem;
        let support = |n: &str| p.supports.iter().find(|s| s.name == n).unwrap();
        assert!(
            support(from).holds(&p.start.objects[0], 1e-9),
            "{name} starts on {from}"
        );
        let goal = &p.goal.objects[0];
        let to = support(to);
        assert_eq!(
            (goal.coords[0], goal.coords[1], goal.coords[2]),
            (
                CoordGoal::Range(to.x.0, to.x.1),
                CoordGoal::Range(to.y.0, to.y.1),
                CoordGoal::Fixed(to.z)
            ),
            "{name}: the goal region is {}'s",
            to.name
        );
        assert_eq!(
            goal.up.map(|u| u.into_inner()),
            bottom_up.then(|| -mopl_core::Vec3::z()),
            "{name}"
        );
        assert!(
            p.goal.robot.iter().all(|c| *c == CoordGoal::Free),
            "{name}: any final pose"
        );
        assert_eq!(b.planner.transition_cost(), Some(3.0), "{name}");
    }
}

#[test]
fn the_cages_are_the_vamp_example_s_with_the_issue_s_configurations() {
    for (name, start, goal) in [
        (
            "panda_cage",
            [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
            [2.35, 1.0, 0.0, -0.8, 0.0, 2.5, 0.785],
        ),
        (
            "iiwa_cage",
            [0.0, 0.3, 0.0, -1.2, 0.0, 0.8, 0.0],
            [2.35, 1.2, 0.0, -0.3, 0.0, 0.3, 0.0],
        ),
    ] {
        let b = load(name)
            .unwrap()
            .build(&Registry::with_defaults())
            .unwrap();
        let p = &b.problem;
        assert_eq!(p.start.robot, start, "{name}");
        let g: Vec<CoordGoal> = goal.iter().map(|&v| CoordGoal::Fixed(v)).collect();
        assert_eq!(p.goal.robot, g, "{name}");
        let spheres: Vec<_> = p.world.obstacles().collect();
        assert_eq!(spheres.len(), 14, "{name}");
        for (_, at, shape) in spheres {
            assert_eq!(*shape, mopl_core::Shape::Sphere { radius: 0.2 });
            let z = at.translation.vector.z;
            assert!(z == 0.25 || z == 0.8, "{name}: {z}");
        }
    }
}
