//! Collision shapes as the project describes them (balls, boxes, upright cylinders and
//! capsules, convex hulls): their one validity check, bounding radii, the matching parry shapes
//! and triangle meshes for pictures.

use parry3d_f64::math::{Pose3, Rot3, Vec3 as PVec3};
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, SharedShape};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// What makes a shape impossible to build, with the field at fault as the scenario format
/// names it (`radius`, `half_extents[1]`, `points[3]`).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ShapeError {
    /// A size that must be finite and > 0.
    #[error("`{field}` must be a finite number > 0, not {value}")]
    NotPositive {
        /// The field.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A convex shape with fewer than four points.
    #[error("a convex shape needs at least 4 points, not {0}")]
    TooFewPoints(usize),
    /// A point's coordinate that is NaN or infinite.
    #[error("`{field}` must be a finite number, not {value}")]
    NotFinite {
        /// The coordinate's field.
        field: String,
        /// Its value.
        value: f64,
    },
    /// Points whose hull has no volume (all on one plane).
    #[error("the convex shape's points are all on one plane: their hull has no volume")]
    Flat,
}

impl ShapeError {
    /// The field at fault (`points` for a shape whose points as a whole are wrong).
    pub fn field(&self) -> &str {
        match self {
            ShapeError::NotPositive { field, .. } | ShapeError::NotFinite { field, .. } => field,
            ShapeError::TooFewPoints(_) | ShapeError::Flat => "points",
        }
    }
}

/// A collision shape as the project describes it. Cylinders and capsules stand along their z axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    /// A ball.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box given by its half extents.
    Cuboid {
        /// Half extents along x, y, z (m).
        half_extents: [f64; 3],
    },
    /// An upright cylinder.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half height (m).
        half_height: f64,
    },
    /// An upright capsule (the half height excludes the caps).
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half height of the straight part (m).
        half_height: f64,
    },
    /// The convex hull of points.
    Convex {
        /// Points in the shape's frame.
        points: Vec<[f64; 3]>,
    },
}

