//! Tests of the MOPL planner on the room task: plans valid and reproducible, restarts, forward
//! connections and a backward tree grown by clear parts sound, bad parameters and tasks refused.

use mopl_core::{ValidationOptions, validate};

use super::*;
use crate::fixtures::{plan, room, table};

fn planner(p: MoplRrtParams) -> MoplRrt {
    MoplRrt::new("mopl_rrt", p).expect("valid parameters")
}

/// A run of `p` on `problem` that solved, its plan accepted by the validator.
fn solved_valid(p: &MoplRrt, problem: &Problem, seed: u64) -> Outcome {
    let o = plan(p, problem, seed);
    assert!(o.solved(), "seed {seed}: {:?}", o.kind);
    let t = o.trajectory.as_ref().expect("a plan");
    validate(problem, t, &ValidationOptions::default())
        .unwrap_or_else(|v| panic!("seed {seed}: {v}"));
    o
}

#[test]
fn plans_push_the_can_past_the_wall_and_validate() {
    let problem = room();
    for seed in 1..=3 {
        let o = plan(&planner(MoplRrtParams::default()), &problem, seed);
        assert!(o.solved(), "seed {seed}: {:?} {:?}", o.kind, o.stats);
        let t = o.trajectory.expect("a plan");
        validate(&problem, &t, &ValidationOptions::default())
            .unwrap_or_else(|v| panic!("seed {seed}: {v}"));
        assert!(problem.goal.contains(t.end().expect("not empty")));
        // Only pushes move the can, and some segment does.
        assert!(t.segments.iter().any(|s| s.contact.object == Some(0)));
        assert_eq!(o.stats.extra(figures::RESTARTS), 0.0);
    }
}

#[test]
fn the_same_seed_gives_the_same_plan_and_search() {
    let problem = room();
    let p = planner(MoplRrtParams::default());
    let (a, b) = (plan(&p, &problem, 7), plan(&p, &problem, 7));
    assert_eq!(a.trajectory, b.trajectory);
    assert_eq!(a.stats.iterations, b.stats.iterations);
    assert_ne!(a.trajectory, plan(&p, &problem, 8).trajectory);
}

#[test]
fn connecting_from_the_forward_tree_and_restarting_give_valid_plans() {
    let problem = room();
    let p = planner(MoplRrtParams {
        connect_forward: true,
        restart_after: Some(30),
        ..MoplRrtParams::default()
    });
    let mut restarted = false;
    for seed in 1..=4 {
        let o = solved_valid(&p, &problem, seed);
        let restarts = o.stats.extra(figures::RESTARTS);
        // A restart begins after every 30 fruitless iterations, none after the plan.
        assert_eq!(
            restarts,
            ((o.stats.iterations - 1) / 30) as f64,
            "seed {seed}"
        );
        restarted |= restarts > 0.0;
    }
    assert!(
        restarted,
        "no seed needed a restart: the test shows nothing"
    );
}

#[test]
fn bad_parameters_and_tasks_are_refused_naming_what_is_wrong() {
    let bad = |p: MoplRrtParams| MoplRrt::new("m", p).unwrap_err().param;
    let d = MoplRrtParams::default;
    let step = MoplRrtParams {
        extend_step: 0.0,
        ..d()
    };
    assert_eq!(bad(step).as_deref(), Some("extend_step"));
    let restart = MoplRrtParams {
        restart_after: Some(0),
        ..d()
    };
    assert_eq!(bad(restart).as_deref(), Some("restart_after"));
    let chain = MoplRrtParams {
        max_chain: 0,
        ..d()
    };
    assert_eq!(bad(chain).as_deref(), Some("max_chain"));
    // The table task lists no primitive: nothing to grow trees with.
    let e = planner(d()).check(&table()).unwrap_err();
    assert!(e.to_string().contains("primitives"), "{e}");
    assert!(planner(d()).check(&room()).is_ok());
}

#[test]
fn a_backward_tree_keeps_the_clear_part_of_a_free_motion_only_when_asked() {
    let problem = room();
    let sampler = crate::FocusSampler::new("focus", Default::default()).expect("a sampler");
    let metric = crate::SummedMetric::new("summed", Default::default()).expect("a metric");
    let base = |x: f64, y: f64| {
        let mut c = problem.start.clone();
        c.robot = vec![x, y];
        c
    };
    // The vertex west of the wall; the motion to it starts east of the wall, so only its
    // western part is clear.
    let (vertex, target) = (base(0.0, 1.5), base(1.5, 1.5));
    for partial in [false, true] {
        let p = MoplRrtParams {
            backward_partial: partial,
            ..MoplRrtParams::default()
        };
        let mut s = Search {
            problem: &problem,
            sampler: &sampler,
            metric: &metric,
            p: &p,
            rng: Rng::seed_from_u64(1),
            ext: Extender::new(&problem, p.extend_step),
            stats: PlanStats::default(),
            times: Times::default(),
            restarts: 0,
            tallies: Vec::new(),
        };
        let mut tree = Tree::new(
            TreeRoot::Goal,
            mopl_core::IndexBuilder::build(&mopl_core::LinearScanBuilder::new("linear")),
        );
        let tool = problem.robot.tool_pose(&vertex.robot);
        tree.add(vertex.clone(), tool, None, None);
        let (last, whole) = s.extend(&mut tree, 0, &target, false, Phase::Propagate);
        assert!(!whole);
        if !partial {
            assert_eq!((last, tree.len()), (None, 1), "all or nothing");
            continue;
        }
        let last = last.expect("the clear part is kept");
        // Kept from the vertex up to the wall's face less the base's radius (0.7), its
        // motion running towards the vertex, free and labelled as the transit it is part of.
        assert!(tree.len() > 1);
        for v in 1..tree.len() {
            let x = tree.configs[v].robot[0];
            assert!((0.0..=0.7).contains(&x), "{x}");
        }
        let path: Vec<&Edge> = tree.path_edges(last);
        let t = assemble(&path);
        assert_eq!(t.end(), Some(&vertex));
        assert!(t.segments.iter().all(|seg| seg.primitive == "transit"));
        for seg in &t.segments {
            assert!(s.ext.checker.line_free(
                seg.start(),
                seg.end(),
                &s.ext.checker.scope(&Contact::FREE)
            ));
        }
    }
}

#[test]
fn growing_the_backward_tree_by_clear_parts_gives_valid_plans() {
    let problem = room();
    let p = planner(MoplRrtParams {
        backward_partial: true,
        ..MoplRrtParams::default()
    });
    for seed in 1..=3 {
        solved_valid(&p, &problem, seed);
    }
}
