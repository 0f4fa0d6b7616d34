//! Footprints: the outline of a collision shape seen from above, for the top-view picture.

use mopl_core::{Iso3, Point3, Shape};

/// The outline of a body seen from above.
#[derive(Debug, Clone, PartialEq)]
pub enum Footprint {
    /// A disc: centre and radius (m).
    Circle {
        /// Centre x.
        x: f64,
        /// Centre y.
        y: f64,
        /// Radius.
        r: f64,
    },
    /// A convex polygon, counter-clockwise.
    Polygon(Vec<(f64, f64)>),
}

impl Footprint {
    /// The footprint of `shape` placed at `pose`. Boxes and hulls project exactly (the convex
    /// hull of their projected corners); balls, and cylinders and capsules standing upright,
    /// are discs about their centre; a lying cylinder or capsule, the hull of its mesh.
    pub fn of(shape: &Shape, pose: &Iso3) -> Footprint {
        let c = pose.translation.vector;
        let project = |pts: &mut dyn Iterator<Item = [f64; 3]>| {
            let pts: Vec<(f64, f64)> = pts
                .map(|p| {
                    let w = pose * Point3::new(p[0], p[1], p[2]);
                    (w.x, w.y)
                })
                .collect();
            Footprint::Polygon(convex_hull(pts))
        };
        let upright = (pose.rotation * mopl_core::Vec3::z()).z.abs() > 1.0 - 1e-9;
        match shape {
            Shape::Cylinder { .. } | Shape::Capsule { .. } if !upright => {
                project(&mut shape.to_trimesh(24).0.into_iter())
            }
            Shape::Sphere { radius }
            | Shape::Cylinder { radius, .. }
            | Shape::Capsule { radius, .. } => Footprint::Circle {
                x: c.x,
                y: c.y,
                r: *radius,
            },
            Shape::Cuboid { half_extents: h } => {
                let mut corners = (0..8).map(|i| {
                    let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                    [s(1) * h[0], s(2) * h[1], s(4) * h[2]]
                });
                project(&mut corners)
            }
            Shape::Convex { points } => project(&mut points.iter().copied()),
        }
    }

    /// Axis-aligned bounds: (min x, min y, max x, max y).
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        match self {
            Footprint::Circle { x, y, r } => (x - r, y - r, x + r, y + r),
            Footprint::Polygon(pts) => pts.iter().fold(
                (
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ),
                |b, &(x, y)| (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y)),
            ),
        }
    }
}

/// Andrew's monotone chain; counter-clockwise, no repeated first point.
fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(pts.len() * 2);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        // The last point of each chain is the first of the other.
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use mopl_core::Vec3;

    use super::*;

    #[test]
    fn rotated_box_footprint_is_a_rotated_rectangle() {
        let pose = Iso3::new(
            Vec3::zeros(),
            Vec3::new(0.0, 0.0, std::f64::consts::FRAC_PI_4),
        );
        let f = Footprint::of(
            &Shape::Cuboid {
                half_extents: [1.0, 1.0, 1.0],
            },
            &pose,
        );
        let Footprint::Polygon(pts) = f else {
            panic!("a box projects to a polygon")
        };
        assert_eq!(pts.len(), 4);
        for (x, y) in pts {
            assert!(((x * x + y * y).sqrt() - 2f64.sqrt()).abs() < 1e-9);
        }
    }

    #[test]
    fn a_lying_cylinder_projects_to_its_side_rectangle() {
        let lying = Iso3::new(
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        );
        let cylinder = Shape::Cylinder {
            radius: 0.1,
            half_height: 0.5,
        };
        let (x0, y0, x1, y1) = Footprint::of(&cylinder, &lying).bounds();
        assert!((x0 - 0.9).abs() < 1e-9 && (x1 - 1.1).abs() < 1e-9);
        assert!((y0 + 0.5).abs() < 1e-9 && (y1 - 0.5).abs() < 1e-9);
        let upright = Footprint::of(&cylinder, &Iso3::identity());
        assert!(matches!(upright, Footprint::Circle { r, .. } if r == 0.1));
    }

    #[test]
    fn hull_drops_interior_points() {
        let h = convex_hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
        ]);
        assert_eq!(h, vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    }
}
