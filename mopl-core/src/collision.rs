//! The collision world on parry3d-f64: robot links, fixed obstacles and movable objects, with a
//! bounding-sphere pre-test before each exact test and counters of queries and of free answers.
//!
//! parry 0.31 speaks glam types; the conversion from nalgebra happens once per body pose here.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};

use parry3d_f64::math::{Pose3, Rot3, Vec3 as PVec3};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, SharedShape};
use serde::{Deserialize, Serialize};

use crate::contact::Contact;
use crate::robot::Robot;
use crate::space::ObjectPose;
use crate::{CoreError, Iso3, Point3};

/// A collision shape as the project describes it. Cylinders and capsules stand along their z axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    /// A ball.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box given by its half extents.
    Cuboid {
        /// Half extents along x, y, z (m).
        half_extents: [f64; 3],
    },
    /// An upright cylinder.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half height (m).
        half_height: f64,
    },
    /// An upright capsule (the half height excludes the caps).
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half height of the straight part (m).
        half_height: f64,
    },
    /// The convex hull of points.
    Convex {
        /// Points in the shape's frame.
        points: Vec<[f64; 3]>,
    },
}

impl Shape {
    fn check(&self) -> Result<(), CoreError> {
        let pos = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(CoreError::NotPositive {
                    what: what.into(),
                    value: v,
                })
            }
        };
        match self {
            Shape::Sphere { radius } => pos("radius", *radius),
            Shape::Cuboid { half_extents } => {
                half_extents.iter().try_for_each(|h| pos("half extent", *h))
            }
            Shape::Cylinder {
                radius,
                half_height,
            }
            | Shape::Capsule {
                radius,
                half_height,
            } => {
                pos("radius", *radius)?;
                pos("half height", *half_height)
            }
            Shape::Convex { points } => {
                if points.len() < 4 || points.iter().flatten().any(|v| !v.is_finite()) {
                    Err(CoreError::Invalid(
                        "a convex shape needs at least 4 finite points".into(),
                    ))
                } else {
                    Ok(())
                }
            }
        }
    }

    /// Is the shape round about its own z axis (a ball, an upright cylinder or capsule)? Then
    /// a turn about that axis changes nothing anyone could see or hit: a hand may twist about
    /// a held bottle without the bottle's pose changing.
    pub fn is_round(&self) -> bool {
        matches!(
            self,
            Shape::Sphere { .. } | Shape::Cylinder { .. } | Shape::Capsule { .. }
        )
    }

    /// Radius of a sphere about the shape's origin that contains it.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Sphere { radius } => *radius,
            Shape::Cuboid { half_extents: h } => (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt(),
            Shape::Cylinder {
                radius,
                half_height,
            } => (radius * radius + half_height * half_height).sqrt(),
            Shape::Capsule {
                radius,
                half_height,
            } => radius + half_height,
            Shape::Convex { points } => points
                .iter()
                .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
                .fold(0.0, f64::max),
        }
    }

    /// A triangle mesh of the shape's surface in its own frame, for pictures: vertices and
    /// triangles (indices into them). Round shapes are cut into `segments` around their axis.
    /// A convex shape whose points are degenerate has no mesh.
    pub fn to_trimesh(&self, segments: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let n = segments.max(3);
        let (points, triangles) = match self {
            Shape::Sphere { radius } => Ball::new(*radius).to_trimesh(n, n / 2),
            Shape::Cuboid { half_extents: h } => {
                Cuboid::new(PVec3::new(h[0], h[1], h[2])).to_trimesh()
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => Cylinder::new(*half_height, *radius).to_trimesh(n),
            Shape::Capsule {
                radius,
                half_height,
            } => Capsule::new_y(*half_height, *radius).to_trimesh(n, n / 2),
            Shape::Convex { points } => {
                if self.check().is_err() {
                    return (Vec::new(), Vec::new());
                }
                let pts: Vec<PVec3> = points
                    .iter()
                    .map(|p| PVec3::new(p[0], p[1], p[2]))
                    .collect();
                parry3d_f64::transformation::convex_hull(&pts)
            }
        };
        // parry's round shapes stand along y; the project's along z.
        let y_up = matches!(self, Shape::Cylinder { .. } | Shape::Capsule { .. });
        let points = points
            .iter()
            .map(|p| {
                if y_up {
                    [p.x, -p.z, p.y]
                } else {
                    [p.x, p.y, p.z]
                }
            })
            .collect();
        (points, triangles)
    }

    /// The parry shape and the rotation that makes parry's y-axis shapes stand along z.
    fn to_parry(&self) -> Result<(SharedShape, Pose3), CoreError> {
        self.check()?;
        let y_to_z = Pose3::from_rotation(Rot3::from_rotation_x(std::f64::consts::FRAC_PI_2));
        Ok(match self {
            Shape::Sphere { radius } => (SharedShape::new(Ball::new(*radius)), Pose3::IDENTITY),
            Shape::Cuboid { half_extents: h } => (
                SharedShape::new(Cuboid::new(PVec3::new(h[0], h[1], h[2]))),
                Pose3::IDENTITY,
            ),
            Shape::Cylinder {
                radius,
                half_height,
            } => (
                SharedShape::new(Cylinder::new(*half_height, *radius)),
                y_to_z,
            ),
            Shape::Capsule {
                radius,
                half_height,
            } => (
                SharedShape::new(Capsule::new_y(*half_height, *radius)),
                y_to_z,
            ),
            Shape::Convex { points } => {
                let pts: Vec<PVec3> = points
                    .iter()
                    .map(|p| PVec3::new(p[0], p[1], p[2]))
                    .collect();
                let hull = ConvexPolyhedron::from_convex_hull(&pts).ok_or_else(|| {
                    CoreError::Invalid("the convex shape's points are degenerate".into())
                })?;
                (SharedShape::new(hull), Pose3::IDENTITY)
            }
        })
    }
}

