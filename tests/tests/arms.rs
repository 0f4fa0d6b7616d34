//! The 7-DoF arm scenario KUKA TABLE solved for several seeds, every plan accepted by the
//! independent validator and moving each cylinder by carrying it.

use mopl_core::{ValidationOptions, validate};
use mopl_tests::{build, run, solved};

#[test]
fn kuka_table_solves_and_validates_for_several_seeds() {
    let b = build("kuka_table");
    for seed in 1..=3 {
        let plan = solved(&run(&b, seed), &format!("kuka_table seed {seed}"));
        validate(&b.problem, &plan, &ValidationOptions::default())
            .unwrap_or_else(|v| panic!("seed {seed}: {v}"));
        let (_, _, transfers) = plan.primitive_counts();
        assert!(
            transfers >= 3,
            "seed {seed}: each cylinder changes tables in the hand"
        );
    }
}
