//! ARCHITECTURE.md names crates, modules, files and types rather than linking them, so that it
//! stays readable as text; this keeps those names true: every type, `Type::item`, function
//! path and file it names in backticks exists, and so does the module each code-map entry
//! starts with.

use std::collections::BTreeSet;
use std::path::Path;

use mopl_tests::{files_under, repo_root};

/// The crates whose sources the map describes, and the examples it points at.
const SOURCES: [&str; 8] = [
    "mopl-core",
    "mopl-robots",
    "mopl-primitives",
    "mopl-planners",
    "mopl-scenarios",
    "tests",
    "examples",
    "fuzz",
];

/// Names of the standard library the map may use.
const STD: [&str; 9] = [
    "BTreeMap", "HashMap", "Err", "Ok", "Option", "Result", "Vec", "String", "Arc",
];

/// What the sources declare: type names (structs, enums, traits, type aliases, re-export
/// aliases), function and field names, and module names.
#[derive(Default)]
struct Declared {
    types: BTreeSet<String>,
    members: BTreeSet<String>,
    modules: BTreeSet<String>,
}

/// The identifier at the start of `s`.
fn ident(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

fn declared() -> Declared {
    let root = repo_root();
    let mut d = Declared::default();
    d.types.extend(STD.iter().map(|s| s.to_string()));
    for dir in SOURCES {
        for path in files_under(&root.join(dir)) {
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            // Every file is a module: `foo.rs` and `foo/mod.rs` are `foo`.
            let stem = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default();
            let module = if stem == "mod" {
                path.parent()
                    .and_then(Path::file_name)
                    .and_then(|s| s.to_str())
                    .unwrap_or_default()
            } else {
                stem
            };
            d.modules.insert(module.to_owned());
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
            for line in text.lines() {
                // A public field: `pub name: Type`.
                let field = line.trim_start().strip_prefix("pub ").map(ident);
                if let Some(f) = field.filter(|f| line.contains(&format!("{f}:"))) {
                    d.members.insert(f.to_owned());
                }
                let words: Vec<&str> = line.split_whitespace().collect();
                for (i, w) in words.iter().enumerate() {
                    let Some(next) = words.get(i + 1) else {
                        continue;
                    };
                    match *w {
                        "struct" | "enum" | "trait" | "type" | "union" => {
                            d.types.insert(ident(next).to_owned());
                        }
                        "fn" => {
                            d.members.insert(ident(next).to_owned());
                        }
                        "mod" => {
                            d.modules.insert(ident(next).to_owned());
                        }
                        // `use a::B as C;` declares C.
                        "as" => {
                            d.types.insert(ident(next).to_owned());
                        }
                        _ => {}
                    }
                }
            }
        }
    }
    d
}

/// The text between backticks, span by span (code blocks count as text, not spans).
fn spans(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_block = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if in_block {
            continue;
        }
        let mut parts = line.split('`');
        parts.next();
        while let (Some(inside), Some(_)) = (parts.next(), parts.next()) {
            out.push(inside.to_owned());
        }
        // An unclosed span at the end of a line is left alone.
    }
    out
}

fn is_type_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_uppercase())
        && s.chars().any(|c| c.is_ascii_lowercase())
        && s.chars().all(|c| c.is_ascii_alphanumeric())
}

fn is_ident(s: &str) -> bool {
    !s.is_empty()
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !s.starts_with(|c: char| c.is_ascii_digit())
}

/// What is wrong with one span, if anything.
fn check_span(span: &str, d: &Declared) -> Option<String> {
    let root = repo_root();
    // A call written with its arguments: its path alone.
    let span = span.split('(').next().unwrap_or(span).trim_end_matches('?');
    if span.contains('/') && !span.contains(' ') {
        // A file or folder; `NAME` stands for any name.
        if span.contains("NAME") || span.contains('*') {
            return None;
        }
        let path = span.split(':').next().unwrap_or(span);
        let looks_like_file = [".rs", ".ron", ".md", ".urdf", ".toml"]
            .iter()
            .any(|ext| path.ends_with(ext))
            || path.ends_with('/');
        if looks_like_file && !root.join(path).exists() {
            return Some(format!("the file `{path}` does not exist"));
        }
        return None;
    }
    if is_type_name(span) {
        return (!d.types.contains(span)).then(|| format!("no type `{span}` is declared"));
    }
    let segments: Vec<&str> = span.split("::").collect();
    if segments.len() > 1 && segments.iter().all(|s| is_ident(s)) {
        let last = segments[segments.len() - 1];
        for s in &segments[..segments.len() - 1] {
            if is_type_name(s) && !d.types.contains(*s) {
                return Some(format!("`{span}`: no type `{s}` is declared"));
            }
        }
        let known = if is_type_name(last) {
            d.types.contains(last)
        } else {
            // A function, a field or a module.
            d.members.contains(last) || d.modules.contains(last)
        };
        return (!known).then(|| format!("`{span}`: nothing named `{last}` is declared"));
    }
    None
}

#[test]
fn every_name_in_the_architecture_map_exists() {
    let text = std::fs::read_to_string(repo_root().join("ARCHITECTURE.md"))
        .expect("ARCHITECTURE.md is readable");
    let d = declared();
    let spans = spans(&text);
    assert!(
        spans.iter().filter(|s| is_type_name(s)).count() > 50,
        "the map names few types: is the span parser broken?"
    );
    let mut wrong: Vec<String> = spans.iter().filter_map(|s| check_span(s, &d)).collect();
    // Each code-map entry starts with the module (or crate) it describes.
    let mut in_map = false;
    for line in text.lines() {
        if line.starts_with("## ") {
            in_map = line == "## Code map";
        }
        let Some(entry) = line.strip_prefix("- `").filter(|_| in_map) else {
            continue;
        };
        let name = entry.split('`').next().unwrap_or_default();
        let is_crate = name.starts_with("mopl-");
        let exists = if is_crate {
            repo_root().join(name).join("Cargo.toml").exists()
        } else {
            d.modules.contains(name)
        };
        if !exists {
            wrong.push(format!(
                "the code map's entry `{name}` is no module or crate"
            ));
        }
    }
    assert!(wrong.is_empty(), "ARCHITECTURE.md:\n{}", wrong.join("\n"));
}

#[test]
fn the_checks_catch_a_wrong_name() {
    let d = declared();
    assert!(check_span("CollisionWorld", &d).is_none());
    assert!(check_span("Registry::with_defaults()", &d).is_none());
    assert!(check_span("mopl-planners/src/mopl_rrt.rs", &d).is_none());
    assert!(check_span("NoSuchThing", &d).is_some());
    assert!(check_span("CollisionWorld::no_such_method", &d).is_some());
    assert!(check_span("mopl-core/src/no_such_file.rs", &d).is_some());
    assert!(check_span("Reach", &d).is_some());
}