/// Converts a nalgebra isometry to parry's pose type.
pub fn to_pose(iso: &Iso3) -> Pose3 {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose3::from_parts(
        PVec3::new(t.x, t.y, t.z),
        Rot3::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// One shape placed in a body's frame.
#[derive(Clone)]
struct Part {
    shape: SharedShape,
    /// Pose of the shape in the body frame (including the y→z fix).
    local: Iso3,
    /// Parry's own correction, applied after `local`.
    fix: Pose3,
    /// Centre of the bounding sphere in the body frame.
    centre: Point3,
    radius: f64,
    /// Half extents of a box, whose distance to a point is cheap and much tighter than its
    /// bounding sphere (a table top's sphere covers half the workspace).
    half: Option<crate::Vec3>,
}

impl Part {
    fn new(local: Iso3, shape: &Shape) -> Result<Part, CoreError> {
        let (parry, fix) = shape.to_parry()?;
        Ok(Part {
            shape: parry,
            centre: local * Point3::origin(),
            local,
            fix,
            radius: shape.bounding_radius(),
            half: match shape {
                Shape::Cuboid { half_extents: h } => Some(crate::Vec3::new(h[0], h[1], h[2])),
                _ => None,
            },
        })
    }
}

/// A lower bound of the distance between two parts, each at its body's world pose, or `None`
/// when the bound is already at least `limit`: their bounding spheres first, then, for a box,
/// its exact distance to the other's bounding sphere (a table top's sphere covers half the
/// workspace, its box does not).
#[inline]
#[allow(clippy::too_many_arguments)]
fn parts_gap(
    a: &Part,
    ca: &Point3,
    a_body: &Iso3,
    b: &Part,
    cb: &Point3,
    b_body: &Iso3,
    limit: f64,
) -> Option<f64> {
    let r = a.radius + b.radius;
    let d2 = (ca - cb).norm_squared();
    // Spheres farther apart than `limit`: no square root needed.
    if limit.is_finite() && d2 > (r + limit.max(0.0)).powi(2) {
        return None;
    }
    let mut gap = d2.sqrt() - r;
    if let Some(h) = &b.half {
        gap = gap.max(box_distance(&(b_body * b.local), h, ca) - a.radius);
    }
    if let Some(h) = &a.half {
        gap = gap.max(box_distance(&(a_body * a.local), h, cb) - b.radius);
    }
    (gap < limit).then_some(gap)
}

/// Calls `f` with each pair of parts of two placed bodies and the parts' world centres (the
/// body's own centre for a one-part body, whose sphere is its part's).
#[inline]
fn each_part_pair(
    a: &Placed,
    b: &Placed,
    mut f: impl FnMut(&Part, &Point3, &Part, &Point3) -> ControlFlow<()>,
) -> ControlFlow<()> {
    let centre = |p: &Placed, part: &Part| {
        if p.body.parts.len() == 1 {
            p.centre
        } else {
            p.pose * part.centre
        }
    };
    for x in &a.body.parts {
        let cx = centre(a, x);
        for y in &b.body.parts {
            f(x, &cx, y, &centre(b, y))?;
        }
    }
    ControlFlow::Continue(())
}

/// Distance from point `p` to the box of half extents `h` at `pose` (0 inside).
#[inline]
fn box_distance(pose: &Iso3, h: &crate::Vec3, p: &Point3) -> f64 {
    let l = pose.inverse_transform_point(p);
    crate::Vec3::new(
        (l.x.abs() - h.x).max(0.0),
        (l.y.abs() - h.y).max(0.0),
        (l.z.abs() - h.z).max(0.0),
    )
    .norm()
}

/// Do two parts, each at its body's world pose (world centres `ca`, `cb`), intersect? Cheap
/// bounds are tested before any pose is converted for parry.
fn parts_hit(a: &Part, ca: &Point3, a_body: &Iso3, b: &Part, cb: &Point3, b_body: &Iso3) -> bool {
    // Touching counts as contact, so only a positive lower bound rules it out.
    if parts_gap(a, ca, a_body, b, cb, b_body, f64::MIN_POSITIVE).is_none() {
        return false;
    }
    let pa = to_pose(&(a_body * a.local)) * a.fix;
    let pb = to_pose(&(b_body * b.local)) * b.fix;
    // Unsupported pairs cannot occur with the shapes above; count them as contact to be safe.
    query::intersection_test(&pa, &*a.shape, &pb, &*b.shape).map_or(true, |i| i.intersecting)
}

/// The distance between two parts, each at its body's world pose (0 when they touch).
fn parts_distance(a: &Part, a_body: &Iso3, b: &Part, b_body: &Iso3) -> f64 {
    let pa = to_pose(&(a_body * a.local)) * a.fix;
    let pb = to_pose(&(b_body * b.local)) * b.fix;
    // Unsupported pairs cannot occur with the shapes above; report touching, as `parts_hit` does.
    query::distance(&pa, &*a.shape, &pb, &*b.shape).map_or(0.0, |d| d.distance)
}

fn bodies_hit(a: &Placed, b: &Placed) -> bool {
    each_part_pair(a, b, |x, cx, y, cy| {
        if parts_hit(x, cx, &a.pose, y, cy, &b.pose) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .is_break()
}

/// A body at its world pose, with the world centre of its bounding sphere.
struct Placed<'w> {
    id: BodyId,
    body: &'w Body,
    pose: Iso3,
    centre: Point3,
}

/// Identifies a body in the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BodyId {
    /// A robot link, by index.
    Link(usize),
    /// A fixed obstacle, by index.
    Obstacle(usize),
    /// A movable object, by index.
    Object(usize),
}

/// Which bodies a query must consider.
#[derive(Debug, Clone, Copy)]
pub struct CheckScope<'a> {
    /// Objects that may have moved and must be tested against obstacles and other objects;
    /// `None` tests all of them.
    pub moving_objects: Option<&'a [usize]>,
    /// Pairs that are allowed to touch (for example the hand and a pushed object).
    pub allowed: &'a [(BodyId, BodyId)],
    /// Test only this object's pairs — with the links and, when `moving_objects` counts it as
    /// moving, with the obstacles and the other objects — for a robot configuration already
    /// known to be free of everything else (a motion checked once without the object, then
    /// against each of its poses). An object at rest is tested against the links alone: its
    /// pose is fixed, and where it rests was checked when it was placed (an object resting just
    /// above its support would make every clearance tiny).
    pub only_object: Option<usize>,
}

impl CheckScope<'_> {
    /// Everything against everything, nothing allowed.
    pub const ALL: CheckScope<'static> = CheckScope {
        moving_objects: None,
        allowed: &[],
        only_object: None,
    };

    fn allows(&self, a: BodyId, b: BodyId) -> bool {
        self.allowed
            .iter()
            .any(|&(x, y)| (x == a && y == b) || (x == b && y == a))
    }
}

