//! The composed space X = R × O1 × … × On: configurations, samples with undefined subspaces,
//! and straight-line interpolation whose endpoints are exact.

use serde::{Deserialize, Serialize};

use crate::robot::JointLimit;

/// The layout of X: the robot's joint limits and the number of objects.
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    /// Joint limits of the robot subspace R, one per degree of freedom.
    pub robot_limits: Vec<JointLimit>,
    /// Number of object subspaces.
    pub objects: usize,
}

impl Space {
    /// Degrees of freedom of the robot.
    pub fn robot_dof(&self) -> usize {
        self.robot_limits.len()
    }
}

/// The pose of one object: position of its centre and yaw about the world z axis.
/// Objects stand upright on supports or are held upright, so four numbers suffice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectPose {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Centre z (m).
    pub z: f64,
    /// Yaw about world z (rad).
    pub yaw: f64,
}

impl ObjectPose {
    /// A pose from its four numbers.
    pub const fn new(x: f64, y: f64, z: f64, yaw: f64) -> Self {
        Self { x, y, z, yaw }
    }

    /// The centre as a point.
    pub fn position(&self) -> crate::Point3 {
        crate::Point3::new(self.x, self.y, self.z)
    }

    /// The pose as an isometry (rotation about z).
    pub fn isometry(&self) -> crate::Iso3 {
        crate::Iso3::new(
            crate::Vec3::new(self.x, self.y, self.z),
            crate::Vec3::new(0.0, 0.0, self.yaw),
        )
    }

    /// Euclidean distance between the centres.
    pub fn distance(&self, other: &ObjectPose) -> f64 {
        ((self.x - other.x).powi(2) + (self.y - other.y).powi(2) + (self.z - other.z).powi(2))
            .sqrt()
    }

    /// Largest coordinate difference (yaw as a wrapped angle).
    pub fn max_delta(&self, other: &ObjectPose) -> f64 {
        (self.x - other.x)
            .abs()
            .max((self.y - other.y).abs())
            .max((self.z - other.z).abs())
            .max(angle_diff(self.yaw, other.yaw).abs())
    }

    /// True when every coordinate differs by at most `eps`. On the nearest-neighbour hot path:
    /// exits at the first differing coordinate and wraps the yaw only when it must.
    #[inline]
    pub fn approx_eq(&self, other: &ObjectPose, eps: f64) -> bool {
        (self.x - other.x).abs() <= eps
            && (self.y - other.y).abs() <= eps
            && (self.z - other.z).abs() <= eps
            && ((self.yaw - other.yaw).abs() <= eps || angle_diff(self.yaw, other.yaw).abs() <= eps)
    }

    /// Linear interpolation; `t = 0` gives `self` and `t = 1` gives `to`, bit for bit.
    pub fn lerp(&self, to: &ObjectPose, t: f64) -> ObjectPose {
        ObjectPose {
            x: lerp(self.x, to.x, t),
            y: lerp(self.y, to.y, t),
            z: lerp(self.z, to.z, t),
            yaw: lerp(self.yaw, self.yaw + angle_diff(to.yaw, self.yaw), t),
        }
        .with_exact_end(to, t)
    }

    fn with_exact_end(self, to: &ObjectPose, t: f64) -> ObjectPose {
        if t >= 1.0 { *to } else { self }
    }
}

/// `to - from` wrapped into (-π, π].
pub fn angle_diff(to: f64, from: f64) -> f64 {
    let d = (to - from).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// Scalar interpolation that returns its endpoints exactly at `t = 0` and `t = 1`.
pub fn lerp(a: f64, b: f64, t: f64) -> f64 {
    if t <= 0.0 {
        a
    } else if t >= 1.0 {
        b
    } else {
        a + (b - a) * t
    }
}

/// A fully defined point of X.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// Joint vector of the robot.
    pub robot: Vec<f64>,
    /// Pose of every object.
    pub objects: Vec<ObjectPose>,
}

impl Config {
    /// Straight-line interpolation in every subspace; exact endpoints.
    pub fn lerp(&self, to: &Config, t: f64) -> Config {
        if t <= 0.0 {
            return self.clone();
        }
        if t >= 1.0 {
            return to.clone();
        }
        Config {
            robot: self
                .robot
                .iter()
                .zip(&to.robot)
                .map(|(a, b)| lerp(*a, *b, t))
                .collect(),
            objects: self
                .objects
                .iter()
                .zip(&to.objects)
                .map(|(a, b)| a.lerp(b, t))
                .collect(),
        }
    }

    /// Interpolation into an existing buffer (no allocation on the hot path).
    pub fn lerp_into(&self, to: &Config, t: f64, out: &mut Config) {
        out.robot.clear();
        out.robot.extend(
            self.robot
                .iter()
                .zip(&to.robot)
                .map(|(a, b)| lerp(*a, *b, t)),
        );
        out.objects.clear();
        out.objects.extend(
            self.objects
                .iter()
                .zip(&to.objects)
                .map(|(a, b)| a.lerp(b, t)),
        );
    }

