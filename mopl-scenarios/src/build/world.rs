//! The world of a scenario, value by value: obstacles and objects with unique names, their
//! shapes, supports, the sampling box, the robot's start and goal, and the objects' goals;
//! each wrong value named by its place in the file.

use std::collections::HashMap;

use mopl_core::{
    CoordGoal, Iso3, Object, ObjectGoal, ObjectPose, Robot, SamplingBox, Shape, ShapeError,
    Support, Vec3,
};

use super::{Builder, Objects, R};
use crate::spec::{CoordGoalSpec, ObjectGoalSpec, ScenarioSpec, ShapeSpec};

impl Builder<'_> {
    pub(super) fn obstacles<'s>(
        &self,
        spec: &'s ScenarioSpec,
        names: &mut HashMap<&'s str, String>,
    ) -> R<Vec<(String, Iso3, Shape)>> {
        let mut out = Vec::new();
        for (i, o) in spec.obstacles.iter().enumerate() {
            let p = format!("obstacles[{i}]");
            self.unique(names, &o.name, &p)?;
            let shape = self.shape(&format!("{p}.shape"), &o.shape)?;
            let (x, y, z) = self.point(&format!("{p}.position"), o.position)?;
            self.finite(&format!("{p}.yaw"), o.yaw)?;
            let pose = Iso3::new(Vec3::new(x, y, z), Vec3::new(0.0, 0.0, o.yaw));
            out.push((o.name.clone(), pose, shape));
        }
        Ok(out)
    }

    pub(super) fn objects<'s>(
        &self,
        spec: &'s ScenarioSpec,
        names: &mut HashMap<&'s str, String>,
    ) -> R<Objects> {
        let mut out = Objects {
            objects: Vec::new(),
            starts: Vec::new(),
            goals: Vec::new(),
        };
        for (i, o) in spec.objects.iter().enumerate() {
            let p = format!("objects[{i}]");
            self.unique(names, &o.name, &p)?;
            let shape = self.shape(&format!("{p}.shape"), &o.shape)?;
            let (x, y, z) = self.point(&format!("{p}.start"), o.start)?;
            self.finite(&format!("{p}.start_yaw"), o.start_yaw)?;
            out.objects.push(Object {
                name: o.name.clone(),
                shape,
            });
            out.starts.push(ObjectPose::new(x, y, z, o.start_yaw));
            out.goals
                .push(self.object_goal(&format!("{p}.goal"), &o.goal)?);
        }
        Ok(out)
    }

    pub(super) fn supports(&self, spec: &ScenarioSpec) -> R<Vec<Support>> {
        let mut names = HashMap::new();
        let mut out = Vec::new();
        for (i, s) in spec.supports.iter().enumerate() {
            let p = format!("supports[{i}]");
            self.unique(&mut names, &s.name, &p)?;
            self.interval(&format!("{p}.x"), s.x)?;
            self.interval(&format!("{p}.y"), s.y)?;
            self.finite(&format!("{p}.z"), s.z)?;
            out.push(Support {
                name: s.name.clone(),
                x: s.x,
                y: s.y,
                z: s.z,
            });
        }
        Ok(out)
    }

    pub(super) fn sampling_box(&self, spec: &ScenarioSpec) -> R<Option<SamplingBox>> {
        let Some(b) = &spec.sampling_box else {
            return Ok(None);
        };
        let min = self.point("sampling_box.min", b.min)?;
        let max = self.point("sampling_box.max", b.max)?;
        if !(min.0 <= max.0 && min.1 <= max.1 && min.2 <= max.2) {
            return Err(self.invalid(
                "sampling_box",
                "`max` at least `min` in every coordinate",
                format!("min {min:?}, max {max:?}"),
            ));
        }
        Ok(Some(SamplingBox {
            min: [min.0, min.1, min.2],
            max: [max.0, max.1, max.2],
        }))
    }

    /// Checks the robot's start and goal against its joints; returns the goal.
    pub(super) fn robot_vectors(
        &self,
        spec: &ScenarioSpec,
        robot: &dyn Robot,
    ) -> R<Vec<CoordGoal>> {
        let dof = robot.dof();
        let per_joint = |what: &str| {
            format!(
                "{dof} {what} (robot `{}` has {dof} degrees of freedom)",
                robot.name()
            )
        };
        let within = |path: &str, j: usize, v: f64| {
            let l = robot.limits()[j];
            if v.is_finite() && l.contains(v, 1e-9) {
                Ok(())
            } else {
                Err(self.invalid(
                    path,
                    format!(
                        "a value within the limits [{}, {}] of {}",
                        l.min,
                        l.max,
                        joint_label(robot, j)
                    ),
                    format!("{v}{}", degrees_hint(robot, j, v)),
                ))
            }
        };
        if spec.start.len() != dof {
            return Err(self.invalid(
                "start",
                per_joint("joint values"),
                format!("{} values", spec.start.len()),
            ));
        }
        for (j, v) in spec.start.iter().enumerate() {
            within(&format!("start[{j}]"), j, *v)?;
        }
        if spec.goal.len() != dof {
            return Err(self.invalid(
                "goal",
                per_joint("joint goals"),
                format!("{} goals", spec.goal.len()),
            ));
        }
        let mut goal = Vec::new();
        for (j, g) in spec.goal.iter().enumerate() {
            let p = format!("goal[{j}]");
            let g = self.coord_goal(&p, g)?;
            if let CoordGoal::Fixed(v) = g {
                within(&p, j, v)?;
            }
            goal.push(g);
        }
        Ok(goal)
    }

    /// The robot's own collision shapes must be valid too; the factory may not have checked.
    pub(super) fn check_links(&self, robot: &dyn Robot) -> R<()> {
        for link in robot.links() {
            for (_, shape) in &link.shapes {
                shape.check().map_err(|e| {
                    self.invalid(
                        "robot.params",
                        format!("link `{}` to have a shape that can be built", link.name),
                        e,
                    )
                })?;
            }
        }
        Ok(())
    }

    /// The shape `s` at `path`, checked by [`Shape::check`], whose error names the field.
    pub(super) fn shape(&self, path: &str, s: &ShapeSpec) -> R<Shape> {
        let shape = match s {
            ShapeSpec::Sphere { radius } => Shape::Sphere { radius: *radius },
            ShapeSpec::Cuboid { half_extents: h } => Shape::Cuboid {
                half_extents: [h.0, h.1, h.2],
            },
            ShapeSpec::Cylinder {
                radius,
                half_height,
            } => Shape::Cylinder {
                radius: *radius,
                half_height: *half_height,
            },
            ShapeSpec::Capsule {
                radius,
                half_height,
            } => Shape::Capsule {
                radius: *radius,
                half_height: *half_height,
            },
            ShapeSpec::Convex { points } => Shape::Convex {
                points: points.iter().map(|&(x, y, z)| [x, y, z]).collect(),
            },
        };
        shape.check().map_err(|e| {
            let at = format!("{path}.{}", e.field());
            match e {
                ShapeError::NotPositive { value, .. } => {
                    self.invalid(&at, "a finite number > 0", value)
                }
                ShapeError::NotFinite { value, .. } => self.invalid(&at, "a finite number", value),
                ShapeError::TooFewPoints(n) => self.invalid(&at, "at least 4 points", n),
                ShapeError::Flat => self.invalid(
                    &at,
                    "points that enclose a volume",
                    "points all on one plane",
                ),
                e => self.invalid(&at, "a shape that can be built", e),
            }
        })?;
        Ok(shape)
    }

    pub(super) fn object_goal(&self, path: &str, g: &ObjectGoalSpec) -> R<ObjectGoal> {
        Ok(match g {
            ObjectGoalSpec::Free => ObjectGoal::FREE,
            ObjectGoalSpec::At(x, y, z) => {
                let (x, y, z) = self.point(path, (*x, *y, *z))?;
                ObjectGoal::at(x, y, z)
            }
            ObjectGoalSpec::Pose { x, y, z, yaw, up } => ObjectGoal {
                coords: [
                    self.coord_goal(&format!("{path}.x"), x)?,
                    self.coord_goal(&format!("{path}.y"), y)?,
                    self.coord_goal(&format!("{path}.z"), z)?,
                    self.coord_goal(&format!("{path}.yaw"), yaw)?,
                ],
                up: match up {
                    None => None,
                    Some(a) => Some(self.unit_axis(&format!("{path}.up"), *a)?),
                },
            },
        })
    }

    pub(super) fn coord_goal(&self, path: &str, g: &CoordGoalSpec) -> R<CoordGoal> {
        Ok(match *g {
            CoordGoalSpec::Fixed(v) => {
                self.finite(path, v)?;
                CoordGoal::Fixed(v)
            }
            CoordGoalSpec::Free => CoordGoal::Free,
            CoordGoalSpec::Range(lo, hi) => {
                self.interval(path, (lo, hi))?;
                CoordGoal::Range(lo, hi)
            }
        })
    }

    pub(super) fn unique<'n>(
        &self,
        seen: &mut HashMap<&'n str, String>,
        name: &'n str,
        path: &str,
    ) -> R<()> {
        let at = format!("{path}.name");
        if name.is_empty() {
            return Err(self.invalid(&at, "a non-empty name", "\"\""));
        }
        if let Some(first) = seen.get(name) {
            return Err(self.invalid(
                &at,
                "a name not used before",
                format!("`{name}`, already used by {first}"),
            ));
        }
        seen.insert(name, path.to_string());
        Ok(())
    }
}

/// Degree of freedom `j` as messages name it: the joint's own name where the robot has one.
pub(crate) fn joint_label(robot: &dyn Robot, j: usize) -> String {
    match robot.joint_name(j) {
        Some(name) => format!("joint `{name}` ({j})"),
        None => format!("joint {j}"),
    }
}

/// A hint for a turning joint's value that is outside every joint's range in radians but
/// inside its own in degrees: the commonest unit slip.
pub(crate) fn degrees_hint(robot: &dyn Robot, j: usize, v: f64) -> String {
    let rad = v.to_radians();
    let outside_all = !robot.limits().iter().any(|l| l.contains(v, 1e-9));
    let fits = robot.limits().get(j).is_some_and(|l| l.contains(rad, 1e-9));
    if robot.joint_turns(j) && v.is_finite() && outside_all && fits {
        format!(" (the value looks like degrees: {v}° is {rad:.4} rad)")
    } else {
        String::new()
    }
}
