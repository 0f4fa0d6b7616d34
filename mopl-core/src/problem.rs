//! The multi-modal manipulation problem ⟨R, {O_i}, {B_j}, {p_k}, x_0, X_G⟩ of Definition III.2,
//! plus support surfaces, the free-space sampling box and the collision-checking resolution.

use std::sync::Arc;

use crate::collision::{CheckScope, CollisionWorld};
use crate::contact::ContactKinds;
use crate::goal::{CoordGoal, Goal};
use crate::primitive::Primitive;
use crate::robot::Robot;
use crate::shape::Shape;
use crate::space::{Config, ObjectPose, Space};
use crate::{CoreError, Iso3};

/// A movable object.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// Name, for messages.
    pub name: String,
    /// Its collision shape, centred at the object's origin.
    pub shape: Shape,
}

/// A horizontal support surface: objects resting on it have their centre at height `z` and
/// their centre's x, y inside the rectangle.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Name, for messages.
    pub name: String,
    /// x range of object centres.
    pub x: (f64, f64),
    /// y range of object centres.
    pub y: (f64, f64),
    /// Height of a resting object's centre.
    pub z: f64,
}

impl Support {
    /// Does an object at `p` rest on this support (within `tol`)?
    pub fn holds(&self, p: &ObjectPose, tol: f64) -> bool {
        (p.z - self.z).abs() <= tol
            && p.x >= self.x.0 - tol
            && p.x <= self.x.1 + tol
            && p.y >= self.y.0 - tol
            && p.y <= self.y.1 + tol
    }
}

/// A box in free space where held objects may be sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplingBox {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

impl SamplingBox {
    /// Is the point `p` inside the box (faces included)?
    pub fn contains(&self, p: &[f64; 3]) -> bool {
        (0..3).all(|k| p[k] >= self.min[k] && p[k] <= self.max[k])
    }
}

/// Everything a planner needs to know about one task.
pub struct Problem {
    /// Name of the scenario.
    pub name: String,
    /// The robot.
    pub robot: Arc<dyn Robot>,
    /// The movable objects.
    pub objects: Vec<Object>,
    /// Support surfaces.
    pub supports: Vec<Support>,
    /// Free-space sampling region for held objects, if any.
    pub sampling_box: Option<SamplingBox>,
    /// The primitives the robot may apply.
    pub primitives: Vec<Box<dyn Primitive>>,
    /// The contact kinds segments may be in, and the rules the validator checks for each.
    pub contact_kinds: ContactKinds,
    /// The labels a plan's segments may carry: the primitives' names, and those of motions
    /// made without a primitive object (a planner's own motions; in a problem built to check
    /// plans alone, the primitives named by the scenario but not built).
    pub labels: Vec<String>,
    /// Collision geometry of everything.
    pub world: CollisionWorld,
    /// x_0.
    pub start: Config,
    /// X_G.
    pub goal: Goal,
    /// Largest coordinate change between two collision checks along a motion.
    pub resolution: f64,
    /// Tolerance for "rests on a support" and "object unchanged".
    pub tolerance: f64,
}

impl std::fmt::Debug for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("name", &self.name)
            .field("robot", &self.robot.name())
            .field("objects", &self.objects.len())
            .finish_non_exhaustive()
    }
}

/// The parts of a problem, before the checks that [`Problem::new`] makes.
pub struct ProblemParts {
    /// Name of the scenario.
    pub name: String,
    /// The robot.
    pub robot: Arc<dyn Robot>,
    /// Fixed obstacles: name, pose, shape.
    pub obstacles: Vec<(String, Iso3, Shape)>,
    /// The movable objects.
    pub objects: Vec<Object>,
    /// Support surfaces.
    pub supports: Vec<Support>,
    /// Free-space sampling region.
    pub sampling_box: Option<SamplingBox>,
    /// The primitives.
    pub primitives: Vec<Box<dyn Primitive>>,
    /// The contact kinds; each primitive's ([`Primitive::contact_kinds`]) must be among them.
    pub contact_kinds: ContactKinds,
    /// Labels segments may carry besides the primitives' names: the planner's own motions'
    /// (a planner that moves without primitives labels them with its name), and in a problem
    /// built to check plans alone, the names of the primitives not built.
    pub labels: Vec<String>,
    /// x_0.
    pub start: Config,
    /// X_G.
    pub goal: Goal,
    /// Collision-checking resolution.
    pub resolution: f64,
}

