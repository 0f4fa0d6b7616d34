//! Collision meshes of URDF links: STL and OBJ files read into triangle meshes, then turned into
//! one convex hull, or into convex pieces by parry's V-HACD when one hull would be too coarse.

use std::path::Path;

use parry3d_f64::math::Vector as PVec3;
use parry3d_f64::transformation::convex_hull;
use parry3d_f64::transformation::vhacd::{VHACD, VHACDParameters};
use serde::Deserialize;

/// How meshes become convex collision shapes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshParams {
    /// A mesh is split into convex pieces when its convex hull is too coarse: when the part of
    /// the hull's volume that the mesh does not fill exceeds this fraction (0–1). A hand with
    /// open fingers has a hull far larger than itself, and a hull would collide where the hand
    /// does not. The default (1) never splits.
    pub decompose_above: f64,
    /// Most convex pieces per mesh.
    pub max_pieces: u32,
    /// Voxels along the longest side of the mesh for the decomposition; finer is slower and
    /// follows the shape more closely.
    pub voxels: u32,
}

impl Default for MeshParams {
    fn default() -> Self {
        MeshParams {
            decompose_above: 1.0,
            max_pieces: 16,
            voxels: 64,
        }
    }
}

impl MeshParams {
    /// Checks the ranges of the values.
    pub fn check(&self) -> Result<(), String> {
        if !(0.0..=1.0).contains(&self.decompose_above) {
            return Err(format!(
                "meshes.decompose_above must be a fraction in [0, 1], got {}",
                self.decompose_above
            ));
        }
        if self.max_pieces == 0 || self.voxels < 8 {
            return Err(format!(
                "meshes.max_pieces must be at least 1 and meshes.voxels at least 8, got {} and {}",
                self.max_pieces, self.voxels
            ));
        }
        Ok(())
    }
}

/// A triangle mesh: vertices and triangles as vertex indices.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub points: Vec<[f64; 3]>,
    /// Triangles, counter-clockwise seen from outside for a closed mesh.
    pub triangles: Vec<[u32; 3]>,
}

/// Reads the STL or OBJ mesh at `path`, scaled per axis; the error says what is wrong with the
/// file.
pub fn load(path: &Path, scale: [f64; 3]) -> Result<Mesh, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mut mesh = match ext.as_deref() {
        Some("stl") => read_stl(path)?,
        Some("obj") => read_obj(path)?,
        Some("dae") => {
            return Err(format!(
                "{}: COLLADA meshes (`.dae`) are not read; convert it to STL or OBJ \
                 (for example `assimp export FILE.dae FILE.obj`)",
                path.display()
            ));
        }
        other => {
            return Err(format!(
                "{}: unknown mesh format `{}` (STL and OBJ meshes are read)",
                path.display(),
                other.map_or(String::new(), |e| format!(".{e}"))
            ));
        }
    };
    for p in &mut mesh.points {
        for k in 0..3 {
            p[k] *= scale[k];
        }
    }
    if mesh.points.len() < 4 || mesh.points.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!(
            "{}: a convex hull needs at least 4 finite vertices, found {}",
            path.display(),
            mesh.points.len()
        ));
    }
    Ok(mesh)
}

fn read_stl(path: &Path) -> Result<Mesh, String> {
    let bytes = crate::limits::read_bounded(path, crate::limits::MAX_MESH_BYTES, "mesh file")
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let stl = stl_io::read_stl(&mut std::io::Cursor::new(bytes))
        .map_err(|e| format!("{}: not a readable STL file: {e}", path.display()))?;
    Ok(Mesh {
        points: stl
            .vertices
            .iter()
            .map(|v| [0, 1, 2].map(|k| f64::from(v.0[k])))
            .collect(),
        triangles: stl
            .faces
            .iter()
            .map(|f| f.vertices.map(|i| i as u32))
            .collect(),
    })
}

fn read_obj(path: &Path) -> Result<Mesh, String> {
    if !path.is_file() {
        return Err(format!("{}: no such file", path.display()));
    }
    let max = crate::limits::MAX_MESH_BYTES;
    if std::fs::metadata(path).is_ok_and(|m| m.len() > max) {
        return Err(format!(
            "{}: the mesh file is larger than the {max} bytes a mesh file may have",
            path.display()
        ));
    }
    // Materials do not matter for collision; a missing .mtl file is no error.
    let (models, _materials) = tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS)
        .map_err(|e| format!("{}: not a readable OBJ file: {e}", path.display()))?;
    let mut mesh = Mesh::default();
    for m in &models {
        let base = mesh.points.len() as u32;
        mesh.points.extend(
            m.mesh
                .positions
                .chunks_exact(3)
                .map(|p| [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])]),
        );
        for t in m.mesh.indices.chunks_exact(3) {
            if t.iter().any(|&i| i + base >= mesh.points.len() as u32) {
                return Err(format!(
                    "{}: a face refers to a vertex that does not exist",
                    path.display()
                ));
            }
            mesh.triangles.push([t[0] + base, t[1] + base, t[2] + base]);
        }
    }
    Ok(mesh)
}

