//! `Transit`: a straight line in the robot's joint space with every object left where it is.

use mopl_core::{
    Config, Contact, Primitive, PrimitiveKind, Problem, PropagateCtx, Propagation, Segment,
};
use serde::Deserialize;

/// Parameters of [`Transit`] (none yet; the struct keeps scenario files forward compatible).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransitParams {}

/// Moves the robot on a straight joint-space line; objects unchanged.
#[derive(Debug, Clone)]
pub struct Transit {
    name: String,
}

impl Transit {
    /// The primitive, registered as `name`.
    pub fn new(name: impl Into<String>, _params: TransitParams) -> Self {
        Transit { name: name.into() }
    }

    /// The motion from `from` to the robot configuration `q`, objects unmoved; `None` when the
    /// robot is already there.
    pub fn line_to(&self, from: &Config, q: &[f64]) -> Option<Segment> {
        if from.robot.as_slice() == q {
            return None;
        }
        let to = Config {
            robot: q.to_vec(),
            objects: from.objects.clone(),
        };
        Some(Segment::line(&self.name, Contact::FREE, from.clone(), to))
    }
}

impl Default for Transit {
    fn default() -> Self {
        Transit::new("transit", TransitParams::default())
    }
}

impl Primitive for Transit {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transit
    }

    fn straight_line_shortcuts(&self) -> bool {
        true
    }

    /// Useful when only the robot differs and nothing is held (every object rests on a
    /// support: a transit cannot let go of an object in the air).
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        from.robot != towards.robot
            && from.objects.iter().all(|o| problem.support_of(o).is_some())
            && from
                .moved_objects(towards, problem.tolerance)
                .next()
                .is_none()
    }

    fn propagate(&self, from: &Config, towards: &Config, _ctx: &mut PropagateCtx) -> Propagation {
        Propagation {
            segments: self.line_to(from, &towards.robot).into_iter().collect(),
            reached: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use mopl_core::PropagateCtx;
    use mopl_core::conformance::{UniformSampler, check_primitive};

    use super::*;
    use crate::fixtures::{can_at, floor, rng};

    fn transit() -> Transit {
        Transit::new("transit", TransitParams::default())
    }

    #[test]
    fn a_transit_drives_straight_to_the_robot_target_and_nowhere_else() {
        let p = floor(vec![Box::new(transit())]);
        let from = p.start.clone();
        let mut towards = from.clone();
        towards.robot = vec![-1.0, 0.5];
        let t = transit();
        assert!(t.is_useful(&from, &towards, &p));
        let out = t.propagate(&from, &towards, &mut PropagateCtx::new(&p, &mut rng(1)));
        assert!(out.reached);
        let [seg] = &out.segments[..] else {
            panic!("one segment, got {:?}", out.segments);
        };
        assert_eq!(seg.contact, Contact::FREE);
        assert_eq!(seg.primitive, "transit");
        assert_eq!(seg.waypoints, vec![from.clone(), towards.clone()]);
        // Nothing to do where the robot already is, and no object can move with it.
        assert!(!t.is_useful(&from, &from, &p));
        assert!(!t.is_useful(&from, &can_at(&towards, 1.0, 0.0, 0.5), &p));
    }

    #[test]
    fn a_transit_obeys_the_primitive_laws() {
        let p = floor(vec![Box::new(transit())]);
        let report = check_primitive(&transit(), &p, &UniformSampler, &mut rng(2), 20).unwrap();
        assert!(
            report.moved > 0 && report.reached == report.moved,
            "{report:?}"
        );
    }
}
