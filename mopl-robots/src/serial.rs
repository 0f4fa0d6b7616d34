//! Serial-chain robots: one chain of revolute, prismatic and fixed joints from a root link to a
//! tip link (read from a URDF by `urdf`), with forward kinematics written for the planner's hot
//! loop, the geometric Jacobian of the tool frame and a conservative motion bound for
//! continuous checking.

use std::collections::BTreeMap;
use std::path::Path;

use crate::mesh::MeshParams;
use crate::packages::Packages;
use mopl_core::robot::{IkGoal, InverseKinematics, JointLimit, Link, Robot};
use mopl_core::{Iso3, Rng, Vec3};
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

/// The project's Franka Emika Panda (`robots/panda.urdf`): the published kinematics and limits,
/// collision cylinders and spheres of the project's own, the hand and its two fingers (the
/// second mimics the first). No meshes, so it needs no `base_dir`. Its tool centre point is
/// [`PANDA_TOOL`] from the tip `panda_hand`.
pub const PANDA_URDF: &str = include_str!("../robots/panda.urdf");

/// The project's KUKA LBR iiwa 14 R820 (`robots/iiwa14.urdf`): the published kinematics and
/// limits, collision cylinders and spheres of the project's own. Its flange is the link
/// `iiwa_link_ee`. No meshes, so it needs no `base_dir`.
pub const IIWA14_URDF: &str = include_str!("../robots/iiwa14.urdf");

/// The Panda's tool centre point: 0.1034 m beyond the hand frame, between the fingertips.
pub const PANDA_TOOL: XyzRpy = ([0.0, 0.0, 0.1034], [0.0; 3]);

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
    /// moving joints separate them: neighbours touch at their joint by construction. Pairs that
    /// touch in every one of a sample of configurations are left out as well (see
    /// [`Robot::self_collision_exclusions`]).
    #[serde(default = "default_skip")]
    pub self_collision_skip: usize,
    /// Values (rad or m) of joints off the planned chain (fingers, a second arm, a head), by
    /// URDF joint name. A joint not named is held at its zero brought within its limits, or as
    /// its `mimic` rule says.
    #[serde(default)]
    pub hold: BTreeMap<String, f64>,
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
            hold: BTreeMap::new(),
            ik: DlsParams::default(),
            meshes: MeshParams::default(),
            limit_margin: 0.0,
        }
    }
}

/// What a joint does to the frame it carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Motion {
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
    /// Chain order: `links[0]` is the root, `links[i + 1]` the child of `joints[i]`; then the
    /// links off the chain, `links[joints.len() + 1 + k]` placed by `branches[k]`.
    links: Vec<Link>,
    joints: Vec<Joint>,
    /// Links off the chain: parent link and the fixed offset from it.
    branches: Vec<(usize, Iso3)>,
    /// Joints off the chain and their held values.
    held: Vec<(String, f64)>,
    /// Link pairs left out of self-collision checks because they touched in every sampled
    /// configuration.
    always_touching: Vec<(usize, usize)>,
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

