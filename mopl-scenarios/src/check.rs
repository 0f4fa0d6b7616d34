//! `mopl check`: the static checks of a built scenario's problem ([`mopl_core::diagnose`]),
//! each finding placed at the line and column of the part of the file it is about, and what
//! the robot's model holds (its joints in order, the joints held off the chain, the
//! self-collision pairs left out), so nothing the model does is silent.

use std::fmt;

use mopl_core::diagnose::diagnose;
use mopl_core::{BodyId, Finding, Robot, Severity, Subject};
use rand::SeedableRng;

use crate::Location;
use crate::build::Built;
use crate::load::{Scenario, Source};

/// Seed of the checks' own random stream (IK restarts): a check gives the same findings every
/// time, and planning's streams are untouched.
const SEED: u64 = 0xc4ec;

/// One finding, placed in the file.
#[derive(Debug, Clone)]
pub struct Located {
    /// Where the part it is about is written.
    pub at: Location,
    /// What was found.
    pub finding: Finding,
    /// The bodies involved and where each is declared (none for the robot's links, which its
    /// own file declares).
    pub declared: Vec<(String, Location)>,
}

impl fmt::Display for Located {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {}: {}",
            self.at, self.finding.severity, self.finding.message
        )?;
        for (name, at) in &self.declared {
            write!(
                f,
                "; `{name}` is declared at {}:{}:{}",
                at.origin, at.line, at.column
            )?;
        }
        Ok(())
    }
}

impl Scenario {
    /// Where the spec path `path` (`goal`, `objects[2].start`) is written in the file.
    pub fn locate(&self, path: &str) -> Location {
        *Source::new(self.text(), self.origin()).at(path)
    }

    /// The static findings of `built` (this scenario, built), errors first, each placed in
    /// the file.
    pub fn check(&self, built: &Built) -> Vec<Located> {
        let problem = &built.problem;
        let mut rng = mopl_core::Rng::seed_from_u64(SEED);
        let mut found: Vec<Located> = diagnose(problem, &mut rng)
            .into_iter()
            .map(|finding| {
                let path = match finding.subject {
                    Subject::RobotGoal => "goal".to_owned(),
                    Subject::ObjectStart(i) => format!("objects[{i}].start"),
                    Subject::ObjectGoal(i) => format!("objects[{i}].goal"),
                    Subject::Primitive(i) => format!("primitives[{i}]"),
                };
                let declared = finding
                    .bodies
                    .iter()
                    .filter_map(|b| {
                        let path = match *b {
                            BodyId::Obstacle(o) => format!("obstacles[{o}]"),
                            BodyId::Object(k) => format!("objects[{k}]"),
                            _ => return None,
                        };
                        Some((problem.world.name(*b).to_owned(), self.locate(&path)))
                    })
                    .collect();
                Located {
                    at: self.locate(&path),
                    finding,
                    declared,
                }
            })
            .collect();
        found.sort_by_key(|l| l.finding.severity);
        found
    }
}

/// The robot's model as `mopl check` prints it: its joints in order (the order of `start`
/// and `goal`) with their ranges, the joints held off the chain, and the self-collision pairs
/// checked and left out.
pub fn describe_robot(robot: &dyn Robot) -> Vec<String> {
    let mut out = vec![format!(
        "robot `{}`: {} joints, {} links",
        robot.name(),
        robot.dof(),
        robot.links().len()
    )];
    for (j, l) in robot.limits().iter().enumerate() {
        let unit = if robot.joint_turns(j) { "rad" } else { "" };
        let name = robot
            .joint_name(j)
            .map_or_else(|| format!("joint {j}"), str::to_owned);
        out.push(
            format!("  [{j}] {name} [{}, {}] {unit}", l.min, l.max)
                .trim_end()
                .to_owned(),
        );
    }
    let held = robot.held_joints();
    if !held.is_empty() {
        let list: Vec<String> = held.iter().map(|(n, v)| format!("{n} = {v}")).collect();
        out.push(format!("held off the chain: {}", list.join(", ")));
    }
    let link = |i: usize| robot.links()[i].name.as_str();
    out.push(format!(
        "self-collision: {} link pairs checked",
        robot.self_collision_pairs().len()
    ));
    let left = robot.self_collision_exclusions();
    if !left.is_empty() {
        let list: Vec<String> = left
            .iter()
            .map(|&(a, b)| format!("{}–{}", link(a), link(b)))
            .collect();
        out.push(format!(
            "  left out, touching in every sampled configuration: {}",
            list.join(", ")
        ));
    }
    out
}

/// How many findings are errors.
pub fn errors(found: &[Located]) -> usize {
    found
        .iter()
        .filter(|l| l.finding.severity == Severity::Error)
        .count()
}
