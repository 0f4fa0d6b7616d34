//! Tests of the roadmap a build gives on the arm-and-table task: whole, its validity bits and
//! joins true to the modes, its edges symmetric, and the same for a seed whatever the threads.

use mopl_core::Iso3;

use super::*;
use crate::fixtures::table;
use crate::rmr::{RmrStar, RmrStarParams};

fn build(seed: u64) -> (Problem, RigidModes, Roadmap) {
    let problem = table();
    let rmr = RmrStar::new(
        "rmr_star",
        RmrStarParams {
            n: 2,
            ..RmrStarParams::default()
        },
    )
    .expect("valid parameters");
    let modes = rmr.modes(&problem).expect("a cuboid to move");
    let roadmap = Roadmap::build(&problem, &modes, Sizes::sweep(2), 0.1, seed);
    (problem, modes, roadmap)
}

#[test]
fn a_built_roadmap_is_whole_and_true_to_its_modes() {
    let (problem, modes, r) = build(1);
    r.check_whole(&problem).expect("whole");
    assert!(
        r.len() > 150 && !r.transitions.is_empty(),
        "{} nodes",
        r.len()
    );
    assert!(r.modes.iter().any(Mode::is_placed) && !r.modes.iter().all(Mode::is_placed));
    let mut buf = vec![Iso3::identity(); problem.robot.links().len()];
    for (c, sigma) in r.modes.iter().enumerate() {
        for (n, q) in r.nodes.iter().enumerate() {
            assert_eq!(
                r.is_valid(c, n),
                modes.valid(&problem, sigma, q, &mut buf),
                "{c} {n}"
            );
        }
    }
    for (n, near) in r.neighbours.iter().enumerate() {
        assert!(near.windows(2).all(|w| w[0] < w[1]), "ascending");
        for &m in near {
            assert!(
                r.neighbours[m as usize].contains(&(n as u32)),
                "{n}–{m} one way"
            );
        }
    }
    for tr in &r.transitions {
        // One side a placement, the other a grasp; joins valid in their side's mode.
        let [a, b] = tr.modes.map(|c| r.modes[c as usize].is_placed());
        assert_ne!(a, b);
        for s in 0..2 {
            let c = tr.modes[s] as usize;
            assert!(modes.valid(&problem, &r.modes[c], &tr.retreats[s], &mut buf));
            assert!(tr.joins[s].iter().all(|&n| r.is_valid(c, n as usize)));
        }
        assert!(tr.inner() >= 0.0);
    }
}

#[test]
fn the_same_seed_gives_the_same_roadmap_with_one_thread_or_two() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (_, _, a) = one.install(|| build(3));
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let (_, _, b) = two.install(|| build(3));
    assert_eq!(a, b);
    let (_, _, c) = build(4);
    assert_ne!(a.nodes, c.nodes);
}

#[test]
fn a_roadmap_cut_short_is_not_whole() {
    let (problem, _, mut r) = build(5);
    r.valid.pop();
    assert!(r.check_whole(&problem).is_err());
}
