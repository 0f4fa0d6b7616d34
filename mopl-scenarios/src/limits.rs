//! The limits of every file this crate reads (scenarios, plan files, roadmaps, benchmark
//! reports): how large a file and how deep its nesting may be, so that no input can exhaust
//! memory or the stack. Over a limit is an error naming the file and the limit.

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest scenario file (bytes): scenarios are a few kB.
pub const MAX_SCENARIO_BYTES: u64 = 16 << 20;
/// Deepest nesting of brackets in a scenario (a scenario needs about 10 levels).
pub const MAX_SCENARIO_DEPTH: usize = 64;
/// Largest plan file (bytes): plans of real tasks are a few MB.
pub const MAX_PLAN_BYTES: u64 = 256 << 20;
/// Largest roadmap file (bytes): the largest bundled task's roadmap is tens of MB.
pub const MAX_ROADMAP_BYTES: u64 = 1 << 30;
/// Largest `mopl bench --json` report (bytes).
pub const MAX_REPORT_BYTES: u64 = 64 << 20;

/// A file or text over a limit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LimitError {
    /// More bytes than the limit.
    TooLarge {
        /// The file.
        path: PathBuf,
        /// What it holds.
        what: &'static str,
        /// The limit (bytes).
        limit: u64,
    },
    /// Nested deeper than the limit, at a byte offset.
    TooDeep {
        /// The limit (levels).
        limit: usize,
        /// Where the limit is passed.
        offset: usize,
    },
}

impl fmt::Display for LimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LimitError::TooLarge { path, what, limit } => write!(
                f,
                "{}: the {what} is larger than the {limit} bytes a {what} may have",
                path.display()
            ),
            LimitError::TooDeep { limit, .. } => {
                write!(f, "nested deeper than the {limit} levels a file may nest")
            }
        }
    }
}

/// The text of `path`, refused when it has more than `limit` bytes (read no further than
/// that); `Err(Ok(..))` over the limit, `Err(Err(..))` when it cannot be read.
pub fn read_text(
    path: &Path,
    limit: u64,
    what: &'static str,
) -> Result<String, Result<LimitError, std::io::Error>> {
    let file = std::fs::File::open(path).map_err(Err)?;
    let mut text = String::new();
    file.take(limit + 1)
        .read_to_string(&mut text)
        .map_err(Err)?;
    if text.len() as u64 > limit {
        return Err(Ok(LimitError::TooLarge {
            path: path.to_path_buf(),
            what,
            limit,
        }));
    }
    Ok(text)
}

/// The first byte offset where brackets of RON `text` nest deeper than `limit`, strings, chars
/// and comments skipped: checked before any parser recurses into the text.
pub fn ron_too_deep(text: &str, limit: usize) -> Option<usize> {
    let s = text.as_bytes();
    let (mut i, mut depth) = (0, 0usize);
    while i < s.len() {
        match s[i] {
            b'/' if s.get(i + 1) == Some(&b'/') => {
                while i < s.len() && s[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if s.get(i + 1) == Some(&b'*') => {
                // Block comments nest in RON.
                let mut level = 0;
                while i < s.len() {
                    if s[i..].starts_with(b"/*") {
                        level += 1;
                        i += 2;
                    } else if s[i..].starts_with(b"*/") {
                        level -= 1;
                        i += 2;
                        if level == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            }
            q @ (b'"' | b'\'') => {
                i += 1;
                while i < s.len() && s[i] != q {
                    i += if s[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            b'r' if raw_string_hashes(&s[i + 1..]).is_some() => {
                let hashes = raw_string_hashes(&s[i + 1..]).unwrap_or(0);
                i += hashes + 2;
                let mut close = vec![b'"'];
                close.extend(std::iter::repeat_n(b'#', hashes));
                while i < s.len() && !s[i..].starts_with(&close) {
                    i += 1;
                }
                i += close.len();
            }
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > limit {
                    return Some(i);
                }
                i += 1;
            }
            b')' | b']' | b'}' => {
                depth = depth.saturating_sub(1);
                i += 1;
            }
            _ => i += 1,
        }
    }
    None
}

/// After an `r`: the hashes of a raw string's opening (`r"`, `r#"`), if it is one.
fn raw_string_hashes(rest: &[u8]) -> Option<usize> {
    let hashes = rest.iter().take_while(|c| **c == b'#').count();
    (rest.get(hashes) == Some(&b'"')).then_some(hashes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_outside_strings_and_comments() {
        assert_eq!(ron_too_deep("(a: [1, (2)])", 3), None);
        assert_eq!(ron_too_deep("(a: [1, (2)])", 2), Some(8));
        let quiet = "(s: \"((((\", c: '(', r: r#\"[[[\"#, // (((\n /* ((( /* ((( */ */ x: ())";
        assert_eq!(ron_too_deep(quiet, 2), None);
        let deep = format!("{}{}", "(".repeat(200_000), ")".repeat(200_000));
        assert_eq!(ron_too_deep(&deep, 64), Some(64));
    }

    #[test]
    fn a_file_over_its_limit_is_refused_unread() {
        let dir = std::env::temp_dir().join(format!("mopl-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.ron");
        std::fs::write(&path, "x".repeat(100)).unwrap();
        assert_eq!(read_text(&path, 100, "scenario").unwrap().len(), 100);
        let e = read_text(&path, 99, "scenario").unwrap_err().unwrap();
        assert!(
            e.to_string()
                .ends_with("the scenario is larger than the 99 bytes a scenario may have"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
