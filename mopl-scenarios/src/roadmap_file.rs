//! RMR* roadmap files: a built roadmap as JSON in a versioned envelope, written by
//! `mopl roadmap` and read back (bit for bit) for queries.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use mopl_planners::rmr::Roadmap;
use serde::{Deserialize, Serialize};

/// What the envelope's `format` says.
const FORMAT: &str = "mopl-rmr-roadmap";
/// The envelope's version this build reads and writes.
const VERSION: u32 = 2;

#[derive(Serialize)]
struct Out<'a> {
    format: &'a str,
    version: u32,
    roadmap: &'a Roadmap,
}

/// The envelope read in two steps, so that a file of another format or version is named as
/// such rather than as a missing field.
#[derive(Deserialize)]
struct Head {
    format: String,
    version: u32,
}

#[derive(Deserialize)]
struct In {
    roadmap: Roadmap,
}

/// Writes `roadmap` to `path`.
pub fn write_roadmap(roadmap: &Roadmap, path: &Path) -> Result<(), String> {
    let fail =
        |e: &dyn std::fmt::Display| format!("{}: cannot write the roadmap: {e}", path.display());
    let file = File::create(path).map_err(|e| fail(&e))?;
    let mut w = BufWriter::new(file);
    serde_json::to_writer(
        &mut w,
        &Out {
            format: FORMAT,
            version: VERSION,
            roadmap,
        },
    )
    .map_err(|e| fail(&e))?;
    w.flush().map_err(|e| fail(&e))
}

/// Reads the roadmap in `path`; errors name the file, and the line and column where the
/// content is at fault.
pub fn read_roadmap(path: &Path) -> Result<Roadmap, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read the roadmap: {e}", path.display()))?;
    let at = |e: serde_json::Error| {
        format!(
            "{}:{}:{}: not a roadmap file: {e}",
            path.display(),
            e.line(),
            e.column()
        )
    };
    let head: Head = serde_json::from_str(&text).map_err(at)?;
    if head.format != FORMAT {
        return Err(format!(
            "{}: `format` is `{}`, not `{FORMAT}`: not a roadmap file",
            path.display(),
            head.format
        ));
    }
    if head.version != VERSION {
        return Err(format!(
            "{}: roadmap file version {}; this mopl reads version {VERSION} (build the roadmap again)",
            path.display(),
            head.version
        ));
    }
    let full: In = serde_json::from_str(&text).map_err(at)?;
    Ok(full.roadmap)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mopl_planners::RmrStar;

    #[test]
    fn a_roadmap_reads_back_bit_for_bit() {
        let text = crate::bundled::get("rmr_cube_1")
            .expect("bundled")
            .replace("n: 25,", "n: 1,");
        let built = crate::load_str(&text, "rmr_cube_1.ron", None)
            .and_then(|s| s.build(&crate::Registry::with_defaults()))
            .expect("builds");
        let rmr = RmrStar::new(
            "rmr_star",
            mopl_planners::RmrStarParams {
                n: 1,
                placements: vec!["upper".into(), "box".into()],
                ..Default::default()
            },
        )
        .expect("valid");
        let roadmap = rmr.build_roadmap(&built.problem, 3).expect("a roadmap");
        assert!(!roadmap.transitions.is_empty() && !roadmap.scene.is_empty());
        let path = std::env::temp_dir().join(format!("mopl-roadmap-{}.json", std::process::id()));
        write_roadmap(&roadmap, &path).expect("written");
        let back = read_roadmap(&path).expect("read");
        let _ = std::fs::remove_file(&path);
        assert_eq!(back, roadmap);
        // Floats exactly: PartialEq would let -0.0 pass for 0.0.
        let bits =
            |r: &Roadmap| -> Vec<u64> { r.nodes.iter().flatten().map(|v| v.to_bits()).collect() };
        assert_eq!(bits(&back), bits(&roadmap));
    }
}
