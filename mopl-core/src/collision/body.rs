//! The bodies of the collision world and the tests between two of them: bounding spheres
//! first, then a box's exact distance to the other's sphere, then parry's exact answer.
//!
//! parry 0.31 speaks glam types; the conversion from nalgebra happens once per body pose here.

use std::ops::ControlFlow;

use parry3d_f64::math::{Pose3, Rot3, Vec3 as PVec3};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use super::BodyId;
use crate::shape::{Shape, ShapeError};
use crate::{Iso3, Point3};

/// One shape placed in a body's frame.
#[derive(Clone)]
pub(super) struct Part {
    pub(super) shape: SharedShape,
    /// Pose of the shape in the body frame (including the y→z fix).
    pub(super) local: Iso3,
    /// Parry's own correction, applied after `local`.
    pub(super) fix: Pose3,
    /// Centre of the bounding sphere in the body frame.
    pub(super) centre: Point3,
    pub(super) radius: f64,
    /// Half extents of a box, whose distance to a point is cheap and much tighter than its
    /// bounding sphere (a table top's sphere covers half the workspace).
    pub(super) half: Option<crate::Vec3>,
}

impl Part {
    pub(super) fn new(local: Iso3, shape: &Shape) -> Result<Part, ShapeError> {
        let (parry, fix) = shape.to_parry()?;
        Ok(Part {
            shape: parry,
            centre: local * Point3::origin(),
            local,
            fix,
            radius: shape.bounding_radius(),
            half: match shape {
                Shape::Cuboid { half_extents: h } => Some(crate::Vec3::new(h[0], h[1], h[2])),
                _ => None,
            },
        })
    }
}

/// A lower bound of the distance between two parts, each at its body's world pose, or `None`
/// when the bound is already at least `limit`: their bounding spheres first, then, for a box,
/// its exact distance to the other's bounding sphere (a table top's sphere covers half the
/// workspace, its box does not).
#[inline]
#[allow(clippy::too_many_arguments)]
pub(super) fn parts_gap(
    a: &Part,
    ca: &Point3,
    a_body: &Iso3,
    b: &Part,
    cb: &Point3,
    b_body: &Iso3,
    limit: f64,
) -> Option<f64> {
    let r = a.radius + b.radius;
    let d2 = (ca - cb).norm_squared();
    // Spheres farther apart than `limit`: no square root needed.
    if limit.is_finite() && d2 > (r + limit.max(0.0)).powi(2) {
        return None;
    }
    let mut gap = d2.sqrt() - r;
    if let Some(h) = &b.half {
        gap = gap.max(box_distance(&(b_body * b.local), h, ca) - a.radius);
    }
    if let Some(h) = &a.half {
        gap = gap.max(box_distance(&(a_body * a.local), h, cb) - b.radius);
    }
    (gap < limit).then_some(gap)
}

/// Calls `f` with each pair of parts of two placed bodies and the parts' world centres (the
/// body's own centre for a one-part body, whose sphere is its part's).
#[inline]
pub(super) fn each_part_pair(
    a: &Placed,
    b: &Placed,
    mut f: impl FnMut(&Part, &Point3, &Part, &Point3) -> ControlFlow<()>,
) -> ControlFlow<()> {
    let centre = |p: &Placed, part: &Part| {
        if p.body.parts.len() == 1 {
            p.centre
        } else {
            p.pose * part.centre
        }
    };
    for x in &a.body.parts {
        let cx = centre(a, x);
        for y in &b.body.parts {
            f(x, &cx, y, &centre(b, y))?;
        }
    }
    ControlFlow::Continue(())
}

/// Distance from point `p` to the box of half extents `h` at `pose` (0 inside).
#[inline]
fn box_distance(pose: &Iso3, h: &crate::Vec3, p: &Point3) -> f64 {
    let l = pose.inverse_transform_point(p);
    crate::Vec3::new(
        (l.x.abs() - h.x).max(0.0),
        (l.y.abs() - h.y).max(0.0),
        (l.z.abs() - h.z).max(0.0),
    )
    .norm()
}

/// Do two parts, each at its body's world pose (world centres `ca`, `cb`), intersect? Cheap
/// bounds are tested before any pose is converted for parry.
pub(super) fn parts_hit(
    a: &Part,
    ca: &Point3,
    a_body: &Iso3,
    b: &Part,
    cb: &Point3,
    b_body: &Iso3,
) -> bool {
    // Touching counts as contact, so only a positive lower bound rules it out.
    if parts_gap(a, ca, a_body, b, cb, b_body, f64::MIN_POSITIVE).is_none() {
        return false;
    }
    let pa = to_pose(&(a_body * a.local)) * a.fix;
    let pb = to_pose(&(b_body * b.local)) * b.fix;
    // Unsupported pairs cannot occur with the shapes above; count them as contact to be safe.
    query::intersection_test(&pa, &*a.shape, &pb, &*b.shape).map_or(true, |i| i.intersecting)
}

/// The distance between two parts, each at its body's world pose (0 when they touch).
pub(super) fn parts_distance(a: &Part, a_body: &Iso3, b: &Part, b_body: &Iso3) -> f64 {
    let pa = to_pose(&(a_body * a.local)) * a.fix;
    let pb = to_pose(&(b_body * b.local)) * b.fix;
    // Unsupported pairs cannot occur with the shapes above; report touching, as `parts_hit` does.
    query::distance(&pa, &*a.shape, &pb, &*b.shape).map_or(0.0, |d| d.distance)
}

pub(super) fn bodies_hit(a: &Placed, b: &Placed) -> bool {
    each_part_pair(a, b, |x, cx, y, cy| {
        if parts_hit(x, cx, &a.pose, y, cy, &b.pose) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .is_break()
}

/// A body at its world pose, with the world centre of its bounding sphere.
pub(super) struct Placed<'w> {
    pub(super) id: BodyId,
    pub(super) body: &'w Body,
    pub(super) pose: Iso3,
    pub(super) centre: Point3,
}

/// A named body with its parts.
#[derive(Clone)]
pub(super) struct Body {
    pub(super) name: String,
    pub(super) parts: Vec<Part>,
    /// Bounding sphere of all parts, in the body frame.
    pub(super) centre: Point3,
    pub(super) radius: f64,
}

impl Body {
    pub(super) fn new(name: String, parts: Vec<Part>) -> Body {
        let centre = match parts.as_slice() {
            [only] => only.centre,
            [] => Point3::origin(),
            many => Point3::from(
                many.iter().map(|p| p.centre.coords).sum::<crate::Vec3>() / many.len() as f64,
            ),
        };
        let radius = parts
            .iter()
            .map(|p| (p.centre - centre).norm() + p.radius)
            .fold(0.0, f64::max);
        Body {
            name,
            parts,
            centre,
            radius,
        }
    }
}

/// Converts a nalgebra isometry to parry's pose type.
pub(crate) fn to_pose(iso: &Iso3) -> Pose3 {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose3::from_parts(
        PVec3::new(t.x, t.y, t.z),
        Rot3::from_xyzw(q.i, q.j, q.k, q.w),
    )
}
