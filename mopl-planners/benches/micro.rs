//! Micro-benchmarks of the planner's inner loop on KUKA TABLE: forward kinematics of the 7-DoF
//! arm, one full collision check, one IK solve and one nearest-neighbour query in a 10 000-vertex
//! tree. Run with `cargo bench -p mopl-planners --bench micro`.
//!
//! Everything a benchmark needs is built in a `LazyLock` that is forced before the timed closure,
//! so that setup never lands in a sample.

use std::sync::LazyLock;

use divan::{Bencher, black_box};
use mopl_core::metric::Order;
use mopl_core::robot::Orientation;
use mopl_core::{
    CollisionWorld, Config, IkGoal, Iso3, LinearScan, NearestIndex, ObjectPose, Point3, Query, Rng,
    Robot, Sample, Shape, collision::CheckScope,
};
use mopl_planners::nn::BucketIndex;
use mopl_planners::{SummedMetric, SummedMetricParams};
use mopl_robots::{DlsParams, SerialChain};
use rand::{RngExt, SeedableRng};

fn main() {
    divan::main();
}

/// The arm as KUKA TABLE loads it (tool at the grasp centre).
static KUKA: LazyLock<SerialChain> = LazyLock::new(|| SerialChain::kuka_lwr4(DlsParams::default()));

/// Fixed joint vectors: the start pose (straight up), a pose above the first table, and one that
/// folds the arm down into the first table.
const ZERO: [f64; 7] = [0.0; 7];
const RAISED: [f64; 7] = [0.0, 0.4, 0.0, -1.2, 0.0, 0.6, 0.0];
const REACHING: [f64; 7] = [0.2, 0.6, -0.1, -1.2, 0.1, 0.9, 0.3];
const INTO_TABLE: [f64; 7] = [0.0, 1.4, 0.0, 0.6, 0.0, 0.0, 0.0];

fn config(name: &str) -> &'static [f64; 7] {
    match name {
        "zero" => &ZERO,
        "raised" => &RAISED,
        "reaching" => &REACHING,
        "into_table" => &INTO_TABLE,
        _ => unreachable!("unknown configuration {name}"),
    }
}

/// Object centres at their KUKA TABLE starts, upright on the first table's top (z = 0.43 + 0.05)
/// plus 1 mm: parry counts touching as intersecting, so a cylinder flush with the top would be
/// in collision with the table.
const OBJECT_Z: f64 = 0.481;
const STARTS: [ObjectPose; 3] = [
    ObjectPose::new(0.6, 0.12, OBJECT_Z, 0.0),
    ObjectPose::new(0.61, 0.0, OBJECT_Z, 0.0),
    ObjectPose::new(0.45, -0.1, OBJECT_Z, 0.0),
];

