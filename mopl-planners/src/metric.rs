//! The summed metric of Section III-B.3: the robot term plus, per object to be moved, a penalty,
//! its displacement and the tool's travel to it (nearest first), then the tool's travel to the
//! target robot configuration.

use mopl_core::metric::{Metric, MetricBounds, Order, Query, ToolBox, VertexView};
use mopl_core::{Iso3, ObjectPose, ParamError, PrimitiveKind, Problem, Vec3};
use serde::Deserialize;

/// Where the tool travels to before moving an object, as [`SummedMetricParams::approach`]
/// says it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
pub enum ApproachParams {
    /// To the object's centre (a grasp).
    #[default]
    Centre,
    /// So far behind the object's centre along its motion (m): a push's stand-off.
    Behind(f64),
    /// So far ahead of it (m): a pull's.
    Ahead(f64),
    /// To the nearest of the points the problem's transport primitives approach from
    /// ([`Primitive::approach`](mopl_core::Primitive::approach); the centre for those that do
    /// not say).
    FromPrimitives,
}

/// Weights of [`SummedMetric`]; defaults are the original MOBILE BLOCKED settings.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SummedMetricParams {
    /// Weight of the joint-space distance ‖Δq‖.
    pub joint_weight: f64,
    /// Weight of the tool's Cartesian distance ‖Δp‖.
    pub position_weight: f64,
    /// Weight of the tool's orientation distance 1 − |⟨q1, q2⟩|.
    pub orientation_weight: f64,
    /// Constant added per object that must move.
    pub moving_object_penalty: f64,
    /// Constant added per travel of the tool to an object.
    pub move_to_object_penalty: f64,
    /// Weight of the tool's travel to an object.
    pub move_to_object_factor: f64,
    /// Two object poses closer than this count as the same (m, rad).
    pub same_pose_tolerance: f64,
    /// Where the tool travels to before moving an object: its centre by default, behind it for
    /// pushing, ahead of it for pulling, or wherever the problem's primitives say.
    pub approach: ApproachParams,
}

impl Default for SummedMetricParams {
    fn default() -> Self {
        SummedMetricParams {
            joint_weight: 0.5,
            position_weight: 1.0,
            orientation_weight: 2.0,
            moving_object_penalty: 0.6,
            move_to_object_penalty: 0.1,
            move_to_object_factor: 1.0,
            same_pose_tolerance: 1e-6,
            approach: ApproachParams::Centre,
        }
    }
}

/// ρ summed over subspaces (not symmetric: moving an object costs the travel to it).
#[derive(Debug, Clone)]
pub struct SummedMetric {
    name: String,
    p: SummedMetricParams,
    /// The approach points, as distances ahead of an object's centre along its motion.
    approaches: Vec<f64>,
}

