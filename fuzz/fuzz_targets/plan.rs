//! Fuzz target `plan`: arbitrary bytes as a plan file (`mopl-plan/2`, or the first format)
//! through the plan-file reader and the independent validator, `mopl_core::validate`, against
//! bundled scenarios. Any plan may be refused or found invalid; none may panic.

#![no_main]

use std::path::Path;
use std::sync::LazyLock;

use libfuzzer_sys::fuzz_target;
use mopl_core::{Problem, ValidationOptions};
use mopl_scenarios::Registry;
use mopl_scenarios::planfile::PlanFile;

/// Built once each: building a scenario takes far longer than validating most inputs, and the
/// validator only reads the problem (its collision counters are atomic). Built as `mopl
/// validate` builds it: the problem alone.
fn problem(name: &str) -> Problem {
    mopl_scenarios::load(name)
        .and_then(|s| s.build_problem(&Registry::with_defaults()))
        .unwrap_or_else(|e| panic!("bundled scenario `{name}` does not build: {e}"))
}
static MOBILE_BLOCKED: LazyLock<Problem> = LazyLock::new(|| problem("mobile_blocked"));
static KUKA_TABLE: LazyLock<Problem> = LazyLock::new(|| problem("kuka_table"));

fuzz_target!(|data: &[u8]| {
    // Plan files are JSON text; as `mopl validate`, refuse bytes that are not UTF-8 up front.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(plan) = PlanFile::from_json(text, Path::new("fuzz.json")) else {
        return;
    };
    let opts = ValidationOptions::default();
    // The arm scenario too when the first byte is odd, so the arm's code is fuzzed as well; the
    // byte lets the fuzzer choose (`{` is odd, leading white space even).
    let problems: &[&Problem] = if data.first().is_some_and(|b| b % 2 == 1) {
        &[&MOBILE_BLOCKED, &KUKA_TABLE]
    } else {
        &[&MOBILE_BLOCKED]
    };
    for p in problems {
        if let Ok(t) = plan.trajectory(&p.contact_kinds) {
            let _ = mopl_core::validate(p, &t, &opts);
        }
    }
});