/// Volume enclosed by a closed triangle mesh (the divergence theorem); meaningless, but
/// harmless, for an open one.
fn volume(points: &[PVec3], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| points[i as usize]);
            a.dot(b.cross(c)) / 6.0
        })
        .sum::<f64>()
        .abs()
}

/// The convex pieces of `mesh`: its hull, or V-HACD's pieces when the hull leaves more than
/// `p.decompose_above` of its volume empty. Each piece is a point set whose hull is taken.
pub fn convex_pieces(mesh: &Mesh, p: &MeshParams) -> Vec<Vec<[f64; 3]>> {
    let pts: Vec<PVec3> = mesh
        .points
        .iter()
        .map(|q| PVec3::new(q[0], q[1], q[2]))
        .collect();
    let whole = || vec![mesh.points.clone()];
    if p.decompose_above >= 1.0 || mesh.triangles.is_empty() {
        return whole();
    }
    let (hull_pts, hull_tris) = convex_hull(&pts);
    let hull = volume(&hull_pts, &hull_tris);
    let filled = volume(&pts, &mesh.triangles);
    if hull <= 0.0 || 1.0 - filled / hull <= p.decompose_above {
        return whole();
    }
    let params = VHACDParameters {
        resolution: p.voxels,
        max_convex_hulls: p.max_pieces,
        ..VHACDParameters::default()
    };
    let pieces: Vec<Vec<[f64; 3]>> = VHACD::decompose(&params, &pts, &mesh.triangles, false)
        .compute_convex_hulls(params.convex_hull_downsampling)
        .into_iter()
        .map(|(v, _)| v.iter().map(|q| [q.x, q.y, q.z]).collect::<Vec<_>>())
        .filter(|v: &Vec<[f64; 3]>| v.len() >= 4)
        .collect();
    if pieces.is_empty() { whole() } else { pieces }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// An L-shaped slab (0..2, 0..1, 0..1) ∪ (0..1, 1..2, 0..1) as a closed OBJ surface: volume
    /// 3, its hull's 3.5, so a seventh of the hull is empty.
    pub(crate) fn l_shape_obj() -> String {
        let v = [
            (0, 0, 0),
            (2, 0, 0),
            (2, 1, 0),
            (1, 1, 0),
            (1, 2, 0),
            (0, 2, 0),
        ];
        let mut s = String::new();
        for z in [0, 1] {
            for (x, y, _) in v {
                s += &format!("v {x} {y} {z}\n");
            }
        }
        // Bottom (seen from below) and top, as fans from vertex 1 / 7 of the L's outline.
        s += "f 1 4 3\nf 1 3 2\nf 1 6 5\nf 1 5 4\n";
        s += "f 7 8 9\nf 7 9 10\nf 7 10 11\nf 7 11 12\n";
        // Sides: each outline edge (i, i+1) as a quad.
        for i in 0..6 {
            let (a, b) = (i + 1, (i + 1) % 6 + 1);
            s += &format!("f {a} {b} {} {}\n", b + 6, a + 6);
        }
        s
    }

    fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("mopl-mesh-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn obj_is_read_and_scaled() {
        let path = temp_file("l.obj", &l_shape_obj());
        let mesh = load(&path, [0.5, 1.0, 2.0]).unwrap();
        assert_eq!(mesh.points.len(), 12);
        assert_eq!(mesh.triangles.len(), 20);
        let max = |k: usize| mesh.points.iter().map(|p| p[k]).fold(f64::MIN, f64::max);
        assert_eq!((max(0), max(1), max(2)), (1.0, 2.0, 2.0));
        let pts: Vec<PVec3> = mesh
            .points
            .iter()
            .map(|q| PVec3::new(q[0], q[1], q[2]))
            .collect();
        assert!((volume(&pts, &mesh.triangles) - 3.0).abs() < 1e-9);
    }

    #[test]
    fn a_coarse_hull_is_split_and_a_tight_one_kept() {
        let path = temp_file("split.obj", &l_shape_obj());
        let mesh = load(&path, [1.0; 3]).unwrap();
        // A seventh of the hull is empty: kept whole at 0.3, split at 0.1.
        let keep = MeshParams {
            decompose_above: 0.3,
            ..MeshParams::default()
        };
        assert_eq!(convex_pieces(&mesh, &keep).len(), 1);
        let split = MeshParams {
            decompose_above: 0.1,
            ..MeshParams::default()
        };
        let pieces = convex_pieces(&mesh, &split);
        assert!(pieces.len() >= 2, "{} pieces", pieces.len());
        // No piece reaches into the L's notch (x > 1.05 and y > 1.05).
        for piece in &pieces {
            for q in piece {
                assert!(!(q[0] > 1.05 && q[1] > 1.05), "{q:?} lies in the notch");
            }
        }
    }

    #[test]
    fn unknown_format_and_missing_file_are_errors() {
        let dae = temp_file("hand.dae", "<COLLADA/>");
        let e = load(&dae, [1.0; 3]).unwrap_err();
        assert!(e.contains("COLLADA meshes (`.dae`) are not read"), "{e}");
        let e = load(Path::new("no/such/mesh.obj"), [1.0; 3]).unwrap_err();
        assert!(e.contains("no such file"), "{e}");
    }
}
