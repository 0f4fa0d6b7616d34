//! The composed space X = R × O1 × … × On: object poses, configurations, samples with undefined
//! subspaces, and straight-line interpolation whose endpoints are exact.

use nalgebra::{Quaternion, UnitQuaternion};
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

/// The attitude of an object that stands as its shape is modelled.
pub const UPRIGHT: UnitQuaternion<f64> =
    UnitQuaternion::new_unchecked(Quaternion::new(1.0, 0.0, 0.0, 0.0));

/// The pose of one object: position of its centre, yaw about the world z axis and, for an object
/// not standing as modelled (a cube resting on another face, or held at a slant), its attitude.
/// The rotation is `Rz(yaw) · attitude`; poses built from a rotation
/// ([`ObjectPose::from_isometry`]) take the attitude with no turn about the vertical (the swing of
/// a swing–twist split), so every rotation has one pose. Upright objects (every MOPL task) keep
/// the identity attitude, which plan files leave out.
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
    /// The object's own rotation, applied before the yaw; [`UPRIGHT`] for an upright object.
    #[serde(default = "upright", skip_serializing_if = "is_identity")]
    pub attitude: UnitQuaternion<f64>,
}

fn upright() -> UnitQuaternion<f64> {
    UPRIGHT
}

fn is_identity(q: &UnitQuaternion<f64>) -> bool {
    *q == UPRIGHT
}

/// Below this angle (rad) an attitude is taken for upright: it is rounding, not a tilt.
const UPRIGHT_ANGLE: f64 = 1e-12;

impl ObjectPose {
    /// An upright pose from its four numbers.
    pub const fn new(x: f64, y: f64, z: f64, yaw: f64) -> Self {
        Self {
            x,
            y,
            z,
            yaw,
            attitude: UPRIGHT,
        }
    }

    /// The pose of an object whose frame is `iso`: the rotation split into a yaw about world z
    /// and an attitude with no such turn (identity when `iso` only yaws).
    pub fn from_isometry(iso: &crate::Iso3) -> ObjectPose {
        let t = iso.translation.vector;
        let q = iso.rotation.quaternion();
        // Swing–twist about z: the twist is the quaternion's projection onto (w, k). A half turn
        // about a horizontal axis has none, so its twist is taken as the identity.
        let n = (q.w * q.w + q.k * q.k).sqrt();
        let (yaw, twist) = if n > 1e-12 {
            let twist = UnitQuaternion::new_unchecked(Quaternion::new(q.w / n, 0.0, 0.0, q.k / n));
            (2.0 * q.k.atan2(q.w), twist)
        } else {
            (0.0, UPRIGHT)
        };
        let swing = twist.inverse() * iso.rotation;
        let attitude = if swing.angle() < UPRIGHT_ANGLE {
            UPRIGHT
        } else {
            swing
        };
        ObjectPose {
            x: t.x,
            y: t.y,
            z: t.z,
            yaw: angle_diff(yaw, 0.0),
            attitude,
        }
    }

    /// The same pose with another attitude.
    pub fn with_attitude(self, attitude: UnitQuaternion<f64>) -> ObjectPose {
        ObjectPose { attitude, ..self }
    }

    /// True when the object stands as modelled: only its yaw turns it.
    #[inline]
    pub fn is_upright(&self) -> bool {
        is_identity(&self.attitude)
    }

    /// The centre as a point.
    pub fn position(&self) -> crate::Point3 {
        crate::Point3::new(self.x, self.y, self.z)
    }

