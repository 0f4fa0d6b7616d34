//! The scenario file as written (RON), kept apart from the runtime types it is built into.
//!
//! Every struct denies unknown fields, so a misspelt field is an error rather than a silent
//! default. Plugin parameters stay raw text ([`RawValue`]) until the plugin's own factory
//! deserializes them, which is why these types borrow from the file's text.

use ron::value::RawValue;
use serde::Deserialize;

/// A whole scenario file: `Scenario( … )`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scenario")]
pub struct ScenarioSpec<'a> {
    /// Short name, used in reports (by convention the file name without `.ron`).
    pub name: String,
    /// What the task is, for people.
    #[serde(default)]
    pub description: String,
    /// The robot: a registered robot kind and its parameters.
    #[serde(borrow)]
    pub robot: PluginSpec<'a>,
    /// Fixed obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Movable objects, with their start poses and goals.
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    /// Horizontal surfaces objects rest on.
    #[serde(default)]
    pub supports: Vec<SupportSpec>,
    /// Free-space region where held objects may be sampled; none by default.
    #[serde(default)]
    pub sampling_box: Option<SamplingBoxSpec>,
    /// The robot's start joint vector.
    pub start: Vec<f64>,
    /// The robot's goal, one entry per joint.
    pub goal: Vec<CoordGoalSpec>,
    /// Tolerance of `Fixed` and `Range` goals; 1e-6 when left out.
    #[serde(default)]
    pub goal_tolerance: Option<f64>,
    /// Largest coordinate change between two collision checks along a motion.
    pub resolution: f64,
    /// The primitives the robot may apply, in order.
    #[serde(borrow)]
    pub primitives: Vec<PluginSpec<'a>>,
    /// The sampler.
    #[serde(borrow)]
    pub sampler: PluginSpec<'a>,
    /// The metric.
    #[serde(borrow)]
    pub metric: PluginSpec<'a>,
    /// The planner.
    #[serde(borrow)]
    pub planner: PluginSpec<'a>,
    /// The default planning budget (s).
    pub timeout: f64,
}

/// A plugin instance: `(kind: "push", name: "push_far", params: (stand_off: 0.41))`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Plugin")]
pub struct PluginSpec<'a> {
    /// The registered name of the factory.
    pub kind: String,
    /// The instance name (a primitive's segment label); the kind when left out.
    #[serde(default)]
    pub name: Option<String>,
    /// Parameters, deserialized by the factory; `()` when left out.
    #[serde(borrow, default)]
    pub params: Option<&'a RawValue>,
}

impl PluginSpec<'_> {
    /// The instance name: `name`, else `kind`.
    pub fn instance_name(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.kind)
    }
}

/// A collision shape, centred on its owner's origin; cylinders and capsules stand along z.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Shape")]
pub enum ShapeSpec {
    /// `Sphere(radius: r)`.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// `Cuboid(half_extents: (hx, hy, hz))`: a box of size 2·hx × 2·hy × 2·hz.
    Cuboid {
        /// Half extents (m).
        half_extents: (f64, f64, f64),
    },
    /// `Cylinder(radius: r, half_height: h)`: height 2·h.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half height (m).
        half_height: f64,
    },
    /// `Capsule(radius: r, half_height: h)`; the half height excludes the caps.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half height of the straight part (m).
        half_height: f64,
    },
    /// `Convex(points: [(x, y, z), …])`: the convex hull of at least four points.
    Convex {
        /// Points in the shape's frame (m).
        points: Vec<(f64, f64, f64)>,
    },
}

/// A fixed obstacle.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Obstacle")]
pub struct ObstacleSpec {
    /// Name, unique among obstacles and objects.
    pub name: String,
    /// Its shape.
    pub shape: ShapeSpec,
    /// Where the shape's centre is (m).
    pub position: (f64, f64, f64),
    /// Rotation about the world z axis (rad); 0 when left out.
    #[serde(default)]
    pub yaw: f64,
}

