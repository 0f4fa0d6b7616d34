//! A holonomic planar base: joints x, y and optionally yaw, one rigid body at a fixed height, an
//! analytic inverse kinematics for its tool (the body's centre).

use mopl_core::robot::{IkGoal, InverseKinematics, JointLimit, Link, Orientation, Robot};
use mopl_core::{Iso3, Rng, Shape, Vec3};
use serde::Deserialize;

use crate::RobotError;

/// Parameters of a planar base, as a scenario gives them.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarBaseParams {
    /// Range of the x joint (m).
    pub x: (f64, f64),
    /// Range of the y joint (m).
    pub y: (f64, f64),
    /// Range of the yaw joint (rad); no yaw joint when absent.
    #[serde(default)]
    pub yaw: Option<(f64, f64)>,
    /// Height of the body's centre (m).
    pub z: f64,
    /// The body's collision shape, centred on the tool frame.
    pub body: Shape,
}

/// The robot built from [`PlanarBaseParams`].
#[derive(Debug, Clone)]
pub struct PlanarBase {
    limits: Vec<JointLimit>,
    links: Vec<Link>,
    z: f64,
    /// Farthest point of the body from its centre.
    reach: f64,
}

impl PlanarBase {
    /// Checks the parameters and builds the robot.
    pub fn new(p: PlanarBaseParams) -> Result<PlanarBase, RobotError> {
        let mut limits = Vec::new();
        let mut push = |joint: &str, (min, max): (f64, f64)| {
            if !(min.is_finite() && max.is_finite() && min <= max) {
                return Err(RobotError::BadLimits {
                    joint: joint.into(),
                    min,
                    max,
                });
            }
            limits.push(JointLimit { min, max });
            Ok(())
        };
        push("x", p.x)?;
        push("y", p.y)?;
        if let Some(yaw) = p.yaw {
            push("yaw", yaw)?;
        }
        if !p.z.is_finite() {
            return Err(RobotError::BadParams(format!(
                "`z` must be a finite number, got {}",
                p.z
            )));
        }
        let r = p.body.bounding_radius();
        if !(r.is_finite() && r > 0.0) {
            return Err(RobotError::NotPositive {
                field: "the bounding radius of `body`".into(),
                value: r,
            });
        }
        Ok(PlanarBase {
            reach: r,
            limits,
            links: vec![Link {
                name: "base".into(),
                shapes: vec![(Iso3::identity(), p.body)],
            }],
            z: p.z,
        })
    }

    /// Height of the body.
    pub fn z(&self) -> f64 {
        self.z
    }

    fn pose(&self, q: &[f64]) -> Iso3 {
        let yaw = if self.limits.len() > 2 { q[2] } else { 0.0 };
        Iso3::new(Vec3::new(q[0], q[1], self.z), Vec3::new(0.0, 0.0, yaw))
    }
}

impl Robot for PlanarBase {
    fn name(&self) -> &str {
        "planar_base"
    }

    fn limits(&self) -> &[JointLimit] {
        &self.limits
    }

    fn joint_name(&self, dof: usize) -> Option<&str> {
        (dof < self.limits.len()).then(|| ["x", "y", "yaw"][dof])
    }

    fn joint_turns(&self, dof: usize) -> bool {
        dof == 2 && self.limits.len() > 2
    }

    fn links(&self) -> &[Link] {
        &self.links
    }

    fn link_poses(&self, q: &[f64], out: &mut [Iso3]) {
        out[0] = self.pose(q);
    }

    fn tool_pose(&self, q: &[f64]) -> Iso3 {
        self.pose(q)
    }

    fn tool_links(&self) -> &[usize] {
        &[0]
    }

    /// Translation plus the body's reach times the turn.
    fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64 {
        let t = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        if self.limits.len() > 2 {
            t + self.reach * (a[2] - b[2]).abs()
        } else {
            t
        }
    }

    fn ik(&self) -> Option<&dyn InverseKinematics> {
        Some(self)
    }
}

