//! `mopl check`, and the same checks run before `plan` and `bench`: a scenario whose goal no
//! plan can reach stops with its reason, file and line, instead of running to its timeout.

use std::process::ExitCode;

use super::commands::{Failure, Loaded};
use crate::check::{Located, describe_robot, errors};
use crate::cli::say;
use crate::{Built, Scenario};

/// `mopl check`: builds the scenario, prints what its robot model holds and every static
/// finding; exit 0 without errors (warnings allowed), 2 with one.
pub fn check(loaded: &Loaded, built: &Built) -> Result<ExitCode, Failure> {
    let problem = &built.problem;
    say!(
        "{}: scenario `{}`",
        loaded.scenario.origin(),
        loaded.scenario.name()
    );
    for line in describe_robot(&*problem.robot) {
        say!("{line}");
    }
    let names: Vec<&str> = problem.primitives.iter().map(|p| p.name()).collect();
    say!(
        "{} obstacles, {} objects, {} supports; primitives: {}; planner: {}",
        problem.world.obstacle_count(),
        problem.objects.len(),
        problem.supports.len(),
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(", ")
        },
        built.planner.name()
    );
    let found = loaded.scenario.check(built);
    for f in &found {
        say!("{f}");
    }
    let e = errors(&found);
    let w = found.len() - e;
    say!("{}", tally(e, w));
    Ok(if e == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

/// "no errors", "1 error", "3 errors".
fn count(k: usize, what: &str) -> String {
    match k {
        0 => format!("no {what}s"),
        1 => format!("1 {what}"),
        _ => format!("{k} {what}s"),
    }
}

fn tally(errors: usize, warnings: usize) -> String {
    format!("{}, {}", count(errors, "error"), count(warnings, "warning"))
}

/// The checks before planning: warnings go to standard error, and an error ends the command
/// (exit 2) with every error found.
pub fn preflight(scenario: &Scenario, built: &Built) -> Result<(), Failure> {
    let found: Vec<Located> = scenario.check(built);
    let (bad, warn): (Vec<&Located>, Vec<&Located>) = found
        .iter()
        .partition(|l| l.finding.severity == mopl_core::Severity::Error);
    for w in warn {
        eprintln!("{w}");
    }
    if bad.is_empty() {
        return Ok(());
    }
    let lines: Vec<String> = bad.iter().map(ToString::to_string).collect();
    Err(format!(
        "{}\nno plan can exist ({}; `mopl check` lists every finding)",
        lines.join("\n"),
        count(bad.len(), "error")
    ))
}
