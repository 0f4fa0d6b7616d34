//! The MOPL planner on the bundled MOBILE BLOCKED problem, built here with its own planner,
//! sampler, metric and index settings: plans validate, seeds reproduce, the bucketed
//! nearest-neighbour index gives the same search as the linear scan, and the checker's path
//! walk and probes are sound.

use std::time::Duration;

use mopl_core::{IndexBuilder, LinearScanBuilder, PlanContext, Planner, Problem, Termination};
use mopl_planners::{
    ApproachParams, BucketIndexBuilder, FocusSampler, FocusSamplerParams, MoplRrt, MoplRrtParams,
    SummedMetric, SummedMetricParams,
};

/// The nearest-neighbour index of a run.
#[derive(Clone, Copy)]
enum NnKind {
    Linear,
    Bucketed,
}

impl NnKind {
    fn builder(self) -> Box<dyn IndexBuilder> {
        match self {
            NnKind::Linear => Box::new(LinearScanBuilder::new("linear")),
            NnKind::Bucketed => Box::new(BucketIndexBuilder::new("bucketed")),
        }
    }
}
/// The bundled MOBILE BLOCKED problem.
fn mobile_blocked() -> Problem {
    mopl_tests::build("mobile_blocked").problem
}

fn run(seed: u64, nn: NnKind) -> mopl_core::Outcome {
    run_on(&mobile_blocked(), seed, nn)
}

fn run_on(problem: &Problem, seed: u64, nn: NnKind) -> mopl_core::Outcome {
    run_with(
        problem,
        seed,
        nn,
        MoplRrtParams {
            max_chain: 12,
            random_goal_roots: false,
            ..Default::default()
        },
    )
}

fn run_with(problem: &Problem, seed: u64, nn: NnKind, params: MoplRrtParams) -> mopl_core::Outcome {
    let sampler = FocusSampler::new(
        "focus",
        FocusSamplerParams {
            focus_robot_goal: 0.5,
            free_object_undefined: 1.0,
            goal_object_undefined: 0.3,
            goal_object_goal: 0.5,
            mirror_backward: true,
            object_focus: 0.6,
            robot_goal: 0.2,
        },
    )
    .unwrap();
    let metric = SummedMetric::new(
        "summed",
        SummedMetricParams {
            joint_weight: 0.0,
            position_weight: 1.0,
            orientation_weight: 0.0,
            moving_object_penalty: 0.6,
            move_to_object_penalty: 0.1,
            approach: ApproachParams::Behind(0.41),
            ..Default::default()
        },
    )
    .unwrap();
    let planner = MoplRrt::new("mopl_rrt", params).unwrap();
    planner.plan(&PlanContext {
        problem,
        sampler: Some(&sampler),
        metric: Some(&metric),
        index: Some(&*nn.builder()),
        // An iteration cap, not a time limit, decides: a loaded machine then cannot fail a
        // seed that solves. The time limit only guards against a hang.
        termination: Termination {
            time_limit: Some(Duration::from_secs(300)),
            max_iterations: Some(MAX_ITERATIONS),
            max_vertices: None,
        },
        seed,
    })
}

/// Enough for the seeds below; some other seeds need more.
const MAX_ITERATIONS: u64 = 20_000;

#[test]
fn solves_mobile_blocked() {
    for seed in [1, 7, 16, 19] {
        let problem = mobile_blocked();
        let o = run_on(&problem, seed, NnKind::Bucketed);
        assert!(o.solved(), "seed {seed}: {:?} {:?}", o.kind, o.stats);
        let t = o.trajectory.unwrap();
        if let Err(v) = mopl_core::validate(&problem, &t, &Default::default()) {
            panic!("seed {seed}: invalid plan: {v}");
        }
        let end = t.end().unwrap();
        assert!((end.objects[2].x + 0.9).abs() < 1e-6);
        eprintln!("seed {seed}: {:?}", o.stats);
    }
}

