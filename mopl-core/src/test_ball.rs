//! A test robot shared by the crate's unit tests: a ball of radius 0.2 at height 0.5, moved by
//! joints x and y in [−2, 2]; its tool is its centre.

use crate::Iso3;
use crate::collision::Shape;
use crate::robot::{JointLimit, Link, Robot};

/// The ball; a `lazy` one halves its displacement bound (a broken robot, for the conformance
/// kit's own tests).
#[derive(Debug)]
pub(crate) struct Ball {
    limits: Vec<JointLimit>,
    links: Vec<Link>,
    lazy: bool,
}

impl Ball {
    /// A ball with a correct displacement bound.
    pub(crate) fn new() -> Ball {
        Ball::with_lazy_bound(false)
    }

    /// A ball whose displacement bound is halved when `lazy`.
    pub(crate) fn with_lazy_bound(lazy: bool) -> Ball {
        Ball {
            limits: vec![
                JointLimit {
                    min: -2.0,
                    max: 2.0
                };
                2
            ],
            links: vec![Link {
                name: "ball".into(),
                shapes: vec![(Iso3::identity(), Shape::Sphere { radius: 0.2 })],
            }],
            lazy,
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
        Iso3::translation(q[0], q[1], 0.5)
    }
    fn tool_links(&self) -> &[usize] {
        &[0]
    }
    fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64 {
        let d = crate::space::joint_distance(a, b);
        if self.lazy { d / 2.0 } else { d }
    }
}
