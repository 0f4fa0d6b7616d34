//! RMR*'s modes of one rigid object — placements on supports, grasps of a parallel
//! gripper — and the paper's three primitive operations on them (Section III-B):
//! `sample_mode`, `sample_free(σ)` and `sample_transition(σ1, σ2)`.
//!
//! Decisions worth knowing:
//! - The object is a cuboid. It may rest on each face whose half extent equals the upright
//!   one's, so that a support's height (that of a resting centre) holds for every placement: a
//!   cube rests on all six.
//! - The gripper's fingers close along the tool's y axis and it approaches along the tool's z
//!   axis (the KUKA arm's gripper). A grasp approaches a face of the object head on, closes on
//!   one of the two face pairs across that approach, either way round, and may sit off the
//!   object's centre: towards the approach face by `depth` and sideways by `slide` (fractions
//!   of the half extents). So grasps spread over all six faces, with two continuous offsets.
//! - Every pose a mode produces is canonical ([`ObjectPose::from_isometry`]), so the same
//!   rotation always gives the same numbers and plans replay bit for bit.

use mopl_core::collision::{BodyId, CheckScope, CollisionWorld};
use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{
    Config, Contact, ContactKindId, Grasp, GraspFamily, GraspOffset, Iso3, ObjectPose, ParamError,
    Problem, Rng, Shape, TaskError, Vec3,
};
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion};
use rand::RngExt;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// A mode σ of the manipulated object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Mode {
    /// At rest on support `support` at `pose`.
    Placed {
        /// The object's pose.
        pose: ObjectPose,
        /// Index into the problem's supports.
        support: usize,
    },
    /// Held by the tool: `grasp` is the object's pose in the tool frame.
    Held {
        /// Tool frame → object frame.
        grasp: Grasp,
    },
}

impl Mode {
    /// True for a placement.
    pub fn is_placed(&self) -> bool {
        matches!(self, Mode::Placed { .. })
    }
}

/// The parallel gripper's geometry, as grasps need it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct GripperParams {
    /// Distance between the fingers' inner faces (m).
    pub opening: f64,
    /// Room the object must leave on either side between the fingers (m).
    pub margin: f64,
    /// Range of the grasp centre's offset from the object's centre towards the approach face,
    /// as fractions of the half extent along the approach (0: fingers centred on the object).
    pub depth: (f64, f64),
    /// Largest sideways offset of the grasp centre along the face, as a fraction of the half
    /// extent across the fingers' closing direction and the approach.
    pub slide: f64,
}

impl Default for GripperParams {
    fn default() -> Self {
        GripperParams {
            opening: 0.08,
            margin: 0.005,
            depth: (0.0, 0.5),
            slide: 0.5,
        }
    }
}

impl GripperParams {
    /// Checks every value.
    pub fn check(&self) -> Result<(), ParamError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        ParamError::positive("opening", self.opening)?;
        ParamError::non_negative("margin", self.margin)?;
        if !ok(self.slide) || self.slide > 1.0 {
            return Err(ParamError::new(
                "slide",
                format!("gripper slide must be in [0, 1], got {}", self.slide),
            ));
        }
        let (a, b) = self.depth;
        if !(ok(a) && ok(b) && a <= b && b <= 1.0) {
            return Err(ParamError::new(
                "depth",
                format!("gripper depth must be a range within [0, 1], got ({a}, {b})"),
            ));
        }
        Ok(())
    }
}

/// The modes of one cuboid object and the operations RMR* samples them with.
#[derive(Debug, Clone)]
pub struct RigidModes {
    object: usize,
    /// Attitudes of the faces the object may rest on.
    resting: Vec<UnitQuaternion<f64>>,
    /// The gripper's grasps: 24 families (approach face × closing face pair × way round), each
    /// with its offsets towards the approach face and along it.
    families: Vec<GraspFamily>,
    /// Supports placements are sampled on.
    supports: Vec<usize>,
    /// The tool links' poses in the tool frame: they move with the tool.
    tool_links: Vec<(usize, Iso3)>,
    /// The tool links' indices alone, and the pairs a held object may touch (tool links and
    /// object), computed once: transition sampling asks for them at every attempt.
    tool_link_ids: Vec<usize>,
    held_allowed: Vec<(BodyId, BodyId)>,
    /// The problem's contact kind for a held object.
    hold: ContactKindId,
}

