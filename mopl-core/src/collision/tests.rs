//! Tests of the collision world: distances to upright shapes, the scope of a query, and that
//! the cheap pre-tests never call a colliding pair free.

use super::*;
use crate::Vec3;
use crate::robot::Robot as _;
use crate::test_ball::Ball;

#[test]
fn distance_measures_upright_cylinders_and_boxes() {
    let robot = Ball::in_space(0.1);
    let cylinder = Shape::Cylinder {
        radius: 0.2,
        half_height: 0.25,
    };
    let wall = Shape::Cuboid {
        half_extents: [0.5, 0.1, 0.5],
    };
    let world = CollisionWorld::new(
        &robot,
        &[(
            "wall".into(),
            Iso3::new(Vec3::new(0.0, 2.0, 0.0), Vec3::zeros()),
            wall,
        )],
        &[("can".into(), cylinder)],
    )
    .unwrap();
    let can = [ObjectPose::new(0.0, 0.0, 0.0, 0.3)];
    let d =
        |q: [f64; 3], b: BodyId| world.distance(&[robot.tool_pose(&q)], &can, BodyId::Link(0), b);
    let can_id = BodyId::Object(0);
    // Beside the can: 0.5 − 0.2 − 0.1. A cylinder left lying along parry's y axis would
    // give 0.5 − 0.25 − 0.1 here.
    assert!((d([0.0, 0.5, 0.0], can_id) - 0.2).abs() < 1e-9);
    // Above it: 0.65 − 0.25 − 0.1 (lying along y, the top would be at 0.2).
    assert!((d([0.0, 0.0, 0.65], can_id) - 0.3).abs() < 1e-9);
    // Overlapping bodies are at distance 0.
    assert_eq!(d([0.1, 0.0, 0.0], can_id), 0.0);
    // The wall's near face is at y = 1.9.
    assert!((d([0.0, 1.5, 0.0], BodyId::Obstacle(0)) - 0.3).abs() < 1e-9);
    // Symmetric, and uncounted.
    let q = [0.0, 0.5, 0.0];
    let ba = world.distance(&[robot.tool_pose(&q)], &can, can_id, BodyId::Link(0));
    assert!((ba - 0.2).abs() < 1e-9);
    assert_eq!(world.counts(), (0, 0));
}

#[test]
fn only_object_tests_its_pairs_and_a_resting_object_not_against_its_support() {
    let robot = Ball::in_space(0.1);
    let table = Shape::Cuboid {
        half_extents: [1.0, 1.0, 0.1],
    };
    let cube = Shape::Cuboid {
        half_extents: [0.05, 0.05, 0.05],
    };
    let world = CollisionWorld::new(
        &robot,
        &[("table".into(), Iso3::identity(), table)],
        &[("cube".into(), cube)],
    )
    .unwrap();
    // The cube sinks 1 cm into the table; the ball is clear of the cube but in the table.
    let objects = [ObjectPose::new(0.0, 0.0, 0.14, 0.0)];
    let in_table = [robot.tool_pose(&[0.5, 0.0, 0.0])];
    let scope = |moving: &'static [usize]| CheckScope {
        moving_objects: Some(moving),
        allowed: &[],
        only_object: Some(0),
    };
    // The robot's own pairs are left out, and a cube at rest is not tested against its
    // support; a moving one is.
    assert!(world.is_free(&in_table, &objects, scope(&[])));
    assert!(world.clearance(&in_table, &objects, scope(&[]), 10.0) > 0.3);
    assert!(!world.is_free(&in_table, &objects, scope(&[0])));
    // The ball against the cube counts either way.
    let at_cube = [robot.tool_pose(&[0.0, 0.0, 0.25])];
    assert!(!world.is_free(&at_cube, &objects, scope(&[])));
    assert!(!world.is_free(&at_cube, &objects, CheckScope::ALL));
}

mod pretests {
    //! The pre-tests (bounding spheres, a box's distance to the other's sphere) against
    //! parry's exact answers, for every kind of shape at random poses.

    use proptest::prelude::*;

    use super::super::body::{Body, Part, Placed, bodies_hit, each_part_pair, parts_gap, to_pose};
    use super::*;

    fn shape() -> impl Strategy<Value = Shape> {
        let size = 0.02..0.6f64;
        prop_oneof![
            size.clone().prop_map(|radius| Shape::Sphere { radius }),
            [size.clone(), size.clone(), size.clone()]
                .prop_map(|half_extents| Shape::Cuboid { half_extents }),
            (size.clone(), size.clone()).prop_map(|(radius, half_height)| Shape::Cylinder {
                radius,
                half_height
            }),
            (size.clone(), size.clone()).prop_map(|(radius, half_height)| Shape::Capsule {
                radius,
                half_height
            }),
            // A tetrahedron with a corner at the origin, and more points.
            (
                prop::collection::vec([-0.4..0.4f64, -0.4..0.4, -0.4..0.4], 0..4),
                size
            )
                .prop_map(|(mut points, s)| {
                    points.extend([[0.0; 3], [s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s]]);
                    Shape::Convex { points }
                }),
        ]
    }

    fn pose() -> impl Strategy<Value = Iso3> {
        (
            [-0.8..0.8f64, -0.8..0.8, -0.8..0.8],
            [-3.2..3.2f64, -3.2..3.2, -3.2..3.2],
        )
            .prop_map(|(t, r)| Iso3::new(Vec3::new(t[0], t[1], t[2]), Vec3::new(r[0], r[1], r[2])))
    }