impl Shape {
    /// Checks that the shape can be built: every size finite and > 0, a convex shape's points
    /// at least four, finite, and not all on one plane. The only place shapes are validated:
    /// the scenario loader points at the field the error names, the collision world refuses
    /// the body.
    pub fn check(&self) -> Result<(), ShapeError> {
        let pos = |field: String, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ShapeError::NotPositive { field, value })
            }
        };
        match self {
            Shape::Sphere { radius } => pos("radius".into(), *radius),
            Shape::Cuboid { half_extents } => half_extents
                .iter()
                .enumerate()
                .try_for_each(|(k, h)| pos(format!("half_extents[{k}]"), *h)),
            Shape::Cylinder {
                radius,
                half_height,
            }
            | Shape::Capsule {
                radius,
                half_height,
            } => {
                pos("radius".into(), *radius)?;
                pos("half_height".into(), *half_height)
            }
            Shape::Convex { points } => {
                if points.len() < 4 {
                    return Err(ShapeError::TooFewPoints(points.len()));
                }
                for (k, p) in points.iter().enumerate() {
                    if let Some(j) = p.iter().position(|v| !v.is_finite()) {
                        return Err(ShapeError::NotFinite {
                            field: format!("points[{k}][{j}]"),
                            value: p[j],
                        });
                    }
                }
                if !spans_volume(points) || hull(points).is_none() {
                    return Err(ShapeError::Flat);
                }
                Ok(())
            }
        }
    }

    /// Is the shape round about its own z axis (a ball, an upright cylinder or capsule)? Then
    /// a turn about that axis changes nothing anyone could see or hit: a hand may twist about
    /// a held bottle without the bottle's pose changing.
    pub fn is_round(&self) -> bool {
        matches!(
            self,
            Shape::Sphere { .. } | Shape::Cylinder { .. } | Shape::Capsule { .. }
        )
    }

    /// Radius of a sphere about the shape's origin that contains it.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Sphere { radius } => *radius,
            Shape::Cuboid { half_extents: h } => (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt(),
            Shape::Cylinder {
                radius,
                half_height,
            } => (radius * radius + half_height * half_height).sqrt(),
            Shape::Capsule {
                radius,
                half_height,
            } => radius + half_height,
            Shape::Convex { points } => points
                .iter()
                .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
                .fold(0.0, f64::max),
        }
    }

    /// A triangle mesh of the shape's surface in its own frame, for pictures: vertices and
    /// triangles (indices into them). Round shapes are cut into `segments` around their axis.
    /// A convex shape whose points are degenerate has no mesh.
    pub fn to_trimesh(&self, segments: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let n = segments.max(3);
        let (points, triangles) = match self {
            Shape::Sphere { radius } => Ball::new(*radius).to_trimesh(n, n / 2),
            Shape::Cuboid { half_extents: h } => {
                Cuboid::new(PVec3::new(h[0], h[1], h[2])).to_trimesh()
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => Cylinder::new(*half_height, *radius).to_trimesh(n),
            Shape::Capsule {
                radius,
                half_height,
            } => Capsule::new_y(*half_height, *radius).to_trimesh(n, n / 2),
            Shape::Convex { points } => {
                if self.check().is_err() {
                    return (Vec::new(), Vec::new());
                }
                let pts: Vec<PVec3> = points
                    .iter()
                    .map(|p| PVec3::new(p[0], p[1], p[2]))
                    .collect();
                parry3d_f64::transformation::convex_hull(&pts)
            }
        };
        // parry's round shapes stand along y; the project's along z.
        let y_up = matches!(self, Shape::Cylinder { .. } | Shape::Capsule { .. });
        let points = points
            .iter()
            .map(|p| {
                if y_up {
                    [p.x, -p.z, p.y]
                } else {
                    [p.x, p.y, p.z]
                }
            })
            .collect();
        (points, triangles)
    }

    /// The parry shape and the rotation that makes parry's y-axis shapes stand along z.
    pub(crate) fn to_parry(&self) -> Result<(SharedShape, Pose3), ShapeError> {
        self.check()?;
        let y_to_z = Pose3::from_rotation(Rot3::from_rotation_x(std::f64::consts::FRAC_PI_2));
        Ok(match self {
            Shape::Sphere { radius } => (SharedShape::new(Ball::new(*radius)), Pose3::IDENTITY),
            Shape::Cuboid { half_extents: h } => (
                SharedShape::new(Cuboid::new(PVec3::new(h[0], h[1], h[2]))),
                Pose3::IDENTITY,
            ),
            Shape::Cylinder {
                radius,
                half_height,
            } => (
                SharedShape::new(Cylinder::new(*half_height, *radius)),
                y_to_z,
            ),
            Shape::Capsule {
                radius,
                half_height,
            } => (
                SharedShape::new(Capsule::new_y(*half_height, *radius)),
                y_to_z,
            ),
            Shape::Convex { points } => (
                SharedShape::new(hull(points).ok_or(ShapeError::Flat)?),
                Pose3::IDENTITY,
            ),
        })
    }
}

/// Do `points` span a volume: is some point off the plane of the three that spread most?
/// (parry builds a flat hull of points on a plane without complaint.)
fn spans_volume(points: &[[f64; 3]]) -> bool {
    use nalgebra::Vector3;
    let v: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p)).collect();
    let farthest = |key: &dyn Fn(&Vector3<f64>) -> f64| {
        v.iter().copied().max_by(|a, b| key(a).total_cmp(&key(b)))
    };
    let o = v[0];
    let Some(a) = farthest(&|p| (p - o).norm_squared()) else {
        return false;
    };
    let axis = a - o;
    let Some(b) = farthest(&|p| (p - o).cross(&axis).norm_squared()) else {
        return false;
    };
    let normal = axis.cross(&(b - o));
    let scale = axis.norm();
    if normal.norm() <= 1e-12 * scale * scale {
        return false;
    }
    let n = normal.normalize();
    v.iter().any(|p| (p - o).dot(&n).abs() > 1e-9 * scale)
}