/// A movable object.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Object")]
pub struct ObjectSpec {
    /// Name, unique among obstacles and objects.
    pub name: String,
    /// Its shape.
    pub shape: ShapeSpec,
    /// Start position of its centre (m); it must rest on a support.
    pub start: (f64, f64, f64),
    /// Start yaw (rad); 0 when left out.
    #[serde(default)]
    pub start_yaw: f64,
    /// Where it must end up; anywhere when left out.
    #[serde(default)]
    pub goal: ObjectGoalSpec,
}

/// The goal of one object.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, rename = "ObjectGoal")]
pub enum ObjectGoalSpec {
    /// Any pose.
    #[default]
    Free,
    /// `At(x, y, z)`: its centre at this point, any yaw.
    At(f64, f64, f64),
    /// `Pose(x: …, y: …, z: …, yaw: …, up: …)`: per coordinate; coordinates left out are free.
    /// `up: (0, 0, -1)` asks for the object's own −z axis to point up: bottom up.
    Pose {
        /// Centre x.
        #[serde(default)]
        x: CoordGoalSpec,
        /// Centre y.
        #[serde(default)]
        y: CoordGoalSpec,
        /// Centre z.
        #[serde(default)]
        z: CoordGoalSpec,
        /// Yaw (rad).
        #[serde(default)]
        yaw: CoordGoalSpec,
        /// An axis of the object's own frame that must end pointing straight up; any way up
        /// when left out.
        #[serde(default)]
        up: Option<(f64, f64, f64)>,
    },
}

/// The goal of one coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(rename = "CoordGoal")]
pub enum CoordGoalSpec {
    /// `Fixed(v)`: exactly v (within the goal tolerance).
    Fixed(f64),
    /// `Free`: any value.
    #[default]
    Free,
    /// `Range(lo, hi)`: any value in [lo, hi].
    Range(f64, f64),
}

/// A horizontal support surface: the rectangle its objects' centres may occupy, at a height.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Support")]
pub struct SupportSpec {
    /// Name, unique among supports.
    pub name: String,
    /// Range of object centre x (m).
    pub x: (f64, f64),
    /// Range of object centre y (m).
    pub y: (f64, f64),
    /// Height of a resting object's centre (m).
    pub z: f64,
}

/// An axis-aligned box in free space.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "SamplingBox")]
pub struct SamplingBoxSpec {
    /// Lower corner (m).
    pub min: (f64, f64, f64),
    /// Upper corner (m).
    pub max: (f64, f64, f64),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn goal(text: &str) -> Result<ObjectGoalSpec, ron::error::SpannedError> {
        crate::load::ron_options().from_str(text)
    }

    #[test]
    fn object_goals_read_as_written() {
        assert_eq!(goal("Free").unwrap(), ObjectGoalSpec::Free);
        assert_eq!(
            goal("At(1, 2, 0.5)").unwrap(),
            ObjectGoalSpec::At(1.0, 2.0, 0.5)
        );
        assert_eq!(
            goal("Pose(x: Range(0, 1), yaw: Fixed(0.5))").unwrap(),
            ObjectGoalSpec::Pose {
                x: CoordGoalSpec::Range(0.0, 1.0),
                y: CoordGoalSpec::Free,
                z: CoordGoalSpec::Free,
                yaw: CoordGoalSpec::Fixed(0.5),
                up: None,
            }
        );
        assert_eq!(
            goal("Pose(z: Fixed(0.5), up: (0, 0, -1))").unwrap(),
            ObjectGoalSpec::Pose {
                x: CoordGoalSpec::Free,
                y: CoordGoalSpec::Free,
                z: CoordGoalSpec::Fixed(0.5),
                yaw: CoordGoalSpec::Free,
                up: Some((0.0, 0.0, -1.0)),
            }
        );
        let e = goal("Pose(x: Free, w: Free)").unwrap_err();
        assert!(
            matches!(e.code, ron::Error::NoSuchStructField { .. }),
            "{e}"
        );
    }

    #[test]
    fn plugin_params_stay_raw() {
        let text = "(kind: \"push\", params: (stand_off: 0.41))";
        let p: PluginSpec = crate::load::ron_options().from_str(text).unwrap();
        assert_eq!(p.instance_name(), "push");
        assert_eq!(p.params.unwrap().get_ron().trim(), "(stand_off: 0.41)");
    }
}