impl Problem {
    /// Checks the parts for consistency (dimensions, limits, a collision-free start, objects on
    /// supports) and builds the collision world.
    pub fn new(p: ProblemParts) -> Result<Problem, CoreError> {
        let dof = p.robot.dof();
        let n = p.objects.len();
        let dim = |what: &str, expected: usize, got: usize| {
            if expected == got {
                Ok(())
            } else {
                Err(CoreError::Dimension {
                    what: what.into(),
                    expected,
                    got,
                })
            }
        };
        dim("start.robot", dof, p.start.robot.len())?;
        dim("start.objects", n, p.start.objects.len())?;
        dim("goal.robot", dof, p.goal.robot.len())?;
        dim("goal.objects", n, p.goal.objects.len())?;
        if !(p.resolution.is_finite() && p.resolution > 0.0) {
            return Err(CoreError::NotPositive {
                what: "resolution".into(),
                value: p.resolution,
            });
        }
        for (j, (l, v)) in p.robot.limits().iter().zip(&p.start.robot).enumerate() {
            if !v.is_finite() || !l.contains(*v, 1e-9) {
                return Err(CoreError::OutOfRange {
                    what: format!("start.robot[{j}]"),
                    value: *v,
                    min: l.min,
                    max: l.max,
                });
            }
        }
        let tolerance = 1e-6;
        for (i, o) in p.start.objects.iter().enumerate() {
            if ![o.x, o.y, o.z, o.yaw].iter().all(|v| v.is_finite()) {
                return Err(CoreError::Invalid(format!(
                    "start pose of object `{}` is not finite",
                    p.objects[i].name
                )));
            }
            if !p.supports.iter().any(|s| s.holds(o, tolerance)) {
                return Err(CoreError::Invalid(format!(
                    "object `{}` does not start on a support surface (at {:.3}, {:.3}, {:.3})",
                    p.objects[i].name, o.x, o.y, o.z
                )));
            }
        }
        let objects: Vec<(String, Shape)> = p
            .objects
            .iter()
            .map(|o| (o.name.clone(), o.shape.clone()))
            .collect();
        let world = CollisionWorld::new(&*p.robot, &p.obstacles, &objects)?;
        let mut poses = vec![Iso3::identity(); p.robot.links().len()];
        p.robot.link_poses(&p.start.robot, &mut poses);
        if let Some((a, b)) = world.first_collision(&poses, &p.start.objects, CheckScope::ALL) {
            return Err(CoreError::StartInCollision {
                between: format!("`{}` and `{}`", world.name(a), world.name(b)),
            });
        }
        check_goals_reachable(&p, tolerance)?;
        check_contact_kinds(&p)?;
        let mut labels: Vec<String> = p.primitives.iter().map(|q| q.name().to_owned()).collect();
        for l in &p.labels {
            if !labels.contains(l) {
                labels.push(l.clone());
            }
        }
        check_supports_usable(&p, &world)?;
        Ok(Problem {
            name: p.name,
            robot: p.robot,
            objects: p.objects,
            supports: p.supports,
            sampling_box: p.sampling_box,
            primitives: p.primitives,
            contact_kinds: p.contact_kinds,
            labels,
            world,
            start: p.start,
            goal: p.goal,
            resolution: p.resolution,
            tolerance,
        })
    }

    /// The layout of X.
    pub fn space(&self) -> Space {
        Space {
            robot_limits: self.robot.limits().to_vec(),
            objects: self.objects.len(),
        }
    }

    /// The support an object at `p` rests on, if any.
    pub fn support_of(&self, p: &ObjectPose) -> Option<usize> {
        self.supports
            .iter()
            .position(|s| s.holds(p, self.tolerance))
    }

    /// Whether `label` names one of the problem's primitives or the planner's own motions: the
    /// labels a plan's segments may carry.
    pub fn knows_label(&self, label: &str) -> bool {
        self.labels.iter().any(|l| l == label)
    }