/// parry's convex hull of `points`, `None` when parry cannot make one.
fn hull(points: &[[f64; 3]]) -> Option<ConvexPolyhedron> {
    let pts: Vec<PVec3> = points
        .iter()
        .map(|p| PVec3::new(p[0], p[1], p[2]))
        .collect();
    ConvexPolyhedron::from_convex_hull(&pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_cover_their_shapes_and_no_more() {
        let shapes = [
            Shape::Sphere { radius: 0.3 },
            Shape::Cuboid {
                half_extents: [0.1, 0.2, 0.3],
            },
            Shape::Cylinder {
                radius: 0.1,
                half_height: 0.4,
            },
            Shape::Capsule {
                radius: 0.1,
                half_height: 0.4,
            },
            Shape::Convex {
                points: vec![
                    [0.0, 0.0, 0.0],
                    [0.2, 0.0, 0.0],
                    [0.0, 0.2, 0.0],
                    [0.0, 0.0, 0.2],
                    [0.05, 0.05, 0.05],
                ],
            },
        ];
        for shape in &shapes {
            let (points, triangles) = shape.to_trimesh(16);
            assert!(!triangles.is_empty(), "{shape:?}");
            assert!(
                triangles
                    .iter()
                    .flatten()
                    .all(|&i| (i as usize) < points.len())
            );
            let r = shape.bounding_radius();
            assert!(
                points
                    .iter()
                    .all(|p| p[0].hypot(p[1]).hypot(p[2]) <= r + 1e-9)
            );
            // Round shapes stand along z, as their collision shapes do.
            let top = points.iter().map(|p| p[2]).fold(f64::MIN, f64::max);
            match shape {
                Shape::Cylinder { half_height, .. } => assert!((top - half_height).abs() < 1e-9),
                Shape::Capsule {
                    half_height,
                    radius,
                } => assert!((top - half_height - radius).abs() < 1e-9),
                _ => {}
            }
        }
        // The convex hull drops the inner point.
        let (points, _) = shapes[4].to_trimesh(16);
        assert_eq!(points.len(), 4);
        let flat = Shape::Convex {
            points: vec![[0.0; 3]; 3],
        };
        assert!(flat.to_trimesh(8).1.is_empty());
    }

    #[test]
    fn check_names_the_field_at_fault() {
        let err = |s: Shape| s.check().unwrap_err();
        let e = err(Shape::Cuboid {
            half_extents: [0.1, -0.2, 0.3],
        });
        assert_eq!(e.field(), "half_extents[1]");
        assert_eq!(
            e.to_string(),
            "`half_extents[1]` must be a finite number > 0, not -0.2"
        );
        let e = err(Shape::Capsule {
            radius: 0.1,
            half_height: f64::NAN,
        });
        assert_eq!(e.field(), "half_height");
        assert_eq!(err(Shape::Sphere { radius: 0.0 }).field(), "radius");
        let mut points = vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        assert_eq!(
            err(Shape::Convex {
                points: points.clone()
            }),
            ShapeError::TooFewPoints(3)
        );
        // Four points on the plane z = 0 enclose nothing.
        points.push([1.0, 1.0, 0.0]);
        assert_eq!(
            err(Shape::Convex {
                points: points.clone()
            }),
            ShapeError::Flat
        );
        points.push([0.0, 0.0, f64::INFINITY]);
        assert_eq!(
            err(Shape::Convex {
                points: points.clone()
            })
            .field(),
            "points[4][2]"
        );
        points[4][2] = 1.0;
        assert_eq!(Shape::Convex { points }.check(), Ok(()));
        // What `check` refuses, parry is never asked to build.
        assert!(Shape::Sphere { radius: -1.0 }.to_parry().is_err());
    }
}
