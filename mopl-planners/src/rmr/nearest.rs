//! Exact nearest-point distances in joint space for RMR*'s search heuristic: a kiddo k-d tree
//! over the targets where the robot's number of joints has a compiled tree (1 to 12), a linear
//! scan otherwise.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use mopl_core::space::joint_distance;

/// A query of a tree built for one number of joints.
type Query = Box<dyn Fn(&[f64]) -> f64 + Send + Sync>;

/// The distance from a joint vector to the nearest of a fixed set of targets.
pub struct NearestTarget {
    inner: Inner,
}

enum Inner {
    Empty,
    Scan(Vec<Vec<f64>>),
    Tree(Query),
}

fn tree<const K: usize>(targets: &[Vec<f64>]) -> Option<Query> {
    let points: Vec<[f64; K]> = targets
        .iter()
        .map(|t| std::array::from_fn(|k| t[k]))
        .collect();
    let tree: ImmutableKdTree<f64, K> = ImmutableKdTree::new_from_slice(&points).ok()?;
    Some(Box::new(move |q: &[f64]| {
        let p: [f64; K] = std::array::from_fn(|k| q[k]);
        let found = tree
            .query(&p)
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute();
        found.distance.max(0.0).sqrt()
    }))
}

impl NearestTarget {
    /// Over `targets`, joint vectors of `dof` entries each.
    pub fn new(targets: Vec<Vec<f64>>, dof: usize) -> NearestTarget {
        if targets.is_empty() {
            return NearestTarget {
                inner: Inner::Empty,
            };
        }
        macro_rules! dispatch {
            ($($k:literal)*) => {
                match dof {
                    $($k => tree::<$k>(&targets),)*
                    _ => None,
                }
            };
        }
        let inner = match dispatch!(1 2 3 4 5 6 7 8 9 10 11 12) {
            Some(f) => Inner::Tree(f),
            None => Inner::Scan(targets),
        };
        NearestTarget { inner }
    }

    /// The distance from `q` to the nearest target; infinite without targets.
    pub fn distance(&self, q: &[f64]) -> f64 {
        match &self.inner {
            Inner::Empty => f64::INFINITY,
            Inner::Scan(t) => t
                .iter()
                .map(|t| joint_distance(q, t))
                .fold(f64::INFINITY, f64::min),
            Inner::Tree(f) => f(q),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn the_tree_agrees_with_a_scan() {
        let mut rng = mopl_core::Rng::seed_from_u64(4);
        for dof in [2, 7, 14] {
            let mut point = || {
                (0..dof)
                    .map(|_| rng.random_range(-3.0..3.0))
                    .collect::<Vec<f64>>()
            };
            let targets: Vec<Vec<f64>> = (0..300).map(|_| point()).collect();
            let queries: Vec<Vec<f64>> = (0..50).map(|_| point()).collect();
            let fast = NearestTarget::new(targets.clone(), dof);
            for q in &queries {
                let scan = targets
                    .iter()
                    .map(|t| joint_distance(q, t))
                    .fold(f64::INFINITY, f64::min);
                assert!((fast.distance(q) - scan).abs() < 1e-9, "dof {dof}");
            }
        }
        assert_eq!(
            NearestTarget::new(Vec::new(), 7).distance(&[0.0; 7]),
            f64::INFINITY
        );
    }
}