impl SummedMetric {
    /// Checks the weights (finite, ≥ 0) and builds the metric, registered as `name`.
    pub fn new(name: impl Into<String>, p: SummedMetricParams) -> Result<Self, ParamError> {
        let w = [
            ("joint_weight", p.joint_weight),
            ("position_weight", p.position_weight),
            ("orientation_weight", p.orientation_weight),
            ("moving_object_penalty", p.moving_object_penalty),
            ("move_to_object_penalty", p.move_to_object_penalty),
            ("move_to_object_factor", p.move_to_object_factor),
            ("same_pose_tolerance", p.same_pose_tolerance),
        ];
        for (n, v) in w {
            ParamError::non_negative(n, v)?;
        }
        let approaches = match p.approach {
            ApproachParams::Centre | ApproachParams::FromPrimitives => vec![0.0],
            ApproachParams::Behind(d) => {
                ParamError::non_negative("approach", d)?;
                vec![-d]
            }
            ApproachParams::Ahead(d) => {
                ParamError::non_negative("approach", d)?;
                vec![d]
            }
        };
        Ok(SummedMetric {
            name: name.into(),
            p,
            approaches,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SummedMetricParams {
        &self.p
    }
}

impl SummedMetric {
    /// The robot term: weighted joint, tool position and tool orientation distances.
    fn robot_term(&self, qa: &[f64], ta: &Iso3, qb: &[f64], tb: &Iso3) -> f64 {
        let mut d = 0.0;
        if self.p.joint_weight > 0.0 {
            d += self.p.joint_weight * mopl_core::space::joint_distance(qa, qb);
        }
        if self.p.position_weight > 0.0 {
            d += self.p.position_weight * (ta.translation.vector - tb.translation.vector).norm();
        }
        // ⟨r, r⟩ of a unit quaternion may round to just below 1, so equal orientations are
        // skipped: ρ must be 0 between identical configurations (the `Metric` contract).
        if self.p.orientation_weight > 0.0 && ta.rotation != tb.rotation {
            let dot = ta.rotation.coords.dot(&tb.rotation.coords).abs().min(1.0);
            d += self.p.orientation_weight * (1.0 - dot);
        }
        d
    }

    /// Moved objects as (from, to) pose pairs, in the order of motion.
    fn moves<'a>(
        &self,
        vertex: &'a [ObjectPose],
        sample: &'a [Option<ObjectPose>],
        order: Order,
    ) -> impl Iterator<Item = (ObjectPose, ObjectPose)> + 'a {
        let tol = self.p.same_pose_tolerance;
        vertex.iter().zip(sample).filter_map(move |(v, s)| match s {
            Some(s) if !v.approx_eq(s, tol) => Some(match order {
                Order::FromVertex => (*v, *s),
                Order::ToVertex => (*s, *v),
            }),
            _ => None,
        })
    }

    /// Of the approaches to moving an object from `a` to `b`, the one whose start is nearest
    /// to `c` (as a distance ahead of the object) and that start's squared distance from `c`.
    /// For several approaches; `distance` measures a single one inline.
    fn nearest_approach(&self, a: &ObjectPose, b: &ObjectPose, c: &Vec3) -> (f64, f64) {
        let mut best = (f64::INFINITY, self.approaches[0]);
        for &ahead in &self.approaches {
            let d = (approach_points(a, b, ahead).0 - c).norm_squared();
            if d < best.0 {
                best = (d, ahead);
            }
        }
        best
    }
}

/// Where the tool is while moving an object from `a` to `b`: at the start and at the end, the
/// approach distance `ahead` of the object's centre along the motion (the horizontal direction;
/// a vertical or zero motion leaves the centre; negative is behind).
#[inline]
fn approach_points(a: &ObjectPose, b: &ObjectPose, ahead: f64) -> (Vec3, Vec3) {
    let (pa, pb) = (a.position().coords, b.position().coords);
    let d = Vec3::new(pb.x - pa.x, pb.y - pa.y, 0.0);
    let n = d.norm();
    if ahead == 0.0 || n == 0.0 {
        return (pa, pb);
    }
    let off = d * (ahead / n);
    (pa + off, pb + off)
}

/// Objects the tour orders exactly; scenes have a handful.
const TOUR_CAPACITY: usize = 32;

impl Metric for SummedMetric {
    fn name(&self) -> &str {
        &self.name
    }

    fn distance(&self, v: VertexView, q: &Query) -> f64 {
        // Compiled twice: one approach, the common case, keeps the tour as lean as it can be
        // (this runs for every vertex measured).
        match self.approaches[..] {
            [first] => self.measure::<false>(v, q, first),
            _ => self.measure::<true>(v, q, self.approaches[0]),
        }
    }

    fn bounds(&self) -> Option<&dyn MetricBounds> {
        Some(self)
    }

