//! What a run ran into: how often each pair of bodies was the collision the collision world's
//! counted queries found, for the report of a run that found no plan.

use std::sync::atomic::{AtomicU64, Ordering};

use super::{BodyId, CollisionWorld};

/// Most pair counters a world keeps (8 MiB of them).
const MAX_COUNTERS: usize = 1 << 20;

impl CollisionWorld {
    /// One counter per pair of bodies; none for a world so large that they would take more
    /// than [`MAX_COUNTERS`] (its reports then name no pairs).
    pub(super) fn with_hit_counters(mut self) -> CollisionWorld {
        let n = self.links.len() + self.obstacles.len() + self.objects.len();
        if n.saturating_mul(n) <= MAX_COUNTERS {
            self.hits = (0..n * n).map(|_| AtomicU64::new(0)).collect();
        }
        self
    }

    /// A body's place among all bodies: links, then obstacles, then objects.
    fn slot(&self, b: BodyId) -> usize {
        match b {
            BodyId::Link(l) => l,
            BodyId::Obstacle(o) => self.links.len() + o,
            BodyId::Object(k) => self.links.len() + self.obstacles.len() + k,
        }
    }

    fn body_of(&self, slot: usize) -> BodyId {
        let (l, o) = (self.links.len(), self.obstacles.len());
        if slot < l {
            BodyId::Link(slot)
        } else if slot < l + o {
            BodyId::Obstacle(slot - l)
        } else {
            BodyId::Object(slot - l - o)
        }
    }

    pub(super) fn count_hit(&self, hit: Option<(BodyId, BodyId)>) {
        if let Some((a, b)) = hit {
            let n = self.links.len() + self.obstacles.len() + self.objects.len();
            let (x, y) = (self.slot(a), self.slot(b));
            let (lo, hi) = (x.min(y), x.max(y));
            if let Some(c) = self.hits.get(lo * n + hi) {
                c.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    /// The `k` pairs of bodies that counted queries found colliding most often, by name, with
    /// their counts; ties in body order.
    pub fn top_collisions(&self, k: usize) -> Vec<(String, String, u64)> {
        let n = self.links.len() + self.obstacles.len() + self.objects.len();
        let mut pairs: Vec<(u64, usize)> = self
            .hits
            .iter()
            .enumerate()
            .map(|(i, c)| (c.load(Ordering::Relaxed), i))
            .filter(|&(c, _)| c > 0)
            .collect();
        pairs.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        pairs
            .into_iter()
            .take(k)
            .map(|(c, i)| {
                let (a, b) = (self.body_of(i / n), self.body_of(i % n));
                (self.name(a).to_owned(), self.name(b).to_owned(), c)
            })
            .collect()
    }
}
