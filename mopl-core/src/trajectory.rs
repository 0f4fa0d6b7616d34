//! Labelled trajectories: segments made by one primitive in one contact state, piecewise linear
//! between their waypoints, so any path can be replayed, validated and drawn.

use serde::{Deserialize, Serialize};

use crate::primitive::PrimitiveKind;
use crate::robot::Robot;
use crate::space::Config;

/// The contact state during a segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Contact {
    /// The robot touches nothing; objects stay where they are.
    Free,
    /// The robot's tool pushes `object` along a straight line on its support.
    Push {
        /// The pushed object.
        object: usize,
    },
    /// `object` is rigidly attached to the tool.
    Hold {
        /// The held object.
        object: usize,
    },
}

impl Contact {
    /// The object in contact, if any.
    pub fn object(&self) -> Option<usize> {
        match *self {
            Contact::Free => None,
            Contact::Push { object } | Contact::Hold { object } => Some(object),
        }
    }
}

/// A motion made by one primitive: linear interpolation between consecutive waypoints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Name of the primitive that made it (as registered).
    pub primitive: String,
    /// Transit or transfer.
    pub kind: PrimitiveKind,
    /// The contact state throughout the segment.
    pub contact: Contact,
    /// At least two configurations.
    pub waypoints: Vec<Config>,
}

impl Segment {
    /// A straight segment from `a` to `b`.
    pub fn line(
        primitive: &str,
        kind: PrimitiveKind,
        contact: Contact,
        a: Config,
        b: Config,
    ) -> Segment {
        Segment {
            primitive: primitive.to_owned(),
            kind,
            contact,
            waypoints: vec![a, b],
        }
    }

    /// First configuration.
    pub fn start(&self) -> &Config {
        &self.waypoints[0]
    }

    /// Last configuration.
    pub fn end(&self) -> &Config {
        &self.waypoints[self.waypoints.len() - 1]
    }

    /// Same primitive and contact (so two pieces may be joined into one segment).
    pub fn same_mode(&self, other: &Segment) -> bool {
        self.primitive == other.primitive && self.contact == other.contact
    }
}

/// A sequence of segments; each starts where the previous ended.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Trajectory {
    /// The segments, in order.
    pub segments: Vec<Segment>,
}

impl Trajectory {
    /// Number of distinct configurations along the path (shared endpoints counted once).
    pub fn vertex_count(&self) -> usize {
        match self.segments.len() {
            0 => 0,
            _ => {
                1 + self
                    .segments
                    .iter()
                    .map(|s| s.waypoints.len() - 1)
                    .sum::<usize>()
            }
        }
    }

    /// First configuration.
    pub fn start(&self) -> Option<&Config> {
        self.segments.first().map(Segment::start)
    }

    /// Last configuration.
    pub fn end(&self) -> Option<&Config> {
        self.segments.last().map(Segment::end)
    }

    /// Cartesian length of the tool's path (m), with each linear piece subdivided so that no
    /// coordinate changes by more than `step`.
    pub fn tool_length(&self, robot: &dyn Robot, step: f64) -> f64 {
        let mut len = 0.0;
        let mut buf = self.start().cloned().unwrap_or(Config {
            robot: vec![],
            objects: vec![],
        });
        for s in &self.segments {
            for w in s.waypoints.windows(2) {
                let n = (w[0].max_delta(&w[1]) / step).ceil().max(1.0) as usize;
                let mut prev = robot.tool_pose(&w[0].robot).translation.vector;
                for k in 1..=n {
                    w[0].lerp_into(&w[1], k as f64 / n as f64, &mut buf);
                    let p = robot.tool_pose(&buf.robot).translation.vector;
                    len += (p - prev).norm();
                    prev = p;
                }
            }
        }
        len
    }

    /// How many times each kind of motion is applied: (transits, pushes, transfers). A transit
    /// is a run of free segments; a push one pushing segment; a transfer a run of segments
    /// holding the same object (grasp, lift, carry, lower: one pick-and-place).
    pub fn primitive_counts(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        let mut previous: Option<Contact> = None;
        for s in &self.segments {
            match s.contact {
                Contact::Free if previous == Some(Contact::Free) => {}
                Contact::Free => c.0 += 1,
                Contact::Push { .. } => c.1 += 1,
                Contact::Hold { .. } if previous == Some(s.contact) => {}
                Contact::Hold { .. } => c.2 += 1,
            }
            previous = Some(s.contact);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::ObjectPose;

    #[test]
    fn a_pick_and_place_counts_once_and_pushes_each() {
        let c = Config {
            robot: vec![0.0],
            objects: vec![ObjectPose::new(0.0, 0.0, 0.0, 0.0)],
        };
        let seg = |contact: Contact| {
            let kind = match contact {
                Contact::Free => PrimitiveKind::Transit,
                _ => PrimitiveKind::Transfer,
            };
            Segment::line("p", kind, contact, c.clone(), c.clone())
        };
        let (free, push, hold) = (
            Contact::Free,
            Contact::Push { object: 0 },
            Contact::Hold { object: 0 },
        );
        let t = Trajectory {
            segments: [free, free, hold, hold, free, push, push, free]
                .into_iter()
                .map(seg)
                .collect(),
        };
        assert_eq!(t.primitive_counts(), (3, 2, 1));
    }
}