    /// The largest change of any single coordinate between two configurations; the unit in which
    /// collision-checking resolution is measured (metres for positions, radians for angles).
    pub fn max_delta(&self, other: &Config) -> f64 {
        let r = self
            .robot
            .iter()
            .zip(&other.robot)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        self.objects
            .iter()
            .zip(&other.objects)
            .fold(r, |m, (a, b)| m.max(a.max_delta(b)))
    }

    /// Euclidean distance of the robot joint vectors.
    pub fn robot_distance(&self, other: &Config) -> f64 {
        joint_distance(&self.robot, &other.robot)
    }

    /// True when both configurations agree within `eps` in every coordinate.
    pub fn approx_eq(&self, other: &Config, eps: f64) -> bool {
        self.robot.len() == other.robot.len()
            && self.objects.len() == other.objects.len()
            && self.max_delta(other) <= eps
    }

    /// Indices of the objects whose pose differs by more than `eps`.
    pub fn moved_objects<'a>(
        &'a self,
        other: &'a Config,
        eps: f64,
    ) -> impl Iterator<Item = usize> + 'a {
        self.objects
            .iter()
            .zip(&other.objects)
            .enumerate()
            .filter(move |(_, (a, b))| !a.approx_eq(b, eps))
            .map(|(i, _)| i)
    }
}

/// Euclidean distance between two joint vectors.
pub fn joint_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// A point of X whose subspaces may be undefined (`None`): nearest-neighbour search completes an
/// undefined subspace with the neighbour's own value, so it costs nothing in the metric.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sample {
    /// The robot's joints, if defined.
    pub robot: Option<Vec<f64>>,
    /// Each object's pose, if defined.
    pub objects: Vec<Option<ObjectPose>>,
}

impl Sample {
    /// A sample with every subspace defined.
    pub fn full(c: &Config) -> Sample {
        Sample {
            robot: Some(c.robot.clone()),
            objects: c.objects.iter().map(|o| Some(*o)).collect(),
        }
    }

    /// A sample with every subspace undefined.
    pub fn undefined(objects: usize) -> Sample {
        Sample {
            robot: None,
            objects: vec![None; objects],
        }
    }

    /// Fills the undefined subspaces with `base`'s values.
    pub fn complete(&self, base: &Config) -> Config {
        Config {
            robot: self.robot.clone().unwrap_or_else(|| base.robot.clone()),
            objects: self
                .objects
                .iter()
                .zip(&base.objects)
                .map(|(s, b)| s.unwrap_or(*b))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pose() -> impl Strategy<Value = ObjectPose> {
        (-5.0..5.0, -5.0..5.0, -1.0..2.0, -4.0..4.0)
            .prop_map(|(x, y, z, w): (f64, f64, f64, f64)| ObjectPose::new(x, y, z, w))
    }

    fn config() -> impl Strategy<Value = Config> {
        (
            prop::collection::vec(-3.0..3.0_f64, 3),
            prop::collection::vec(pose(), 2),
        )
            .prop_map(|(robot, objects)| Config { robot, objects })
    }

    proptest! {
        #[test]
        fn interpolation_endpoints_are_exact(a in config(), b in config()) {
            prop_assert_eq!(a.lerp(&b, 0.0), a.clone());
            prop_assert_eq!(a.lerp(&b, 1.0), b.clone());
            let mut buf = a.clone();
            a.lerp_into(&b, 1.0, &mut buf);
            prop_assert_eq!(buf, b);
        }

        #[test]
        fn interpolation_stays_between(a in config(), b in config(), t in 0.0..1.0_f64) {
            let m = a.lerp(&b, t);
            for ((x, y), z) in a.robot.iter().zip(&b.robot).zip(&m.robot) {
                prop_assert!(*z >= x.min(*y) - 1e-12 && *z <= x.max(*y) + 1e-12);
            }
            // Moving along the line never overshoots the total change.
            prop_assert!(a.max_delta(&m) <= a.max_delta(&b) + 1e-12);
        }

        #[test]
        fn angle_diff_is_wrapped(a in -20.0..20.0_f64, b in -20.0..20.0_f64) {
            let d = angle_diff(a, b);
            prop_assert!(d > -std::f64::consts::PI - 1e-12 && d <= std::f64::consts::PI + 1e-12);
            prop_assert!(((b + d - a).rem_euclid(std::f64::consts::TAU)).min(
                std::f64::consts::TAU - (b + d - a).rem_euclid(std::f64::consts::TAU)) < 1e-9);
        }
    }

    #[test]
    fn complete_takes_base_for_undefined() {
        let base = Config {
            robot: vec![1.0, 2.0],
            objects: vec![ObjectPose::new(0.0, 0.0, 0.5, 0.0); 2],
        };
        let mut s = Sample::undefined(2);
        s.objects[1] = Some(ObjectPose::new(1.0, 1.0, 0.5, 0.0));
        let c = s.complete(&base);
        assert_eq!(c.robot, base.robot);
        assert_eq!(c.objects[0], base.objects[0]);
        assert_eq!(c.objects[1].x, 1.0);
    }
}
