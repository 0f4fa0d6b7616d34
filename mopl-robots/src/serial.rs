//! Serial-chain robots loaded from URDF: one chain of revolute, prismatic and fixed joints from a
//! root link to a tip link, with forward kinematics written for the planner's hot loop, the
//! geometric Jacobian of the tool frame and a conservative motion bound for continuous checking.
//!
//! Decisions worth knowing:
//! - `continuous` joints are accepted with the limits [−π, π]: the planner works on bounded
//!   intervals, and one turn covers every orientation (a motion across ±π takes the long way).
//! - Collision geometry: box, cylinder, sphere, urdf-rs's capsule extension, and STL and OBJ
//!   meshes, which become the convex hull of their (scaled) vertices, or convex pieces where the
//!   hull is too coarse (`mesh`, [`MeshParams`]). `package://PKG/rest` and relative mesh names
//!   resolve against `base_dir`, which plays the package's root. Other mesh formats (DAE) are
//!   refused with an error that names the link and the file.
//! - Links off the root→tip path (side branches) are ignored.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use crate::mesh::{self, MeshParams};
use mopl_core::robot::{IkGoal, InverseKinematics, JointLimit, Link, Robot};
use mopl_core::{Iso3, Rng, Shape, Vec3};
use nalgebra::{Matrix6xX, Quaternion, Translation3, UnitQuaternion};
use serde::Deserialize;

use crate::RobotError;
use crate::ik::{DlsIk, DlsParams};

/// The project's KUKA LWR4-like arm (`robots/kuka_lwr4.urdf`), embedded so that it loads from
/// anywhere. It has no meshes, so it needs no `base_dir`.
pub const KUKA_LWR4_URDF: &str = include_str!("../robots/kuka_lwr4.urdf");

/// The project's humanoid torso and right arm in the manner of the Meka M1
/// (`robots/meka_torso_arm.urdf`, MEKA CLEAN-UP): 3 torso and 7 arm joints; its tool frame is
/// the link `grasp`, the chain's tip. No meshes, so it needs no `base_dir`.
pub const MEKA_TORSO_ARM_URDF: &str = include_str!("../robots/meka_torso_arm.urdf");

/// The KUKA arm's tool frame (the grasp centre): 0.285 m beyond the flange, link `link_7`.
pub const KUKA_LWR4_TOOL: XyzRpy = ([0.0, 0.0, 0.285], [0.0; 3]);

/// A pose given as URDF writes it: translation `xyz` (m) and fixed-axis roll, pitch, yaw (rad).
pub type XyzRpy = ([f64; 3], [f64; 3]);

/// How a serial chain is cut out of a URDF and where its tool sits.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SerialChainParams {
    /// The robot's name; the URDF's `<robot name>` when absent.
    #[serde(default)]
    pub name: Option<String>,
    /// The chain's first link; when absent, the top ancestor of the named tip, or else the URDF's
    /// unique parentless link.
    #[serde(default)]
    pub root: Option<String>,
    /// The chain's last link; the unique leaf below the root when absent.
    #[serde(default)]
    pub tip: Option<String>,
    /// The tool frame as a fixed offset from the tip link's frame.
    #[serde(default)]
    pub tool: XyzRpy,
    /// Where the root link stands in the world.
    #[serde(default)]
    pub base: XyzRpy,
    /// Two links are checked against each other for self-collision only when more than this many
    /// moving joints separate them: neighbours touch at their joint by construction.
    #[serde(default = "default_skip")]
    pub self_collision_skip: usize,
    /// Settings of the damped-least-squares inverse kinematics the chain offers.
    #[serde(default)]
    pub ik: DlsParams,
    /// How collision meshes become convex shapes (one hull, or convex pieces).
    #[serde(default)]
    pub meshes: MeshParams,
    /// Widens every revolute and prismatic joint's range by this fraction of its span at both
    /// ends (0: the URDF's limits). For a model whose published limits its original planner
    /// itself overstepped, such as MEKA CLEAN-UP's (its original planner sampled 15 % past
    /// them).
    #[serde(default)]
    pub limit_margin: f64,
}

fn default_skip() -> usize {
    2
}

impl Default for SerialChainParams {
    fn default() -> SerialChainParams {
        SerialChainParams {
            name: None,
            root: None,
            tip: None,
            tool: ([0.0; 3], [0.0; 3]),
            base: ([0.0; 3], [0.0; 3]),
            self_collision_skip: default_skip(),
            ik: DlsParams::default(),
            meshes: MeshParams::default(),
            limit_margin: 0.0,
        }
    }
}

/// What a joint does to the frame it carries.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    Revolute,
    Prismatic,
    Fixed,
}

/// One joint, precomputed for forward kinematics.
#[derive(Debug, Clone)]
struct Joint {
    /// Parent link frame → joint frame (the child's frame at q = 0).
    origin: Iso3,
    /// Unit axis in the joint frame.
    axis: Vec3,
    motion: Motion,
    /// Index into the joint vector (moving joints only).
    dof: usize,
}

impl Joint {
    /// The child link's world pose from the parent's.
    #[inline(always)]
    fn apply(&self, parent: &Iso3, q: &[f64]) -> Iso3 {
        let base = parent * self.origin;
        match self.motion {
            Motion::Fixed => base,
            Motion::Revolute => {
                // The axis is a unit vector, so the quaternion is built directly: no normalising.
                let (s, c) = (0.5 * q[self.dof]).sin_cos();
                let a = self.axis * s;
                let turn = UnitQuaternion::new_unchecked(Quaternion::new(c, a.x, a.y, a.z));
                Iso3::from_parts(base.translation, base.rotation * turn)
            }
            Motion::Prismatic => {
                let t = base.translation.vector + base.rotation * (self.axis * q[self.dof]);
                Iso3::from_parts(Translation3::from(t), base.rotation)
            }
        }
    }
}

