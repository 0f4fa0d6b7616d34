//! Goal sets: per coordinate fixed, free or a range, and the projection of a sample onto them
//! (PROJ SAMP of Algorithm 1).

use serde::{Deserialize, Serialize};

use crate::Rng;
use crate::Vec3;
use crate::problem::Problem;
use crate::sampler::Sampler;
use crate::space::{Config, ObjectPose, Sample, angle_diff};
use nalgebra::{Unit, UnitQuaternion};

/// What the goal asks of one coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CoordGoal {
    /// Exactly this value (within the goal tolerance).
    Fixed(f64),
    /// Any value.
    Free,
    /// Any value in `[lo, hi]`.
    Range(f64, f64),
}

impl CoordGoal {
    /// Does `v` satisfy this coordinate's goal? `angular` wraps differences.
    pub fn accepts(&self, v: f64, tol: f64, angular: bool) -> bool {
        match *self {
            CoordGoal::Fixed(g) => {
                let d = if angular { angle_diff(v, g) } else { v - g };
                d.abs() <= tol
            }
            CoordGoal::Free => true,
            CoordGoal::Range(lo, hi) => v >= lo - tol && v <= hi + tol,
        }
    }

    /// The goal value nearest to `v`.
    pub fn project(&self, v: f64) -> f64 {
        match *self {
            CoordGoal::Fixed(g) => g,
            CoordGoal::Free => v,
            CoordGoal::Range(lo, hi) => v.clamp(lo, hi),
        }
    }

    /// True when the coordinate is pinned to one value.
    pub fn is_fixed(&self) -> bool {
        matches!(self, CoordGoal::Fixed(_))
    }
}

/// The goal of one object: x, y, z, yaw, and which way up it must end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectGoal {
    /// Per coordinate: x, y, z, yaw.
    pub coords: [CoordGoal; 4],
    /// An axis of the object's own frame that must point straight up (−z: bottom up), within
    /// the goal tolerance as an angle; `None`: any way up.
    #[serde(default)]
    pub up: Option<Unit<Vec3>>,
}

impl ObjectGoal {
    /// Any pose at all.
    pub const FREE: ObjectGoal = ObjectGoal {
        coords: [CoordGoal::Free; 4],
        up: None,
    };

    /// A fixed position with free yaw.
    pub fn at(x: f64, y: f64, z: f64) -> ObjectGoal {
        ObjectGoal {
            coords: [
                CoordGoal::Fixed(x),
                CoordGoal::Fixed(y),
                CoordGoal::Fixed(z),
                CoordGoal::Free,
            ],
            up: None,
        }
    }

    /// True when nothing is constrained.
    pub fn is_free(&self) -> bool {
        self.up.is_none() && self.coords.iter().all(|c| matches!(c, CoordGoal::Free))
    }

    /// The angle (rad) between the object's `up` axis at `p` and the vertical; 0 without one.
    pub fn tilt(&self, p: &ObjectPose) -> f64 {
        self.up.map_or(0.0, |up| {
            // By atan2: acos near ±1 would lose half the digits.
            let a = p.rotation() * up;
            a.x.hypot(a.y).atan2(a.z)
        })
    }

    /// Does `p` satisfy this goal?
    pub fn accepts(&self, p: &ObjectPose, tol: f64) -> bool {
        let v = [p.x, p.y, p.z, p.yaw];
        self.coords
            .iter()
            .zip(v)
            .enumerate()
            .all(|(i, (c, v))| c.accepts(v, tol, i == 3))
            && self.tilt(p) <= tol
    }

    /// The goal pose nearest to `p`: the coordinates projected, then the object turned by the
    /// least rotation that brings its `up` axis upright.
    pub fn project(&self, p: &ObjectPose) -> ObjectPose {
        let mut q = ObjectPose {
            x: self.coords[0].project(p.x),
            y: self.coords[1].project(p.y),
            z: self.coords[2].project(p.z),
            yaw: self.coords[3].project(p.yaw),
            ..*p
        };
        if let Some(up) = self.up {
            let r = q.rotation();
            let now = r * up;
            // Upside down, any horizontal axis is a least turn: x is taken.
            let fix = UnitQuaternion::rotation_between(&now, &Vec3::z()).unwrap_or_else(|| {
                UnitQuaternion::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
            });
            let turned = ObjectPose::from_isometry(&crate::Iso3::from_parts(
                nalgebra::Translation3::new(q.x, q.y, q.z),
                fix * r,
            ));
            q = ObjectPose {
                yaw: self.coords[3].project(turned.yaw),
                ..turned
            };
        }
        q
    }
}

