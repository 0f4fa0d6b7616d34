//! The cost of a plan as RMR* optimises it (eq. 1 of Schmitt et al., "Optimal, Sampling-Based
//! Manipulation Planning", ICRA 2017): the joint-space
//! length of every motion plus a fixed cost per change of contact; and its check against the
//! cost a planner claims, which the validator's callers make.

use crate::space::joint_distance;
use crate::trajectory::Trajectory;

/// Joint-space length of `plan` (every piece between consecutive waypoints) plus
/// `transition_cost` for each pair of consecutive segments whose contacts differ.
pub fn path_cost(plan: &Trajectory, transition_cost: f64) -> f64 {
    let length: f64 = plan
        .segments
        .iter()
        .flat_map(|s| s.waypoints.windows(2))
        .map(|w| joint_distance(&w[0].robot, &w[1].robot))
        .sum();
    let changes = plan
        .segments
        .windows(2)
        .filter(|w| w[0].contact != w[1].contact)
        .count();
    length + transition_cost * changes as f64
}

/// Relative difference allowed between a claimed and a recomputed cost: the planner sums its
/// graph's edges, the check the plan's waypoints, so the two differ by rounding only.
pub const COST_TOLERANCE: f64 = 1e-9;

/// Recomputes `plan`'s cost and compares it with `claimed`; the recomputed cost, or a message
/// with both.
pub fn check_cost(plan: &Trajectory, transition_cost: f64, claimed: f64) -> Result<f64, String> {
    let cost = path_cost(plan, transition_cost);
    if (cost - claimed).abs() <= COST_TOLERANCE * cost.abs().max(1.0) {
        Ok(cost)
    } else {
        Err(format!(
            "the plan's cost is {cost:.9} (joint-space length plus {transition_cost} per change \
             of contact), but the planner claims {claimed:.9}"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Contact, ContactKind, ContactKinds};
    use crate::space::{Config, ObjectPose};
    use crate::trajectory::Segment;

    fn at(q: f64) -> Config {
        Config {
            robot: vec![q, 0.0],
            objects: vec![ObjectPose::new(0.0, 0.0, 0.0, 0.0)],
        }
    }

    #[test]
    fn length_plus_a_cost_per_change_of_contact() {
        let seg = |contact, a: f64, b: f64| Segment::line("s", contact, at(a), at(b));
        let kinds = ContactKinds::new([ContactKind::hold()]).unwrap();
        let hold = Contact::with(kinds.id("hold").unwrap(), 0);
        let plan = Trajectory {
            segments: vec![
                seg(Contact::FREE, 0.0, 1.0),
                seg(Contact::FREE, 1.0, 1.5),
                seg(hold, 1.5, 3.5),
                seg(Contact::FREE, 3.5, 3.0),
            ],
        };
        // 1 + 0.5 + 2 + 0.5 of motion, two changes of contact.
        assert!((path_cost(&plan, 3.0) - 10.0).abs() < 1e-12);
        assert!(check_cost(&plan, 3.0, 10.0).is_ok());
        let e = check_cost(&plan, 3.0, 9.0).unwrap_err();
        assert!(
            e.contains("10.000000000") && e.contains("claims 9.0"),
            "{e}"
        );
    }
}
