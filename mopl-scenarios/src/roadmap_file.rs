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
const VERSION: u32 = 3;

#[derive(Serialize)]
struct Out<'a> {
    format: &'a str,
    version: u32,
    roadmap: &'a Roadmap,
}

/// The envelope's head: read alone only when the whole does not parse, so that a file of
/// another format or version is named as such rather than as a missing field.
#[derive(Deserialize)]
struct Head {
    format: String,
    version: u32,
}

#[derive(Deserialize)]
struct In {
    format: String,
    version: u32,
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
    let text = crate::limits::read_text(path, crate::limits::MAX_ROADMAP_BYTES, "roadmap file")
        .map_err(|e| match e {
            Ok(limit) => limit.to_string(),
            Err(e) => format!("{}: cannot read the roadmap: {e}", path.display()),
        })?;
    let at = |e: serde_json::Error| {
        format!(
            "{}:{}:{}: not a roadmap file: {e}",
            path.display(),
            e.line(),
            e.column()
        )
    };
    let check = |format: &str, version: u32| {
        if format != FORMAT {
            return Err(format!(
                "{}: `format` is `{format}`, not `{FORMAT}`: not a roadmap file",
                path.display(),
            ));
        }
        if version != VERSION {
            return Err(format!(
                "{}: roadmap file version {version}; this mopl reads version {VERSION} (build the roadmap again)",
                path.display(),
            ));
        }
        Ok(())
    };
    // One parse of the whole (the files run to tens of MB); the head again only to explain a
    // failure.
    match serde_json::from_str::<In>(&text) {
        Ok(full) => {
            check(&full.format, full.version)?;
            Ok(full.roadmap)
        }
        Err(e) => {
            if let Ok(head) = serde_json::from_str::<Head>(&text) {
                check(&head.format, head.version)?;
            }
            Err(at(e))
        }
    }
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

    #[test]
    fn a_file_that_is_not_this_roadmap_format_says_what_it_is() {
        let dir = std::env::temp_dir();
        let case = |name: &str, text: &str| {
            let path = dir.join(format!("mopl-roadmap-{}-{name}.json", std::process::id()));
            std::fs::write(&path, text).expect("written");
            let e = read_roadmap(&path).expect_err("refused");
            let _ = std::fs::remove_file(&path);
            assert!(e.starts_with(&path.display().to_string()), "{e}");
            e
        };
        let e = case(
            "old",
            r#"{"format": "mopl-rmr-roadmap", "version": 2, "roadmap": {}}"#,
        );
        assert!(
            e.contains("version 2") && e.contains("build the roadmap again"),
            "{e}"
        );
        let e = case(
            "other",
            r#"{"format": "mopl-plan/1", "version": 2, "roadmap": 3}"#,
        );
        assert!(e.contains("`format` is `mopl-plan/1`"), "{e}");
        // This format and version, a broken roadmap: the line and column of the fault.
        let e = case(
            "broken",
            "{\"format\": \"mopl-rmr-roadmap\", \"version\": 3,\n \"roadmap\": {\"seed\": \"x\"}}",
        );
        assert!(e.contains(":2:") && e.contains("not a roadmap file"), "{e}");
        let e = read_roadmap(&dir.join("mopl-no-such-roadmap.json")).expect_err("missing");
        assert!(e.contains("cannot read the roadmap"), "{e}");
    }
}
