//! Reading one serial chain out of a URDF: the text screened before any parser sees it (size,
//! nesting, joint types), names unique, the root→tip path found, its joints converted, and
//! the links' collision geometry turned into shapes (meshes into convex hulls or pieces).
//!
//! Decisions worth knowing:
//! - `continuous` joints get the limits [−π, π]: the planner works on bounded intervals, and
//!   one turn covers every orientation (a motion across ±π takes the long way).
//! - Collision geometry: box, cylinder, sphere, urdf-rs's capsule extension, and STL and OBJ
//!   meshes. `package://PKG/rest` and relative mesh names resolve against `base_dir`, which
//!   plays the package's root. Other mesh formats (DAE) are refused with an error that names
//!   the link and the file.
//! - Links off the root→tip path (side branches) are ignored.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use mopl_core::robot::{JointLimit, Link};
use mopl_core::{Iso3, Shape, Vec3};

use crate::RobotError;
use crate::mesh::{self, MeshParams};
use crate::serial::{Motion, iso};

/// One joint of the chain as the URDF gives it.
pub(crate) struct ChainJoint {
    pub(crate) name: String,
    /// Parent link frame → joint frame.
    pub(crate) origin: Iso3,
    /// Unit axis in the joint frame (z for a fixed joint without one).
    pub(crate) axis: Vec3,
    pub(crate) motion: Motion,
    /// The limits of a moving joint, as written ([−π, π] for a continuous one).
    pub(crate) limits: Option<JointLimit>,
    /// A continuous joint: its one turn is not to be widened.
    pub(crate) continuous: bool,
}

/// The chain from the root link to the tip: `links[0]` is the root, `links[i + 1]` the child
/// of `joints[i]`.
pub(crate) struct UrdfChain {
    /// The robot's name in the file.
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<ChainJoint>,
}

/// The text of the URDF at `path`, refused past the size a URDF may have.
pub(crate) fn read_file(path: &Path) -> Result<String, RobotError> {
    let bytes = crate::limits::read_bounded(path, crate::limits::MAX_URDF_BYTES, "URDF file")
        .map_err(|reason| RobotError::MissingFile {
            path: path.to_path_buf(),
            reason,
        })?;
    String::from_utf8(bytes).map_err(|e| RobotError::MissingFile {
        path: path.to_path_buf(),
        reason: format!("not UTF-8 text: {e}"),
    })
}

/// The chain of `text` from `root` to `tip` (found when the URDF leaves no doubt); meshes are
/// looked up under `base_dir`.
pub(crate) fn chain(
    text: &str,
    base_dir: Option<&Path>,
    want_root: Option<&str>,
    want_tip: Option<&str>,
    meshes: &MeshParams,
) -> Result<UrdfChain, RobotError> {
    let urdf = parse(text)?;
    let tree = Tree::new(&urdf)?;
    let root = tree.root(want_root, want_tip)?;
    let tip = tree.tip(root, want_tip)?;
    let path = tree.path(root, tip)?;
    let joints = path
        .iter()
        .map(|&j| joint(&urdf.joints[j]))
        .collect::<Result<Vec<_>, _>>()?;
    if joints.iter().all(|j| j.motion == Motion::Fixed) {
        return Err(RobotError::NoMovingJoint {
            root: tree.name(root).into(),
            tip: tree.name(tip).into(),
        });
    }
    let chain_links =
        std::iter::once(root).chain(path.iter().map(|&j| tree.link(&urdf.joints[j].child.link)));
    let links = chain_links
        .map(|l| link(&urdf.links[l], base_dir, meshes))
        .collect::<Result<_, _>>()?;
    Ok(UrdfChain {
        name: urdf.name.clone(),
        links,
        joints,
    })
}

/// The URDF in `text`, screened before the parser sees it: a hostile file must not exhaust
/// the stack, and an unknown joint type is named with its joint.
fn parse(text: &str) -> Result<urdf_rs::Robot, RobotError> {
    if let Some(offset) = crate::limits::xml_too_deep(text, crate::limits::MAX_URDF_DEPTH) {
        return Err(RobotError::UrdfParse {
            reason: format!(
                "elements nest deeper than the {} levels a URDF may nest (at byte {offset})",
                crate::limits::MAX_URDF_DEPTH
            ),
        });
    }
    check_joint_types(text)?;
    urdf_rs::read_from_string(text).map_err(|e| RobotError::UrdfParse {
        reason: e.to_string(),
    })
}

/// The URDF's links as a tree: each link's parent joint and child links, names unique.
struct Tree<'u> {
    urdf: &'u urdf_rs::Robot,
    link_of: HashMap<&'u str, usize>,
    /// Per link, the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
    /// Per link, its child links.
    children: Vec<Vec<usize>>,
}