/// A named body with its parts.
#[derive(Clone)]
struct Body {
    name: String,
    parts: Vec<Part>,
    /// Bounding sphere of all parts, in the body frame.
    centre: Point3,
    radius: f64,
}

impl Body {
    fn new(name: String, parts: Vec<Part>) -> Body {
        let centre = match parts.as_slice() {
            [only] => only.centre,
            [] => Point3::origin(),
            many => Point3::from(
                many.iter().map(|p| p.centre.coords).sum::<crate::Vec3>() / many.len() as f64,
            ),
        };
        let radius = parts
            .iter()
            .map(|p| (p.centre - centre).norm() + p.radius)
            .fold(0.0, f64::max);
        Body {
            name,
            parts,
            centre,
            radius,
        }
    }
}

/// The collision world of one problem.
pub struct CollisionWorld {
    /// Fixed obstacles: body, world pose, world centre of its bounding sphere.
    obstacles: Vec<(Body, Iso3, Point3)>,
    /// The obstacles' shapes as given, for drawing and reports (parallel to `obstacles`).
    obstacle_shapes: Vec<Shape>,
    objects: Vec<Body>,
    links: Vec<Body>,
    self_pairs: Vec<(usize, usize)>,
    queries: AtomicU64,
    free: AtomicU64,
}