/// The orders of a stratified sample of modes ([`RigidModes::strata`]): indices into
/// the sampled supports, the resting faces and the grasp families.
#[derive(Debug, Clone, PartialEq)]
pub struct Strata {
    supports: Vec<usize>,
    faces: Vec<usize>,
    families: Vec<usize>,
}

/// The contact kind of a held object ([`ContactKind::hold`](mopl_core::ContactKind::hold)).
pub const HOLD: &str = "hold";

/// Tries of a rejection sampler before it gives up.
const TRIES: usize = 100;

/// Largest difference (m or rad) between a placement and the pose the arm holds the object at
/// in a transition: what IK leaves. Plans snap the object to the placement there, well within
/// the validator's grasp tolerance.
pub const HOLD_TOLERANCE: f64 = 1e-5;

impl RigidModes {
    /// The modes of object `object` of `problem`, placed on the supports `supports` (all when
    /// empty).
    pub fn new(
        problem: &Problem,
        object: usize,
        gripper: GripperParams,
        supports: Vec<usize>,
    ) -> Result<RigidModes, TaskError> {
        gripper.check().map_err(|e| e.within("gripper"))?;
        let o = problem.objects.get(object).ok_or_else(|| {
            ParamError::new(
                "object",
                format!(
                    "the problem has no object {object} ({} objects)",
                    problem.objects.len()
                ),
            )
        })?;
        let Shape::Cuboid { half_extents: h } = o.shape else {
            return Err(TaskError::part(
                format!("objects[{object}].shape"),
                format!(
                    "RMR* grasps and places cuboids; `{}` is a {:?}",
                    o.name, o.shape
                ),
            ));
        };
        let hold = problem
            .contact_kinds
            .id(HOLD)
            .filter(|&id| problem.contact_kinds.kind(id).attaches())
            .ok_or_else(|| {
                TaskError::part(
                    "planner",
                    format!(
                        "RMR* holds the object in contact kind `{HOLD}`, which the problem does \
                         not declare as an attachment (kinds: {})",
                        problem.contact_kinds.names().join(", ")
                    ),
                )
            })?;
        let axes = [Vec3::x(), Vec3::y(), Vec3::z()];
        let mut resting = Vec::new();
        for (k, a) in axes.iter().enumerate() {
            if (h[k] - h[2]).abs() > 1e-9 {
                continue;
            }
            for n in [*a, -a] {
                // The least turn that sets face n down; bottom up turns about x.
                let r = UnitQuaternion::rotation_between(&n, &-Vec3::z()).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
                });
                resting.push(r);
            }
        }
        let mut families = Vec::new();
        for k in 0..3 {
            for sign in [1.0, -1.0] {
                let normal = axes[k] * sign;
                for j in (0..3).filter(|&j| j != k) {
                    if 2.0 * h[j] > gripper.opening - 2.0 * gripper.margin {
                        continue;
                    }
                    let m = 3 - j - k;
                    for close in [1.0, -1.0] {
                        let z = -normal;
                        let y = axes[j] * close;
                        let x = y.cross(&z);
                        let rotation = UnitQuaternion::from_rotation_matrix(
                            &Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])),
                        );
                        // The grasp centre moves towards the approach face by `depth` and
                        // along the face across the fingers by `slide` (fractions of the half
                        // extents).
                        families.push(GraspFamily {
                            rotation,
                            centre: Vec3::zeros(),
                            offsets: vec![
                                GraspOffset {
                                    axis: normal,
                                    scale: h[k],
                                    range: gripper.depth,
                                },
                                GraspOffset {
                                    axis: axes[m],
                                    scale: h[m],
                                    range: (-gripper.slide, gripper.slide),
                                },
                            ],
                            free_turn: None,
                        });
                    }
                }
            }
        }
        let supports = if supports.is_empty() {
            (0..problem.supports.len()).collect()
        } else {
            supports
        };
        if supports.is_empty() {
            return Err(TaskError::part(
                "supports",
                "RMR* needs a support to place the object on",
            ));
        }
        let q0: Vec<f64> = problem
            .robot
            .limits()
            .iter()
            .map(|l| 0.5 * (l.min + l.max))
            .collect();
        let mut links = vec![Iso3::identity(); problem.robot.links().len()];
        problem.robot.link_poses(&q0, &mut links);
        let tool_inv = problem.robot.tool_pose(&q0).inverse();
        let tool_links: Vec<(usize, Iso3)> = problem
            .robot
            .tool_links()
            .iter()
            .map(|&l| (l, tool_inv * links[l]))
            .collect();
        Ok(RigidModes {
            object,
            resting,
            families,
            supports,
            tool_link_ids: tool_links.iter().map(|(l, _)| *l).collect(),
            tool_links,
            held_allowed: CollisionWorld::allowed_pairs(
                &*problem.robot,
                &Contact::with(hold, object),
            ),
            hold,
        })
    }

    /// The manipulated object's index.
    pub fn object(&self) -> usize {
        self.object
    }

    /// Number of faces the object may rest on, and of grasp families.
    pub fn counts(&self) -> (usize, usize) {
        (self.resting.len(), self.families.len())
    }

    /// A random mode: a placement or a grasp, with even odds while both exist. `None`
    /// when no placement free of obstacles was found.
    pub fn sample_mode(&self, problem: &Problem, rng: &mut Rng) -> Option<Mode> {
        if self.families.is_empty() || rng.random_bool(0.5) {
            self.sample_placement(problem, rng)
        } else {
            Some(self.sample_grasp(rng))
        }
    }

    /// The orders in which a stratified sample takes the supports, faces and grasp families:
    /// shuffled, so that a sample too small for every stratum favours none.
    pub fn strata(&self, rng: &mut Rng) -> Strata {
        let shuffled = |n: usize, rng: &mut Rng| {
            let mut v: Vec<usize> = (0..n).collect();
            v.shuffle(rng);
            v
        };
        Strata {
            supports: shuffled(self.supports.len(), rng),
            faces: shuffled(self.resting.len(), rng),
            families: shuffled(self.families.len(), rng),
        }
    }

    /// Mode `index` of a stratified sample: even indices are placements, odd ones grasps
    /// (all placements when no grasp fits); placement j rests on the (j mod S)-th support of
    /// `strata` with its ((j div S) mod F)-th face, grasp j is of its (j mod G)-th family;
    /// positions, yaw and offsets are uniform. Every support, face and family gets its share
    /// of the modes however few are drawn, where independent draws leave a small sample
    /// without, say, a bottom-up placement in the box; the sample stays dense as it grows, so
    /// the roadmap's guarantees hold.
    pub fn sample_stratum(
        &self,
        problem: &Problem,
        strata: &Strata,
        index: usize,
        rng: &mut Rng,
    ) -> Option<Mode> {
        if self.families.is_empty() || index % 2 == 0 {
            let j = if self.families.is_empty() {
                index
            } else {
                index / 2
            };
            let n = self.supports.len();
            let stratum = (
                strata.supports[j % n],
                strata.faces[(j / n) % self.resting.len()],
            );
            self.placement(problem, Some(stratum), rng)
        } else {
            let family = strata.families[index / 2 % self.families.len()];
            Some(self.grasp(Some(family), rng))
        }
    }

    /// A placement on a support chosen uniformly (not by area: a goal region as small as the
    /// box's would otherwise get few placements, and fewer still of each face), uniform on it,
    /// its face and yaw uniform, clear of the obstacles.
    pub fn sample_placement(&self, problem: &Problem, rng: &mut Rng) -> Option<Mode> {
        self.placement(problem, None, rng)
    }

    /// A placement, on the support and face of `stratum` (indices into the sampled supports and
    /// the resting faces) or on random ones.
    fn placement(
        &self,
        problem: &Problem,
        stratum: Option<(usize, usize)>,
        rng: &mut Rng,
    ) -> Option<Mode> {
        for _ in 0..TRIES {
            let (si, fi) = stratum.unwrap_or_else(|| {
                (
                    rng.random_range(0..self.supports.len()),
                    rng.random_range(0..self.resting.len()),
                )
            });
            let support = self.supports[si];
            let s = &problem.supports[support];
            let within = |rng: &mut Rng, (lo, hi): (f64, f64)| {
                if hi > lo {
                    rng.random_range(lo..=hi)
                } else {
                    lo
                }
            };
            let (x, y) = (within(rng, s.x), within(rng, s.y));
            let face = self.resting[fi];
            let yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            let rotation = UnitQuaternion::from_axis_angle(&Vec3::z_axis(), yaw) * face;
            let pose = ObjectPose::from_isometry(&Iso3::from_parts(
                Translation3::new(x, y, s.z),
                rotation,
            ));
            if problem
                .world
                .object_obstacle_collision(self.object, &pose)
                .is_none()
            {
                return Some(Mode::Placed { pose, support });
            }
        }
        None
    }

    /// A grasp: a family uniformly, its offsets uniformly within the gripper's ranges.
    pub fn sample_grasp(&self, rng: &mut Rng) -> Mode {
        self.grasp(None, rng)
    }

    /// A grasp of family `family` (or a random one), its offsets uniform.
    fn grasp(&self, family: Option<usize>, rng: &mut Rng) -> Mode {
        let f = &self.families[family.unwrap_or_else(|| rng.random_range(0..self.families.len()))];
        Mode::Held {
            grasp: f.sample(rng),
        }
    }

    /// The grasp families (the shared grasp model, `mopl_core::grasp`).
    pub fn families(&self) -> &[GraspFamily] {
        &self.families
    }

    /// The object's pose with the robot at `q` in mode `sigma`.
    pub fn object_pose(&self, problem: &Problem, sigma: &Mode, q: &[f64]) -> ObjectPose {
        match sigma {
            Mode::Placed { pose, .. } => *pose,
            Mode::Held { grasp } => {
                ObjectPose::from_isometry(&grasp.object_pose(&problem.robot.tool_pose(q)))
            }
        }
    }

    /// The configuration of X: the robot at `q`, the object as `sigma` puts it, every other
    /// object at its start.
    pub fn config(&self, problem: &Problem, sigma: &Mode, q: &[f64]) -> Config {
        let mut objects = problem.start.objects.clone();
        objects[self.object] = self.object_pose(problem, sigma, q);
        Config {
            robot: q.to_vec(),
            objects,
        }
    }

    /// The plan's contact (the core's [`Contact`]) of the object in `sigma`.
    pub fn plan_contact(&self, sigma: &Mode) -> Contact {
        match sigma {
            Mode::Placed { .. } => Contact::FREE,
            Mode::Held { .. } => Contact::with(self.hold, self.object),
        }
    }

    /// Pairs allowed to touch in `sigma`: the tool and the object it holds.
    pub fn allowed(&self, sigma: &Mode) -> &[(BodyId, BodyId)] {
        match sigma {
            Mode::Placed { .. } => &[],
            Mode::Held { .. } => &self.held_allowed,
        }
    }

    /// Is `q` valid in `sigma`: robot and object free of everything?
    pub fn valid(&self, problem: &Problem, sigma: &Mode, q: &[f64], links: &mut [Iso3]) -> bool {
        let c = self.config(problem, sigma, q);
        problem.robot.link_poses(q, links);
        let allowed = self.allowed(sigma);
        let scope = CheckScope {
            moving_objects: None,
            allowed,
            only_object: None,
        };
        problem.world.is_free(links, &c.objects, scope)
    }

    /// Is `q`, whose robot alone is known to be free, valid in `sigma`? Tests the object's
    /// pairs only.
    pub fn object_free(
        &self,
        problem: &Problem,
        sigma: &Mode,
        q: &[f64],
        allowed: &[(BodyId, BodyId)],
        links: &mut [Iso3],
    ) -> bool {
        let c = self.config(problem, sigma, q);
        problem.robot.link_poses(q, links);
        let scope = CheckScope {
            moving_objects: None,
            allowed,
            only_object: Some(self.object),
        };
        problem.world.is_free(links, &c.objects, scope)
    }

    /// sampleFree(σ): a uniform configuration valid in `sigma`, by rejection.
    pub fn sample_free(
        &self,
        problem: &Problem,
        sigma: &Mode,
        rng: &mut Rng,
        links: &mut [Iso3],
    ) -> Option<Vec<f64>> {
        (0..TRIES).find_map(|_| {
            let q = uniform(problem, rng);
            self.valid(problem, sigma, &q, links).then_some(q)
        })
    }

    /// sampleTransition(σ1, σ2): a configuration that holds the object in the grasp of one
    /// state exactly where the other places it, by IK from a random seed (so the arm's
    /// redundancy is sampled), valid with the object in the hand. `None` unless one state is a
    /// placement and the other a grasp, or when IK finds nothing valid.
    pub fn sample_transition(
        &self,
        problem: &Problem,
        a: &Mode,
        b: &Mode,
        rng: &mut Rng,
        links: &mut [Iso3],
    ) -> Option<Vec<f64>> {
        let (place, grasp) = match (a, b) {
            (Mode::Placed { pose, .. }, Mode::Held { grasp })
            | (Mode::Held { grasp }, Mode::Placed { pose, .. }) => (pose, grasp),
            _ => return None,
        };
        let tool = grasp.tool_pose(place);
        if !self.gripper_clear(problem, place, &tool, links) {
            return None;
        }
        let ik = problem.robot.ik()?;
        let goal = IkGoal {
            position: tool.translation.vector.into(),
            orientation: Orientation::Fixed(tool.rotation),
        };
        let seed = uniform(problem, rng);
        let q = ik.solve(&goal, &seed, rng)?;
        let held = Mode::Held { grasp: *grasp };
        // The held object's pose follows from the arm; it must be the placement's, or the
        // transition would jump.
        let at = self.object_pose(problem, &held, &q);
        (at.max_delta(place) <= HOLD_TOLERANCE && self.valid(problem, &held, &q, links))
            .then_some(q)
    }

    /// Are the gripper's links clear of obstacles and of the other objects with the tool at
    /// `tool` (the object at `place` may touch them)? A test before asking IK for the arm.
    fn gripper_clear(
        &self,
        problem: &Problem,
        place: &ObjectPose,
        tool: &Iso3,
        links: &mut [Iso3],
    ) -> bool {
        for (l, rel) in &self.tool_links {
            links[*l] = tool * rel;
        }
        let mut objects = problem.start.objects.clone();
        objects[self.object] = *place;
        problem
            .world
            .links_collision(&self.tool_link_ids, links, &objects, &self.held_allowed)
            .is_none()
    }
}

/// A joint vector uniform within the limits.
pub fn uniform(problem: &Problem, rng: &mut Rng) -> Vec<f64> {
    problem
        .robot
        .limits()
        .iter()
        .map(|l| {
            if l.max > l.min {
                rng.random_range(l.min..=l.max)
            } else {
                l.min
            }
        })
        .collect()
}
