//! EXTEND: checks the empty-space planner's motion against the collision world at the problem's
//! resolution, truncates it at the first collision, and adds vertices along what is kept —
//! from the tree vertex forwards (forward tree) or backwards in time (backward tree).

use mopl_core::collision::{BodyId, CheckScope, CollisionWorld};
use mopl_core::sampler::TreeRoot;
use mopl_core::{Config, Contact, Iso3, Problem, Segment};

use crate::tree::{Edge, Tree};

/// Continuous collision checking: configurations are measured by their clearance, and the
/// motion between two of them counts as free only when the clearances add up to more than any
/// body point can travel between them (bisecting where they do not). So nothing can collide
/// between two checks — the validator's finer re-check then finds nothing the planner missed.
pub struct Checker<'a> {
    problem: &'a Problem,
    links: Vec<Iso3>,
    object_reach: Vec<f64>,
}

/// The collision scope of one contact state, computed once per segment.
pub struct Scope {
    allowed: Vec<(BodyId, BodyId)>,
    moving: Vec<usize>,
    only_object: Option<usize>,
}

/// Most discrete probes of a line before its continuous check (a power of two).
const PROBES: usize = 16;
/// Bisections allowed inside one resolution step before a tight passage counts as blocked.
const MAX_DEPTH: u32 = 10;

impl<'a> Checker<'a> {
    /// A checker for `problem`.
    pub fn new(problem: &'a Problem) -> Self {
        Checker {
            problem,
            links: vec![Iso3::identity(); problem.robot.links().len()],
            object_reach: problem
                .objects
                .iter()
                .map(|o| o.shape.bounding_radius())
                .collect(),
        }
    }

    /// The scope of a contact: the object in contact may touch the tool and is the only one
    /// that moves, so only it is tested against obstacles and other objects.
    pub fn scope(&self, contact: &Contact) -> Scope {
        Scope {
            allowed: CollisionWorld::allowed_pairs(&*self.problem.robot, contact),
            moving: contact.object.into_iter().collect(),
            only_object: None,
        }
    }

    /// The scope of a contact for a motion whose robot is known free of obstacles, of the
    /// other objects and of itself: only `object`'s pairs are tested (RMR*'s shared roadmap edges, checked once
    /// without the object).
    pub fn object_scope(&self, contact: &Contact, object: usize) -> Scope {
        Scope {
            only_object: Some(object),
            ..self.scope(contact)
        }
    }

