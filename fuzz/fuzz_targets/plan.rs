//! Fuzz target `plan`: arbitrary bytes as a plan file (`mopl-plan/1` JSON) through the
//! independent validator, `mopl_core::validate`, against bundled scenarios. Any plan may be
//! found invalid; none may panic.

#![no_main]

use std::sync::LazyLock;

use libfuzzer_sys::fuzz_target;
use mopl_core::{Problem, Trajectory, ValidationOptions};
use mopl_scenarios::Registry;
use serde::Deserialize;

/// The plan file as `mopl validate` reads it. Its type (`PlanFile`,
/// mopl-scenarios/src/cli/planfile.rs) belongs to the `mopl` binary, not the library, so its
/// fields are repeated here, as strict, and serde_json decodes floats the same way (its
/// `float_roundtrip` feature, as in mopl-scenarios).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanFile {
    format: String,
    // Only checked for being there: `mopl validate` warns about a mismatch, nothing more.
    #[allow(dead_code)]
    scenario: String,
    #[allow(dead_code)]
    planner: String,
    #[allow(dead_code)]
    seed: u64,
    trajectory: Trajectory,
}

/// Built once each: building a scenario takes far longer than validating most inputs, and the
/// validator only reads the problem (its collision counters are atomic).
fn problem(name: &str) -> Problem {
    mopl_scenarios::load(name)
        .and_then(|s| s.build(&Registry::with_defaults()))
        .unwrap_or_else(|e| panic!("bundled scenario `{name}` does not build: {e}"))
        .problem
}
static MOBILE_BLOCKED: LazyLock<Problem> = LazyLock::new(|| problem("mobile_blocked"));
static KUKA_TABLE: LazyLock<Problem> = LazyLock::new(|| problem("kuka_table"));

fuzz_target!(|data: &[u8]| {
    // Plan files are JSON text; as `mopl validate`, refuse bytes that are not UTF-8 up front.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(plan) = serde_json::from_str::<PlanFile>(text) else {
        return;
    };
    if plan.format != "mopl-plan/1" {
        return;
    }
    let opts = ValidationOptions::default();
    let _ = mopl_core::validate(&MOBILE_BLOCKED, &plan.trajectory, &opts);
    // The arm scenario too when the first byte is odd, so the arm's code is fuzzed as well; the
    // byte lets the fuzzer choose (`{` is odd, leading white space even).
    if data.first().is_some_and(|b| b % 2 == 1) {
        let _ = mopl_core::validate(&KUKA_TABLE, &plan.trajectory, &opts);
    }
});
