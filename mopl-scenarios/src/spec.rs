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
    #[serde(borrow, default)]
    pub primitives: Vec<PluginSpec<'a>>,
    /// Contact kinds declared in the file, besides those the registry's plugins declare: the
    /// rules the validator checks segments of each kind by.
    #[serde(default)]
    pub contacts: Vec<ContactKindSpec>,
    /// The sampler, for planners that draw samples (MOPL); left out for others.
    #[serde(borrow, default)]
    pub sampler: Option<PluginSpec<'a>>,
    /// The metric, for planners that measure distances (MOPL); left out for others.
    #[serde(borrow, default)]
    pub metric: Option<PluginSpec<'a>>,
    /// The nearest-neighbour index, for planners that search neighbours (MOPL); the planner's
    /// own choice when left out.
    #[serde(borrow, default)]
    pub index: Option<PluginSpec<'a>>,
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

/// A contact kind written in the file: `(name: "tow", object: (motion: Slides(straight: true),
/// touch: (when: Throughout, side: Ahead)))`. The validator checks segments of the kind by
/// these rules (see `mopl_core::contact`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "ContactKind")]
pub struct ContactKindSpec {
    /// Its name, as segments and plan files give it.
    pub name: String,
    /// The rules for the object in contact; none for a kind that touches nothing.
    #[serde(default)]
    pub object: Option<ObjectRulesSpec>,
}

/// The rules for the object of a contact kind.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "ObjectRules")]
pub struct ObjectRulesSpec {
    /// `Still`, `Slides(straight: bool)` or `Attached(round_twist: bool)`.
    pub motion: MotionSpec,
    /// `(when: Throughout | AtStart, side: Behind | Ahead | Any)`; no touch rule when left out.
    #[serde(default)]
    pub touch: Option<TouchSpec>,
}

/// How the object in contact may move.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Motion")]
pub enum MotionSpec {
    /// It does not move.
    Still,
    /// It slides on one support in its plane; with `straight`, along one line, never back.
    Slides {
        /// Along one straight line per segment.
        straight: bool,
    },
    /// It is fixed in the tool frame; with `round_twist` a round object may turn about its axis.
    Attached {
        /// A round object may twist in the hand.
        round_twist: bool,
    },
}

/// The tool touches the object.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Touch")]
pub struct TouchSpec {
    /// `Throughout` or `AtStart`.
    pub when: WhenSpec,
    /// `Behind`, `Ahead` or `Any` (the default).
    #[serde(default)]
    pub side: SideSpec,
}

/// When the tool must touch the object.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "When")]
pub enum WhenSpec {
    /// At every check point.
    Throughout,
    /// At the segment's start.
    AtStart,
}

/// Where the tool must be along the object's motion.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(rename = "Side")]
pub enum SideSpec {
    /// Behind its centre.
    Behind,
    /// Ahead of its centre.
    Ahead,
    /// Anywhere.
    #[default]
    Any,
}

impl ContactKindSpec {
    /// The core's declaration.
    pub fn kind(&self) -> mopl_core::ContactKind {
        use mopl_core::contact::{Motion, ObjectRules, Side, Touch, When};
        mopl_core::ContactKind {
            name: self.name.clone(),
            object: self.object.map(|o| ObjectRules {
                motion: match o.motion {
                    MotionSpec::Still => Motion::Still,
                    MotionSpec::Slides { straight } => Motion::Slides { straight },
                    MotionSpec::Attached { round_twist } => Motion::Attached { round_twist },
                },
                touch: o.touch.map(|t| Touch {
                    when: match t.when {
                        WhenSpec::Throughout => When::Throughout,
                        WhenSpec::AtStart => When::AtStart,
                    },
                    side: match t.side {
                        SideSpec::Behind => Side::Behind,
                        SideSpec::Ahead => Side::Ahead,
                        SideSpec::Any => Side::Any,
                    },
                }),
            }),
        }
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
    fn contact_kinds_read_as_written() {
        let text = "(name: \"tow\", object: (motion: Slides(straight: true), touch: (when: \
                    Throughout, side: Ahead)))";
        let k: ContactKindSpec = crate::load::ron_options().from_str(text).unwrap();
        let mut tow = mopl_core::ContactKind::push();
        tow.name = "tow".into();
        tow.object.as_mut().unwrap().touch.as_mut().unwrap().side = mopl_core::Side::Ahead;
        assert_eq!(k.kind(), tow);
        let hold: ContactKindSpec = crate::load::ron_options()
            .from_str("(name: \"hold\", object: (motion: Attached(round_twist: true), touch: (when: AtStart)))")
            .unwrap();
        assert_eq!(hold.kind(), mopl_core::ContactKind::hold());
    }

    #[test]
    fn plugin_params_stay_raw() {
        let text = "(kind: \"push\", params: (stand_off: 0.41))";
        let p: PluginSpec = crate::load::ron_options().from_str(text).unwrap();
        assert_eq!(p.instance_name(), "push");
        assert_eq!(p.params.unwrap().get_ron().trim(), "(stand_off: 0.41)");
    }
}