    fn check_scope<'s>(scope: &'s Scope) -> CheckScope<'s> {
        CheckScope {
            moving_objects: Some(&scope.moving),
            allowed: &scope.allowed,
            only_object: scope.only_object,
        }
    }

    /// Clearance of `c` under `scope`, capped at `cap`; 0 means contact.
    pub fn clearance(&mut self, c: &Config, scope: &Scope, cap: f64) -> f64 {
        self.problem.robot.link_poses(&c.robot, &mut self.links);
        self.problem
            .world
            .clearance(&self.links, &c.objects, Self::check_scope(scope), cap)
    }

    /// Is `c` free under `scope` (a discrete test, cheaper than a clearance)?
    fn free_in(&mut self, c: &Config, scope: &Scope) -> bool {
        self.problem.robot.link_poses(&c.robot, &mut self.links);
        self.problem
            .world
            .is_free(&self.links, &c.objects, Self::check_scope(scope))
    }

    /// Is `c` free with every body tested against every other?
    pub fn free_all(&mut self, c: &Config) -> bool {
        self.problem.robot.link_poses(&c.robot, &mut self.links);
        self.problem
            .world
            .is_free(&self.links, &c.objects, CheckScope::ALL)
    }

    /// How far two bodies tested under `scope` can approach each other along the straight
    /// motion from `a` to `b`.
    pub fn displacement(&self, a: &Config, b: &Config, scope: &Scope) -> f64 {
        let robot = self.problem.robot.max_displacement(&a.robot, &b.robot);
        let objects = scope
            .moving
            .iter()
            .map(|&i| {
                let (p, q) = (&a.objects[i], &b.objects[i]);
                p.distance(q) + self.object_reach[i] * p.turn_to(q)
            })
            .fold(0.0, f64::max);
        // Two links of the robot approach each other at up to twice its displacement; without
        // self-collision pairs to test, no two links are.
        let self_pairs =
            scope.only_object.is_none() && !self.problem.robot.self_collision_pairs().is_empty();
        (robot + objects).max(if self_pairs { 2.0 * robot } else { 0.0 })
    }

    /// Is the straight motion from `a` (clearance `ca`) to `b` free? A lower bound of `b`'s
    /// clearance if so. When `ca` alone exceeds how far any body can travel, the motion is free
    /// without measuring `b`.
    pub fn step(&mut self, a: &Config, ca: f64, b: &Config, scope: &Scope) -> Option<f64> {
        let l = self.displacement(a, b, scope);
        if ca > l {
            return Some(ca - l);
        }
        // Capped at the displacement: measuring far pairs exactly costs more than it saves.
        let cb = self.clearance(b, scope, l.max(f64::MIN_POSITIVE));
        (cb > 0.0 && self.interval(a, ca, b, cb, scope, l, MAX_DEPTH)).then_some(cb)
    }

    #[allow(clippy::too_many_arguments)]
    fn interval(
        &mut self,
        a: &Config,
        ca: f64,
        b: &Config,
        cb: f64,
        scope: &Scope,
        l: f64,
        depth: u32,
    ) -> bool {
        if ca + cb > l {
            return true;
        }
        if depth == 0 {
            return false;
        }
        let m = a.lerp(b, 0.5);
        let lm = self
            .displacement(a, &m, scope)
            .max(self.displacement(&m, b, scope));
        let cm = self.clearance(&m, scope, l);
        cm > 0.0
            && self.interval(a, ca, &m, cm, scope, lm, depth - 1)
            && self.interval(&m, cm, b, cb, scope, lm, depth - 1)
    }

    /// Is the straight motion from `a` to `b` free under `scope` (end points included)?
    pub fn line_free(&mut self, a: &Config, b: &Config, scope: &Scope) -> bool {
        let n = steps(a, b, self.problem.resolution);
        // Most lines that collide do so well inside: a few discrete checks reject them before
        // the continuous pass measures clearances.
        let mut c = a.clone();
        if !self.probes_free(a, b, n, scope, &mut c) {
            return false;
        }
        // A motion that moves nothing is free where it stands: its cap must stay above the 0
        // that means contact.
        let cap = (2.0 * self.displacement(a, b, scope) / n as f64).max(f64::MIN_POSITIVE);
        let mut ca = self.clearance(a, scope, cap);
        if ca <= 0.0 {
            return false;
        }
        let mut prev = a.clone();
        for k in 1..=n {
            a.lerp_into(b, k as f64 / n as f64, &mut c);
            match self.step(&prev, ca, &c, scope) {
                Some(cc) => ca = cc,
                None => return false,
            }
            std::mem::swap(&mut prev, &mut c);
        }
        true
    }

    /// Is the motion through `waypoints` free under `scope`, each piece at most one resolution
    /// step long (a held object's motion, its poses from the arm)? A few waypoints are probed
    /// first, coarse to fine; then the pieces are walked with the clearance carried from one
    /// to the next, as `line_free` walks its own steps.
    pub fn path_free(&mut self, waypoints: &[Config], scope: &Scope) -> bool {
        let Some(first) = waypoints.first() else {
            return true;
        };
        if !self.waypoints_probes_free(waypoints, scope) {
            return false;
        }
        let cap = waypoints
            .windows(2)
            .map(|w| 2.0 * self.displacement(&w[0], &w[1], scope))
            .fold(f64::MIN_POSITIVE, f64::max);
        let mut ca = self.clearance(first, scope, cap);
        if ca <= 0.0 {
            return false;
        }
        for w in waypoints.windows(2) {
            match self.step(&w[0], ca, &w[1], scope) {
                Some(cb) => ca = cb,
                None => return false,
            }
        }
        true
    }

    /// Discrete checks at some of `waypoints` (at most [`PROBES`]), coarse to fine.
    fn waypoints_probes_free(&mut self, waypoints: &[Config], scope: &Scope) -> bool {
        let n = waypoints.len().saturating_sub(1);
        let mut denom = 2;
        while denom <= n.min(PROBES) {
            for k in (1..denom).step_by(2) {
                if !self.free_in(&waypoints[k * n / denom], scope) {
                    return false;
                }
            }
            denom *= 2;
        }
        true
    }

    /// The discrete probes that [`Checker::line_free`] (two waypoints) or
    /// [`Checker::path_free`] (more) start with, without the continuous pass: false means the
    /// motion collides; true is no proof of freedom. A screen far cheaper than the check
    /// where most motions are free.
    pub fn motion_passes_probes(&mut self, waypoints: &[Config], scope: &Scope) -> bool {
        match waypoints {
            [] | [_] => true,
            [a, b] => {
                let n = steps(a, b, self.problem.resolution);
                let mut c = a.clone();
                self.probes_free(a, b, n, scope, &mut c)
            }
            _ => self.waypoints_probes_free(waypoints, scope),
        }
    }

    /// Discrete checks inside the line from `a` to `b` (`n` resolution steps long), coarse to
    /// fine (1/2, 1/4, 3/4, …), at most [`PROBES`] of them; `c` is scratch space.
    fn probes_free(
        &mut self,
        a: &Config,
        b: &Config,
        n: usize,
        scope: &Scope,
        c: &mut Config,
    ) -> bool {
        let mut denom = 2;
        while denom <= n.min(PROBES) {
            for k in (1..denom).step_by(2) {
                a.lerp_into(b, k as f64 / denom as f64, c);
                if !self.free_in(c, scope) {
                    return false;
                }
            }
            denom *= 2;
        }
        true
    }

    /// A quick screen of `segments`' motion, each segment under its contact's scope: its
    /// waypoints and a few points of each piece between them are free. False means a
    /// collision; true is no proof of freedom (the continuous check is that).
    pub fn segments_pass_probes(&mut self, segments: &[Segment]) -> bool {
        segments.iter().all(|s| {
            let scope = self.scope(&s.contact);
            let Some(first) = s.waypoints.first() else {
                return true;
            };
            let mut c = first.clone();
            self.free_in(first, &scope)
                && s.waypoints.windows(2).all(|w| {
                    let n = steps(&w[0], &w[1], self.problem.resolution);
                    self.free_in(&w[1], &scope) && self.probes_free(&w[0], &w[1], n, &scope, &mut c)
                })
        })
    }
}