    /// With `approach: FromPrimitives`, the approach points of the problem's transport
    /// primitives.
    fn prepare(&mut self, problem: &Problem) {
        if self.p.approach == ApproachParams::FromPrimitives {
            let mut approaches: Vec<f64> = problem
                .primitives
                .iter()
                .filter(|p| p.kind() == PrimitiveKind::Transport)
                .map(|p| p.approach().map_or(0.0, |a| a.ahead))
                .collect();
            approaches.dedup();
            if !approaches.is_empty() {
                self.approaches = approaches;
            }
        }
    }
}

impl SummedMetric {
    /// ρ with the approaches `first` and, when `SEVERAL`, the others.
    #[inline(always)]
    fn measure<const SEVERAL: bool>(&self, v: VertexView, q: &Query, first: f64) -> f64 {
        let s = &q.sample;
        let tol = self.p.same_pose_tolerance;
        // First pass: which objects move (indices only, so the common "nothing moves" case
        // costs a few comparisons).
        let mut moved = [0u16; TOUR_CAPACITY];
        let mut n = 0;
        let mut rest = 0.0;
        for (i, (vo, so)) in v.config.objects.iter().zip(&s.objects).enumerate() {
            if let Some(so) = so {
                if !vo.approx_eq(so, tol) {
                    if n < TOUR_CAPACITY {
                        moved[n] = i as u16;
                        n += 1;
                    } else {
                        // Beyond the buffer: cost without the travel term (a fair estimate).
                        rest += self.p.moving_object_penalty
                            + self.p.move_to_object_penalty
                            + vo.distance(so);
                    }
                }
            }
        }
        if n == 0 && rest == 0.0 {
            return match (&s.robot, &q.tool) {
                (Some(qs), Some(ts)) => self.robot_term(&v.config.robot, v.tool, qs, ts),
                _ => 0.0,
            };
        }
        let pair = |i: u16| {
            let (vo, so) = (
                v.config.objects[i as usize],
                s.objects[i as usize].unwrap_or(v.config.objects[i as usize]),
            );
            match q.order {
                Order::FromVertex => (vo, so),
                Order::ToVertex => (so, vo),
            }
        };
        let (start_tool, end_tool) = match q.order {
            Order::FromVertex => (Some(v.tool), q.tool.as_ref()),
            Order::ToVertex => (q.tool.as_ref(), Some(v.tool)),
        };
        // The ESP's tour: from the tool to the approach point of the nearest object still to
        // move, move it to its target, continue from there; finally travel to the target robot
        // pose.
        let several = SEVERAL;
        let mut cost = rest;
        let mut cur: Option<Vec3> = start_tool.map(|t| t.translation.vector);
        let todo = &mut moved[..n];
        for k in 0..todo.len() {
            if let Some(c) = cur {
                let mut pick = k;
                let mut best = f64::INFINITY;
                for (m, &i) in todo.iter().enumerate().skip(k) {
                    let (a, b) = pair(i);
                    let d = if several {
                        self.nearest_approach(&a, &b, &c).0
                    } else {
                        (approach_points(&a, &b, first).0 - c).norm_squared()
                    };
                    if d < best {
                        best = d;
                        pick = m;
                    }
                }
                todo.swap(k, pick);
            }
            let (a, b) = pair(todo[k]);
            let ahead = match cur {
                Some(c) if several => self.nearest_approach(&a, &b, &c).1,
                _ => first,
            };
            let (from, to) = approach_points(&a, &b, ahead);
            let travel = cur.map_or(0.0, |c| (from - c).norm());
            cost += self.p.move_to_object_penalty
                + self.p.move_to_object_factor * travel
                + self.p.moving_object_penalty
                + a.distance(&b);
            cur = Some(to);
        }
        if let (Some(c), Some(t)) = (cur, end_tool) {
            cost += self.p.move_to_object_factor * (t.translation.vector - c).norm();
        }
        cost
    }
}

impl MetricBounds for SummedMetric {
    /// With no object to move, the robot term is at least `position_weight · ‖Δp‖`; with
    /// objects to move, the tour from one tool pose to the other is a chain of legs weighted 1
    /// (pushes) or `move_to_object_factor` (travel), so by the triangle inequality it is at
    /// least the smaller weight times ‖Δp‖.
    fn tool_lower_bound_factor(&self) -> f64 {
        self.p
            .position_weight
            .min(1.0)
            .min(self.p.move_to_object_factor)
    }

