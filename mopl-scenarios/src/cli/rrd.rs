//! `--rrd`: a plan recorded for the Rerun viewer (cargo feature `rerun`, off by default): the
//! player's scene, each mesh logged once as static data, then on a `plan` timeline the moving
//! bodies' transforms frame by frame, the tool's path as one line strip per segment (blue in
//! transits, red where an object moves) and the current segment as a text log entry.

use std::path::Path;

use rerun::{
    LineStrips3D, Mesh3D, Quaternion, RecordingStreamBuilder, Rgba32, TextLog, Transform3D,
};

use super::player::Data;

/// A CSS colour `#rrggbb` as Rerun's.
fn colour(hex: &str) -> Rgba32 {
    let n = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap_or(0x808080);
    Rgba32::from_unmultiplied_rgba((n >> 16) as u8, (n >> 8) as u8, n as u8, 255)
}

fn transform(p: &[f64]) -> Transform3D {
    let f = |i: usize| p[i] as f32;
    Transform3D::from_translation_rotation(
        [f(0), f(1), f(2)],
        Quaternion::from_xyzw([f(3), f(4), f(5), f(6)]),
    )
}

/// An entity path part from a body's name: letters, digits and `_` only.
fn part(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

/// Writes `scene` to `path` as a Rerun recording.
pub fn record(scene: &Data, path: &Path) -> Result<(), String> {
    let failed = |e: &dyn std::fmt::Display| format!("{}: cannot record: {e}", path.display());
    let rec = RecordingStreamBuilder::new("mopl")
        .save(path)
        .map_err(|e| failed(&e))?;
    let entity = |i: usize| {
        let b = &scene.bodies[i];
        format!("world/{}/{i}_{}", b.kind, part(&b.name))
    };
    for (i, b) in scene.bodies.iter().enumerate() {
        let m = &scene.meshes[b.mesh];
        let positions: Vec<[f32; 3]> =
            m.v.chunks_exact(3)
                .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32])
                .collect();
        let triangles: Vec<[u32; 3]> = m.f.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let mesh = Mesh3D::new(positions)
            .with_triangle_indices(triangles)
            .with_albedo_factor(colour(b.color));
        rec.log_static(entity(i), &mesh).map_err(|e| failed(&e))?;
        if let Some(pose) = &b.pose {
            rec.log_static(entity(i), &transform(pose))
                .map_err(|e| failed(&e))?;
        }
    }
    let f = &scene.frames;
    let mut strips = Vec::new();
    let mut colours = Vec::new();
    for (k, info) in scene.segments.iter().enumerate() {
        let strip: Vec<[f32; 3]> = (0..f.t.len())
            .filter(|&i| f.segment[i] == k || f.segment.get(i + 1) == Some(&k))
            .map(|i| {
                [
                    f.tool[3 * i] as f32,
                    f.tool[3 * i + 1] as f32,
                    f.tool[3 * i + 2] as f32,
                ]
            })
            .collect();
        strips.push(strip);
        colours.push(colour(if info.kind == "transit" {
            "#1f5fd6"
        } else {
            "#d62728"
        }));
    }
    rec.log_static(
        "world/tool_path",
        &LineStrips3D::new(strips).with_colors(colours),
    )
    .map_err(|e| failed(&e))?;
    let tracked: Vec<usize> = (0..scene.bodies.len())
        .filter(|&i| scene.bodies[i].track.is_some())
        .collect();
    for i in 0..f.t.len() {
        rec.set_duration_secs("plan", f.t[i]);
        for &b in &tracked {
            let at = (i * scene.tracks + scene.bodies[b].track.unwrap_or(0)) * 7;
            rec.log(entity(b), &transform(&f.poses[at..at + 7]))
                .map_err(|e| failed(&e))?;
        }
        if i == 0 || f.segment[i] != f.segment[i - 1] {
            if let Some(info) = scene.segments.get(f.segment[i]) {
                let text = format!(
                    "segment {} of {}: {} ({}, {})",
                    f.segment[i] + 1,
                    scene.segments.len(),
                    info.kind,
                    info.primitive,
                    info.contact
                );
                rec.log("segment", &TextLog::new(text))
                    .map_err(|e| failed(&e))?;
            }
        }
    }
    rec.flush_blocking();
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::{Registry, load};

    use super::*;

    #[test]
    fn a_plan_is_recorded_to_a_rerun_file() {
        let built = load("mobile_blocked")
            .and_then(|s| s.build(&Registry::with_defaults()))
            .expect("a bundled scenario");
        let scene = super::super::player::scene(&built.problem, None, "t");
        let dir = std::env::temp_dir().join(format!("mopl-rrd-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a directory");
        let path = dir.join("scene.rrd");
        record(&scene, &path).expect("recorded");
        let bytes = std::fs::read(&path).expect("the file");
        // Rerun's files start with their magic bytes, "RRF2".
        assert!(
            bytes.starts_with(b"RRF2"),
            "{:?}",
            &bytes[..bytes.len().min(8)]
        );
        assert!(bytes.len() > 1000);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