/// Number of checks so that no coordinate moves more than `resolution` between two of them.
pub fn steps(a: &Config, b: &Config, resolution: f64) -> usize {
    ((a.max_delta(b) / resolution).ceil() as usize).max(1)
}

/// What an extension added.
#[derive(Debug, Clone, Default)]
pub struct Extension {
    /// Vertices added, in the order they were added.
    pub added: Vec<usize>,
    /// True when the whole motion was free (nothing truncated).
    pub complete: bool,
}

/// Places vertices along checked motion and keeps the origin counter of ESP segments.
pub struct Extender<'a> {
    /// Collision checks.
    pub checker: Checker<'a>,
    /// Distance between vertices along a motion.
    pub extend_step: f64,
    next_origin: u64,
}

impl<'a> Extender<'a> {
    /// An extender for `problem`.
    pub fn new(problem: &'a Problem, extend_step: f64) -> Self {
        Extender {
            checker: Checker::new(problem),
            extend_step,
            next_origin: 0,
        }
    }

    /// Adds `segments` (motion in empty space) to `tree` at vertex `at`: starting there for a
    /// forward tree, ending there for a backward tree. Checking always starts at the tree, so
    /// what is kept is connected to it.
    pub fn extend(&mut self, tree: &mut Tree, at: usize, segments: &[Segment]) -> Extension {
        // Each piece as (segment, where checking starts, where it ends).
        let pieces: Vec<(usize, &Config, &Config)> = match tree.direction {
            TreeRoot::Start => segments
                .iter()
                .enumerate()
                .flat_map(|(i, s)| s.waypoints.windows(2).map(move |w| (i, &w[0], &w[1])))
                .collect(),
            TreeRoot::Goal => segments
                .iter()
                .enumerate()
                .rev()
                .flat_map(|(i, s)| s.waypoints.windows(2).rev().map(move |w| (i, &w[1], &w[0])))
                .collect(),
        };
        let resolution = self.checker.problem.resolution;
        let mut ext = Extension::default();
        let mut last = at;
        let mut current: Option<(usize, u64, Scope)> = None;
        let mut clear = 0.0;
        // Waypoints passed since the last vertex: an edge keeps the curve it follows, so
        // vertices are spaced by `extend_step` however densely a primitive sets waypoints.
        let mut trail: Vec<Config> = Vec::new();
        let mut since = 0.0;
        for (p, &(i, from, to)) in pieces.iter().enumerate() {
            let seg = &segments[i];
            let ends_segment = pieces.get(p + 1).is_none_or(|next| next.0 != i);
            let n = steps(from, to, resolution);
            if current.as_ref().is_none_or(|c| c.0 != i) {
                // A new contact state: the start's clearance under its scope.
                let scope = self.checker.scope(&seg.contact);
                let cap = (2.0 * self.checker.displacement(from, to, &scope) / n as f64)
                    .max(f64::MIN_POSITIVE);
                clear = self.checker.clearance(from, &scope, cap);
                current = Some((i, self.origin(), scope));
                trail.clear();
                since = 0.0;
            }
            let (_, origin, scope) = current.as_ref().expect("set above");
            let origin = *origin;
            if clear <= 0.0 {
                return ext;
            }
            let piece = from.max_delta(to) / n as f64;
            let mut prev = from.clone();
            let mut c = from.clone();
            for k in 1..=n {
                from.lerp_into(to, k as f64 / n as f64, &mut c);
                match self.checker.step(&prev, clear, &c, scope) {
                    Some(cc) => clear = cc,
                    None => {
                        if prev != tree.configs[last] {
                            if k == 1 {
                                // `prev` is the piece's start, already in the trail.
                                trail.pop();
                            }
                            self.add(tree, last, prev, &trail, seg, origin, &mut ext);
                        }
                        return ext;
                    }
                }
                since += piece;
                if since >= self.extend_step - 1e-12 || (k == n && ends_segment) {
                    last = self.add(tree, last, c.clone(), &trail, seg, origin, &mut ext);
                    trail.clear();
                    since = 0.0;
                } else if k == n {
                    trail.push(c.clone());
                }
                std::mem::swap(&mut prev, &mut c);
            }
        }
        ext.complete = true;
        ext
    }