impl std::fmt::Debug for CollisionWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionWorld")
            .field("obstacles", &self.obstacles.len())
            .field("objects", &self.objects.len())
            .field("links", &self.links.len())
            .finish()
    }
}

impl CollisionWorld {
    /// Builds the world from named obstacles (shape at a fixed pose), object shapes (in the
    /// object's frame: origin at its centre) and the robot's links.
    pub fn new(
        robot: &dyn Robot,
        obstacles: &[(String, Iso3, Shape)],
        objects: &[(String, Shape)],
    ) -> Result<CollisionWorld, CoreError> {
        let obstacle_shapes = obstacles.iter().map(|(_, _, s)| s.clone()).collect();
        let obstacles = obstacles
            .iter()
            .map(|(n, p, s)| {
                let body = Body::new(n.clone(), vec![Part::new(Iso3::identity(), s)?]);
                let centre = p * body.centre;
                Ok((body, *p, centre))
            })
            .collect::<Result<_, CoreError>>()?;
        let objects = objects
            .iter()
            .map(|(n, s)| Ok(Body::new(n.clone(), vec![Part::new(Iso3::identity(), s)?])))
            .collect::<Result<_, CoreError>>()?;
        let links = robot
            .links()
            .iter()
            .map(|l| {
                let parts = l
                    .shapes
                    .iter()
                    .map(|(p, s)| Part::new(*p, s))
                    .collect::<Result<_, CoreError>>()?;
                Ok(Body::new(l.name.clone(), parts))
            })
            .collect::<Result<_, CoreError>>()?;
        Ok(CollisionWorld {
            obstacles,
            obstacle_shapes,
            objects,
            links,
            self_pairs: robot.self_collision_pairs().to_vec(),
            queries: AtomicU64::new(0),
            free: AtomicU64::new(0),
        })
    }

    /// The name of a body, for messages.
    pub fn name(&self, id: BodyId) -> &str {
        match id {
            BodyId::Link(i) => &self.links[i].name,
            BodyId::Obstacle(i) => &self.obstacles[i].0.name,
            BodyId::Object(i) => &self.objects[i].name,
        }
    }

    /// Number of fixed obstacles.
    pub fn obstacle_count(&self) -> usize {
        self.obstacles.len()
    }

    /// The fixed obstacles as given: name, world pose, shape (for drawing and reports).
    pub fn obstacles(&self) -> impl Iterator<Item = (&str, &Iso3, &Shape)> {
        self.obstacles
            .iter()
            .zip(&self.obstacle_shapes)
            .map(|((b, p, _), s)| (b.name.as_str(), p, s))
    }

    /// The first pair of bodies in contact, or `None` when the configuration is free. Counts one
    /// query, and one free answer when free.
    pub fn first_contact(
        &self,
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        scope: CheckScope,
    ) -> Option<(BodyId, BodyId)> {
        self.queries.fetch_add(1, Ordering::Relaxed);
        let hit = self.contact_uncounted(link_poses, objects, scope);
        if hit.is_none() {
            self.free.fetch_add(1, Ordering::Relaxed);
        }
        hit
    }

    /// The first obstacle that object `i` at `pose` touches, if any; robot and other objects
    /// are not considered. Not counted as a query: it serves checks of the problem, not search.
    pub fn object_obstacle_contact(&self, i: usize, pose: &ObjectPose) -> Option<BodyId> {
        let iso = pose.isometry();
        let object = Placed {
            id: BodyId::Object(i),
            body: &self.objects[i],
            pose: iso,
            centre: iso * self.objects[i].centre,
        };
        self.obstacles
            .iter()
            .enumerate()
            .find_map(|(o, (body, pose, centre))| {
                let obstacle = Placed {
                    id: BodyId::Obstacle(o),
                    body,
                    pose: *pose,
                    centre: *centre,
                };
                let r = object.body.radius + body.radius;
                ((object.centre - centre).norm_squared() <= r * r && bodies_hit(&object, &obstacle))
                    .then_some(obstacle.id)
            })
    }

