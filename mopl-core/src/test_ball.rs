//! A test robot shared by the crate's unit tests: a ball whose joints are its centre's
//! coordinates, its tool at the centre. [`Ball::new`] rolls at height 0.5 (joints x and y in
//! [−2, 2], radius 0.2); [`Ball::in_space`] flies (x, y and z in [−5, 5]).

use crate::Iso3;
use crate::robot::{JointLimit, Link, Robot};
use crate::shape::Shape;

/// The ball; a `lazy` one halves its displacement bound (a broken robot, for the conformance
/// kit's own tests).
#[derive(Debug)]
pub(crate) struct Ball {
    limits: Vec<JointLimit>,
    links: Vec<Link>,
    /// The fixed height of a rolling ball; `None` for one whose third joint is its height.
    height: Option<f64>,
    lazy: bool,
}

impl Ball {
    /// A ball of radius 0.2 rolling at height 0.5, with a correct displacement bound.
    pub(crate) fn new() -> Ball {
        Ball::with_lazy_bound(false)
    }

    /// The rolling ball, whose displacement bound is halved when `lazy`.
    pub(crate) fn with_lazy_bound(lazy: bool) -> Ball {
        Ball {
            lazy,
            ..Ball::make(2, 2.0, 0.2, Some(0.5))
        }
    }

    /// A ball of `radius` free in space: joints x, y, z in [−5, 5].
    pub(crate) fn in_space(radius: f64) -> Ball {
        Ball::make(3, 5.0, radius, None)
    }

    /// The flying ball's joints moving a link of any `shapes` instead (its tool at the link's
    /// origin).
    pub(crate) fn with_link(shapes: Vec<(Iso3, Shape)>) -> Ball {
        let mut ball = Ball::in_space(0.1);
        ball.links[0].shapes = shapes;
        ball
    }

    fn make(dof: usize, reach: f64, radius: f64, height: Option<f64>) -> Ball {
        Ball {
            limits: vec![
                JointLimit {
                    min: -reach,
                    max: reach
                };
                dof
            ],
            links: vec![Link {
                name: "ball".into(),
                shapes: vec![(Iso3::identity(), Shape::Sphere { radius })],
            }],
            height,
            lazy: false,
        }
    }
}

impl Robot for Ball {
    fn name(&self) -> &str {
        "ball"
    }
    fn limits(&self) -> &[JointLimit] {
        &self.limits
    }
    fn links(&self) -> &[Link] {
        &self.links
    }
    fn link_poses(&self, q: &[f64], out: &mut [Iso3]) {
        out[0] = self.tool_pose(q);
    }
    fn tool_pose(&self, q: &[f64]) -> Iso3 {
        Iso3::translation(q[0], q[1], self.height.unwrap_or_else(|| q[2]))
    }
    fn tool_links(&self) -> &[usize] {
        &[0]
    }
    fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64 {
        let d = crate::space::joint_distance(a, b);
        if self.lazy { d / 2.0 } else { d }
    }
}