/// A goal set X_G: per-coordinate constraints on the robot and on every object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Goal {
    /// Per robot joint.
    pub robot: Vec<CoordGoal>,
    /// Per object.
    pub objects: Vec<ObjectGoal>,
    /// Tolerance of `Fixed` and `Range` coordinates.
    pub tolerance: f64,
}

impl Goal {
    /// Is `c` in the goal set?
    pub fn contains(&self, c: &Config) -> bool {
        self.robot
            .iter()
            .zip(&c.robot)
            .all(|(g, v)| g.accepts(*v, self.tolerance, false))
            && self
                .objects
                .iter()
                .zip(&c.objects)
                .all(|(g, p)| g.accepts(p, self.tolerance))
    }

    /// True when the robot's goal is any configuration.
    pub fn robot_free(&self) -> bool {
        self.robot.iter().all(|g| matches!(g, CoordGoal::Free))
    }

    /// PROJ SAMP: the goal configuration nearest to the sample. Subspaces undefined in the sample
    /// and not fixed by the goal are drawn from `sampler`.
    pub fn project(
        &self,
        s: &Sample,
        sampler: &dyn Sampler,
        problem: &Problem,
        rng: &mut Rng,
    ) -> Config {
        let robot = match &s.robot {
            Some(q) => self
                .robot
                .iter()
                .zip(q)
                .map(|(g, v)| g.project(*v))
                .collect(),
            None if self.robot.iter().all(CoordGoal::is_fixed) => {
                self.robot.iter().map(|g| g.project(0.0)).collect()
            }
            None => {
                let q = sampler.robot(problem, rng);
                self.robot
                    .iter()
                    .zip(&q)
                    .map(|(g, v)| g.project(*v))
                    .collect()
            }
        };
        let objects = self
            .objects
            .iter()
            .zip(&s.objects)
            .enumerate()
            .map(|(i, (g, o))| match o {
                Some(p) => g.project(p),
                None => g.project(&sampler.object_pose(problem, i, rng)),
            })
            .collect();
        Config { robot, objects }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinate_projection_lands_in_goal() {
        let g = ObjectGoal {
            coords: [
                CoordGoal::Fixed(1.0),
                CoordGoal::Range(-1.0, 1.0),
                CoordGoal::Free,
                CoordGoal::Free,
            ],
            up: None,
        };
        let p = g.project(&ObjectPose::new(3.0, 3.0, 0.5, 0.2));
        assert!(g.accepts(&p, 1e-12));
        assert_eq!((p.x, p.y, p.z, p.yaw), (1.0, 1.0, 0.5, 0.2));
    }

    #[test]
    fn bottom_up_accepts_a_flipped_object_and_projects_onto_it() {
        let g = ObjectGoal {
            up: Some(-Vec3::z_axis()),
            ..ObjectGoal::FREE
        };
        let upright = ObjectPose::new(0.0, 0.0, 0.5, 0.3);
        assert!(!g.accepts(&upright, 1e-9));
        assert!((g.tilt(&upright) - std::f64::consts::PI).abs() < 1e-12);
        let flip = UnitQuaternion::from_axis_angle(&Vec3::y_axis(), std::f64::consts::PI);
        let flipped = upright.with_attitude(flip);
        assert!(g.accepts(&flipped, 1e-9), "tilt {}", g.tilt(&flipped));
        // A quarter turn on its side projects to bottom up, the centre kept.
        let side = upright.with_attitude(UnitQuaternion::from_axis_angle(&Vec3::x_axis(), 1.2));
        let p = g.project(&side);
        assert!(g.accepts(&p, 1e-9), "tilt {}", g.tilt(&p));
        assert_eq!((p.x, p.y, p.z), (0.0, 0.0, 0.5));
    }

    #[test]
    fn fixed_angle_accepts_wrapped_values() {
        let c = CoordGoal::Fixed(std::f64::consts::PI);
        assert!(c.accepts(-std::f64::consts::PI, 1e-9, true));
        assert!(!c.accepts(-std::f64::consts::PI, 1e-9, false));
    }
}