/// The two tables (top and four legs each) and the three cylinders.
static WORLD: LazyLock<CollisionWorld> = LazyLock::new(|| {
    let mut obstacles = Vec::new();
    for (t, (cx, cy)) in [(0.5, 0.0), (0.2, -0.6)].into_iter().enumerate() {
        obstacles.push((
            format!("table{t}_top"),
            Iso3::translation(cx, cy, 0.405),
            Shape::Cuboid {
                half_extents: [0.27, 0.27, 0.025],
            },
        ));
        // Legs run from the floor to the underside of the top (z = 0.38).
        for (l, (sx, sy)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
            .into_iter()
            .enumerate()
        {
            obstacles.push((
                format!("table{t}_leg{l}"),
                Iso3::translation(cx + sx * 0.233, cy + sy * 0.233, 0.19),
                Shape::Cuboid {
                    half_extents: [0.03, 0.03, 0.19],
                },
            ));
        }
    }
    let objects: Vec<(String, Shape)> = (0..3)
        .map(|i| {
            (
                format!("cylinder{i}"),
                Shape::Cylinder {
                    radius: 0.03,
                    half_height: 0.05,
                },
            )
        })
        .collect();
    CollisionWorld::new(&*KUKA, &obstacles, &objects).expect("the KUKA TABLE world builds")
});

fn link_poses(q: &[f64]) -> Vec<Iso3> {
    let robot = &*KUKA;
    let mut out = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(q, &mut out);
    out
}

mod fk {
    use super::*;

    const CONFIGS: [&str; 3] = ["zero", "raised", "reaching"];

    /// All link poses into a buffer reused across iterations, as the planner does.
    #[divan::bench(args = CONFIGS)]
    fn link_poses(bencher: Bencher, name: &str) {
        let robot = &*KUKA;
        let q = config(name);
        let mut out = vec![Iso3::identity(); robot.links().len()];
        bencher.bench_local(|| {
            robot.link_poses(black_box(q), black_box(&mut out));
        });
    }

    #[divan::bench(args = CONFIGS)]
    fn tool_pose(bencher: Bencher, name: &str) {
        let robot = &*KUKA;
        let q = config(name);
        bencher.bench_local(|| robot.tool_pose(black_box(q)));
    }
}

mod collision {
    use super::*;

    /// `is_free` over every pair the scope names; the link poses are computed outside the timed
    /// part.
    fn check(bencher: Bencher, name: &str, scope: CheckScope<'static>, expect_free: bool) {
        let world = &*WORLD;
        let poses = link_poses(config(name));
        // A check that answers early on the first pair would measure something else: make sure
        // the configuration is what its name says.
        assert_eq!(
            world.is_free(&poses, &STARTS, scope),
            expect_free,
            "{name}: contact {:?}",
            world.first_collision(&poses, &STARTS, scope)
        );
        bencher.bench_local(|| world.is_free(black_box(&poses), black_box(&STARTS), scope));
    }

    /// Every pair: links × obstacles, links × objects, self-collision, objects × obstacles and
    /// objects × objects.
    #[divan::bench(args = ["zero", "raised"])]
    fn free(bencher: Bencher, name: &str) {
        check(bencher, name, CheckScope::ALL, true);
    }

    /// As `free`, with no object moving (a transit step): shows what the objects' own pairs
    /// cost, since each resting object is always within bounding-sphere range of its table.
    #[divan::bench(args = ["zero", "raised"])]
    fn free_objects_static(bencher: Bencher, name: &str) {
        let scope = CheckScope {
            moving_objects: Some(&[]),
            allowed: &[],
            only_object: None,
        };
        check(bencher, name, scope, true);
    }

    #[divan::bench(args = ["into_table"])]
    fn in_collision(bencher: Bencher, name: &str) {
        check(bencher, name, CheckScope::ALL, false);
    }
}

mod ik {
    use super::*;

    /// Solves for the tool pose of `REACHING` (a 6-D target, so reachable by construction).
    fn solve(bencher: Bencher, seed: &[f64]) {
        let robot = &*KUKA;
        let ik = robot.ik().expect("the chain offers IK");
        let target = robot.tool_pose(&REACHING);
        let goal = IkGoal {
            position: Point3::from(target.translation.vector),
            orientation: Orientation::Fixed(target.rotation),
        };
        // Time only solves that succeed and land on the target.
        let q = ik
            .solve(&goal, seed, &mut Rng::seed_from_u64(7))
            .unwrap_or_else(|| panic!("IK from {seed:?} fails"));
        let reached = robot.tool_pose(&q);
        assert!((reached.translation.vector - target.translation.vector).norm() < 1e-3);
        assert!(reached.rotation.angle_to(&target.rotation) < 1e-2);
        // A fresh generator per iteration (made outside the timing) keeps every iteration on the
        // same restarts, so a sample is one solve, not a mix of lucky and unlucky ones.
        bencher
            .with_inputs(|| Rng::seed_from_u64(7))
            .bench_local_refs(|rng| ik.solve(black_box(&goal), black_box(seed), rng));
    }

    /// Seeded 0.05 rad from the solution on every joint.
    #[divan::bench]
    fn warm(bencher: Bencher) {
        let seed = REACHING.map(|q| q + 0.05);
        solve(bencher, &seed);
    }

    /// Seeded at the start pose, far from the solution.
    #[divan::bench]
    fn cold(bencher: Bencher) {
        solve(bencher, &ZERO);
    }
}

mod nn {
    use super::*;

    const VERTICES: usize = 10_000;
    const QUERIES: usize = 256;

    /// A tree's vertices and both indexes over them, plus query pools.
    struct Tree {
        configs: Vec<Config>,
        tools: Vec<Iso3>,
        bucket: BucketIndex,
        linear: LinearScan,
        metric: SummedMetric,
        robot_queries: Vec<Query>,
        full_queries: Vec<Query>,
    }

    fn random_joints(rng: &mut Rng) -> Vec<f64> {
        KUKA.limits()
            .iter()
            .map(|l| rng.random_range(l.min..=l.max))
            .collect()
    }

    /// A pose on one of the two table tops, away from the edges.
    fn random_on_table(rng: &mut Rng) -> ObjectPose {
        let (cx, cy) = if rng.random_bool(0.5) {
            (0.5, 0.0)
        } else {
            (0.2, -0.6)
        };
        ObjectPose::new(
            cx + rng.random_range(-0.2..=0.2),
            cy + rng.random_range(-0.2..=0.2),
            OBJECT_Z,
            rng.random_range(-std::f64::consts::PI..=std::f64::consts::PI),
        )
    }

    /// Vertices mimic a grown tree: transit runs share object poses, so 90 % of them keep the
    /// starts and the rest take one of 20 assignments where one object has moved.
    static TREE: LazyLock<Tree> = LazyLock::new(|| {
        let mut rng = Rng::seed_from_u64(42);
        let moved: Vec<Vec<ObjectPose>> = (0..20)
            .map(|_| {
                let mut objects = STARTS.to_vec();
                objects[rng.random_range(0..3)] = random_on_table(&mut rng);
                objects
            })
            .collect();
        let mut configs = Vec::with_capacity(VERTICES);
        let mut tools = Vec::with_capacity(VERTICES);
        let mut bucket = BucketIndex::new();
        let mut linear = LinearScan::default();
        for id in 0..VERTICES {
            let robot = random_joints(&mut rng);
            let objects = if rng.random_bool(0.9) {
                STARTS.to_vec()
            } else {
                moved[rng.random_range(0..moved.len())].clone()
            };
            let c = Config { robot, objects };
            let tool = KUKA.tool_pose(&c.robot);
            bucket.insert(id, &c, &tool);
            linear.insert(id, &c, &tool);
            configs.push(c);
            tools.push(tool);
        }
        let query = |objects: bool, rng: &mut Rng| {
            let q = random_joints(rng);
            let tool = Some(KUKA.tool_pose(&q));
            // As the sampler does: each defined object stays at its start or goes somewhere else.
            let objects = if objects {
                STARTS
                    .iter()
                    .map(|s| {
                        Some(if rng.random_bool(0.7) {
                            *s
                        } else {
                            random_on_table(rng)
                        })
                    })
                    .collect()
            } else {
                vec![None; STARTS.len()]
            };
            Query {
                sample: Sample {
                    robot: Some(q),
                    objects,
                },
                tool,
                order: Order::FromVertex,
            }
        };
        let robot_queries = (0..QUERIES).map(|_| query(false, &mut rng)).collect();
        let full_queries = (0..QUERIES).map(|_| query(true, &mut rng)).collect();
        let metric = SummedMetric::new("summed", SummedMetricParams::default())
            .expect("the default weights are valid");
        Tree {
            configs,
            tools,
            bucket,
            linear,
            metric,
            robot_queries,
            full_queries,
        }
    });

    /// One `nearest` per iteration, cycling through the query pool (the pick is untimed).
    fn run(bencher: Bencher, index: &dyn NearestIndex, queries: &'static [Query]) {
        let t = &*TREE;
        // The bucket index must answer exactly as the linear scan; a wrong fast index is no
        // benchmark.
        for q in queries {
            assert_eq!(
                t.bucket.nearest(q, &t.metric, &t.configs, &t.tools),
                t.linear.nearest(q, &t.metric, &t.configs, &t.tools)
            );
        }
        let mut i = 0;
        bencher
            .with_inputs(|| {
                i = (i + 1) % queries.len();
                &queries[i]
            })
            .bench_local_values(|q| index.nearest(black_box(q), &t.metric, &t.configs, &t.tools));
    }

    #[divan::bench]
    fn bucket_robot(bencher: Bencher) {
        run(bencher, &TREE.bucket, &TREE.robot_queries);
    }

    #[divan::bench]
    fn bucket_objects(bencher: Bencher) {
        run(bencher, &TREE.bucket, &TREE.full_queries);
    }

    #[divan::bench]
    fn linear_robot(bencher: Bencher) {
        run(bencher, &TREE.linear, &TREE.robot_queries);
    }

    #[divan::bench]
    fn linear_objects(bencher: Bencher) {
        run(bencher, &TREE.linear, &TREE.full_queries);
    }
}