/// A serial-chain robot built from a URDF.
#[derive(Debug, Clone)]
pub struct SerialChain {
    name: String,
    limits: Vec<JointLimit>,
    /// Chain order: `links[0]` is the root, `links[i + 1]` the child of `joints[i]`.
    links: Vec<Link>,
    joints: Vec<Joint>,
    joint_names: Vec<String>,
    /// For each degree of freedom, the index of its joint.
    dof_joint: Vec<usize>,
    base: Iso3,
    tool: Iso3,
    tool_links: Vec<usize>,
    pairs: Vec<(usize, usize)>,
    /// For each degree of freedom, how far a unit of its motion can move any point of the robot.
    reach: Vec<f64>,
    ik: DlsIk,
}

fn iso((xyz, rpy): &XyzRpy) -> Iso3 {
    // nalgebra's Euler angles are URDF's: roll about x, then pitch about y, then yaw about z,
    // all about fixed axes.
    Iso3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

fn urdf_iso(p: &urdf_rs::Pose) -> Iso3 {
    iso(&(p.xyz.0, p.rpy.0))
}

/// The value of attribute `name` in the text of one start tag.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let mut s = tag;
    loop {
        let i = s.find(name)?;
        let after = s[i + name.len()..].trim_start();
        if s[..i].ends_with(char::is_whitespace) && after.starts_with('=') {
            let v = after[1..].trim_start();
            let quote = v.chars().next().filter(|c| *c == '"' || *c == '\'')?;
            let v = &v[1..];
            return v.find(quote).map(|e| &v[..e]);
        }
        s = &s[i + name.len()..];
    }
}

/// urdf-rs reports a joint type it does not know as a bare deserialisation error; scanning the
/// joint tags first lets the error name the joint and the type.
fn check_joint_types(text: &str) -> Result<(), RobotError> {
    const KNOWN: [&str; 7] = [
        "revolute",
        "continuous",
        "prismatic",
        "fixed",
        "floating",
        "planar",
        "spherical",
    ];
    let mut rest = text;
    while let Some(i) = rest.find("<joint") {
        let tag = &rest[i + "<joint".len()..];
        let end = tag.find('>').unwrap_or(tag.len());
        let (head, tail) = tag.split_at(end);
        rest = tail;
        if !head.starts_with(char::is_whitespace) {
            continue;
        }
        if let Some(kind) = attr(head, "type") {
            if !KNOWN.contains(&kind) {
                return Err(RobotError::UnknownJointType {
                    joint: attr(head, "name").unwrap_or("?").into(),
                    kind: kind.into(),
                });
            }
        }
    }
    Ok(())
}

/// Where a mesh file named in a URDF lies: `package://PKG/rest` and relative names are taken
/// relative to `base_dir` (which plays the package's root).
fn resolve_mesh(file: &str, base_dir: Option<&Path>) -> PathBuf {
    let rel = if let Some(rest) = file.strip_prefix("package://") {
        rest.split_once('/').map_or(rest, |(_, r)| r)
    } else {
        file.strip_prefix("file://").unwrap_or(file)
    };
    let p = Path::new(rel);
    match base_dir {
        Some(d) if p.is_relative() => d.join(p),
        _ => p.to_path_buf(),
    }
}

fn positive(field: String, v: f64) -> Result<f64, RobotError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(RobotError::NotPositive { field, value: v })
    }
}

