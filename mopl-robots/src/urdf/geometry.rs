//! A URDF link's collision geometry as shapes: boxes, cylinders, capsules and spheres as they
//! are, meshes found through the package map and turned into convex hulls or pieces; a mesh
//! error names the link, the URDF line and the file.

use mopl_core::Shape;
use mopl_core::robot::Link;

use super::{Sources, positive, urdf_iso};
use crate::RobotError;
use crate::mesh;
use crate::packages::find_mesh;

/// One URDF link with its collision shapes.
pub(super) fn link(text: &str, ul: &urdf_rs::Link, sources: &Sources) -> Result<Link, RobotError> {
    let mut shapes = Vec::with_capacity(ul.collision.len());
    for c in &ul.collision {
        let at = urdf_iso(&c.origin);
        for shape in shapes_of(text, &ul.name, &c.geometry, sources)? {
            shapes.push((at, shape));
        }
    }
    Ok(Link {
        name: ul.name.clone(),
        shapes,
    })
}

/// The 1-based line of `text` on which the attribute value `value` first appears (a mesh's
/// file name, for messages); `None` when it is written with escapes the text search misses.
fn line_of(text: &str, value: &str) -> Option<usize> {
    let at = text
        .find(&format!("\"{value}\""))
        .or_else(|| text.find(&format!("'{value}'")))?;
    Some(1 + text[..at].bytes().filter(|&b| b == b'\n').count())
}

/// The collision shapes of one URDF geometry: one, or a mesh's convex pieces.
fn shapes_of(
    text: &str,
    link: &str,
    g: &urdf_rs::Geometry,
    sources: &Sources,
) -> Result<Vec<Shape>, RobotError> {
    let f = |what: &str| format!("link `{link}`: {what}");
    Ok(vec![match g {
        urdf_rs::Geometry::Box { size } => Shape::Cuboid {
            half_extents: [
                0.5 * positive(f("box size x"), size.0[0])?,
                0.5 * positive(f("box size y"), size.0[1])?,
                0.5 * positive(f("box size z"), size.0[2])?,
            ],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: positive(f("cylinder radius"), *radius)?,
            half_height: 0.5 * positive(f("cylinder length"), *length)?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: positive(f("capsule radius"), *radius)?,
            half_height: 0.5 * positive(f("capsule length"), *length)?,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere {
            radius: positive(f("sphere radius"), *radius)?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            let line = line_of(text, filename);
            let path =
                find_mesh(filename, sources.urdf_dir, sources.packages).map_err(|searched| {
                    RobotError::MeshNotFound {
                        link: link.into(),
                        uri: filename.clone(),
                        line,
                        searched,
                    }
                })?;
            let m = mesh::load(&path, scale).map_err(|reason| RobotError::Mesh {
                link: link.into(),
                file: filename.clone(),
                line,
                reason,
            })?;
            return Ok(mesh::convex_pieces(&m, sources.meshes)
                .into_iter()
                .map(|points| Shape::Convex { points })
                .collect());
        }
    }])
}
