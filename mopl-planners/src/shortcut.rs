//! Post-processing: random shortcuts inside each run of segments of one straight-line transit
//! primitive (objects fixed), kept when the straight joint-space line between two of the run's
//! vertices is collision-free.

use mopl_core::{Config, Contact, Rng, Segment, Trajectory};
use rand::RngExt;

use crate::extend::Checker;

/// Joins each run of consecutive segments of one primitive for which `straight(name)` holds
/// (it may move along any straight joint-space line, objects unmoved) into one segment and
/// shortens it with `attempts` random shortcut attempts. Other segments stay as they are.
pub fn shortcut_transits(
    traj: Trajectory,
    checker: &mut Checker,
    attempts: usize,
    rng: &mut Rng,
    straight: impl Fn(&str) -> bool,
) -> Trajectory {
    let mut out: Vec<Segment> = Vec::with_capacity(traj.segments.len());
    let mut run: Vec<Segment> = Vec::new();
    let flush =
        |run: &mut Vec<Segment>, out: &mut Vec<Segment>, checker: &mut Checker, rng: &mut Rng| {
            if run.is_empty() {
                return;
            }
            let mut pts: Vec<Config> = vec![run[0].start().clone()];
            for s in run.iter() {
                pts.extend(s.waypoints[1..].iter().cloned());
            }
            shorten(&mut pts, checker, attempts, rng);
            out.push(Segment {
                primitive: run[0].primitive.clone(),
                contact: Contact::FREE,
                waypoints: pts,
            });
            run.clear();
        };
    for s in traj.segments {
        let joins = s.contact.is_free() && straight(&s.primitive);
        if joins && run.last().is_none_or(|r| r.primitive == s.primitive) {
            run.push(s);
        } else if joins {
            flush(&mut run, &mut out, checker, rng);
            run.push(s);
        } else {
            flush(&mut run, &mut out, checker, rng);
            out.push(s);
        }
    }
    flush(&mut run, &mut out, checker, rng);
    Trajectory { segments: out }
}

fn shorten(pts: &mut Vec<Config>, checker: &mut Checker, attempts: usize, rng: &mut Rng) {
    // Zero-length pieces add nothing.
    pts.dedup();
    if pts.len() == 1 {
        let p = pts[0].clone();
        pts.push(p);
    }
    let scope = checker.scope(&Contact::FREE);
    for _ in 0..attempts {
        if pts.len() < 3 {
            break;
        }
        let i = rng.random_range(0..pts.len() - 2);
        let j = rng.random_range(i + 2..pts.len());
        if checker.line_free(&pts[i], &pts[j], &scope) {
            pts.drain(i + 1..j);
        }
    }
}
