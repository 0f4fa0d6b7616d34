//! One grasp model for every plugin that holds objects, primitives and planners alike: a grasp
//! is the object's pose in the tool frame, and a family of grasps is a tool orientation in the
//! object frame, offsets of the tool's centre along object axes, and optionally a free turn
//! about an axis of the object (a round object's own).
//!
//! The validator does not use this model: it checks an attachment by recomputing the object's
//! pose in the tool frame from the plan ([`crate::contact::Motion::Attached`]).

use nalgebra::{Translation3, Unit, UnitQuaternion};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::robot::{IkGoal, Orientation};
use crate::space::ObjectPose;
use crate::{Iso3, Point3, Rng, Vec3};

/// A grasp: the object's pose in the tool frame (tool frame → object frame), fixed while the
/// object is held.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Grasp(pub Iso3);

impl Grasp {
    /// The grasp of an object at `object` by the tool at `tool`.
    pub fn of(tool: &Iso3, object: &ObjectPose) -> Grasp {
        Grasp(tool.inverse() * object.isometry())
    }

    /// The tool pose that holds an object at `object` in this grasp.
    pub fn tool_pose(&self, object: &ObjectPose) -> Iso3 {
        object.isometry() * self.0.inverse()
    }

    /// The pose of the object held in this grasp by the tool at `tool`.
    pub fn object_pose(&self, tool: &Iso3) -> Iso3 {
        tool * self.0
    }
}

/// An offset of the tool's centre in a [`GraspFamily`]: `u · scale` along `axis` (object frame),
/// `u` in `range`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraspOffset {
    /// The direction, in the object frame.
    pub axis: Vec3,
    /// Metres per unit of `u` (an object half extent, so ranges are fractions of it).
    pub scale: f64,
    /// The range of `u`.
    pub range: (f64, f64),
}

/// A family of grasps of one object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspFamily {
    /// The tool frame's rotation in the object frame.
    pub rotation: UnitQuaternion<f64>,
    /// The tool frame's origin in the object frame with every offset 0.
    pub centre: Vec3,
    /// Offsets of the tool's origin, sampled independently.
    pub offsets: Vec<GraspOffset>,
    /// An axis of the object frame about which the tool may turn freely (through the origin's
    /// line along it): a round object looks the same at any turn, and inverse kinematics picks
    /// the turn.
    pub free_turn: Option<Unit<Vec3>>,
}

impl GraspFamily {
    /// The family of one tool orientation `rotation` (object frame) at `centre`, without offsets
    /// or free turn.
    pub fn fixed(rotation: UnitQuaternion<f64>, centre: Vec3) -> GraspFamily {
        GraspFamily {
            rotation,
            centre,
            offsets: Vec::new(),
            free_turn: None,
        }
    }

    /// The tool frame in the object frame for offsets `u` (one per offset; missing ones 0).
    pub fn tool_in_object(&self, u: &[f64]) -> Iso3 {
        let shift = self
            .offsets
            .iter()
            .zip(u)
            .map(|(o, u)| o.axis * (u * o.scale))
            .reduce(|a, b| a + b);
        // A zero centre is not added: signed zeros of the offsets survive, so grasps replay
        // bit for bit.
        let origin = match shift {
            Some(d) if self.centre == Vec3::zeros() => d,
            Some(d) => self.centre + d,
            None => self.centre,
        };
        Iso3::from_parts(Translation3::from(origin), self.rotation)
    }

    /// The grasp for offsets `u`.
    pub fn grasp(&self, u: &[f64]) -> Grasp {
        Grasp(self.tool_in_object(u).inverse())
    }

    /// A grasp with each offset uniform in its range (drawn in order; a range of one value
    /// gives it without a draw).
    pub fn sample(&self, rng: &mut Rng) -> Grasp {
        let u: Vec<f64> = self
            .offsets
            .iter()
            .map(|o| {
                let (lo, hi) = o.range;
                if hi > lo {
                    rng.random_range(lo..=hi)
                } else {
                    0.5 * (lo + hi)
                }
            })
            .collect();
        self.grasp(&u)
    }

    /// The inverse-kinematics goal of grasping an object at `object` with every offset 0: the
    /// tool at the grasp's centre, oriented as the family says, free to turn about the free
    /// axis where there is one.
    pub fn ik_goal(&self, object: &ObjectPose) -> IkGoal {
        let iso = object.isometry();
        let nominal = object.rotation() * self.rotation;
        IkGoal {
            position: iso * Point3::from(self.centre),
            orientation: match self.free_turn {
                Some(axis) => Orientation::FreeAbout {
                    axis: Unit::new_unchecked(object.rotation() * axis.into_inner()),
                    nominal,
                },
                None => Orientation::Fixed(nominal),
            },
        }
    }