    /// A body of one to three parts at local poses.
    fn body() -> impl Strategy<Value = (Vec<(Iso3, Shape)>, Iso3)> {
        (prop::collection::vec((pose(), shape()), 1..4), pose())
    }

    fn build(parts: &[(Iso3, Shape)]) -> Body {
        let parts = parts
            .iter()
            .map(|(local, s)| Part::new(*local, s).expect("a valid shape"))
            .collect();
        Body::new("b".into(), parts)
    }

    /// parry's answer for every part pair, without any pre-test.
    fn exact_hit(a: &Placed, b: &Placed) -> bool {
        each_part_pair(a, b, |x, _, y, _| {
            let px = to_pose(&(a.pose * x.local)) * x.fix;
            let py = to_pose(&(b.pose * y.local)) * y.fix;
            let hit = query::intersection_test(&px, &*x.shape, &py, &*y.shape)
                .expect("supported shapes")
                .intersecting;
            if hit {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .is_break()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// A pair parry finds intersecting is never called free, and the lower bound of the
        /// gap never exceeds parry's distance.
        #[test]
        fn the_pre_tests_never_call_a_colliding_pair_free((pa, wa) in body(), (pb, wb) in body()) {
            let (ba, bb) = (build(&pa), build(&pb));
            let a = Placed { id: BodyId::Link(0), body: &ba, pose: wa, centre: wa * ba.centre };
            let b = Placed { id: BodyId::Obstacle(0), body: &bb, pose: wb, centre: wb * bb.centre };
            let exact = exact_hit(&a, &b);
            prop_assert_eq!(bodies_hit(&a, &b), exact);
            // The body spheres hold every part.
            for (body, placed) in [(&ba, &a), (&bb, &b)] {
                for p in &body.parts {
                    let c = placed.pose * p.centre;
                    prop_assert!((c - placed.centre).norm() + p.radius <= body.radius + 1e-9);
                }
            }
            let _ = each_part_pair(&a, &b, |x, cx, y, cy| {
                let px = to_pose(&(a.pose * x.local)) * x.fix;
                let py = to_pose(&(b.pose * y.local)) * y.fix;
                let d = query::distance(&px, &*x.shape, &py, &*y.shape).expect("supported").distance;
                if let Some(gap) = parts_gap(x, cx, &a.pose, y, cy, &b.pose, f64::INFINITY) {
                    assert!(gap <= d + 1e-9, "bound {gap} above the distance {d}");
                }
                // Beyond a finite limit no bound is returned only when the parts are that far.
                if parts_gap(x, cx, &a.pose, y, cy, &b.pose, 0.05).is_none() {
                    assert!(d >= 0.05 - 1e-9, "dropped at distance {d}");
                }
                ControlFlow::Continue(())
            });
        }

        /// The world's answers agree with parry's: a link against an obstacle and an object.
        #[test]
        fn the_world_agrees_with_parry(
            (link, _) in body(),
            obstacle in (shape(), pose()),
            object in (shape(), pose()),
            at in [-1.0..1.0f64, -1.0..1.0, -1.0..1.0],
        ) {
            let robot = crate::test_ball::Ball::with_link(link.clone());
            let world = CollisionWorld::new(
                &robot,
                &[("wall".into(), obstacle.1, obstacle.0.clone())],
                &[("box".into(), object.0.clone())],
            )
            .unwrap();
            let q = [at[0], at[1], at[2]];
            let poses = [robot.tool_pose(&q)];
            let o = object.1;
            // Object poses are upright with a yaw.
            let (_, _, y) = o.rotation.euler_angles();
            let objects = [ObjectPose::new(o.translation.x, o.translation.y, o.translation.z, y)];
            let bl = build(&link);
            let bw = build(&[(Iso3::identity(), obstacle.0)]);
            let bo = build(&[(Iso3::identity(), object.0)]);
            fn placed(id: BodyId, body: &Body, pose: Iso3) -> Placed<'_> {
                Placed { id, body, pose, centre: pose * body.centre }
            }
            let l = placed(BodyId::Link(0), &bl, poses[0]);
            let w = placed(BodyId::Obstacle(0), &bw, obstacle.1);
            let ob = placed(BodyId::Object(0), &bo, objects[0].isometry());
            let hits = [exact_hit(&l, &w), exact_hit(&l, &ob), exact_hit(&ob, &w)];
            let free = !hits.iter().any(|&h| h);
            prop_assert_eq!(world.is_free(&poses, &objects, CheckScope::ALL), free);
            let first = world.first_collision(&poses, &objects, CheckScope::ALL);
            prop_assert_eq!(first.is_none(), free);
            if let Some((a, b)) = first {
                let pair = |x: BodyId, y: BodyId| (a == x && b == y) || (a == y && b == x);
                prop_assert!(
                    (hits[0] && pair(BodyId::Link(0), BodyId::Obstacle(0)))
                        || (hits[1] && pair(BodyId::Link(0), BodyId::Object(0)))
                        || (hits[2] && pair(BodyId::Object(0), BodyId::Obstacle(0))),
                    "{:?} does not collide", (a, b)
                );
            }
            prop_assert_eq!(
                world.object_obstacle_collision(0, &objects[0]).is_some(),
                hits[2]
            );
        }
    }
}