    fn origin(&mut self) -> u64 {
        self.next_origin += 1;
        self.next_origin
    }

    /// Adds `c` as a child of `parent`, reached through the waypoints `trail` (in the order
    /// they were checked); the edge's motion runs forward in time.
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        tree: &mut Tree,
        parent: usize,
        c: Config,
        trail: &[Config],
        seg: &Segment,
        origin: u64,
        ext: &mut Extension,
    ) -> usize {
        let mut waypoints = Vec::with_capacity(trail.len() + 2);
        waypoints.push(tree.configs[parent].clone());
        waypoints.extend_from_slice(trail);
        waypoints.push(c.clone());
        if tree.direction == TreeRoot::Goal {
            waypoints.reverse();
        }
        let piece = Segment {
            primitive: seg.primitive.clone(),
            contact: seg.contact,
            waypoints,
        };
        let tool = self.checker.problem.robot.tool_pose(&c.robot);
        let id = tree.add(c, tool, Some(parent), Some(Edge { piece, origin }));
        ext.added.push(id);
        id
    }
}

#[cfg(test)]
mod tests {
    use mopl_core::{Contact, IndexBuilder as _, LinearScanBuilder, TreeRoot};

    use super::*;
    use crate::fixtures::room;

    /// The room's start with the base at (x, y).
    fn at(problem: &Problem, x: f64, y: f64) -> Config {
        let mut c = problem.start.clone();
        c.robot = vec![x, y];
        c
    }