    /// Does the tool at `tool` hold an object at `object` in a grasp of this family with every
    /// offset 0 (any turn about the free axis), to within `tolerance` (m, and the free axis's
    /// tilt)?
    pub fn holds(&self, tool: &Iso3, object: &ObjectPose, tolerance: f64) -> bool {
        let g = self.ik_goal(object);
        let dp = (tool.translation.vector - g.position.coords).norm();
        let turn_ok = match g.orientation {
            Orientation::FreeAbout { axis, nominal } => {
                // A turn about the free axis leaves the axis where it is.
                let rel = tool.rotation * nominal.inverse();
                (rel * axis.into_inner() - axis.into_inner()).norm() <= tolerance
            }
            Orientation::Fixed(r) => tool.rotation.angle_to(&r) <= tolerance,
            Orientation::Free => true,
        };
        dp <= tolerance && turn_ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn from_above() -> GraspFamily {
        GraspFamily {
            rotation: UnitQuaternion::from_euler_angles(0.0, std::f64::consts::PI, 0.0),
            centre: Vec3::new(0.0, 0.0, 0.02),
            offsets: Vec::new(),
            free_turn: Some(Vec3::z_axis()),
        }
    }

    #[test]
    fn a_grasp_puts_tool_and_object_back_where_they_were() {
        let object = ObjectPose::new(0.5, -0.2, 0.4, 0.7);
        let tool = Iso3::new(Vec3::new(0.1, 0.2, 0.9), Vec3::new(0.3, -0.2, 1.0));
        let g = Grasp::of(&tool, &object);
        let back = g.tool_pose(&object);
        assert!((back.translation.vector - tool.translation.vector).norm() < 1e-12);
        assert!(back.rotation.angle_to(&tool.rotation) < 1e-12);
        let o = g.object_pose(&tool);
        assert!((o.translation.vector - object.isometry().translation.vector).norm() < 1e-12);
    }

    #[test]
    fn a_family_holds_its_goal_at_any_turn_about_its_free_axis() {
        let f = from_above();
        let object = ObjectPose::new(0.5, -0.2, 0.4, 0.7);
        let g = f.ik_goal(&object);
        assert!((g.position - Point3::new(0.5, -0.2, 0.42)).norm() < 1e-12);
        let Orientation::FreeAbout { nominal, .. } = g.orientation else {
            panic!("a free turn");
        };
        let at = |turn: f64| {
            Iso3::from_parts(
                Translation3::from(g.position.coords),
                UnitQuaternion::from_axis_angle(&Vec3::z_axis(), turn) * nominal,
            )
        };
        assert!(f.holds(&at(0.0), &object, 1e-9));
        assert!(f.holds(&at(1.3), &object, 1e-9));
        let tilted = Iso3::from_parts(
            Translation3::from(g.position.coords),
            UnitQuaternion::from_axis_angle(&Vec3::x_axis(), 0.1) * nominal,
        );
        assert!(!f.holds(&tilted, &object, 1e-6));
        let fixed = GraspFamily {
            free_turn: None,
            ..from_above()
        };
        assert!(fixed.holds(&at(0.0), &object, 1e-9) && !fixed.holds(&at(1.3), &object, 1e-6));
    }

    #[test]
    fn offsets_move_the_tool_within_their_ranges() {
        let f = GraspFamily {
            offsets: vec![
                GraspOffset {
                    axis: Vec3::x(),
                    scale: 0.03,
                    range: (0.0, 0.5),
                },
                GraspOffset {
                    axis: Vec3::y(),
                    scale: 0.03,
                    range: (-0.5, 0.5),
                },
            ],
            centre: Vec3::zeros(),
            ..from_above()
        };
        let mut rng = Rng::seed_from_u64(3);
        for _ in 0..50 {
            let t = f.sample(&mut rng).0.inverse().translation.vector;
            assert!(
                (0.0..=0.015).contains(&t.x) && t.y.abs() <= 0.015 && t.z == 0.0,
                "{t}"
            );
        }
        let t = f.grasp(&[0.5, -0.5]).0.inverse().translation.vector;
        assert!((t - Vec3::new(0.015, -0.015, 0.0)).norm() < 1e-15);
    }
}
