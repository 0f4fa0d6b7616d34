//! The 7-DoF arm scenarios KUKA TABLE and KUKA CABINET solved for several seeds, every plan
//! accepted by the independent validator; on the table each cylinder is carried, into the
//! cabinet each is pushed.

use mopl_core::Contact;
use mopl_tests::{build, solved_valid};

#[test]
fn kuka_table_solves_and_validates_for_several_seeds() {
    let b = build("kuka_table");
    for seed in 1..=3 {
        let plan = solved_valid(&b, seed, &format!("kuka_table seed {seed}"));
        let transfers = plan.contact_counts(&b.problem.contact_kinds)["hold"];
        assert!(
            transfers >= 3,
            "seed {seed}: each cylinder changes tables in the hand"
        );
    }
}

#[test]
fn kuka_cabinet_solves_and_validates_for_several_seeds() {
    let b = build("kuka_cabinet");
    for seed in [5, 7] {
        let plan = solved_valid(&b, seed, &format!("kuka_cabinet seed {seed}"));
        // No carry can lower an object into the cabinet: each cylinder's last move is a push.
        for object in 0..b.problem.objects.len() {
            let last = plan
                .segments
                .iter()
                .rev()
                .find(|s| s.contact.object == Some(object))
                .expect("every cylinder moves");
            assert!(
                b.problem.contact_name(&last.contact) == "push",
                "seed {seed}: cylinder {object} ends in the cabinet by {}",
                last.primitive
            );
        }
    }
}

#[test]
fn an_arm_push_leaves_the_way_it_came() {
    use mopl_core::{Config, ObjectPose, PropagateCtx, Rng};
    use rand::SeedableRng;
    let b = build("kuka_table");
    let p = &b.problem;
    let push = p.primitive("push_exterior").expect("bundled");
    let mut towards: Config = p.start.clone();
    let o = p.start.objects[2];
    towards.objects[2] = ObjectPose::new(o.x + 0.05, o.y, o.z, o.yaw);
    let mut rng = Rng::seed_from_u64(1);
    let mut ctx = PropagateCtx::new(p, &mut rng);
    let prop = push.propagate(&p.start, &towards, &mut ctx);
    let k = prop
        .segments
        .iter()
        .position(|s| Some(s.contact) == p.contact("push", 2))
        .expect("the third cylinder is pushed");
    let pushed = prop.segments[k].end();
    assert!(pushed.objects[2].approx_eq(&towards.objects[2], 1e-9));
    let [retreat] = &prop.segments[k + 1..] else {
        panic!("one retreat follows the push");
    };
    assert_eq!(retreat.contact, Contact::FREE);
    assert_eq!(retreat.primitive, "push_exterior");
    // The scenario approaches from 5 cm behind the push; the hand leaves 5 cm back along it.
    let (t0, t1) = (
        p.robot.tool_pose(&pushed.robot),
        p.robot.tool_pose(&retreat.end().robot),
    );
    let back = t1.translation.vector - t0.translation.vector;
    assert!(
        (back - nalgebra::Vector3::new(-0.05, 0.0, 0.0)).norm() < 1e-5,
        "{back:?}"
    );
    assert_eq!(retreat.end().objects, pushed.objects);
}
