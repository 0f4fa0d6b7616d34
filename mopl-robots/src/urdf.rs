//! Reading one serial chain out of a URDF: the text screened before any parser sees it (size,
//! nesting, joint types), names unique, the root→tip path found, its joints converted, and
//! the links' collision geometry turned into shapes (meshes into convex hulls or pieces).
//!
//! Decisions worth knowing:
//! - `continuous` joints get the limits [−π, π]: the planner works on bounded intervals, and
//!   one turn covers every orientation (a motion across ±π takes the long way).
//! - Collision geometry: box, cylinder, sphere, urdf-rs's capsule extension, and STL and OBJ
//!   meshes, found as `packages` says. Other mesh formats (COLLADA's DAE) are refused with an
//!   error that names the link, the URDF line and the format.
//! - Every link below the root is part of the robot. Links off the root→tip path (fingers, a
//!   second arm, a head) hang from the chain at joints held at fixed values: the scenario's
//!   `hold`, a mimic joint's rule, or else the joint's zero brought within its limits.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::Path;

use mopl_core::robot::{JointLimit, Link};
use mopl_core::{Iso3, Vec3};

use crate::RobotError;
use crate::mesh::MeshParams;
use crate::packages::Packages;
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
/// of `joints[i]`; the links off the chain follow, each after its parent.
pub(crate) struct UrdfChain {
    /// The robot's name in the file.
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<ChainJoint>,
    /// One per link after the chain's (`links[joints.len() + 1 + k]` for `branches[k]`).
    pub(crate) branches: Vec<BranchLink>,
    /// The moving joints off the chain and the values they are held at, in link order.
    pub(crate) held: Vec<(String, f64)>,
}

/// A link off the chain: rigidly attached to an earlier link.
pub(crate) struct BranchLink {
    /// Index of the parent link in [`UrdfChain::links`] (always lower than this link's).
    pub(crate) parent: usize,
    /// Parent link frame → this link's frame, with its joint at the held value.
    pub(crate) offset: Iso3,
}

/// Where a chain's meshes are found, and what it holds off the chain.
pub(crate) struct Sources<'a> {
    /// The URDF's folder (`None`: the URDF came as text and names are taken as written).
    pub(crate) urdf_dir: Option<&'a Path>,
    pub(crate) packages: &'a Packages,
    pub(crate) meshes: &'a MeshParams,
    /// Values of joints off the chain, by name.
    pub(crate) hold: &'a BTreeMap<String, f64>,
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

/// The chain of `text` from `root` to `tip` (found when the URDF leaves no doubt) and every
/// other link below the root.
pub(crate) fn chain(
    text: &str,
    want_root: Option<&str>,
    want_tip: Option<&str>,
    sources: &Sources,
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
    let chain_links: Vec<usize> = std::iter::once(root)
        .chain(path.iter().map(|&j| tree.link(&urdf.joints[j].child.link)))
        .collect();
    let off = tree.off_chain(&chain_links);
    let branch_joints: Vec<usize> = off.iter().map(|&(_, j)| j).collect();
    let values = hold::held_values(&urdf, &path, &branch_joints, sources.hold)?;
    let mut index: HashMap<usize, usize> = chain_links
        .iter()
        .enumerate()
        .map(|(i, &l)| (l, i))
        .collect();
    let mut branches = Vec::with_capacity(off.len());
    let mut held = Vec::new();
    for (k, &(l, j)) in off.iter().enumerate() {
        let uj = &urdf.joints[j];
        let cj = joint(uj)?;
        let value = values.get(uj.name.as_str()).copied();
        let offset = match (cj.motion, value) {
            (Motion::Revolute, Some(v)) => {
                cj.origin * nalgebra::UnitQuaternion::from_scaled_axis(cj.axis * v)
            }
            (Motion::Prismatic, Some(v)) => cj.origin * nalgebra::Translation3::from(cj.axis * v),
            _ => cj.origin,
        };
        if let (true, Some(v)) = (cj.motion != Motion::Fixed, value) {
            held.push((uj.name.clone(), v));
        }
        index.insert(l, chain_links.len() + k);
        branches.push(BranchLink {
            parent: index[&tree.link(&uj.parent.link)],
            offset,
        });
    }
    let links = chain_links
        .iter()
        .chain(off.iter().map(|(l, _)| l))
        .map(|&l| geometry::link(text, &urdf.links[l], sources))
        .collect::<Result<_, _>>()?;
    Ok(UrdfChain {
        name: urdf.name.clone(),
        links,
        joints,
        branches,
        held,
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

    /// The links below the chain's links that are not on it, each with its parent joint: depth
    /// first from each chain link in chain order, children in the URDF's order, so a link
    /// always comes after its parent. Iterative: a hostile file's deep tree must not exhaust
    /// the stack.
    fn off_chain(&self, chain: &[usize]) -> Vec<(usize, usize)> {
        let on: HashSet<usize> = chain.iter().copied().collect();
        let mut seen = on.clone();
        let mut out = Vec::new();
        for &c in chain {
            let mut stack: Vec<usize> = self.children[c]
                .iter()
                .rev()
                .copied()
                .filter(|l| !on.contains(l))
                .collect();
            while let Some(l) = stack.pop() {
                if !seen.insert(l) {
                    continue;
                }
                if let Some(j) = self.parent_joint[l] {
                    out.push((l, j));
                }
                stack.extend(self.children[l].iter().rev().copied());
            }
        }
        out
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

fn positive(field: String, v: f64) -> Result<f64, RobotError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(RobotError::NotPositive { field, value: v })
    }
}

mod geometry;
mod hold;
#[cfg(test)]
mod tests;
