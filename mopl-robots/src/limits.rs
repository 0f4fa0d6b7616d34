//! The limits of the robot files read here (URDFs and collision meshes): how large a file may
//! be and how deep a URDF's elements may nest, checked before any parser recurses into the
//! text or allocates for what a header claims.

use std::io::Read;
use std::path::Path;

/// Largest URDF file (bytes): robot descriptions are tens of kB.
pub const MAX_URDF_BYTES: u64 = 16 << 20;
/// Deepest nesting of URDF elements (a URDF needs about 6 levels).
pub const MAX_URDF_DEPTH: usize = 64;
/// Largest collision mesh file (bytes).
pub const MAX_MESH_BYTES: u64 = 256 << 20;

/// The bytes of `path`, refused when there are more than `limit` (read no further than that);
/// the error says why, without the path, which the caller names.
pub fn read_bounded(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > limit {
        return Err(format!(
            "the {what} is larger than the {limit} bytes a {what} may have"
        ));
    }
    Ok(bytes)
}

/// The first byte offset where the elements of XML `text` nest deeper than `limit`
/// (comments, CDATA, declarations and processing instructions skipped; quoted attribute values
/// may hold `>`).
pub fn xml_too_deep(text: &str, limit: usize) -> Option<usize> {
    let s = text.as_bytes();
    let (mut i, mut depth) = (0, 0usize);
    let skip_to = |from: usize, end: &[u8]| {
        s[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(s.len(), |p| from + p + end.len())
    };
    while i < s.len() {
        if s[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &s[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // A start tag: to its `>` outside quotes; `/>` closes it at once.
            let start = i;
            let mut quote = None;
            i += 1;
            while i < s.len() {
                match (quote, s[i]) {
                    (None, b'"' | b'\'') => quote = Some(s[i]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                i += 1;
            }
            let empty = i > start + 1 && s[i - 1] == b'/';
            i += 1;
            if !empty {
                depth += 1;
                if depth > limit {
                    return Some(start);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_nesting_is_counted_outside_comments_and_quotes() {
        let urdf = r#"<?xml version="1.0"?><!-- <a><a><a> --><robot name="r">
            <link name="a>b"><visual/><collision><geometry><box size="1 1 1"/></geometry></collision></link>
            <![CDATA[<a><a><a>]]></robot>"#;
        assert_eq!(xml_too_deep(urdf, 4), None);
        assert!(xml_too_deep(urdf, 3).is_some());
        let deep = format!(
            "<robot>{}{}</robot>",
            "<a>".repeat(200_000),
            "</a>".repeat(200_000)
        );
        assert_eq!(xml_too_deep(&deep, 64), Some(7 + 63 * 3));
    }

    #[test]
    fn a_file_over_its_limit_is_refused_unread() {
        let dir = std::env::temp_dir().join(format!("mopl-robot-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.stl");
        let f = std::fs::File::create(&path).unwrap();
        // Sparse: no disk is written for the hole.
        f.set_len(MAX_MESH_BYTES + 1).unwrap();
        drop(f);
        let e = read_bounded(&path, MAX_MESH_BYTES, "mesh file").unwrap_err();
        assert!(
            e == "the mesh file is larger than the 268435456 bytes a mesh file may have",
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