    /// The name of `contact`'s kind (`?` for a kind of another problem).
    pub fn contact_name(&self, contact: &crate::contact::Contact) -> &str {
        self.contact_kinds.name(contact.kind)
    }

    /// A contact of the kind named `kind` with `object`, when the problem knows the kind.
    pub fn contact(&self, kind: &str, object: usize) -> Option<crate::contact::Contact> {
        self.contact_kinds
            .id(kind)
            .map(|k| crate::contact::Contact::with(k, object))
    }

    /// The primitive registered under `name`.
    pub fn primitive(&self, name: &str) -> Option<&dyn Primitive> {
        self.primitives
            .iter()
            .find(|p| p.name() == name)
            .map(|p| &**p)
    }
}

/// An object goal that fixes the position must lie where an object can be: on a support, or in
/// the free-space box where it may be held. Anywhere else no plan can end.
fn check_goals_reachable(p: &ProblemParts, tolerance: f64) -> Result<(), CoreError> {
    for (i, (g, o)) in p.goal.objects.iter().zip(&p.objects).enumerate() {
        let [
            CoordGoal::Fixed(x),
            CoordGoal::Fixed(y),
            CoordGoal::Fixed(z),
            _,
        ] = g.coords
        else {
            continue;
        };
        let at = ObjectPose::new(x, y, z, 0.0);
        let held = p.sampling_box.is_some_and(|b| b.contains(&[x, y, z]));
        if !held && !p.supports.iter().any(|s| s.holds(&at, tolerance)) {
            return Err(CoreError::Part {
                path: format!("objects[{i}].goal"),
                message: format!(
                    "the goal of object `{}` at ({x}, {y}, {z}) lies on no support surface{}: \
                     no plan can leave it there",
                    o.name,
                    if p.sampling_box.is_some() {
                        " and outside the sampling box"
                    } else {
                        ""
                    }
                ),
            });
        }
    }
    Ok(())
}

/// Every contact kind a primitive makes must be one the problem knows, or its segments could
/// not be validated.
fn check_contact_kinds(p: &ProblemParts) -> Result<(), CoreError> {
    for (i, prim) in p.primitives.iter().enumerate() {
        for kind in prim.contact_kinds() {
            if p.contact_kinds.id(kind).is_none() {
                return Err(CoreError::Part {
                    path: format!("primitives[{i}]"),
                    message: format!(
                        "primitive `{}` makes contacts of kind `{kind}`, which is not declared \
                         (known kinds: {}); register the plugin that declares it",
                        prim.name(),
                        p.contact_kinds.names().join(", ")
                    ),
                });
            }
        }
    }
    Ok(())
}

/// Points per side of the grid on which a support is probed for room.
const SUPPORT_PROBES: usize = 9;

/// Every support must have room for some object: a support whose every point puts every object
/// inside an obstacle is a mistake in the description (a region drawn on the wrong table).
fn check_supports_usable(p: &ProblemParts, world: &CollisionWorld) -> Result<(), CoreError> {
    if p.objects.is_empty() {
        return Ok(());
    }
    let at =
        |(lo, hi): (f64, f64), k: usize| lo + (hi - lo) * k as f64 / (SUPPORT_PROBES - 1) as f64;
    for (si, s) in p.supports.iter().enumerate() {
        let mut blocker = None;
        let room = (0..SUPPORT_PROBES).any(|a| {
            (0..SUPPORT_PROBES).any(|b| {
                (0..p.objects.len()).any(|i| {
                    let yaw = p.start.objects[i].yaw;
                    let pose = ObjectPose::new(at(s.x, a), at(s.y, b), s.z, yaw);
                    match world.object_obstacle_collision(i, &pose) {
                        None => true,
                        Some(o) => {
                            blocker.get_or_insert(o);
                            false
                        }
                    }
                })
            })
        });
        if !room {
            let by = blocker.map_or(String::new(), |o| format!(" (`{}`)", world.name(o)));
            return Err(CoreError::Part {
                path: format!("supports[{si}]"),
                message: format!(
                    "no object can rest on support `{}`: at every point of it every object \
                     lies inside an obstacle{by}",
                    s.name
                ),
            });
        }
    }
    Ok(())
}