pub(crate) fn iso((xyz, rpy): &XyzRpy) -> Iso3 {
    // nalgebra's Euler angles are URDF's: roll about x, then pitch about y, then yaw about z,
    // all about fixed axes.
    Iso3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

impl SerialChain {
    /// The built-in KUKA LWR4-like arm ([`KUKA_LWR4_URDF`]), its tool frame at the gripper's
    /// grasp centre ([`KUKA_LWR4_TOOL`]), solving IK with `ik`.
    pub fn kuka_lwr4(ik: DlsParams) -> SerialChain {
        let params = SerialChainParams {
            tool: KUKA_LWR4_TOOL,
            ik,
            ..SerialChainParams::default()
        };
        SerialChain::from_urdf_str(KUKA_LWR4_URDF, None, params)
            .unwrap_or_else(|e| unreachable!("the built-in arm loads: {e}"))
    }

    /// Reads the URDF at `path` (meshes beside it) and builds the chain.
    pub fn from_urdf_file(
        path: &Path,
        params: SerialChainParams,
    ) -> Result<SerialChain, RobotError> {
        SerialChain::from_urdf_file_with(path, &Packages::new(), params)
    }

    /// Reads the URDF at `path` and builds the chain; `package://` meshes are looked for
    /// through `packages`, then beside the URDF.
    pub fn from_urdf_file_with(
        path: &Path,
        packages: &Packages,
        params: SerialChainParams,
    ) -> Result<SerialChain, RobotError> {
        let text = crate::urdf::read_file(path)?;
        SerialChain::build(&text, path.parent(), packages, params).map_err(|e| RobotError::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        })
    }

    /// Builds the chain from URDF text; `base_dir` is where relative and `package://` mesh names
    /// are looked up (as beside a URDF file there).
    pub fn from_urdf_str(
        text: &str,
        base_dir: Option<&Path>,
        params: SerialChainParams,
    ) -> Result<SerialChain, RobotError> {
        SerialChain::build(text, base_dir, &Packages::new(), params)
    }

    fn build(
        text: &str,
        urdf_dir: Option<&Path>,
        packages: &Packages,
        params: SerialChainParams,
    ) -> Result<SerialChain, RobotError> {
        params.meshes.check().map_err(RobotError::BadParams)?;
        if !(params.limit_margin.is_finite() && params.limit_margin >= 0.0) {
            return Err(RobotError::BadParams(format!(
                "limit_margin must be a finite fraction of at least 0, not {}",
                params.limit_margin
            )));
        }
        let sources = crate::urdf::Sources {
            urdf_dir,
            packages,
            meshes: &params.meshes,
            hold: &params.hold,
        };
        let chain = crate::urdf::chain(
            text,
            params.root.as_deref(),
            params.tip.as_deref(),
            &sources,
        )?;
        let mut joints = Vec::with_capacity(chain.joints.len());
        let mut joint_names = Vec::with_capacity(chain.joints.len());
        let mut limits = Vec::new();
        let mut dof_joint = Vec::new();
        for j in chain.joints {
            if let Some(JointLimit { mut min, mut max }) = j.limits {
                // A continuous joint's one turn already covers every orientation.
                if !j.continuous {
                    let widen = params.limit_margin * (max - min);
                    (min, max) = (min - widen, max + widen);
                }
                dof_joint.push(joints.len());
                limits.push(JointLimit { min, max });
            }
            joints.push(Joint {
                origin: j.origin,
                axis: j.axis,
                motion: j.motion,
                dof: limits.len().saturating_sub(1),
            });
            joint_names.push(j.name);
        }
        let links = chain.links;
        let branches: Vec<(usize, Iso3)> = chain
            .branches
            .iter()
            .map(|b| (b.parent, b.offset))
            .collect();
        // Each link's chain link: itself on the chain, else the one its branch hangs from.
        let on_chain = joints.len() + 1;
        let mut anchor: Vec<usize> = (0..on_chain).collect();
        for &(parent, _) in &branches {
            anchor.push(anchor[parent]);
        }
        let tool = iso(&params.tool);
        let reach = reach(
            &links, on_chain, &branches, &anchor, &joints, &limits, &tool,
        );
        let last_moving = joints.iter().rposition(|j| j.motion != Motion::Fixed);
        let first_tool = last_moving.map_or(0, |k| k + 1);
        let tool_links = (0..links.len())
            .filter(|&l| anchor[l] >= first_tool)
            .collect();
        let mut pairs = Vec::new();
        for a in 0..links.len() {
            for b in a + 1..links.len() {
                let (lo, hi) = (anchor[a].min(anchor[b]), anchor[a].max(anchor[b]));
                let between = joints[lo..hi]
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
        let mut robot = SerialChain {
            name: params.name.unwrap_or(chain.name),
            limits,
            links,
            joints,
            branches,
            held: chain.held,
            always_touching: Vec::new(),
            joint_names,
            dof_joint,
            base: iso(&params.base),
            tool,
            tool_links,
            pairs,
            reach,
            ik: DlsIk { params: params.ik },
        };
        robot.always_touching = crate::self_collision::always_touching(&robot);
        robot
            .pairs
            .retain(|p| robot.always_touching.binary_search(p).is_err());
        Ok(robot)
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
/// own extent, a chain link's extent covering the links that hang from it off the chain.
/// Prismatic joints move every point by exactly their travel, so theirs is 1.
fn reach(
    links: &[Link],
    on_chain: usize,
    branches: &[(usize, Iso3)],
    anchor: &[usize],
    joints: &[Joint],
    limits: &[JointLimit],
    tool: &Iso3,
) -> Vec<f64> {
    let own = |l: &Link| {
        l.shapes
            .iter()
            .map(|(p, s)| p.translation.vector.norm() + s.bounding_radius())
            .fold(0.0, f64::max)
    };
    let mut extent: Vec<f64> = links[..on_chain].iter().map(own).collect();
    if let Some(last) = extent.last_mut() {
        *last = last.max(tool.translation.vector.norm());
    }
    // A branch link's frame lies within the sum of the offsets from its chain link.
    let mut from_anchor = vec![0.0; links.len()];
    for (k, (parent, offset)) in branches.iter().enumerate() {
        let l = on_chain + k;
        from_anchor[l] = from_anchor[*parent] + offset.translation.vector.norm();
        let a = anchor[l];
        extent[a] = extent[a].max(from_anchor[l] + own(&links[l]));
    }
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
        let first = self.joints.len() + 1;
        for (k, (parent, offset)) in self.branches.iter().enumerate() {
            out[first + k] = out[*parent] * offset;
        }
    }

    fn joint_name(&self, dof: usize) -> Option<&str> {
        self.dof_joint
            .get(dof)
            .map(|&j| self.joint_names[j].as_str())
    }

    fn joint_turns(&self, dof: usize) -> bool {
        self.dof_joint
            .get(dof)
            .is_some_and(|&j| self.joints[j].motion == Motion::Revolute)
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

    /// Links with shapes separated by more than `self_collision_skip` moving joints, less
    /// those that touched in every sampled configuration.
    fn self_collision_pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    /// The joints off the planned chain, in link order.
    fn held_joints(&self) -> &[(String, f64)] {
        &self.held
    }

    /// The link pairs beyond `self_collision_skip` that touched in every sampled
    /// configuration (links whose covers overlap at their joint): a pair that always touches
    /// says nothing about a plan.
    fn self_collision_exclusions(&self) -> &[(usize, usize)] {
        &self.always_touching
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
mod tests;
