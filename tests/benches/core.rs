//! Micro-benchmarks of the motion core on the bundled arm scenarios, as the planners load
//! them: forward kinematics, one configuration check (free, and in collision) and one short
//! edge checked continuously, for the Panda and the iiwa in their cages, the KUKA arm of KUKA
//! TABLE and the Meka torso of MEKA CLEAN-UP. Run with `cargo bench -p mopl-tests --bench core`.
//!
//! Each scenario is built once in a `LazyLock` forced before the timed closure, and every
//! configuration is checked to be what its benchmark says (free or not) before it is timed.

use std::sync::LazyLock;

use divan::{Bencher, black_box};
use mopl_core::collision::CheckScope;
use mopl_core::{Config, Contact, Iso3, Problem, Rng};
use mopl_planners::extend::Checker;
use mopl_scenarios::{Registry, load};
use rand::{RngExt, SeedableRng};

fn main() {
    divan::main();
}

const SCENARIOS: [&str; 4] = ["panda_cage", "iiwa_cage", "kuka_table", "meka_cleanup"];

/// A bundled scenario's problem, with a free configuration near its start, one in collision
/// and the two ends of a free edge.
struct Case {
    problem: Problem,
    free: Config,
    colliding: Config,
    edge: (Config, Config),
}

fn poses(p: &Problem, c: &Config) -> Vec<Iso3> {
    let mut out = vec![Iso3::identity(); p.robot.links().len()];
    p.robot.link_poses(&c.robot, &mut out);
    out
}

fn free(p: &Problem, c: &Config) -> bool {
    p.robot.within_limits(&c.robot, 0.0)
        && p.world.is_free(&poses(p, c), &c.objects, CheckScope::ALL)
}

/// `c` with every joint moved by up to `r` (rad or m), drawn from `rng`, within the limits.
fn near(p: &Problem, c: &Config, r: f64, rng: &mut Rng) -> Config {
    let mut out = c.clone();
    for (v, l) in out.robot.iter_mut().zip(p.robot.limits()) {
        *v = (*v + rng.random_range(-r..=r)).clamp(l.min, l.max);
    }
    out
}

fn case(name: &str) -> Case {
    let problem = load(name)
        .and_then(|s| s.build(&Registry::with_defaults()))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .problem;
    let mut rng = Rng::seed_from_u64(1);
    let start = problem.start.clone();
    // Seeded draws, so every run times the same configurations.
    let free_near = loop {
        let c = near(&problem, &start, 0.2, &mut rng);
        if free(&problem, &c) {
            break c;
        }
    };
    let colliding = loop {
        let c = near(&problem, &start, 1.5, &mut rng);
        if !free(&problem, &c) {
            break c;
        }
    };
    let mut checker = Checker::new(&problem);
    let scope = checker.scope(&Contact::FREE);
    let edge = loop {
        let b = near(&problem, &free_near, 0.35, &mut rng);
        if checker.line_free(&free_near, &b, &scope) {
            break (free_near.clone(), b);
        }
    };
    Case {
        problem,
        free: free_near,
        colliding,
        edge,
    }
}

static CASES: LazyLock<Vec<(&str, Case)>> =
    LazyLock::new(|| SCENARIOS.iter().map(|&n| (n, case(n))).collect());

fn get(name: &str) -> &'static Case {
    &CASES
        .iter()
        .find(|(n, _)| *n == name)
        .expect("a scenario")
        .1
}

/// All link poses into a buffer reused across iterations, as the planners do.
#[divan::bench(args = SCENARIOS)]
fn forward_kinematics(bencher: Bencher, name: &str) {
    let c = get(name);
    let mut out = vec![Iso3::identity(); c.problem.robot.links().len()];
    bencher.bench_local(|| {
        c.problem
            .robot
            .link_poses(black_box(&c.free.robot), black_box(&mut out))
    });
}

/// One discrete check of `config`: its link poses, then every pair tested (a colliding one
/// may stop at its first contact).
fn check(bencher: Bencher, c: &'static Case, config: &'static Config) {
    let mut links = vec![Iso3::identity(); c.problem.robot.links().len()];
    bencher.bench_local(|| {
        c.problem
            .robot
            .link_poses(black_box(&config.robot), &mut links);
        c.problem
            .world
            .is_free(&links, black_box(&config.objects), CheckScope::ALL)
    });
}

/// A free configuration.
#[divan::bench(args = SCENARIOS)]
fn check_free(bencher: Bencher, name: &str) {
    let c = get(name);
    check(bencher, c, &c.free);
}

/// A configuration in collision.
#[divan::bench(args = SCENARIOS)]
fn check_colliding(bencher: Bencher, name: &str) {
    let c = get(name);
    check(bencher, c, &c.colliding);
}

/// One free edge of up to 0.35 rad per joint, checked as the planners check an extension:
/// discrete probes, then clearances at the problem's resolution.
#[divan::bench(args = SCENARIOS)]
fn edge_free(bencher: Bencher, name: &str) {
    let c = get(name);
    let mut checker = Checker::new(&c.problem);
    let scope = checker.scope(&Contact::FREE);
    let (a, b) = &c.edge;
    bencher.bench_local(|| checker.line_free(black_box(a), black_box(b), &scope));
}
