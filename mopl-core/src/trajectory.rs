//! Labelled trajectories: segments made by one primitive in one contact state, piecewise linear
//! between their waypoints, so any path can be replayed, validated and drawn.

use std::collections::BTreeMap;

use crate::contact::{Contact, ContactKinds};
use crate::robot::Robot;
use crate::space::Config;

/// A motion made by one primitive: linear interpolation between consecutive waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Name of the primitive that made it (as registered), or of the planner for motions a
    /// planner makes without primitives.
    pub primitive: String,
    /// The contact state throughout the segment.
    pub contact: Contact,
    /// At least two configurations.
    pub waypoints: Vec<Config>,
}

impl Segment {
    /// A straight segment from `a` to `b`.
    pub fn line(primitive: &str, contact: Contact, a: Config, b: Config) -> Segment {
        Segment {
            primitive: primitive.to_owned(),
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
#[derive(Debug, Clone, PartialEq, Default)]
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

    /// How many times each contact kind is applied, by name: a run of consecutive segments in
    /// the same contact counts once (a pick, its carry and its place: one `hold`; a transit of
    /// several pieces: one `free`), except for kinds whose every segment is an application of
    /// its own ([`ContactKind::continues_across_segments`](crate::ContactKind), a straight
    /// slide). Kinds not applied are absent.
    pub fn contact_counts(&self, kinds: &ContactKinds) -> BTreeMap<String, u64> {
        let mut counts = BTreeMap::new();
        let mut previous: Option<Contact> = None;
        for s in &self.segments {
            let continues = previous == Some(s.contact)
                && kinds
                    .get(s.contact.kind)
                    .is_some_and(|k| k.continues_across_segments());
            if !continues {
                *counts
                    .entry(kinds.name(s.contact.kind).to_owned())
                    .or_insert(0) += 1;
            }
            previous = Some(s.contact);
        }
        counts
    }

    /// Segments per primitive (or planner) label.
    pub fn primitive_counts(&self) -> BTreeMap<String, u64> {
        let mut counts = BTreeMap::new();
        for s in &self.segments {
            *counts.entry(s.primitive.clone()).or_insert(0) += 1;
        }
        counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactKind;
    use crate::space::ObjectPose;

    #[test]
    fn a_pick_and_place_counts_once_and_pushes_each() {
        let c = Config {
            robot: vec![0.0],
            objects: vec![ObjectPose::new(0.0, 0.0, 0.0, 0.0)],
        };
        let kinds = ContactKinds::new([ContactKind::push(), ContactKind::hold()]).unwrap();
        let seg = |contact: Contact| Segment::line("p", contact, c.clone(), c.clone());
        let free = Contact::FREE;
        let push = Contact::with(kinds.id("push").unwrap(), 0);
        let hold = Contact::with(kinds.id("hold").unwrap(), 0);
        let t = Trajectory {
            segments: [free, free, hold, hold, free, push, push, free]
                .into_iter()
                .map(seg)
                .collect(),
        };
        let counts = t.contact_counts(&kinds);
        let expected: BTreeMap<String, u64> =
            [("free".into(), 3), ("push".into(), 2), ("hold".into(), 1)].into();
        assert_eq!(counts, expected);
        assert_eq!(t.primitive_counts()["p"], 8);
    }
}