    /// The object's rotation: `Rz(yaw) · attitude`.
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        let yaw = UnitQuaternion::from_axis_angle(&crate::Vec3::z_axis(), self.yaw);
        if self.is_upright() {
            yaw
        } else {
            yaw * self.attitude
        }
    }

    /// The pose as an isometry.
    pub fn isometry(&self) -> crate::Iso3 {
        if self.is_upright() {
            crate::Iso3::new(
                crate::Vec3::new(self.x, self.y, self.z),
                crate::Vec3::new(0.0, 0.0, self.yaw),
            )
        } else {
            crate::Iso3::from_parts(
                nalgebra::Translation3::new(self.x, self.y, self.z),
                self.rotation(),
            )
        }
    }

    /// Euclidean distance between the centres.
    pub fn distance(&self, other: &ObjectPose) -> f64 {
        ((self.x - other.x).powi(2) + (self.y - other.y).powi(2) + (self.z - other.z).powi(2))
            .sqrt()
    }

    /// The angle (rad) between the two poses' rotations.
    pub fn turn_to(&self, other: &ObjectPose) -> f64 {
        if self.is_upright() && other.is_upright() {
            angle_diff(self.yaw, other.yaw).abs()
        } else {
            // From the relative turn's half-angle by atan2: acos of a dot product near 1 would
            // give 1e-8 for one and the same rotation.
            let d = self.rotation().inverse() * other.rotation();
            2.0 * d.imag().norm().atan2(d.w.abs())
        }
    }

    /// Largest coordinate difference; the rotations' difference counts as one angle.
    pub fn max_delta(&self, other: &ObjectPose) -> f64 {
        (self.x - other.x)
            .abs()
            .max((self.y - other.y).abs())
            .max((self.z - other.z).abs())
            .max(self.turn_to(other))
    }

    /// True when every coordinate differs by at most `eps`. On the nearest-neighbour hot path:
    /// exits at the first differing coordinate and wraps the yaw only when it must.
    #[inline]
    pub fn approx_eq(&self, other: &ObjectPose, eps: f64) -> bool {
        (self.x - other.x).abs() <= eps
            && (self.y - other.y).abs() <= eps
            && (self.z - other.z).abs() <= eps
            && if self.attitude == other.attitude {
                // Upright, or tilted alike: the yaws alone can differ.
                (self.yaw - other.yaw).abs() <= eps || angle_diff(self.yaw, other.yaw).abs() <= eps
            } else {
                self.turn_to(other) <= eps
            }
    }

    /// Linear interpolation (the rotation along the shorter arc); `t = 0` gives `self` and
    /// `t = 1` gives `to`, bit for bit.
    pub fn lerp(&self, to: &ObjectPose, t: f64) -> ObjectPose {
        if t <= 0.0 {
            return *self;
        }
        if t >= 1.0 {
            return *to;
        }
        if self.is_upright() && to.is_upright() {
            return ObjectPose::new(
                lerp(self.x, to.x, t),
                lerp(self.y, to.y, t),
                lerp(self.z, to.z, t),
                lerp(self.yaw, self.yaw + angle_diff(to.yaw, self.yaw), t),
            );
        }
        let rotation = self
            .rotation()
            .try_slerp(&to.rotation(), t, 1e-12)
            .unwrap_or_else(|| self.rotation());
        ObjectPose::from_isometry(&crate::Iso3::from_parts(
            nalgebra::Translation3::new(
                lerp(self.x, to.x, t),
                lerp(self.y, to.y, t),
                lerp(self.z, to.z, t),
            ),
            rotation,
        ))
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

    /// Of the objects that must move to reach `other` (by more than `eps`) and that `keep`
    /// accepts, the one whose centre is nearest to `point` (ties to the lower index): the
    /// object a primitive acts on next.
    pub fn nearest_moved_object(
        &self,
        other: &Config,
        eps: f64,
        point: &crate::Point3,
        keep: impl Fn(usize) -> bool,
    ) -> Option<usize> {
        self.moved_objects(other, eps)
            .filter(|&i| keep(i))
            .map(|i| (i, (self.objects[i].position() - point).norm_squared()))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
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
        fn poses_from_isometries_round_trip(
            t in prop::array::uniform3(-2.0..2.0_f64),
            axis in prop::array::uniform3(-1.0..1.0_f64),
            angle in -3.1..3.1_f64,
            yaw in -3.1..3.1_f64,
        ) {
            let v = crate::Vec3::from(axis);
            prop_assume!(v.norm() > 1e-3);
            let r = UnitQuaternion::from_axis_angle(&crate::Vec3::z_axis(), yaw)
                * UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(v), angle);
            let iso = crate::Iso3::from_parts(nalgebra::Translation3::from(crate::Vec3::from(t)), r);
            let p = ObjectPose::from_isometry(&iso);
            let back = p.isometry();
            prop_assert!((back.translation.vector - iso.translation.vector).norm() < 1e-12);
            prop_assert!(back.rotation.angle_to(&iso.rotation) < 1e-9);
            // The attitude has no turn about the vertical: the split is unique.
            prop_assert!(p.attitude.quaternion().k.abs() < 1e-9);
            // A pure yaw stays upright.
            let flat = crate::Iso3::new(crate::Vec3::from(t), crate::Vec3::new(0.0, 0.0, yaw));
            let f = ObjectPose::from_isometry(&flat);
            prop_assert!(f.is_upright());
            prop_assert!(angle_diff(f.yaw, yaw).abs() < 1e-12);
        }

        #[test]
        fn tilted_interpolation_has_exact_ends_and_turns_monotonically(
            a in -3.0..3.0_f64, b in -3.0..3.0_f64, s in 0.0..1.0_f64,
        ) {
            let p = ObjectPose::new(0.0, 0.0, 0.5, 0.2)
                .with_attitude(UnitQuaternion::from_axis_angle(&crate::Vec3::x_axis(), a));
            let q = ObjectPose::new(1.0, 0.0, 0.5, -0.4)
                .with_attitude(UnitQuaternion::from_axis_angle(&crate::Vec3::y_axis(), b));
            prop_assert_eq!(p.lerp(&q, 0.0), p);
            prop_assert_eq!(p.lerp(&q, 1.0), q);
            let m = p.lerp(&q, s);
            prop_assert!(p.turn_to(&m) <= p.turn_to(&q) + 1e-9);
            prop_assert!(p.max_delta(&m) <= p.max_delta(&q) + 1e-9);
            prop_assert!(m.approx_eq(&m, 0.0));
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