    fn tree(problem: &Problem, root: TreeRoot, at: Config) -> Tree {
        let mut t = Tree::new(root, LinearScanBuilder::new("linear").build());
        let tool = problem.robot.tool_pose(&at.robot);
        t.add(at, tool, None, None);
        t
    }

    #[test]
    fn a_forward_extension_stops_before_the_wall_with_vertices_a_step_apart() {
        let p = room();
        // Straight through the wall at x ∈ [0.9, 1.1].
        let (from, to) = (at(&p, 1.6, 0.0), at(&p, 0.0, 0.0));
        let seg = Segment::line("transit", Contact::FREE, from.clone(), to);
        let mut ext = Extender::new(&p, 0.2);
        let mut t = tree(&p, TreeRoot::Start, from);
        let out = ext.extend(&mut t, 0, &[seg]);
        assert!(!out.complete);
        let xs: Vec<f64> = out.added.iter().map(|&v| t.configs[v].robot[0]).collect();
        // Stopped short of the wall's face less the base's radius, 1.3.
        let last = *xs.last().expect("some vertices");
        assert!((1.3..1.6).contains(&last), "{xs:?}");
        let mut prev = 1.6;
        for x in xs {
            assert!(prev - x <= 0.2 + 1e-9, "{prev} to {x}");
            prev = x;
        }
        for v in 0..t.len() {
            assert!(ext.checker.free_all(&t.configs[v]));
        }
    }

    #[test]
    fn a_backward_extension_is_kept_only_from_its_vertex() {
        let p = room();
        // Towards the tree's vertex at (0, 1) from behind the wall: what is kept must end at
        // the vertex, so checking starts there and stops at the wall.
        let (from, to) = (at(&p, 1.6, 1.0), at(&p, 0.0, -1.0));
        let seg = Segment::line("transit", Contact::FREE, from, to.clone());
        let mut ext = Extender::new(&p, 0.2);
        let mut t = tree(&p, TreeRoot::Goal, to);
        let out = ext.extend(&mut t, 0, &[seg]);
        assert!(!out.complete && !out.added.is_empty());
        for &v in &out.added {
            assert!(t.configs[v].robot[0] < 0.7, "{:?}", t.configs[v]);
        }
    }

    #[test]
    fn lines_are_free_both_ways_or_neither_and_clearances_shrink_towards_the_wall() {
        let p = room();
        let mut c = Checker::new(&p);
        let scope = c.scope(&Contact::FREE);
        let (a, b, d) = (at(&p, 1.6, 0.0), at(&p, 0.0, 0.0), at(&p, 1.6, -1.5));
        assert!(!c.line_free(&a, &b, &scope) && !c.line_free(&b, &a, &scope));
        assert!(c.line_free(&a, &d, &scope) && c.line_free(&d, &a, &scope));
        let far = c.clearance(&at(&p, 1.8, 0.0), &scope, f64::INFINITY);
        let near = c.clearance(&at(&p, 1.4, 0.0), &scope, f64::INFINITY);
        assert!(near < far, "{near} {far}");
        assert!(
            (near - 0.1).abs() < 1e-9,
            "0.3 from the wall's face less the radius: {near}"
        );
        // A motion that moves nothing is free where its point is.
        assert!(c.line_free(&a, &a, &scope) && c.path_free(&[d.clone(), d.clone()], &scope));
        assert_eq!(steps(&a, &b, 0.05), 32);
    }
}
