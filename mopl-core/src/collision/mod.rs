//! The collision world on parry3d-f64: robot links, fixed obstacles and movable objects; which
//! pairs a query tests, the first pair that collides, clearances and distances, and counters of
//! queries and of free answers. The tests between two bodies are in `body`.

mod body;
mod hits;
#[cfg(test)]
mod tests;

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};

use parry3d_f64::math::Vec3 as PVec3;
use parry3d_f64::query;
use serde::{Deserialize, Serialize};

use self::body::{
    Body, Part, Placed, bodies_hit, each_part_pair, parts_distance, parts_gap, to_pose,
};
use crate::contact::Contact;
use crate::robot::Robot;
use crate::shape::Shape;
use crate::space::ObjectPose;
use crate::{CoreError, Iso3, Point3};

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
    /// How often each pair of bodies was the collision a counted query found, by
    /// [`CollisionWorld::slot`] (row the lower): what a run that found no plan ran into.
    hits: Vec<AtomicU64>,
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
        let part = |body: &str, local: Iso3, shape: &Shape| {
            Part::new(local, shape).map_err(|source| CoreError::Shape {
                body: body.to_owned(),
                source,
            })
        };
        let obstacles = obstacles
            .iter()
            .map(|(n, p, s)| {
                let body = Body::new(n.clone(), vec![part(n, Iso3::identity(), s)?]);
                let centre = p * body.centre;
                Ok((body, *p, centre))
            })
            .collect::<Result<_, CoreError>>()?;
        let objects = objects
            .iter()
            .map(|(n, s)| Ok(Body::new(n.clone(), vec![part(n, Iso3::identity(), s)?])))
            .collect::<Result<_, CoreError>>()?;
        let links = robot
            .links()
            .iter()
            .map(|l| {
                let parts = l
                    .shapes
                    .iter()
                    .map(|(p, s)| part(&l.name, *p, s))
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
            hits: Vec::new(),
        }
        .with_hit_counters())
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

    /// The first pair of bodies that collide (touching counts), or `None` when the configuration is free. Counts one
    /// query, and one free answer when free.
    pub fn first_collision(
        &self,
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        scope: CheckScope,
    ) -> Option<(BodyId, BodyId)> {
        self.counted(self.collision_uncounted(link_poses, objects, scope))
    }

    /// The first obstacle that object `i` at `pose` touches, if any; robot and other objects
    /// are not considered. Not counted as a query: it serves checks of the problem, not search.
    pub fn object_obstacle_collision(&self, i: usize, pose: &ObjectPose) -> Option<BodyId> {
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
    pub fn links_collision(
        &self,
        which: &[usize],
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        allowed: &[(BodyId, BodyId)],
    ) -> Option<(BodyId, BodyId)> {
        self.counted(self.links_hit(which, link_poses, objects, allowed))
    }

    /// `hit`, counted: one query, one free answer when it is `None`, and the pair it names.
    fn counted(&self, hit: Option<(BodyId, BodyId)>) -> Option<(BodyId, BodyId)> {
        self.queries.fetch_add(1, Ordering::Relaxed);
        if hit.is_none() {
            self.free.fetch_add(1, Ordering::Relaxed);
        }
        self.count_hit(hit);
        hit
    }

    /// The first obstacle a link touches at `link_poses`, if any; objects and the robot's own
    /// links are not considered. Not counted as a query: it serves checks of the problem (a
    /// robot goal inside an obstacle), not search.
    pub fn robot_obstacle_collision(&self, link_poses: &[Iso3]) -> Option<(BodyId, BodyId)> {
        let all: Vec<usize> = (0..self.links.len()).collect();
        self.links_hit(&all, link_poses, &[], &[])
    }

    fn links_hit(
        &self,
        which: &[usize],
        link_poses: &[Iso3],
        objects: &[ObjectPose],
        allowed: &[(BodyId, BodyId)],
    ) -> Option<(BodyId, BodyId)> {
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
        hit
    }

    /// Do links `a` and `b` touch at `link_poses`, whether or not the robot checks them against
    /// each other? Not counted as a query: it serves the study of a robot's self-collision
    /// pairs, not search.
    pub fn links_touch(&self, a: usize, b: usize, link_poses: &[Iso3]) -> bool {
        let place = |l: usize| Placed {
            id: BodyId::Link(l),
            body: &self.links[l],
            pose: link_poses[l],
            centre: link_poses[l] * self.links[l].centre,
        };
        let (pa, pb) = (place(a), place(b));
        let r = pa.body.radius + pb.body.radius;
        (pa.centre - pb.centre).norm_squared() <= r * r && bodies_hit(&pa, &pb)
    }

    /// `first_collision(..).is_none()`.
    pub fn is_free(&self, link_poses: &[Iso3], objects: &[ObjectPose], scope: CheckScope) -> bool {
        self.first_collision(link_poses, objects, scope).is_none()
    }

    fn collision_uncounted(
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