impl InverseKinematics for PlanarBase {
    /// Analytic: x, y from the target position; yaw from the target orientation when the base has
    /// a yaw joint, else the orientation must be free. Fails outside the limits or off the
    /// body's plane.
    fn solve(&self, goal: &IkGoal, seed: &[f64], _rng: &mut Rng) -> Option<Vec<f64>> {
        if (goal.position.z - self.z).abs() > 1e-6 {
            return None;
        }
        let mut q = vec![goal.position.x, goal.position.y];
        if self.limits.len() > 2 {
            let yaw = match goal.orientation {
                Orientation::Free | Orientation::FreeAbout { .. } => seed.get(2).copied()?,
                Orientation::Fixed(r) => {
                    let (roll, pitch, yaw) = r.euler_angles();
                    if roll.abs() > 1e-6 || pitch.abs() > 1e-6 {
                        return None;
                    }
                    yaw
                }
            };
            q.push(yaw);
        } else if let Orientation::Fixed(r) = goal.orientation {
            if r.angle() > 1e-6 {
                return None;
            }
        }
        self.within_limits(&q, 0.0).then_some(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mopl_core::Point3;
    use proptest::prelude::*;
    use rand::SeedableRng;

    fn base(yaw: bool) -> PlanarBase {
        PlanarBase::new(PlanarBaseParams {
            x: (-2.5, 2.5),
            y: (-2.5, 2.5),
            yaw: yaw.then_some((-3.2, 3.2)),
            z: 0.5,
            body: Shape::Sphere { radius: 0.2 },
        })
        .unwrap()
    }

    proptest! {
        #[test]
        fn ik_inverts_fk(x in -2.5..2.5_f64, y in -2.5..2.5_f64, yaw in -3.1..3.1_f64) {
            let b = base(true);
            let q = vec![x, y, yaw];
            let t = b.tool_pose(&q);
            let goal = IkGoal {
                position: Point3::from(t.translation.vector),
                orientation: Orientation::Fixed(t.rotation),
            };
            let mut rng = mopl_core::Rng::seed_from_u64(0);
            let s = b.solve(&goal, &[0.0, 0.0, 0.0], &mut rng).unwrap();
            for (a, b) in s.iter().zip(&q) {
                prop_assert!((a - b).abs() < 1e-9);
            }
        }
    }

    proptest! {
        #[test]
        fn displacement_bounds_every_point(a in prop::collection::vec(-2.0..2.0_f64, 3), b in prop::collection::vec(-2.0..2.0_f64, 3), t in 0.0..1.0_f64) {
            // A point on the body's rim moves no farther than the bound.
            let base = base(true);
            let rim = nalgebra::Point3::new(0.2, 0.0, 0.0);
            let m: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + (y - x) * t).collect();
            let moved = (base.tool_pose(&m) * rim - base.tool_pose(&a) * rim).norm();
            prop_assert!(moved <= base.max_displacement(&a, &b) + 1e-12);
        }
    }

    #[test]
    fn ik_refuses_out_of_reach_targets() {
        let b = base(false);
        let mut rng = mopl_core::Rng::seed_from_u64(0);
        let far = IkGoal {
            position: Point3::new(3.0, 0.0, 0.5),
            orientation: Orientation::Free,
        };
        assert!(b.solve(&far, &[0.0, 0.0], &mut rng).is_none());
        let high = IkGoal {
            position: Point3::new(0.0, 0.0, 0.9),
            orientation: Orientation::Free,
        };
        assert!(b.solve(&high, &[0.0, 0.0], &mut rng).is_none());
    }

    #[test]
    fn bad_limits_are_rejected() {
        let e = PlanarBase::new(PlanarBaseParams {
            x: (1.0, -1.0),
            y: (-1.0, 1.0),
            yaw: None,
            z: 0.5,
            body: Shape::Sphere { radius: 0.2 },
        })
        .unwrap_err();
        assert!(matches!(e, RobotError::BadLimits { .. }));
    }
}
