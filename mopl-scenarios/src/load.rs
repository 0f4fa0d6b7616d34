//! Loading scenarios: from text, from a file, or by bundled name; and turning ron's errors into
//! [`ScenarioError`]s that name the file, line, column and spec path.

use std::cell::OnceCell;
use std::path::{Path, PathBuf};

use ron::extensions::Extensions;

use crate::error::{Location, ScenarioError};
use crate::limits::{MAX_SCENARIO_BYTES, MAX_SCENARIO_DEPTH, ron_too_deep};
use crate::locate::{Outline, line_col, offset_of_position, runaway_string, skip_blank, token_at};
use crate::spec::ScenarioSpec;
use crate::suggest::nearest;

/// The RON dialect of scenario files: standard RON, with `Option` fields taking bare values.
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME)
}

/// A loaded scenario: its text, checked to be a well-formed [`ScenarioSpec`]. Plugins are
/// resolved and values validated by [`Scenario::build`].
///
/// The spec borrows plugin parameters from the text, so a `Scenario` keeps the text and parses
/// it again when asked (parsing takes microseconds).
#[derive(Debug, Clone)]
pub struct Scenario {
    text: String,
    origin: String,
    base_dir: Option<PathBuf>,
    name: String,
    description: String,
}

impl Scenario {
    /// The scenario's `name` field.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The scenario's `description` field.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Where the text came from, as errors name it (a file path, or `NAME.ron` when bundled).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The directory relative file references resolve against, if the scenario is a file.
    pub fn base_dir(&self) -> Option<&Path> {
        self.base_dir.as_deref()
    }

    /// The RON text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The parsed spec, borrowing from the text.
    pub fn spec(&self) -> ScenarioSpec<'_> {
        self.parse()
            .unwrap_or_else(|e| unreachable!("the text was parsed when loaded: {e}"))
    }

    pub(crate) fn parse(&self) -> Result<ScenarioSpec<'_>, ScenarioError> {
        parse(&self.text, &self.origin)
    }
}

fn parse<'t>(text: &'t str, origin: &str) -> Result<ScenarioSpec<'t>, ScenarioError> {
    // Before any parser recurses into the text: a hostile file must not exhaust the stack.
    if let Some(offset) = ron_too_deep(text, MAX_SCENARIO_DEPTH) {
        let (line, column) = line_col(text, offset);
        return Err(ScenarioError::Parse {
            at: Box::new(Location {
                origin: origin.to_owned(),
                line,
                column,
                path: String::new(),
            }),
            message: format!(
                "brackets nest deeper than the {MAX_SCENARIO_DEPTH} levels a scenario may nest"
            ),
        });
    }
    ron_options().from_str(text).map_err(|e| {
        Source::new(text, origin).ron_error(offset_of_position(text, e.span.start), &e.code)
    })
}

/// Parses `text` as a scenario. `origin` names it in messages (usually the file name);
/// `base_dir` is where relative file references in it resolve.
pub fn load_str(
    text: &str,
    origin: &str,
    base_dir: Option<&Path>,
) -> Result<Scenario, ScenarioError> {
    let spec = parse(text, origin)?;
    Ok(Scenario {
        name: spec.name.clone(),
        description: spec.description.clone(),
        text: text.to_string(),
        origin: origin.to_string(),
        base_dir: base_dir.map(Path::to_path_buf),
    })
}

/// Reads and parses a scenario file; relative references in it resolve against its directory.
pub fn load_path(path: &Path) -> Result<Scenario, ScenarioError> {
    let text = crate::limits::read_text(path, MAX_SCENARIO_BYTES, "scenario file").map_err(
        |e| match e {
            Ok(limit) => ScenarioError::Limit(limit),
            Err(source) if source.kind() == std::io::ErrorKind::NotFound => not_found(path),
            Err(source) => ScenarioError::Read {
                path: path.to_path_buf(),
                source,
            },
        },
    )?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    load_str(&text, &path.display().to_string(), Some(&dir))
}

/// A bundled scenario by name (see [`crate::bundled::names`]), else a scenario file by path.
/// A bundled name wins over a file of the same name; write `./NAME` for the file.
pub fn load(arg: &str) -> Result<Scenario, ScenarioError> {
    match crate::bundled::get(arg) {
        Some(text) => load_str(text, &format!("{arg}.ron"), None),
        None => load_path(Path::new(arg)),
    }
}

fn not_found(path: &Path) -> ScenarioError {
    ScenarioError::NotFound {
        path: path.to_path_buf(),
        bundled: crate::bundled::names().map(String::from).collect(),
    }
}

/// A text being reported on: turns byte offsets and spec paths into [`Location`]s.
pub(crate) struct Source<'s> {
    text: &'s str,
    origin: &'s str,
    /// Built on the first error only: the happy path never outlines the file.
    outline: OnceCell<Outline>,
}