impl<'u> Tree<'u> {
    fn new(urdf: &'u urdf_rs::Robot) -> Result<Tree<'u>, RobotError> {
        let links = urdf.links.iter().map(|l| l.name.as_str());
        let joints = urdf.joints.iter().map(|j| j.name.as_str());
        for (what, names) in [
            ("link", links.collect::<Vec<_>>()),
            ("joint", joints.collect()),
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
        Ok(Tree {
            urdf,
            link_of,
            parent_joint,
            children,
        })
    }

    fn name(&self, link: usize) -> &'u str {
        &self.urdf.links[link].name
    }

    /// The index of a link known to exist (every joint's links were checked).
    fn link(&self, name: &str) -> usize {
        self.link_of[name]
    }

    /// The parent link of `link`, through its parent joint.
    fn parent(&self, link: usize) -> Option<(usize, usize)> {
        self.parent_joint[link].map(|j| (j, self.link(&self.urdf.joints[j].parent.link)))
    }

    fn names(&self, links: &[usize]) -> String {
        let names: Vec<&str> = links.iter().map(|&l| self.name(l)).collect();
        names.join(", ")
    }

    /// The root: the named one, else the top of a named tip's ancestors, else the only
    /// parentless link.
    fn root(&self, want_root: Option<&str>, want_tip: Option<&str>) -> Result<usize, RobotError> {
        let tip_name = || want_tip.unwrap_or_default().to_owned();
        if let Some(r) = want_root {
            return self
                .link_of
                .get(r)
                .copied()
                .ok_or_else(|| RobotError::NoChain {
                    root: r.into(),
                    tip: tip_name(),
                    reason: "the root link does not exist".into(),
                });
        }
        if let Some(&tip) = want_tip.and_then(|t| self.link_of.get(t)) {
            let mut cur = tip;
            let mut seen = HashSet::new();
            while let Some((_, up)) = self.parent(cur) {
                if !seen.insert(cur) {
                    return Err(RobotError::JointCycle {
                        link: self.name(cur).into(),
                    });
                }
                cur = up;
            }
            return Ok(cur);
        }
        let roots: Vec<usize> = (0..self.urdf.links.len())
            .filter(|&l| self.parent_joint[l].is_none())
            .collect();
        match roots[..] {
            [r] => Ok(r),
            // Every link has a parent: the joints must loop.
            [] => Err(RobotError::JointCycle {
                link: self
                    .urdf
                    .links
                    .first()
                    .map(|l| l.name.clone())
                    .unwrap_or_default(),
            }),
            _ => Err(RobotError::NoChain {
                root: "?".into(),
                tip: tip_name(),
                reason: format!(
                    "several parentless links ({}); name the root",
                    self.names(&roots)
                ),
            }),
        }
    }

    /// The tip: the named one, else the only leaf below `root`.
    fn tip(&self, root: usize, want_tip: Option<&str>) -> Result<usize, RobotError> {
        if let Some(t) = want_tip {
            return self
                .link_of
                .get(t)
                .copied()
                .ok_or_else(|| RobotError::NoChain {
                    root: self.name(root).into(),
                    tip: t.into(),
                    reason: "the tip link does not exist".into(),
                });
        }
        let mut seen = HashSet::from([root]);
        let mut stack = vec![root];
        let mut leaves = Vec::new();
        while let Some(l) = stack.pop() {
            if self.children[l].is_empty() {
                leaves.push(l);
            }
            for &c in &self.children[l] {
                if !seen.insert(c) {
                    return Err(RobotError::JointCycle {
                        link: self.name(c).into(),
                    });
                }
                stack.push(c);
            }
        }
        match leaves[..] {
            [t] => Ok(t),
            _ => Err(RobotError::NoChain {
                root: self.name(root).into(),
                tip: "?".into(),
                reason: format!(
                    "{} leaf links below the root ({}); name the tip",
                    leaves.len(),
                    self.names(&leaves)
                ),
            }),
        }
    }

    /// The joints from `root` down to `tip`, walked up from the tip: a link seen twice means
    /// a loop that never reaches the root.
    fn path(&self, root: usize, tip: usize) -> Result<Vec<usize>, RobotError> {
        let mut path = Vec::new();
        let mut seen = HashSet::new();
        let mut cur = tip;
        while cur != root {
            if !seen.insert(cur) {
                return Err(RobotError::JointCycle {
                    link: self.name(cur).into(),
                });
            }
            let Some((joint, up)) = self.parent(cur) else {
                return Err(RobotError::NoChain {
                    root: self.name(root).into(),
                    tip: self.name(tip).into(),
                    reason: format!(
                        "the tip is not below the root (its ancestors end at `{}`)",
                        self.name(cur)
                    ),
                });
            };
            path.push(joint);
            cur = up;
        }
        path.reverse();
        Ok(path)
    }
}

/// One URDF joint of the chain: its motion, unit axis and limits checked.
fn joint(j: &urdf_rs::Joint) -> Result<ChainJoint, RobotError> {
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
    let continuous = j.joint_type == urdf_rs::JointType::Continuous;
    let axis = Vec3::from(j.axis.xyz.0);
    let norm = axis.norm();
    let limits = if motion == Motion::Fixed {
        None
    } else {
        positive(format!("joint `{}`: axis length", j.name), norm)?;
        let (min, max) = if continuous {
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
        Some(JointLimit { min, max })
    };
    Ok(ChainJoint {
        name: j.name.clone(),
        origin: urdf_iso(&j.origin),
        axis: if norm > 0.0 { axis / norm } else { Vec3::z() },
        motion,
        limits,
        continuous,
    })
}

/// One URDF link with its collision shapes.
fn link(
    ul: &urdf_rs::Link,
    base_dir: Option<&Path>,
    meshes: &MeshParams,
) -> Result<Link, RobotError> {
    let mut shapes = Vec::with_capacity(ul.collision.len());
    for c in &ul.collision {
        let at = urdf_iso(&c.origin);
        for shape in shapes_of(&ul.name, &c.geometry, base_dir, meshes)? {
            shapes.push((at, shape));
        }
    }
    Ok(Link {
        name: ul.name.clone(),
        shapes,
    })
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

#[cfg(test)]
mod tests;
