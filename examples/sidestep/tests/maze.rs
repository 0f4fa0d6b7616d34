//! The plugin story end to end: a scenario file naming `sidestep` builds with a registry that
//! has it, the MOPL planner solves it, and the independent validator accepts the plan.

use std::path::{Path, PathBuf};
use std::time::Duration;

use mopl_core::validate::{ValidationOptions, validate};
use mopl_core::{Outcome, Primitive, PropagateCtx, Rng, Termination, Trajectory};
use mopl_scenarios::{Built, Registry, ScenarioError, load_path, load_str};
use mopl_sidestep::{LegOrder, Sidestep, SidestepParams};
use rand::SeedableRng;

fn maze_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/maze.ron")
}

fn registry() -> Registry {
    let mut r = Registry::with_defaults();
    mopl_sidestep::register(&mut r).unwrap();
    r
}

fn build() -> Built {
    load_path(&maze_path())
        .and_then(|s| s.build(&registry()))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn plan(built: &Built, seed: u64) -> Outcome {
    built.plan(
        // Far above what the maze needs (milliseconds); the cap only stops a broken run.
        Termination::time(Duration::from_secs(30)),
        seed,
    )
}

/// Number of joints that change along the piece from `a` to `b`.
fn joints_moved(a: &[f64], b: &[f64]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

fn pieces(t: &Trajectory) -> impl Iterator<Item = (&[f64], &[f64])> {
    t.segments.iter().flat_map(|s| {
        s.waypoints
            .windows(2)
            .map(|w| (w[0].robot.as_slice(), w[1].robot.as_slice()))
    })
}

#[test]
fn the_maze_is_solved_and_the_plan_validates() {
    let built = build();
    assert_eq!(built.problem.primitives.len(), 1);
    assert_eq!(built.problem.primitives[0].name(), "sidestep");
    for seed in 1..=3 {
        let outcome = plan(&built, seed);
        assert!(outcome.solved(), "seed {seed}: {:?}", outcome.kind);
        let t = outcome.trajectory.expect("a solved run has a plan");
        let report = validate(&built.problem, &t, &ValidationOptions::default())
            .unwrap_or_else(|v| panic!("seed {seed}: {v}"));
        assert_eq!(report.segments, t.segments.len());
        assert!(report.checks > 0);
    }
}

#[test]
fn every_motion_of_the_plan_is_a_sidestep_leg() {
    // The scenario's only primitive is sidestep and shortcutting is off, so each piece of the
    // plan is part of one leg: exactly one joint moves along it.
    let built = build();
    let t = plan(&built, 1).trajectory.expect("solved");
    assert!(t.segments.iter().all(|s| s.primitive == "sidestep"));
    for (a, b) in pieces(&t) {
        assert_eq!(joints_moved(a, b), 1, "piece {a:?} -> {b:?}");
    }
}

#[test]
fn the_same_seed_gives_the_same_plan() {
    let built = build();
    let a = plan(&built, 7).trajectory;
    let b = plan(&built, 7).trajectory;
    assert!(a.is_some());
    assert_eq!(a, b);
}

#[test]
fn propagate_makes_an_l_in_the_order_asked() {
    let built = build();
    let problem = &built.problem;
    let from = problem.start.clone();
    let mut towards = from.clone();
    towards.robot = vec![1.0, 1.0];
    let mut rng = Rng::seed_from_u64(0);
    for (order, corner) in [
        (LegOrder::Ascending, [1.0, -1.0]),
        (LegOrder::Descending, [-1.0, 1.0]),
    ] {
        let s = Sidestep::new("s", SidestepParams { order });
        assert!(s.is_useful(&from, &towards, problem));
        let mut ctx = PropagateCtx::new(problem, &mut rng);
        let p = s.propagate(&from, &towards, &mut ctx);
        assert!(p.reached);
        assert_eq!(p.segments.len(), 1);
        let w: Vec<&[f64]> = p.segments[0]
            .waypoints
            .iter()
            .map(|c| c.robot.as_slice())
            .collect();
        assert_eq!(w, [&[-1.0, -1.0][..], &corner[..], &[1.0, 1.0][..]]);
    }
    // Along one axis there is no corner, and at the target there is nothing to do.
    let s = Sidestep::new("s", SidestepParams::default());
    let mut ctx = PropagateCtx::new(problem, &mut rng);
    let mut east = from.clone();
    east.robot[0] = 1.0;
    let p = s.propagate(&from, &east, &mut ctx);
    assert_eq!(p.segments[0].waypoints.len(), 2);
    assert!(!s.is_useful(&from, &from, problem));
}

#[test]
fn the_default_registry_does_not_know_sidestep() {
    let text = std::fs::read_to_string(maze_path()).unwrap();
    let e = load_str(&text, "maze.ron", None)
        .unwrap()
        .build(&Registry::with_defaults())
        .unwrap_err();
    assert!(matches!(e, ScenarioError::UnknownPlugin { .. }), "{e}");
    let m = e.to_string();
    assert!(
        m.contains(
            "primitives[0].kind: unknown primitive kind `sidestep`, expected `pickup`, `push`, \
                    `transfer_rigid` or `transit`"
        ),
        "{m}"
    );
    // Registering the same name twice is refused.
    assert!(mopl_sidestep::register(&mut registry()).is_err());
}

#[test]
fn bad_parameters_point_into_the_file() {
    let text = std::fs::read_to_string(maze_path())
        .unwrap()
        .replace("(order: Random)", "(order: Sideways)");
    let e = load_str(&text, "maze.ron", None)
        .unwrap()
        .build(&registry())
        .unwrap_err();
    let off = text.find("Sideways").unwrap();
    let line = text[..off].matches('\n').count() + 1;
    let loc = e.location().expect("a file error has a location");
    assert_eq!((loc.origin.as_str(), loc.line), ("maze.ron", line));
    assert!(e.to_string().contains("unknown variant `Sideways`"), "{e}");
}

#[test]
fn the_plugin_obeys_the_conformance_laws() {
    use mopl_scenarios::PluginKind;
    use mopl_scenarios::conformance::{Case, Options, check};
    let scenario = load_path(&maze_path()).unwrap();
    let opts = Options::default().only(&[(PluginKind::Primitive, mopl_sidestep::KIND)]);
    let report = check(&registry(), &[Case::new(&scenario)], &opts);
    assert!(report.failures.is_empty(), "{:#?}", report.failures);
    assert!(report.exercised(PluginKind::Primitive, mopl_sidestep::KIND));
}