#[test]
fn connecting_from_the_forward_tree_gives_valid_plans() {
    let problem = mobile_blocked();
    for seed in [1, 7, 16] {
        let params = MoplRrtParams {
            max_chain: 12,
            random_goal_roots: false,
            connect_forward: true,
            ..Default::default()
        };
        let o = run_with(&problem, seed, NnKind::Bucketed, params);
        assert!(o.solved(), "seed {seed}: {:?} {:?}", o.kind, o.stats);
        let t = o.trajectory.unwrap();
        if let Err(v) = mopl_core::validate(&problem, &t, &Default::default()) {
            panic!("seed {seed}: invalid plan: {v}");
        }
        assert!(problem.goal.contains(t.end().unwrap()), "seed {seed}");
        // The other way of connecting grows other trees from the same random stream.
        let paper = run(seed, NnKind::Bucketed);
        assert_ne!(o.stats.iterations, paper.stats.iterations, "seed {seed}");
    }
}

#[test]
fn bucketed_index_matches_linear_scan() {
    for seed in 1..=3 {
        let a = run(seed, NnKind::Bucketed);
        let b = run(seed, NnKind::Linear);
        assert_eq!(a.trajectory, b.trajectory, "seed {seed}");
        assert_eq!(a.stats.iterations, b.stats.iterations);
    }
}

#[test]
fn same_seed_same_plan() {
    assert_eq!(
        run(7, NnKind::Bucketed).trajectory,
        run(7, NnKind::Bucketed).trajectory
    );
}

/// `count` straight lines between random configurations of mobile_blocked's robot (drawn
/// from `seed`), each with its resolution steps as waypoints.
fn random_lines(
    p: &mopl_core::Problem,
    seed: u64,
    count: usize,
) -> Vec<(mopl_core::Config, mopl_core::Config, Vec<mopl_core::Config>)> {
    use rand::{RngExt, SeedableRng};
    let mut rng = mopl_core::Rng::seed_from_u64(seed);
    let mut at = || mopl_core::Config {
        robot: vec![rng.random_range(-2.3..2.3), rng.random_range(-2.3..2.3)],
        objects: p.start.objects.clone(),
    };
    (0..count)
        .map(|_| {
            let (a, b) = (at(), at());
            let n = mopl_planners::extend::steps(&a, &b, p.resolution);
            let path = (0..=n).map(|k| a.lerp(&b, k as f64 / n as f64)).collect();
            (a, b, path)
        })
        .collect()
}

#[test]
fn walking_a_path_is_sound_and_not_vacuous() {
    // Checker::path_free over a straight line cut into resolution steps: when it says free,
    // every point of the line, sampled 40 times finer, is free; and some lines are not.
    let p = mobile_blocked();
    let mut checker = mopl_planners::extend::Checker::new(&p);
    let scope = checker.scope(&mopl_core::Contact::FREE);
    let (mut free, mut blocked) = (0, 0);
    for (a, b, path) in random_lines(&p, 9, 300) {
        let n = path.len() - 1;
        if checker.path_free(&path, &scope) {
            free += 1;
            for k in 0..=40 * n {
                let c = a.lerp(&b, k as f64 / (40 * n) as f64);
                assert!(
                    checker.free_all(&c),
                    "path_free passed a collision at {c:?}"
                );
            }
            assert!(checker.line_free(&a, &b, &scope), "line_free disagrees");
        } else {
            blocked += 1;
        }
    }
    assert!(free > 20 && blocked > 20, "{free} free, {blocked} blocked");
}

#[test]
fn probes_reject_only_motions_the_check_rejects() {
    // Checker::motion_passes_probes is RMR*'s screen before its checks: a motion failing it
    // must fail line_free and path_free too (so an edge it drops collides), and it must fail
    // some motions, else it screens nothing.
    let p = mobile_blocked();
    let mut checker = mopl_planners::extend::Checker::new(&p);
    let scope = checker.scope(&mopl_core::Contact::FREE);
    let (mut screened_out, mut passed_but_blocked) = (0, 0);
    for (a, b, path) in random_lines(&p, 11, 300) {
        let line = [a.clone(), b.clone()];
        for (waypoints, free) in [
            (&line[..], checker.line_free(&a, &b, &scope)),
            (&path[..], checker.path_free(&path, &scope)),
        ] {
            if !checker.motion_passes_probes(waypoints, &scope) {
                screened_out += 1;
                assert!(!free, "the probes failed a free motion {a:?} → {b:?}");
            } else if !free {
                passed_but_blocked += 1;
            }
        }
    }
    assert!(
        screened_out > 20,
        "{screened_out} motions failed the probes, {passed_but_blocked} passed them and collide"
    );
}