/// The collision shapes of one URDF geometry: one, or a mesh's convex pieces.
fn shapes_of(
    link: &str,
    g: &urdf_rs::Geometry,
    base_dir: Option<&Path>,
    meshes: &MeshParams,
) -> Result<Vec<Shape>, RobotError> {
    let f = |what: &str| format!("link `{link}`: {what}");
    Ok(vec![match g {
        urdf_rs::Geometry::Box { size } => Shape::Cuboid {
            half_extents: [
                0.5 * positive(f("box size x"), size.0[0])?,
                0.5 * positive(f("box size y"), size.0[1])?,
                0.5 * positive(f("box size z"), size.0[2])?,
            ],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: positive(f("cylinder radius"), *radius)?,
            half_height: 0.5 * positive(f("cylinder length"), *length)?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: positive(f("capsule radius"), *radius)?,
            half_height: 0.5 * positive(f("capsule length"), *length)?,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere {
            radius: positive(f("sphere radius"), *radius)?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            let m = mesh::load(&resolve_mesh(filename, base_dir), scale).map_err(|reason| {
                RobotError::Mesh {
                    link: link.into(),
                    file: filename.clone(),
                    reason,
                }
            })?;
            return Ok(mesh::convex_pieces(&m, meshes)
                .into_iter()
                .map(|points| Shape::Convex { points })
                .collect());
        }
    }])
}

impl SerialChain {
    /// Reads the URDF at `path` (meshes resolve against its folder) and builds the chain.
    pub fn from_urdf_file(
        path: &Path,
        params: SerialChainParams,
    ) -> Result<SerialChain, RobotError> {
        let bytes = crate::limits::read_bounded(path, crate::limits::MAX_URDF_BYTES, "URDF file")
            .map_err(|reason| RobotError::MissingFile {
            path: path.to_path_buf(),
            reason,
        })?;
        let text = String::from_utf8(bytes).map_err(|e| RobotError::MissingFile {
            path: path.to_path_buf(),
            reason: format!("not UTF-8 text: {e}"),
        })?;
        SerialChain::from_urdf_str(&text, path.parent(), params).map_err(|e| RobotError::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        })
    }

    /// Builds the chain from URDF text; `base_dir` is where relative and `package://` mesh names
    /// are looked up.
    pub fn from_urdf_str(
        text: &str,
        base_dir: Option<&Path>,
        params: SerialChainParams,
    ) -> Result<SerialChain, RobotError> {
        params.meshes.check().map_err(RobotError::BadParams)?;
        if !(params.limit_margin.is_finite() && params.limit_margin >= 0.0) {
            return Err(RobotError::BadParams(format!(
                "limit_margin must be a finite fraction of at least 0, not {}",
                params.limit_margin
            )));
        }
        // Before any parser recurses into the text: a hostile file must not exhaust the stack.
        if let Some(offset) = crate::limits::xml_too_deep(text, crate::limits::MAX_URDF_DEPTH) {
            return Err(RobotError::UrdfParse {
                reason: format!(
                    "elements nest deeper than the {} levels a URDF may nest (at byte {offset})",
                    crate::limits::MAX_URDF_DEPTH
                ),
            });
        }
        check_joint_types(text)?;
        let urdf = urdf_rs::read_from_string(text).map_err(|e| RobotError::UrdfParse {
            reason: e.to_string(),
        })?;
        for (what, names) in [
            (
                "link",
                urdf.links
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>(),
            ),
            (
                "joint",
                urdf.joints.iter().map(|j| j.name.as_str()).collect(),
            ),
        ] {
            let mut seen = HashSet::new();
            if let Some(name) = names.into_iter().find(|n| !seen.insert(*n)) {
                return Err(RobotError::Duplicate {
                    what,
                    name: name.into(),
                });
            }
        }
        let link_of: HashMap<&str, usize> = urdf
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        // parent_joint[link] = the joint whose child it is; children[link] = its child links.
        let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
        for (ji, j) in urdf.joints.iter().enumerate() {
            let find = |name: &str| {
                link_of
                    .get(name)
                    .copied()
                    .ok_or_else(|| RobotError::UnknownLink {
                        joint: j.name.clone(),
                        link: name.into(),
                    })
            };
            let (p, c) = (find(&j.parent.link)?, find(&j.child.link)?);
            if let Some(other) = parent_joint[c] {
                return Err(RobotError::TwoParents {
                    link: j.child.link.clone(),
                    first: urdf.joints[other].name.clone(),
                    second: j.name.clone(),
                });
            }
            parent_joint[c] = Some(ji);
            children[p].push(c);
        }
        let root = match &params.root {
            Some(r) => *link_of.get(r.as_str()).ok_or_else(|| RobotError::NoChain {
                root: r.clone(),
                tip: params.tip.clone().unwrap_or_default(),
                reason: "the root link does not exist".into(),
            })?,
            // A named tip fixes the root: the top of its ancestors.
            None if params
                .tip
                .as_deref()
                .is_some_and(|t| link_of.contains_key(t)) =>
            {
                let mut cur = link_of[params.tip.as_deref().unwrap_or_default()];
                let mut seen = HashSet::new();
                while let Some(ji) = parent_joint[cur] {
                    if !seen.insert(cur) {
                        return Err(RobotError::JointCycle {
                            link: urdf.links[cur].name.clone(),
                        });
                    }
                    cur = link_of[urdf.joints[ji].parent.link.as_str()];
                }
                cur
            }
            None => {
                let roots: Vec<usize> = (0..urdf.links.len())
                    .filter(|&l| parent_joint[l].is_none())
                    .collect();
                match roots[..] {
                    [r] => r,
                    [] => {
                        // Every link has a parent: the joints must loop.
                        return Err(RobotError::JointCycle {
                            link: urdf
                                .links
                                .first()
                                .map(|l| l.name.clone())
                                .unwrap_or_default(),
                        });
                    }
                    _ => {
                        return Err(RobotError::NoChain {
                            root: "?".into(),
                            tip: params.tip.clone().unwrap_or_default(),
                            reason: format!(
                                "several parentless links ({}); name the root",
                                roots
                                    .iter()
                                    .map(|&l| urdf.links[l].name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        });
                    }
                }
            }
        };
        let root_name = urdf.links[root].name.clone();
        let tip = match &params.tip {
            Some(t) => *link_of.get(t.as_str()).ok_or_else(|| RobotError::NoChain {
                root: root_name.clone(),
                tip: t.clone(),
                reason: "the tip link does not exist".into(),
            })?,
            None => {
                let mut seen = HashSet::from([root]);
                let mut stack = vec![root];
                let mut leaves = Vec::new();
                while let Some(l) = stack.pop() {
                    if children[l].is_empty() {
                        leaves.push(l);
                    }
                    for &c in &children[l] {
                        if !seen.insert(c) {
                            return Err(RobotError::JointCycle {
                                link: urdf.links[c].name.clone(),
                            });
                        }
                        stack.push(c);
                    }
                }
                match leaves[..] {
                    [t] => t,
                    _ => {
                        return Err(RobotError::NoChain {
                            root: root_name,
                            tip: "?".into(),
                            reason: format!(
                                "{} leaf links below the root ({}); name the tip",
                                leaves.len(),
                                leaves
                                    .iter()
                                    .map(|&l| urdf.links[l].name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        });
                    }
                }
            }
        };
        // Walk up from the tip; a link seen twice means a loop that never reaches the root.
        let mut path = Vec::new();
        let mut seen = HashSet::new();
        let mut cur = tip;
        while cur != root {
            if !seen.insert(cur) {
                return Err(RobotError::JointCycle {
                    link: urdf.links[cur].name.clone(),
                });
            }
            let Some(ji) = parent_joint[cur] else {
                return Err(RobotError::NoChain {
                    root: root_name,
                    tip: urdf.links[tip].name.clone(),
                    reason: format!(
                        "the tip is not below the root (its ancestors end at `{}`)",
                        urdf.links[cur].name
                    ),
                });
            };
            path.push(ji);
            cur = link_of[urdf.joints[ji].parent.link.as_str()];
        }
        path.reverse();

        let mut chain_links = vec![root];
        let mut joints = Vec::new();
        let mut joint_names = Vec::new();
        let mut limits = Vec::new();
        let mut dof_joint = Vec::new();
        for &ji in &path {
            let j = &urdf.joints[ji];
            let motion = match j.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Motion::Revolute,
                urdf_rs::JointType::Prismatic => Motion::Prismatic,
                urdf_rs::JointType::Fixed => Motion::Fixed,
                ref other => {
                    return Err(RobotError::UnknownJointType {
                        joint: j.name.clone(),
                        kind: format!("{other:?}").to_ascii_lowercase(),
                    });
                }
            };
            let axis = Vec3::from(j.axis.xyz.0);
            let norm = axis.norm();
            if motion != Motion::Fixed {
                positive(format!("joint `{}`: axis length", j.name), norm)?;
                let (mut min, mut max) = if j.joint_type == urdf_rs::JointType::Continuous {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                } else {
                    (j.limit.lower, j.limit.upper)
                };
                if !(min.is_finite() && max.is_finite() && min <= max) {
                    return Err(RobotError::BadLimits {
                        joint: j.name.clone(),
                        min,
                        max,
                    });
                }
                // A continuous joint's one turn already covers every orientation.
                if j.joint_type != urdf_rs::JointType::Continuous {
                    let widen = params.limit_margin * (max - min);
                    (min, max) = (min - widen, max + widen);
                }
                dof_joint.push(joints.len());
                limits.push(JointLimit { min, max });
            }
            joints.push(Joint {
                origin: urdf_iso(&j.origin),
                axis: if norm > 0.0 { axis / norm } else { Vec3::z() },
                motion,
                dof: limits.len().saturating_sub(1),
            });
            joint_names.push(j.name.clone());
            chain_links.push(link_of[j.child.link.as_str()]);
        }

        if dof_joint.is_empty() {
            return Err(RobotError::NoMovingJoint {
                root: root_name,
                tip: urdf.links[*chain_links.last().expect("the root")]
                    .name
                    .clone(),
            });
        }
        let mut links = Vec::with_capacity(chain_links.len());
        for &l in &chain_links {
            let ul = &urdf.links[l];
            let mut shapes = Vec::with_capacity(ul.collision.len());
            for c in &ul.collision {
                let at = urdf_iso(&c.origin);
                for shape in shapes_of(&ul.name, &c.geometry, base_dir, &params.meshes)? {
                    shapes.push((at, shape));
                }
            }
            links.push(Link {
                name: ul.name.clone(),
                shapes,
            });
        }

        let tool = iso(&params.tool);
        let reach = reach(&links, &joints, &limits, &tool);
        let last_moving = joints.iter().rposition(|j| j.motion != Motion::Fixed);
        let tool_links = (last_moving.map_or(0, |k| k + 1)..links.len()).collect();
        let mut pairs = Vec::new();
        for a in 0..links.len() {
            for b in a + 1..links.len() {
                let between = joints[a..b]
                    .iter()
                    .filter(|j| j.motion != Motion::Fixed)
                    .count();
                if between > params.self_collision_skip
                    && !links[a].shapes.is_empty()
                    && !links[b].shapes.is_empty()
                {
                    pairs.push((a, b));
                }
            }
        }
        Ok(SerialChain {
            name: params.name.unwrap_or(urdf.name),
            limits,
            links,
            joints,
            joint_names,
            dof_joint,
            base: iso(&params.base),
            tool,
            tool_links,
            pairs,
            reach,
            ik: DlsIk { params: params.ik },
        })
    }

    /// Names of the chain's joints, fixed ones included, from the root out.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Names of the moving joints, in joint-vector order.
    pub fn dof_names(&self) -> impl Iterator<Item = &str> {
        self.dof_joint.iter().map(|&j| self.joint_names[j].as_str())
    }

    /// Index of the link called `name` in [`Robot::links`] order.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The tool frame's offset from the tip link's frame.
    pub fn tool_offset(&self) -> &Iso3 {
        &self.tool
    }

    /// The geometric Jacobian of the tool frame at `q`, written into `out` (6 × dof; it is
    /// resized only when its shape is wrong). Rows 0–2: linear velocity of the tool origin; rows
    /// 3–5: angular velocity, both in the world frame. Returns the tool pose, which the
    /// computation yields anyway.
    pub fn jacobian_into(&self, q: &[f64], out: &mut Matrix6xX<f64>) -> Iso3 {
        if out.ncols() != self.limits.len() {
            *out = Matrix6xX::zeros(self.limits.len());
        }
        // First pass: store each moving joint's world point (top) and axis (bottom) in its
        // column; once the tool position is known, turn them into the Jacobian's columns.
        let mut pose = self.base;
        for j in &self.joints {
            pose = j.apply(&pose, q);
            if j.motion != Motion::Fixed {
                let z = pose.rotation * j.axis;
                let mut col = out.column_mut(j.dof);
                col.fixed_rows_mut::<3>(0)
                    .copy_from(&pose.translation.vector);
                col.fixed_rows_mut::<3>(3).copy_from(&z);
            }
        }
        let tool = pose * self.tool;
        let pt = tool.translation.vector;
        for (d, &ji) in self.dof_joint.iter().enumerate() {
            let mut col = out.column_mut(d);
            let p: Vec3 = col.fixed_rows::<3>(0).into_owned();
            let z: Vec3 = col.fixed_rows::<3>(3).into_owned();
            if self.joints[ji].motion == Motion::Revolute {
                col.fixed_rows_mut::<3>(0).copy_from(&z.cross(&(pt - p)));
            } else {
                col.fixed_rows_mut::<3>(0).copy_from(&z);
                col.fixed_rows_mut::<3>(3).fill(0.0);
            }
        }
        tool
    }

    /// The geometric Jacobian of the tool frame at `q` (see [`SerialChain::jacobian_into`]).
    pub fn jacobian(&self, q: &[f64]) -> Matrix6xX<f64> {
        let mut j = Matrix6xX::zeros(self.limits.len());
        self.jacobian_into(q, &mut j);
        j
    }
}

/// For each degree of freedom, a bound on the distance from its joint's origin to any point of
/// any link beyond it (and the tool point), valid in every configuration: the lengths of the fixed
/// offsets along the chain (plus the full travel of prismatic joints on the way) and each link's
/// own extent. Prismatic joints move every point by exactly their travel, so theirs is 1.
fn reach(links: &[Link], joints: &[Joint], limits: &[JointLimit], tool: &Iso3) -> Vec<f64> {
    let extent: Vec<f64> = links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let own = l
                .shapes
                .iter()
                .map(|(p, s)| p.translation.vector.norm() + s.bounding_radius())
                .fold(0.0, f64::max);
            if i + 1 == links.len() {
                own.max(tool.translation.vector.norm())
            } else {
                own
            }
        })
        .collect();
    let mut out = Vec::with_capacity(limits.len());
    for (k, j) in joints.iter().enumerate() {
        match j.motion {
            Motion::Fixed => continue,
            Motion::Prismatic => out.push(1.0),
            Motion::Revolute => {
                // The child link's frame sits on the joint's origin.
                let mut dist = 0.0;
                let mut r = 0.0_f64;
                for (i, e) in extent.iter().enumerate().skip(k + 1) {
                    r = r.max(dist + e);
                    if let Some(next) = joints.get(i) {
                        dist += next.origin.translation.vector.norm();
                        if next.motion == Motion::Prismatic {
                            let l = limits[next.dof];
                            dist += l.min.abs().max(l.max.abs());
                        }
                    }
                }
                out.push(r);
            }
        }
    }
    out
}

impl Robot for SerialChain {
    fn name(&self) -> &str {
        &self.name
    }

    fn limits(&self) -> &[JointLimit] {
        &self.limits
    }

    fn links(&self) -> &[Link] {
        &self.links
    }

    fn link_poses(&self, q: &[f64], out: &mut [Iso3]) {
        out[0] = self.base;
        for (i, j) in self.joints.iter().enumerate() {
            out[i + 1] = j.apply(&out[i], q);
        }
    }

    fn tool_pose(&self, q: &[f64]) -> Iso3 {
        let mut pose = self.base;
        for j in &self.joints {
            pose = j.apply(&pose, q);
        }
        pose * self.tool
    }

    /// The tip link and every link after the last moving joint (they move with the hand).
    fn tool_links(&self) -> &[usize] {
        &self.tool_links
    }

    /// Σ_j |Δq_j| · reach_j: a point's speed is at most Σ_j |q̇_j| times its distance from
    /// joint j's axis (1 for prismatic joints), and the reach bounds that distance everywhere.
    fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64 {
        self.reach
            .iter()
            .zip(a.iter().zip(b))
            .map(|(r, (x, y))| r * (x - y).abs())
            .sum()
    }

    /// Links with shapes separated by more than `self_collision_skip` moving joints.
    fn self_collision_pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    fn ik(&self) -> Option<&dyn InverseKinematics> {
        Some(self)
    }
}

// Named in full, not imported: the trait shares method names with `Robot`.
impl crate::ik::Kinematics for SerialChain {
    fn limits(&self) -> &[JointLimit] {
        &self.limits
    }

    fn tool_pose(&self, q: &[f64]) -> Iso3 {
        Robot::tool_pose(self, q)
    }

    fn tool_jacobian(&self, q: &[f64], out: &mut Matrix6xX<f64>) -> Iso3 {
        self.jacobian_into(q, out)
    }
}

/// The chain's inverse kinematics: damped least squares on its own FK and Jacobian.
impl InverseKinematics for SerialChain {
    fn solve(&self, goal: &IkGoal, seed: &[f64], rng: &mut Rng) -> Option<Vec<f64>> {
        self.ik.solve(self, goal, seed, rng)
    }

    fn solve_near(&self, goal: &IkGoal, seed: &[f64], rng: &mut Rng) -> Option<Vec<f64>> {
        self.ik.near().solve(self, goal, seed, rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mopl_core::{CollisionWorld, Point3, collision::CheckScope};
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_2;

    fn kuka() -> SerialChain {
        SerialChain::from_urdf_str(
            KUKA_LWR4_URDF,
            None,
            SerialChainParams {
                tool: KUKA_LWR4_TOOL,
                ..SerialChainParams::default()
            },
        )
        .unwrap()
    }

    /// Two links of lengths 1 and 0.5 along x, both turning about z.
    const PLANAR: &str = r#"<robot name="planar2">
        <link name="base"/>
        <link name="upper"><collision><origin xyz="0.5 0 0"/>
            <geometry><box size="1 0.1 0.1"/></geometry></collision></link>
        <link name="fore"><collision><origin xyz="0.25 0 0"/>
            <geometry><sphere radius="0.25"/></geometry></collision></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/>
            <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1"/></joint>
        <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/>
            <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
            <limit lower="-3" upper="3" velocity="1"/></joint>
    </robot>"#;

    fn planar() -> SerialChain {
        SerialChain::from_urdf_str(
            PLANAR,
            None,
            SerialChainParams {
                tool: ([0.5, 0.0, 0.0], [0.0; 3]),
                ..SerialChainParams::default()
            },
        )
        .unwrap()
    }

    fn close(a: &Iso3, p: [f64; 3]) -> bool {
        (a.translation.vector - Vec3::from(p)).norm() < 1e-9
    }

    #[test]
    fn kuka_structure() {
        let r = kuka();
        assert_eq!(r.dof(), 7);
        assert_eq!(r.links().len(), 9);
        assert_eq!(r.tool_links(), &[7, 8]);
        assert_eq!(r.link_index("gripper"), Some(8));
        assert_eq!(
            r.dof_names().collect::<Vec<_>>(),
            ["a1", "a2", "a3", "a4", "a5", "a6", "a7"]
        );
        let deg = |d: f64| d.to_radians();
        for (l, d) in r
            .limits()
            .iter()
            .zip([170., 120., 170., 120., 170., 120., 170.])
        {
            assert!((l.max - deg(d)).abs() < 1e-6 && (l.min + deg(d)).abs() < 1e-6);
        }
        // Pairs skip neighbours within two moving joints; the first pair is base vs link_3.
        assert_eq!(r.self_collision_pairs()[0], (0, 3));
        assert!(r.self_collision_pairs().iter().all(|&(a, b)| b >= a + 3));
        // At q = 0 the arm is free of self-collision.
        let world = CollisionWorld::new(&r, &[], &[]).unwrap();
        let mut poses = vec![Iso3::identity(); r.links().len()];
        r.link_poses(&[0.0; 7], &mut poses);
        assert!(world.is_free(&poses, &[], CheckScope::ALL));
    }

    #[test]
    fn kuka_fk_hand_computed() {
        let r = kuka();
        let top = 0.31 + 0.40 + 0.39 + 0.078 + 0.285;
        let t = r.tool_pose(&[0.0; 7]);
        assert!(close(&t, [0.0, 0.0, top]));
        assert!(t.rotation.angle() < 1e-12);
        // Shoulder at 90°: everything beyond it lies along +x at the shoulder's height.
        let mut q = [0.0; 7];
        q[1] = FRAC_PI_2;
        let t = r.tool_pose(&q);
        assert!(close(&t, [top - 0.31, 0.0, 0.31]));
        assert!((t.rotation * Vec3::z() - Vec3::x()).norm() < 1e-12);
        // Then a1 at 90° swings it to +y.
        q[0] = FRAC_PI_2;
        assert!(close(&r.tool_pose(&q), [0.0, top - 0.31, 0.31]));
        // Elbow at 90°: upper arm up, forearm along +x at the elbow's height.
        let mut q = [0.0; 7];
        q[3] = FRAC_PI_2;
        assert!(close(&r.tool_pose(&q), [top - 0.71, 0.0, 0.71]));
        // Elbow at -90° and wrist at +90°: forearm along -x, the hand pointing up again.
        q[3] = -FRAC_PI_2;
        q[5] = FRAC_PI_2;
        let t = r.tool_pose(&q);
        assert!(close(&t, [-0.39, 0.0, 0.71 + 0.078 + 0.285]));
        assert!((t.rotation * Vec3::z() - Vec3::z()).norm() < 1e-12);
        // Link poses agree with the tool pose, and the joints sit where the file says.
        let mut poses = vec![Iso3::identity(); 9];
        r.link_poses(&q, &mut poses);
        assert!(
            ((poses[8] * r.tool_offset()).translation.vector - t.translation.vector).norm() < 1e-12
        );
        assert!(close(&poses[2], [0.0, 0.0, 0.31]));
        assert!(close(&poses[4], [0.0, 0.0, 0.71]));
        assert!(close(&poses[6], [-0.39, 0.0, 0.71]));
    }

    #[test]
    fn kuka_from_file() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/kuka_lwr4.urdf");
        let r = SerialChain::from_urdf_file(&path, SerialChainParams::default()).unwrap();
        assert_eq!(r.name(), "kuka_lwr4");
        // Without a tool offset the tool frame is the flange.
        assert!(close(&r.tool_pose(&[0.0; 7]), [0.0, 0.0, 1.178]));
    }

    #[test]
    fn planar_fk_hand_computed() {
        let r = planar();
        assert_eq!(r.dof(), 2);
        assert!(r.self_collision_pairs().is_empty());
        for (a, b) in [(0.0, 0.0), (FRAC_PI_2, 0.0), (0.3, -1.2), (-2.0, 2.5)] {
            let t = r.tool_pose(&[a, b]);
            let x = a.cos() + 0.5 * (a + b).cos();
            let y = a.sin() + 0.5 * (a + b).sin();
            assert!(close(&t, [x, y, 0.0]), "{a} {b}: {t}");
            assert!((t.rotation.angle() - (a + b).abs()).abs() < 1e-9 || (a + b).abs() > 3.1);
        }
        // The Jacobian of a planar two-link arm, by hand.
        let (a, b) = (0.3, -1.2);
        let j = r.jacobian(&[a, b]);
        let s = (a + b).sin();
        let c = (a + b).cos();
        assert!((j[(0, 0)] - (-a.sin() - 0.5 * s)).abs() < 1e-12);
        assert!((j[(1, 0)] - (a.cos() + 0.5 * c)).abs() < 1e-12);
        assert!((j[(0, 1)] + 0.5 * s).abs() < 1e-12);
        assert!((j[(1, 1)] - 0.5 * c).abs() < 1e-12);
        assert!((j[(5, 0)] - 1.0).abs() < 1e-12 && (j[(5, 1)] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn prismatic_and_continuous() {
        let text = r#"<robot name="lift">
            <link name="a"/><link name="b"/><link name="c"/>
            <joint name="lift" type="prismatic"><parent link="a"/><child link="b"/>
                <axis xyz="0 0 2"/><limit lower="0" upper="0.5" velocity="1"/></joint>
            <joint name="spin" type="continuous"><parent link="b"/><child link="c"/>
                <origin xyz="0.1 0 0"/><axis xyz="0 0 1"/></joint>
        </robot>"#;
        let r = SerialChain::from_urdf_str(text, None, SerialChainParams::default()).unwrap();
        assert_eq!(r.limits()[1].max, std::f64::consts::PI);
        let t = r.tool_pose(&[0.3, FRAC_PI_2]);
        assert!(close(&t, [0.1, 0.0, 0.3]));
        let j = r.jacobian(&[0.3, FRAC_PI_2]);
        assert!(
            (j.column(0) - nalgebra::Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0)).norm() < 1e-12
        );
        assert_eq!(r.tool_links(), &[2]);
    }

    fn err(text: &str, p: SerialChainParams) -> RobotError {
        SerialChain::from_urdf_str(text, None, p).unwrap_err()
    }

    fn two(j1: &str, j2: &str, extra: &str) -> String {
        format!(
            r#"<robot name="x"><link name="a"/><link name="b"/><link name="c"/>{extra}
            <joint name="j1" type="{j1}"><parent link="a"/><child link="b"/>
                <limit lower="-1" upper="1" velocity="1"/></joint>
            <joint name="j2" type="{j2}"><parent link="b"/><child link="c"/>
                <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#
        )
    }

    #[test]
    fn loading_errors() {
        let d = SerialChainParams::default;
        let e = SerialChain::from_urdf_file(Path::new("no/such/robot.urdf"), d()).unwrap_err();
        assert!(
            matches!(&e, RobotError::MissingFile { path, .. } if path.ends_with("robot.urdf")),
            "{e}"
        );
        assert!(matches!(err("<robot", d()), RobotError::UrdfParse { .. }));
        let e = err(&two("revolute", "screw", ""), d());
        assert!(
            matches!(&e, RobotError::UnknownJointType { joint, kind } if joint == "j2" && kind == "screw"),
            "{e}"
        );
        let e = err(&two("floating", "revolute", ""), d());
        assert!(
            matches!(&e, RobotError::UnknownJointType { joint, .. } if joint == "j1"),
            "{e}"
        );
        // Link c under two joints.
        let extra = r#"<joint name="j3" type="fixed"><parent link="a"/><child link="c"/></joint>"#;
        let e = err(&two("revolute", "revolute", extra), d());
        assert!(
            matches!(&e, RobotError::TwoParents { link, .. } if link == "c"),
            "{e}"
        );
        // a → b → c → a: every link has a parent.
        let extra = r#"<joint name="j3" type="fixed"><parent link="c"/><child link="a"/></joint>"#;
        let e = err(&two("revolute", "revolute", extra), d());
        assert!(matches!(e, RobotError::JointCycle { .. }), "{e}");
        // A tip that is not below the root.
        let e = err(
            &two("revolute", "revolute", r#"<link name="lonely"/>"#),
            SerialChainParams {
                root: Some("a".into()),
                tip: Some("lonely".into()),
                ..d()
            },
        );
        assert!(matches!(e, RobotError::NoChain { .. }), "{e}");
        // Two roots: naming the tip is enough to pick one.
        let ok = SerialChain::from_urdf_str(
            &two("revolute", "revolute", r#"<link name="lonely"/>"#),
            None,
            SerialChainParams {
                tip: Some("c".into()),
                ..d()
            },
        );
        assert_eq!(ok.unwrap().dof(), 2);
        // Two roots and nobody named one.
        let e = err(
            &two("revolute", "revolute", r#"<link name="lonely"/>"#),
            d(),
        );
        assert!(matches!(e, RobotError::NoChain { .. }), "{e}");
        let extra =
            r#"<joint name="j3" type="fixed"><parent link="b"/><child link="ghost"/></joint>"#;
        let e = err(&two("revolute", "revolute", extra), d());
        assert!(
            matches!(&e, RobotError::UnknownLink { link, .. } if link == "ghost"),
            "{e}"
        );
        // Revolute joints need finite limits.
        let text = two("revolute", "revolute", "")
            .replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
        assert!(matches!(err(&text, d()), RobotError::BadLimits { .. }));
    }

    #[test]
    fn limit_margin_widens_bounded_joints_only() {
        // j1 revolute [-3, 3]; j2 made continuous, which keeps its one turn.
        let text = PLANAR.replacen(
            r#"name="j2" type="revolute""#,
            r#"name="j2" type="continuous""#,
            1,
        );
        let with = |limit_margin| {
            SerialChain::from_urdf_str(
                &text,
                None,
                SerialChainParams {
                    limit_margin,
                    ..SerialChainParams::default()
                },
            )
        };
        let r = with(0.15).unwrap();
        let l = Robot::limits(&r);
        assert!(
            (l[0].min + 3.9).abs() < 1e-12 && (l[0].max - 3.9).abs() < 1e-12,
            "{l:?}"
        );
        assert_eq!(
            (l[1].min, l[1].max),
            (-std::f64::consts::PI, std::f64::consts::PI)
        );
        assert_eq!(Robot::limits(&with(0.0).unwrap())[0].max, 3.0);
        for bad in [-0.1, f64::NAN, f64::INFINITY] {
            let e = with(bad).unwrap_err();
            assert!(
                matches!(&e, RobotError::BadParams(m) if m.contains("limit_margin")),
                "{e}"
            );
        }
    }

    #[test]
    fn mesh_errors_name_link_and_file() {
        let with_mesh = |file: &str| {
            format!(
                r#"<robot name="m"><link name="a"/><link name="b"><collision>
                <geometry><mesh filename="{file}"/></geometry></collision></link>
                <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
                <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#
            )
        };
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let e = SerialChain::from_urdf_str(
            &with_mesh("package://p/hand.dae"),
            Some(dir),
            SerialChainParams::default(),
        )
        .unwrap_err();
        assert!(
            matches!(&e, RobotError::Mesh { link, file, reason } if link == "b" && file == "package://p/hand.dae" && reason.contains("format")),
            "{e}"
        );
        let e = SerialChain::from_urdf_str(
            &with_mesh("meshes/none.stl"),
            Some(dir),
            SerialChainParams::default(),
        )
        .unwrap_err();
        assert!(
            matches!(&e, RobotError::Mesh { reason, .. } if reason.contains("none.stl")),
            "{e}"
        );
    }

    #[test]
    fn stl_mesh_becomes_convex_points() {
        // A tetrahedron in ASCII STL, in a folder of its own, named through `package://`.
        let dir = std::env::temp_dir().join(format!("mopl-serial-stl-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        let v = ["0 0 0", "1 0 0", "0 1 0", "0 0 1"];
        let mut stl = String::from("solid t\n");
        for f in [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]] {
            stl += "facet normal 0 0 0\nouter loop\n";
            for i in f {
                stl += &format!("vertex {}\n", v[i]);
            }
            stl += "endloop\nendfacet\n";
        }
        stl += "endsolid t\n";
        std::fs::write(dir.join("meshes/tet.stl"), stl).unwrap();
        std::fs::write(dir.join("meshes/bad.stl"), "solid nothing useful").unwrap();
        let text = |file: &str| {
            format!(
                r#"<robot name="m"><link name="a"/><link name="b"><collision>
                <geometry><mesh filename="{file}" scale="2 2 2"/></geometry></collision></link>
                <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
                <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#
            )
        };
        let p = SerialChainParams::default;
        let r = SerialChain::from_urdf_str(&text("package://pkg/meshes/tet.stl"), Some(&dir), p());
        let e = SerialChain::from_urdf_str(&text("meshes/bad.stl"), Some(&dir), p());
        std::fs::remove_dir_all(&dir).unwrap();
        let r = r.unwrap();
        let Shape::Convex { points } = &r.links()[1].shapes[0].1 else {
            panic!("not convex: {:?}", r.links()[1].shapes);
        };
        assert_eq!(points.len(), 4);
        assert!(points.contains(&[0.0, 0.0, 2.0]));
        assert!(CollisionWorld::new(&r, &[], &[]).is_ok());
        assert!(matches!(e.unwrap_err(), RobotError::Mesh { .. }));
    }

    #[test]
    fn obj_mesh_becomes_one_hull_or_convex_pieces() {
        let dir = std::env::temp_dir().join(format!("mopl-serial-obj-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("l.obj"), crate::mesh::tests::l_shape_obj()).unwrap();
        let text = r#"<robot name="m"><link name="a"/><link name="b"><collision>
            <geometry><mesh filename="l.obj" scale="0.1 0.1 0.1"/></geometry></collision></link>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#;
        let hull = SerialChain::from_urdf_str(text, Some(&dir), SerialChainParams::default());
        let split = SerialChain::from_urdf_str(
            text,
            Some(&dir),
            SerialChainParams {
                meshes: MeshParams {
                    decompose_above: 0.1,
                    ..MeshParams::default()
                },
                ..SerialChainParams::default()
            },
        );
        let bad = SerialChain::from_urdf_str(
            text,
            Some(&dir),
            SerialChainParams {
                meshes: MeshParams {
                    decompose_above: 2.0,
                    ..MeshParams::default()
                },
                ..SerialChainParams::default()
            },
        );
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(hull.unwrap().links()[1].shapes.len(), 1);
        let split = split.unwrap();
        assert!(split.links()[1].shapes.len() >= 2);
        assert!(CollisionWorld::new(&split, &[], &[]).is_ok());
        assert!(bad.unwrap_err().to_string().contains("decompose_above"));
    }

    fn within_limits(r: &SerialChain) -> impl Strategy<Value = Vec<f64>> + use<> {
        r.limits().iter().map(|l| l.min..l.max).collect::<Vec<_>>()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Through the `Robot` trait, as primitives will call it: random joints → tool pose →
        /// IK from a perturbed start → the same tool pose, inside the limits.
        #[test]
        fn kuka_ik_round_trip(
            u in prop::collection::vec(0.05..0.95_f64, 7),
            d in prop::collection::vec(-0.2..0.2_f64, 7),
            seed in 0..1000u64,
        ) {
            use rand::SeedableRng;
            let r = kuka();
            let q: Vec<f64> = Robot::limits(&r).iter().zip(&u).map(|(l, t)| l.min + t * l.span()).collect();
            let target = Robot::tool_pose(&r, &q);
            let start: Vec<f64> = q.iter().zip(&d).map(|(a, b)| a + b).collect();
            let goal = IkGoal {
                position: Point3::from(target.translation.vector),
                orientation: mopl_core::robot::Orientation::Fixed(target.rotation),
            };
            let mut rng = mopl_core::Rng::seed_from_u64(seed);
            let sol = r.ik().unwrap().solve(&goal, &start, &mut rng);
            prop_assert!(sol.is_some(), "no IK solution for {q:?}");
            let sol = sol.unwrap();
            prop_assert!(r.within_limits(&sol, 0.0));
            let got = Robot::tool_pose(&r, &sol);
            prop_assert!((got.translation.vector - target.translation.vector).norm() < 1e-4);
            prop_assert!(got.rotation.angle_to(&target.rotation) < 1e-3);
        }
    }

    proptest! {
        #[test]
        fn jacobian_matches_finite_differences(q in within_limits(&kuka())) {
            let r = kuka();
            let j = r.jacobian(&q);
            let h = 1e-6;
            for d in 0..7 {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[d] += h;
                qm[d] -= h;
                let (tp, tm) = (r.tool_pose(&qp), r.tool_pose(&qm));
                let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                let w = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
                prop_assert!((j.fixed_view::<3, 1>(0, d) - v).norm() < 1e-6, "dof {d}: {v}");
                prop_assert!((j.fixed_view::<3, 1>(3, d) - w).norm() < 1e-6, "dof {d}: {w}");
            }
        }

        #[test]
        fn max_displacement_bounds_sampled_points(a in within_limits(&kuka()), b in within_limits(&kuka()), s in 0.01..1.0_f64) {
            // Short motions as well as long ones: scale b towards a.
            let r = kuka();
            let b: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + (y - x) * s).collect();
            let bound = r.max_displacement(&a, &b);
            // Points on every shape's bounding sphere, and the tool point.
            let mut points: Vec<(usize, Point3)> = vec![(8, Point3::from(KUKA_LWR4_TOOL.0))];
            for (i, l) in r.links().iter().enumerate() {
                for (p, sh) in &l.shapes {
                    let c = p.translation.vector;
                    let rad = sh.bounding_radius();
                    for o in [Vec3::x(), -Vec3::x(), Vec3::y(), -Vec3::y(), Vec3::z(), -Vec3::z()] {
                        points.push((i, Point3::from(c + o * rad)));
                    }
                }
            }
            let steps = 32;
            let mut prev = vec![Iso3::identity(); 9];
            let mut cur = prev.clone();
            r.link_poses(&a, &mut prev);
            let mut travelled = vec![0.0; points.len()];
            for k in 1..=steps {
                let t = k as f64 / steps as f64;
                let m: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + (y - x) * t).collect();
                r.link_poses(&m, &mut cur);
                for (n, (i, p)) in points.iter().enumerate() {
                    travelled[n] += (cur[*i] * p - prev[*i] * p).norm();
                }
                std::mem::swap(&mut prev, &mut cur);
            }
            for d in travelled {
                prop_assert!(d <= bound + 1e-12, "{d} > {bound}");
            }
        }
    }
}
