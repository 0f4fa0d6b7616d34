//! The bundled scenarios load by name and build with the default registry, and say what
//! SCENARIOS.md says they should.

use std::time::Duration;

use mopl_core::{CoordGoal, ObjectGoal};
use mopl_scenarios::{Registry, bundled, load, load_path};

#[test]
fn every_bundled_scenario_loads_and_builds() {
    let registry = Registry::with_defaults();
    let names: Vec<_> = bundled::names().collect();
    assert_eq!(names, ["mobile_blocked", "mobile_blocked_3"]);
    for name in names {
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
        assert_eq!(b.sampler.name(), "mopl");
        assert_eq!(b.metric.name(), "summed");
        assert_eq!(b.planner.name(), "mopl");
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