    /// Penalties and displacements of the objects to move, plus the shortest leg between the
    /// group's tools and those objects: going forward the tour starts at the vertex's tool and
    /// must reach some object's start; going backward it ends at the vertex's tool, coming from
    /// some object's target. With nothing to move, the robot term's position part.
    fn group_lower_bound(&self, objects: &[ObjectPose], tools: &ToolBox, q: &Query) -> f64 {
        // As `distance`, compiled apart for one approach.
        match self.approaches[..] {
            [first] => self.lower_bound(objects, tools, q, &[first]),
            _ => self.lower_bound(objects, tools, q, &self.approaches),
        }
    }
}

impl SummedMetric {
    #[inline(always)]
    fn lower_bound(
        &self,
        objects: &[ObjectPose],
        tools: &ToolBox,
        q: &Query,
        approaches: &[f64],
    ) -> f64 {
        let mut sum = 0.0;
        let mut leg = f64::INFINITY;
        for (a, b) in self.moves(objects, &q.sample.objects, q.order) {
            sum += self.p.moving_object_penalty + self.p.move_to_object_penalty + a.distance(&b);
            for &ahead in approaches {
                let (from, to) = approach_points(&a, &b, ahead);
                let near = match q.order {
                    Order::FromVertex => from,
                    Order::ToVertex => to,
                };
                leg = leg.min(tools.distance_to(&near));
            }
        }
        if leg.is_finite() {
            sum + self.p.move_to_object_factor * leg
        } else {
            match (&q.sample.robot, &q.tool) {
                (Some(_), Some(t)) => {
                    self.p.position_weight * tools.distance_to(&t.translation.vector)
                }
                _ => 0.0,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mopl_core::{Config, Sample};
    use proptest::prelude::*;

    fn metric() -> SummedMetric {
        SummedMetric::new(
            "summed",
            SummedMetricParams {
                joint_weight: 1.0,
                position_weight: 0.5,
                orientation_weight: 0.0,
                approach: ApproachParams::Behind(0.3),
                ..Default::default()
            },
        )
        .unwrap()
    }

    fn tool(q: &[f64]) -> Iso3 {
        Iso3::translation(q[0], q[1], 0.5)
    }

    fn config() -> impl Strategy<Value = Config> {
        (
            prop::collection::vec(-2.5..2.5_f64, 2),
            prop::collection::vec((-2.5..2.5_f64, -2.5..2.5_f64), 3),
        )
            .prop_map(|(robot, objs)| Config {
                robot,
                objects: objs
                    .into_iter()
                    .map(|(x, y)| ObjectPose::new(x, y, 0.5, 0.0))
                    .collect(),
            })
    }

    fn query(c: &Config, order: Order) -> Query {
        Query {
            sample: Sample::full(c),
            tool: Some(tool(&c.robot)),
            order,
        }
    }

    fn d(m: &SummedMetric, a: &Config, b: &Config, dir: Order) -> f64 {
        let t = tool(&a.robot);
        m.distance(
            VertexView {
                config: a,
                tool: &t,
            },
            &query(b, dir),
        )
    }

    proptest! {
        #[test]
        fn non_negative_and_zero_on_identity(a in config(), b in config()) {
            let m = metric();
            prop_assert!(d(&m, &a, &b, Order::FromVertex) >= 0.0);
            prop_assert!(d(&m, &a, &b, Order::ToVertex) >= 0.0);
            prop_assert_eq!(d(&m, &a, &a, Order::FromVertex), 0.0);
            prop_assert_eq!(d(&m, &a, &a, Order::ToVertex), 0.0);
        }

        #[test]
        fn symmetric_when_no_object_moves(a in config(), q in prop::collection::vec(-2.5..2.5_f64, 2)) {
            let m = metric();
            let b = Config { robot: q, objects: a.objects.clone() };
            let ab = d(&m, &a, &b, Order::FromVertex);
            let ba = d(&m, &b, &a, Order::FromVertex);
            prop_assert!((ab - ba).abs() < 1e-12);
        }

        #[test]
        fn directions_mirror_each_other(a in config(), b in config()) {
            // ρ(a → b) seen from a forward tree equals ρ(a → b) seen from b in a backward tree.
            let m = metric();
            let fwd = d(&m, &a, &b, Order::FromVertex);
            let bwd = d(&m, &b, &a, Order::ToVertex);
            prop_assert!((fwd - bwd).abs() < 1e-9, "{fwd} vs {bwd}");
        }

        #[test]
        fn lower_bounds_hold(a in config(), b in config()) {
            let m = metric();
            let beta = m.tool_lower_bound_factor();
            prop_assert!(beta > 0.0);
            let tool_gap = (tool(&a.robot).translation.vector - tool(&b.robot).translation.vector).norm();
            for dir in [Order::FromVertex, Order::ToVertex] {
                let dist = d(&m, &a, &b, dir);
                let t = tool(&a.robot).translation.vector;
                let lb = m.group_lower_bound(&a.objects, &ToolBox::point([t.x, t.y, t.z]), &query(&b, dir));
                prop_assert!(lb <= dist + 1e-12);
                prop_assert!(beta * tool_gap <= dist + 1e-12);
            }
        }
    }

    #[test]
    fn identical_configurations_are_at_zero_whatever_the_orientation() {
        // A tool orientation of KUKA TABLE whose ⟨r, r⟩ rounds to just below 1.
        let m = SummedMetric::new("summed", SummedMetricParams::default()).unwrap();
        let a = Config {
            robot: vec![0.3, -1.2],
            objects: vec![],
        };
        let r = nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::from(
            nalgebra::Vector4::new(
                0.9420814753825033,
                0.04352008617351378,
                -0.10150593479353541,
                0.31667813477135753,
            ),
        ));
        let t = Iso3::from_parts(Vec3::new(0.3, -1.2, 0.5).into(), r);
        let dot = t.rotation.coords.dot(&t.rotation.coords);
        assert!(dot < 1.0, "the case must exercise rounding, ⟨r, r⟩ = {dot}");
        let q = Query {
            sample: Sample::full(&a),
            tool: Some(t),
            order: Order::FromVertex,
        };
        let v = VertexView {
            config: &a,
            tool: &t,
        };
        assert_eq!(m.distance(v, &q), 0.0);
    }

    #[test]
    fn undefined_subspaces_cost_nothing() {
        let m = metric();
        let a = Config {
            robot: vec![1.0, 1.0],
            objects: vec![ObjectPose::new(0.0, 0.0, 0.5, 0.0)],
        };
        let q = Query {
            sample: Sample::undefined(1),
            tool: None,
            order: Order::FromVertex,
        };
        let t = tool(&a.robot);
        assert_eq!(
            m.distance(
                VertexView {
                    config: &a,
                    tool: &t
                },
                &q
            ),
            0.0
        );
    }

    #[test]
    fn moving_an_object_costs_the_penalty_and_the_travel() {
        let m = metric();
        let a = Config {
            robot: vec![0.0, 0.0],
            objects: vec![ObjectPose::new(1.0, 0.0, 0.5, 0.0)],
        };
        let mut s = Sample::undefined(1);
        s.objects[0] = Some(ObjectPose::new(2.0, 0.0, 0.5, 0.0));
        let q = Query {
            sample: s,
            tool: None,
            order: Order::FromVertex,
        };
        let t = tool(&a.robot);
        let p = m.params();
        // The tool travels to the approach point 0.3 behind the object, at x = 0.7.
        let expect = p.move_to_object_penalty + 0.7 + p.moving_object_penalty + 1.0;
        assert!(
            (m.distance(
                VertexView {
                    config: &a,
                    tool: &t
                },
                &q
            ) - expect)
                .abs()
                < 1e-12
        );
    }
}