    /// The first body that one of the links `which` touches: an obstacle or an object (pairs in
    /// `allowed` excepted). Other links are neither placed nor tested, so `link_poses` need only
    /// be right for `which`. Counts one query. Serves quick rejections, such as a gripper's pose
    /// tested before inverse kinematics is asked for the arm.
    pub fn links_contact(
        &self,
        which: &[usize],
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        allowed: &[(BodyId, BodyId)],
    ) -> Option<(BodyId, BodyId)> {
        self.queries.fetch_add(1, Ordering::Relaxed);
        let scope = CheckScope {
            moving_objects: None,
            allowed,
            only_object: None,
        };
        let mut hit = None;
        'links: for &l in which.iter().filter(|&&l| l < self.links.len()) {
            let body = &self.links[l];
            let me = Placed {
                id: BodyId::Link(l),
                body,
                pose: link_poses[l],
                centre: link_poses[l] * body.centre,
            };
            let near = |b: &Placed| {
                let r = me.body.radius + b.body.radius;
                (me.centre - b.centre).norm_squared() <= r * r && !scope.allows(me.id, b.id)
            };
            for (o, (ob, pose, centre)) in self.obstacles.iter().enumerate() {
                let other = Placed {
                    id: BodyId::Obstacle(o),
                    body: ob,
                    pose: *pose,
                    centre: *centre,
                };
                if near(&other) && bodies_hit(&me, &other) {
                    hit = Some((me.id, other.id));
                    break 'links;
                }
            }
            for (k, (body, at)) in self.objects.iter().zip(objects).enumerate() {
                let pose = at.isometry();
                let other = Placed {
                    id: BodyId::Object(k),
                    body,
                    pose,
                    centre: pose * body.centre,
                };
                if near(&other) && bodies_hit(&me, &other) {
                    hit = Some((me.id, other.id));
                    break 'links;
                }
            }
        }
        if hit.is_none() {
            self.free.fetch_add(1, Ordering::Relaxed);
        }
        hit
    }

    /// `first_contact(..).is_none()`.
    pub fn is_free(&self, link_poses: &[Iso3], objects: &[ObjectPose], scope: CheckScope) -> bool {
        self.first_contact(link_poses, objects, scope).is_none()
    }

    fn contact_uncounted(
        &self,
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        scope: CheckScope,
    ) -> Option<(BodyId, BodyId)> {
        let mut hit = None;
        let limit = std::cell::Cell::new(f64::MIN_POSITIVE);
        self.each_pair(link_poses, objects, scope, &limit, |a, b| {
            if bodies_hit(a, b) {
                hit = Some((a.id, b.id));
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        hit
    }

    /// Visits every pair of bodies the scope asks to test: links against obstacles and objects,
    /// the robot's self-collision pairs, moving objects against obstacles and other objects.
    /// Pairs whose bounding spheres are farther apart than `limit` (which `f` may lower) are
    /// skipped.
    fn each_pair<'w>(
        &'w self,
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        scope: CheckScope,
        limit: &std::cell::Cell<f64>,
        mut f: impl FnMut(&Placed<'w>, &Placed<'w>) -> ControlFlow<()>,
    ) {
        // Object poses are few; a fixed buffer avoids allocating on the hot path.
        let n = self.objects.len().min(objects.len());
        let mut buf = [(Iso3::identity(), Point3::origin()); 16];
        let heap: Vec<(Iso3, Point3)>;
        let place = |i: usize| {
            let pose = objects[i].isometry();
            (pose, pose * self.objects[i].centre)
        };
        let object_at: &[(Iso3, Point3)] = if n <= buf.len() {
            for (i, b) in buf.iter_mut().enumerate().take(n) {
                *b = place(i);
            }
            &buf[..n]
        } else {
            heap = (0..n).map(place).collect();
            &heap
        };
        let placed_object = |i: usize| Placed {
            id: BodyId::Object(i),
            body: &self.objects[i],
            pose: object_at[i].0,
            centre: object_at[i].1,
        };
        let placed_link = |l: usize| {
            let body = &self.links[l];
            let pose = link_poses[l];
            Placed {
                id: BodyId::Link(l),
                body,
                pose,
                centre: pose * body.centre,
            }
        };
        let placed_obstacle = |o: usize| {
            let (body, pose, centre) = &self.obstacles[o];
            Placed {
                id: BodyId::Obstacle(o),
                body,
                pose: *pose,
                centre: *centre,
            }
        };
        let near = |a: &Placed, b: &Placed| {
            let r = a.body.radius + b.body.radius + limit.get().max(0.0);
            (a.centre - b.centre).norm_squared() <= r * r
        };
        macro_rules! visit {
            ($a:expr, $b:expr) => {
                if near($a, $b) && !scope.allows($a.id, $b.id) && f($a, $b).is_break() {
                    return;
                }
            };
        }
        if let Some(i) = scope.only_object.filter(|&i| i < n) {
            let me = placed_object(i);
            for l in 0..self.links.len().min(link_poses.len()) {
                visit!(&placed_link(l), &me);
            }
            if scope.moving_objects.is_some_and(|m| !m.contains(&i)) {
                return;
            }
            for o in 0..self.obstacles.len() {
                visit!(&me, &placed_obstacle(o));
            }
            for o in (0..n).filter(|&o| o != i) {
                visit!(&me, &placed_object(o));
            }
            return;
        }
        for l in 0..self.links.len().min(link_poses.len()) {
            let me = placed_link(l);
            for o in 0..self.obstacles.len() {
                visit!(&me, &placed_obstacle(o));
            }
            for o in 0..n {
                visit!(&me, &placed_object(o));
            }
        }
        for &(a, b) in &self.self_pairs {
            visit!(&placed_link(a), &placed_link(b));
        }
        let count = n;
        let mut visit_moving = |i: usize| -> ControlFlow<()> {
            let me = &placed_object(i);
            for o in 0..self.obstacles.len() {
                let ob = placed_obstacle(o);
                if near(me, &ob) && !scope.allows(me.id, ob.id) {
                    f(me, &ob)?;
                }
            }
            for o in 0..n {
                // With every object moving, test each unordered pair once.
                let skip = o == i || (scope.moving_objects.is_none() && o < i);
                let ob = placed_object(o);
                if !skip && near(me, &ob) && !scope.allows(me.id, ob.id) {
                    f(me, &ob)?;
                }
            }
            ControlFlow::Continue(())
        };
        match scope.moving_objects {
            Some(m) => {
                for &i in m.iter().filter(|&&i| i < count) {
                    if visit_moving(i).is_break() {
                        return;
                    }
                }
            }
            None => {
                for i in 0..count {
                    if visit_moving(i).is_break() {
                        return;
                    }
                }
            }
        }
    }

    /// The clearance of a configuration: the smallest distance between any two bodies the scope
    /// tests, capped at `cap` (pairs whose bounding spheres are farther apart than `cap` are not
    /// measured). 0 means contact. Counts one query, and one free answer when positive.
    ///
    /// Planners use it for continuous checking: if no point of any body moves more than `L`
    /// between two configurations with clearances `c_a` and `c_b`, and `c_a + c_b > L`, the
    /// straight motion between them is free.
    pub fn clearance(
        &self,
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        scope: CheckScope,
        cap: f64,
    ) -> f64 {
        self.queries.fetch_add(1, Ordering::Relaxed);
        let best = std::cell::Cell::new(cap);
        self.each_pair(link_poses, objects, scope, &best, |a, b| {
            each_part_pair(a, b, |x, cx, y, cy| {
                if parts_gap(x, cx, &a.pose, y, cy, &b.pose, best.get()).is_some() {
                    best.set(best.get().min(parts_distance(x, &a.pose, y, &b.pose)));
                    if best.get() <= 0.0 {
                        return ControlFlow::Break(());
                    }
                }
                ControlFlow::Continue(())
            })
        });
        let best = best.get().max(0.0);
        if best > 0.0 {
            self.free.fetch_add(1, Ordering::Relaxed);
        }
        best
    }

    /// The smallest distance between bodies `a` and `b` (0 when they touch or overlap), with the
    /// links at `link_poses` and the objects at `objects`; infinite when either body has no
    /// shapes. A measurement, not a freedom test, so the query counters are left alone.
    pub fn distance(
        &self,
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        a: BodyId,
        b: BodyId,
    ) -> f64 {
        let (ba, pa) = self.body_at(link_poses, objects, a);
        let (bb, pb) = self.body_at(link_poses, objects, b);
        ba.parts
            .iter()
            .flat_map(|x| bb.parts.iter().map(move |y| (x, y)))
            .map(|(x, y)| parts_distance(x, &pa, y, &pb))
            .fold(f64::INFINITY, f64::min)
    }

    /// The nearest pair of points of bodies `a` and `b` within `margin` of each other (or
    /// overlapping): the distance (negative when they overlap), the point on `a`, the point on
    /// `b`; `None` when they are farther apart than `margin`. A measurement, not counted.
    pub fn closest_points(
        &self,
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        a: BodyId,
        b: BodyId,
        margin: f64,
    ) -> Option<(f64, Point3, Point3)> {
        let (ba, pa) = self.body_at(link_poses, objects, a);
        let (bb, pb) = self.body_at(link_poses, objects, b);
        let point = |v: PVec3| Point3::new(v.x, v.y, v.z);
        let mut best: Option<(f64, Point3, Point3)> = None;
        for x in &ba.parts {
            for y in &bb.parts {
                let px = to_pose(&(pa * x.local)) * x.fix;
                let py = to_pose(&(pb * y.local)) * y.fix;
                if let Ok(Some(c)) = query::contact(&px, &*x.shape, &py, &*y.shape, margin)
                    && best.is_none_or(|b| c.dist < b.0)
                {
                    best = Some((c.dist, point(c.point1), point(c.point2)));
                }
            }
        }
        best
    }

    /// A body and its world pose.
    fn body_at(&self, link_poses: &[Iso3], objects: &[ObjectPose], id: BodyId) -> (&Body, Iso3) {
        match id {
            BodyId::Link(i) => (&self.links[i], link_poses[i]),
            BodyId::Obstacle(i) => (&self.obstacles[i].0, self.obstacles[i].1),
            BodyId::Object(i) => (&self.objects[i], objects[i].isometry()),
        }
    }

    /// (queries, free answers) since the world was built.
    pub fn counts(&self) -> (u64, u64) {
        (
            self.queries.load(Ordering::Relaxed),
            self.free.load(Ordering::Relaxed),
        )
    }

    /// The pairs a contact state allows to touch: the robot's tool links and the object in
    /// contact.
    pub fn allowed_pairs(robot: &dyn Robot, contact: &Contact) -> Vec<(BodyId, BodyId)> {
        match contact.object {
            Some(o) => robot
                .tool_links()
                .iter()
                .map(|&l| (BodyId::Link(l), BodyId::Object(o)))
                .collect(),
            None => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_cover_their_shapes_and_no_more() {
        let shapes = [
            Shape::Sphere { radius: 0.3 },
            Shape::Cuboid {
                half_extents: [0.1, 0.2, 0.3],
            },
            Shape::Cylinder {
                radius: 0.1,
                half_height: 0.4,
            },
            Shape::Capsule {
                radius: 0.1,
                half_height: 0.4,
            },
            Shape::Convex {
                points: vec![
                    [0.0, 0.0, 0.0],
                    [0.2, 0.0, 0.0],
                    [0.0, 0.2, 0.0],
                    [0.0, 0.0, 0.2],
                    [0.05, 0.05, 0.05],
                ],
            },
        ];
        for shape in &shapes {
            let (points, triangles) = shape.to_trimesh(16);
            assert!(!triangles.is_empty(), "{shape:?}");
            assert!(
                triangles
                    .iter()
                    .flatten()
                    .all(|&i| (i as usize) < points.len())
            );
            let r = shape.bounding_radius();
            assert!(
                points
                    .iter()
                    .all(|p| p[0].hypot(p[1]).hypot(p[2]) <= r + 1e-9)
            );
            // Round shapes stand along z, as their collision shapes do.
            let top = points.iter().map(|p| p[2]).fold(f64::MIN, f64::max);
            match shape {
                Shape::Cylinder { half_height, .. } => assert!((top - half_height).abs() < 1e-9),
                Shape::Capsule {
                    half_height,
                    radius,
                } => assert!((top - half_height - radius).abs() < 1e-9),
                _ => {}
            }
        }
        // The convex hull drops the inner point.
        let (points, _) = shapes[4].to_trimesh(16);
        assert_eq!(points.len(), 4);
        let flat = Shape::Convex {
            points: vec![[0.0; 3]; 3],
        };
        assert!(flat.to_trimesh(8).1.is_empty());
    }
    use crate::robot::{JointLimit, Link};
    use crate::{Iso3, Vec3};

    /// A ball of radius 0.1 whose centre is the joint vector (x, y, z).
    #[derive(Debug)]
    struct Ball3 {
        limits: Vec<JointLimit>,
        links: Vec<Link>,
    }

    impl Ball3 {
        fn new() -> Ball3 {
            Ball3 {
                limits: vec![
                    JointLimit {
                        min: -5.0,
                        max: 5.0
                    };
                    3
                ],
                links: vec![Link {
                    name: "ball".into(),
                    shapes: vec![(Iso3::identity(), Shape::Sphere { radius: 0.1 })],
                }],
            }
        }
    }

    impl Robot for Ball3 {
        fn name(&self) -> &str {
            "ball3"
        }
        fn limits(&self) -> &[JointLimit] {
            &self.limits
        }
        fn links(&self) -> &[Link] {
            &self.links
        }
        fn link_poses(&self, q: &[f64], out: &mut [Iso3]) {
            out[0] = Iso3::translation(q[0], q[1], q[2]);
        }
        fn tool_pose(&self, q: &[f64]) -> Iso3 {
            Iso3::translation(q[0], q[1], q[2])
        }
        fn tool_links(&self) -> &[usize] {
            &[0]
        }
        fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64 {
            crate::space::joint_distance(a, b)
        }
    }

    #[test]
    fn distance_measures_upright_cylinders_and_boxes() {
        let robot = Ball3::new();
        let cylinder = Shape::Cylinder {
            radius: 0.2,
            half_height: 0.25,
        };
        let wall = Shape::Cuboid {
            half_extents: [0.5, 0.1, 0.5],
        };
        let world = CollisionWorld::new(
            &robot,
            &[(
                "wall".into(),
                Iso3::new(Vec3::new(0.0, 2.0, 0.0), Vec3::zeros()),
                wall,
            )],
            &[("can".into(), cylinder)],
        )
        .unwrap();
        let can = [ObjectPose::new(0.0, 0.0, 0.0, 0.3)];
        let d = |q: [f64; 3], b: BodyId| {
            world.distance(&[robot.tool_pose(&q)], &can, BodyId::Link(0), b)
        };
        let can_id = BodyId::Object(0);
        // Beside the can: 0.5 − 0.2 − 0.1. A cylinder left lying along parry's y axis would
        // give 0.5 − 0.25 − 0.1 here.
        assert!((d([0.0, 0.5, 0.0], can_id) - 0.2).abs() < 1e-9);
        // Above it: 0.65 − 0.25 − 0.1 (lying along y, the top would be at 0.2).
        assert!((d([0.0, 0.0, 0.65], can_id) - 0.3).abs() < 1e-9);
        // Overlapping bodies are at distance 0.
        assert_eq!(d([0.1, 0.0, 0.0], can_id), 0.0);
        // The wall's near face is at y = 1.9.
        assert!((d([0.0, 1.5, 0.0], BodyId::Obstacle(0)) - 0.3).abs() < 1e-9);
        // Symmetric, and uncounted.
        let q = [0.0, 0.5, 0.0];
        let ba = world.distance(&[robot.tool_pose(&q)], &can, can_id, BodyId::Link(0));
        assert!((ba - 0.2).abs() < 1e-9);
        assert_eq!(world.counts(), (0, 0));
    }

    #[test]
    fn only_object_tests_its_pairs_and_a_resting_object_not_against_its_support() {
        let robot = Ball3::new();
        let table = Shape::Cuboid {
            half_extents: [1.0, 1.0, 0.1],
        };
        let cube = Shape::Cuboid {
            half_extents: [0.05, 0.05, 0.05],
        };
        let world = CollisionWorld::new(
            &robot,
            &[("table".into(), Iso3::identity(), table)],
            &[("cube".into(), cube)],
        )
        .unwrap();
        // The cube sinks 1 cm into the table; the ball is clear of the cube but in the table.
        let objects = [ObjectPose::new(0.0, 0.0, 0.14, 0.0)];
        let in_table = [robot.tool_pose(&[0.5, 0.0, 0.0])];
        let scope = |moving: &'static [usize]| CheckScope {
            moving_objects: Some(moving),
            allowed: &[],
            only_object: Some(0),
        };
        // The robot's own pairs are left out, and a cube at rest is not tested against its
        // support; a moving one is.
        assert!(world.is_free(&in_table, &objects, scope(&[])));
        assert!(world.clearance(&in_table, &objects, scope(&[]), 10.0) > 0.3);
        assert!(!world.is_free(&in_table, &objects, scope(&[0])));
        // The ball against the cube counts either way.
        let at_cube = [robot.tool_pose(&[0.0, 0.0, 0.25])];
        assert!(!world.is_free(&at_cube, &objects, scope(&[])));
        assert!(!world.is_free(&at_cube, &objects, CheckScope::ALL));
    }
}
