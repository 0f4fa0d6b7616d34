//! Fuzz target `scenario`: arbitrary text through the scenario loader and `build` with the
//! default registry. Any input may be refused with an error; none may panic.

#![no_main]

use std::sync::LazyLock;

use libfuzzer_sys::fuzz_target;
use mopl_scenarios::Registry;

// Built once: the registry is immutable and the same for every input.
static REGISTRY: LazyLock<Registry> = LazyLock::new(Registry::with_defaults);

fuzz_target!(|data: &[u8]| {
    // Scenario files are text; the loader takes `&str`, so bytes that are not UTF-8 never reach it.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scenario) = mopl_scenarios::load_str(text, "fuzz.ron", None) {
        // Errors are expected for most inputs; only a panic is a finding.
        let _ = scenario.build(&REGISTRY);
    }
});
