//! The values the joints off a chain are held at: the scenario's `hold`, a mimic joint's rule,
//! or the joint's zero brought within its limits; a `hold` entry that names no such joint, or
//! a value out of range, is an error naming the joint.

use std::collections::{BTreeMap, HashMap};

use mopl_core::robot::JointLimit;

use super::joint;
use crate::RobotError;

/// The value each moving joint off the chain is held at: the scenario's, else its mimic
/// rule's, else its zero brought within its limits. A name in `hold` that is not such a joint,
/// or a value outside the joint's limits, is an error.
pub(super) fn held_values<'u>(
    urdf: &'u urdf_rs::Robot,
    path: &[usize],
    branch: &[usize],
    hold: &BTreeMap<String, f64>,
) -> Result<HashMap<&'u str, f64>, RobotError> {
    let moving = |j: &urdf_rs::Joint| !matches!(j.joint_type, urdf_rs::JointType::Fixed);
    let held: Vec<&urdf_rs::Joint> = branch
        .iter()
        .map(|&j| &urdf.joints[j])
        .filter(|j| moving(j))
        .collect();
    for (name, &v) in hold {
        let Some(j) = held.iter().find(|j| &j.name == name) else {
            let on_chain = path.iter().any(|&j| &urdf.joints[j].name == name);
            return Err(RobotError::BadHold {
                joint: name.clone(),
                reason: if on_chain {
                    "the joint is on the planned chain: its value is the plan's, not held".into()
                } else if urdf.joints.iter().any(|j| &j.name == name) {
                    "the joint is fixed, or not below the chain's root".into()
                } else {
                    "the URDF has no such joint".into()
                },
                known: held.iter().map(|j| j.name.clone()).collect(),
            });
        };
        let l = joint(j)?.limits.unwrap_or(JointLimit { min: v, max: v });
        if !(v.is_finite() && l.contains(v, 1e-9)) {
            return Err(RobotError::BadHold {
                joint: name.clone(),
                reason: format!("{v} is outside the joint's limits [{}, {}]", l.min, l.max),
                known: Vec::new(),
            });
        }
    }
    let mut values: HashMap<&str, f64> = HashMap::new();
    for j in &held {
        if let Some(&v) = hold.get(&j.name) {
            values.insert(&j.name, v);
        } else if j.mimic.is_none() {
            let l = joint(j)?
                .limits
                .unwrap_or(JointLimit { min: 0.0, max: 0.0 });
            values.insert(&j.name, 0.0_f64.clamp(l.min, l.max));
        }
    }
    // Mimic joints follow their leaders; a chain of mimics resolves one link per round.
    let mut left: Vec<&urdf_rs::Joint> = held
        .iter()
        .copied()
        .filter(|j| !values.contains_key(j.name.as_str()))
        .collect();
    while !left.is_empty() {
        let before = left.len();
        left.retain(|j| {
            let m = j.mimic.as_ref().expect("only mimic joints are left");
            let Some(&lead) = values.get(m.joint.as_str()) else {
                return true;
            };
            let v = m.multiplier.unwrap_or(1.0) * lead + m.offset.unwrap_or(0.0);
            values.insert(&j.name, v);
            false
        });
        if left.len() == before {
            let j = left[0];
            return Err(RobotError::BadHold {
                joint: j.name.clone(),
                reason: format!(
                    "it mimics `{}`, which is not a held joint: give it a value in `hold`",
                    j.mimic.as_ref().map_or("", |m| m.joint.as_str())
                ),
                known: Vec::new(),
            });
        }
    }
    Ok(values)
}