impl<'s> Source<'s> {
    pub(crate) fn new(text: &'s str, origin: &'s str) -> Self {
        Source {
            text,
            origin,
            outline: OnceCell::new(),
        }
    }

    fn outline(&self) -> &Outline {
        self.outline.get_or_init(|| Outline::new(self.text))
    }

    fn location(&self, offset: usize, path: String) -> Box<Location> {
        let (line, column) = line_col(self.text, offset);
        Box::new(Location {
            origin: self.origin.to_string(),
            line,
            column,
            path: if path.is_empty() {
                "Scenario".into()
            } else {
                path
            },
        })
    }

    /// Byte offset of the value at `path` (or of its deepest part written in the file).
    pub(crate) fn offset_of(&self, path: &str) -> usize {
        self.outline().offset_of(path)
    }

    /// The location of the value at spec path `path`.
    pub(crate) fn at(&self, path: &str) -> Box<Location> {
        self.location(self.offset_of(path), path.to_string())
    }

    /// The location of byte `offset`, with the spec path of the entry covering it.
    pub(crate) fn at_offset(&self, offset: usize) -> Box<Location> {
        self.location(offset, self.outline().path_at(offset))
    }

    /// A ron error at byte `offset` of the text, in the words of a scenario file.
    pub(crate) fn ron_error(&self, offset: usize, code: &ron::Error) -> ScenarioError {
        let offset = skip_blank(self.text, offset);
        let syntax = matches!(
            code,
            ron::Error::ExpectedComma
                | ron::Error::ExpectedStructLike
                | ron::Error::ExpectedNamedStructLike(_)
                | ron::Error::TrailingCharacters
                | ron::Error::Eof
        );
        let found = || match token_at(self.text, offset) {
            t if t.is_empty() => "the end of the file".to_string(),
            t => format!("`{t}`"),
        };
        // A string left open: the mistake is where it starts, not where ron stumbled.
        if let Some(start) = syntax.then(|| runaway_string(self.text, offset)).flatten() {
            let (line, _) = line_col(self.text, offset);
            return ScenarioError::Parse {
                at: self.at_offset(start),
                message: format!(
                    "this string runs on to line {line}, where {} follows it: is its closing \
                     quote missing?",
                    found()
                ),
            };
        }
        let at = self.at_offset(offset);
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let message = match code {
            ron::Error::NoSuchStructField {
                expected, found, ..
            } => {
                return ScenarioError::UnknownField {
                    at,
                    found: found.clone(),
                    expected: names(expected),
                    suggestion: nearest(found, expected.iter().copied()),
                };
            }
            ron::Error::NoSuchEnumVariant {
                expected, found, ..
            } => {
                return ScenarioError::UnknownVariant {
                    at,
                    found: found.clone(),
                    expected: names(expected),
                    suggestion: nearest(found, expected.iter().copied()),
                };
            }
            ron::Error::MissingStructField { field, outer } => match outer {
                Some(o) => format!("expected field `{field}` (`{o}` requires it), found none"),
                None => format!("expected field `{field}`, found none"),
            },
            ron::Error::DuplicateStructField { field, .. } => {
                format!("expected field `{field}` once, found it twice")
            }
            ron::Error::ExpectedFloat | ron::Error::ExpectedInteger => {
                format!("expected a number, found {}", found())
            }
            ron::Error::ExpectedString | ron::Error::ExpectedStringEnd => {
                format!("expected a string in double quotes, found {}", found())
            }
            ron::Error::ExpectedComma => {
                format!("expected `,` or a closing bracket, found {}", found())
            }
            ron::Error::ExpectedArray => format!("expected a list `[…]`, found {}", found()),
            ron::Error::ExpectedStructLike | ron::Error::ExpectedNamedStructLike(_) => {
                format!("expected `(…)`, found {}", found())
            }
            ron::Error::InvalidValueForType { expected, found } => {
                format!("expected {}, found {found}", file_names(expected))
            }
            ron::Error::ExpectedDifferentLength { expected, found } => {
                format!("expected {}, found {found} elements", file_names(expected))
            }
            ron::Error::Eof => "expected more text, found the end of the file (is a bracket \
                                not closed?)"
                .to_string(),
            ron::Error::TrailingCharacters => {
                format!("expected the end of the file, found {}", found())
            }
            other => {
                let m = other.to_string();
                let m = lowercase_first(&m);
                if m.starts_with("expected") && !m.contains("found") {
                    format!("{m}, found {}", found())
                } else {
                    m
                }
            }
        };
        ScenarioError::Parse { at, message }
    }
}

/// serde's own messages name the Rust types (`ObjectGoalSpec::At`); files name them without
/// the `Spec` suffix.
fn file_names(message: &str) -> String {
    message.replace("Spec::", "::").replace("Spec ", " ")
}

fn lowercase_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}
