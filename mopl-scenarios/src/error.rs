//! Errors of this crate: scenario errors that point into the file (origin, line, column, spec
//! path, what was expected), plugin factory errors, and registry errors.

use std::fmt;
use std::path::PathBuf;

use mopl_core::{CoreError, ParamError};
use thiserror::Error;

use crate::registry::PluginKind;
use crate::suggest::{did_you_mean, one_of};

/// A place in a scenario file: `origin:line:column: path`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file name given to the loader (a bundled scenario's is `NAME.ron`).
    pub origin: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// The spec path, such as `objects[2].shape.radius`; `Scenario` for the top level.
    pub path: String,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.origin, self.line, self.column, self.path
        )
    }
}

/// What can go wrong while loading or building a scenario. Every variant about the file's
/// contents carries its [`Location`] (boxed, to keep `Result`s small).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The text is not RON, or a value has the wrong type or shape.
    #[error("{at}: {message}")]
    Parse {
        /// Where.
        at: Box<Location>,
        /// What was expected and what was found.
        message: String,
    },
    /// A field name that the struct does not have.
    #[error("{at}: unknown field `{found}`, expected {}{}", one_of(.expected), did_you_mean(.suggestion))]
    UnknownField {
        /// Where.
        at: Box<Location>,
        /// The name written.
        found: String,
        /// The fields the struct has.
        expected: Vec<String>,
        /// The nearest expected field, if plausible.
        suggestion: Option<String>,
    },
    /// An enum variant (such as a shape kind) that does not exist.
    #[error("{at}: unknown variant `{found}`, expected {}{}", one_of(.expected), did_you_mean(.suggestion))]
    UnknownVariant {
        /// Where.
        at: Box<Location>,
        /// The name written.
        found: String,
        /// The variants there are.
        expected: Vec<String>,
        /// The nearest variant, if plausible.
        suggestion: Option<String>,
    },
    /// A plugin kind that is not registered.
    #[error("{at}: unknown {kind} kind `{name}`, expected {}{}", one_of(.known), did_you_mean(.suggestion))]
    UnknownPlugin {
        /// Where.
        at: Box<Location>,
        /// Robot, primitive, …
        kind: PluginKind,
        /// The name written.
        name: String,
        /// The registered names of that kind.
        known: Vec<String>,
        /// The nearest registered name, if plausible.
        suggestion: Option<String>,
    },
    /// A value that parses but is not acceptable (a negative radius, a vector of the wrong
    /// length, a duplicate name, …).
    #[error("{at}: expected {expected}, found {found}")]
    Invalid {
        /// Where.
        at: Box<Location>,
        /// What would have been acceptable.
        expected: String,
        /// What the file says.
        found: String,
    },
    /// A plugin's factory refused its parameters.
    #[error("{at}: {kind} `{name}`: {message}")]
    Plugin {
        /// Where.
        at: Box<Location>,
        /// Robot, primitive, …
        kind: PluginKind,
        /// The plugin's kind name in the file.
        name: String,
        /// The plugin's explanation.
        message: String,
    },
    /// The assembled problem is inconsistent (for example the start is in collision).
    #[error("{at}: {source}")]
    Problem {
        /// The part of the file most likely at fault.
        at: Box<Location>,
        /// What the core found.
        source: CoreError,
    },
    /// The scenario file is larger than a scenario may be.
    #[error("{0}")]
    Limit(crate::limits::LimitError),
    /// The scenario file could not be read.
    #[error("{}: cannot read the scenario file: {source}", .path.display())]
    Read {
        /// The path given.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Neither a bundled scenario nor an existing file.
    #[error("`{}` is neither a bundled scenario nor an existing file; bundled scenarios: {}", .path.display(), one_of(.bundled))]
    NotFound {
        /// The argument, taken as a path.
        path: PathBuf,
        /// The bundled scenario names.
        bundled: Vec<String>,
    },
}

impl ScenarioError {
    /// The place in the file, when the error is about the file's contents.
    pub fn location(&self) -> Option<&Location> {
        match self {
            ScenarioError::Parse { at, .. }
            | ScenarioError::UnknownField { at, .. }
            | ScenarioError::UnknownVariant { at, .. }
            | ScenarioError::UnknownPlugin { at, .. }
            | ScenarioError::Invalid { at, .. }
            | ScenarioError::Plugin { at, .. }
            | ScenarioError::Problem { at, .. } => Some(at),
            ScenarioError::Read { .. }
            | ScenarioError::NotFound { .. }
            | ScenarioError::Limit(_) => None,
        }
    }
}

/// What a plugin factory returns when it cannot build its plugin.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PluginError {
    /// The parameters do not deserialize into the plugin's parameter type (made by
    /// [`crate::Params::parse`]).
    #[error("{error} (at byte {offset})")]
    Params {
        /// Byte offset of the error in the text the parameters were read from.
        offset: usize,
        /// ron's description.
        error: ron::Error,
    },
    /// The parameters are well formed but not acceptable.
    #[error("{message}")]
    Invalid {
        /// The parameter at fault, if known (a field of the plugin's parameters).
        field: Option<String>,
        /// The explanation.
        message: String,
    },
}

impl PluginError {
    /// An error about one named parameter (a path inside the parameters, such as
    /// `grasp.approach`).
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        PluginError::Invalid {
            field: Some(field.into()),
            message: message.into(),
        }
    }
}

/// A constructor's typed error: the parameter it names is where the scenario error points.
impl From<ParamError> for PluginError {
    fn from(e: ParamError) -> Self {
        PluginError::Invalid {
            field: e.param,
            message: e.message,
        }
    }
}

/// Errors of the [`crate::Registry`].
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum RegistryError {
    /// A factory of that kind is already registered under that name.
    #[error("a {kind} named `{name}` is already registered")]
    Duplicate {
        /// Robot, primitive, …
        kind: PluginKind,
        /// The name.
        name: String,
    },
    /// A registered name must not be empty.
    #[error("a {kind} cannot be registered under an empty name")]
    EmptyName {
        /// Robot, primitive, …
        kind: PluginKind,
    },
    /// A contact kind that cannot be registered.
    #[error("{0}")]
    ContactKind(#[from] mopl_core::contact::ContactKindError),
    /// No factory of that kind has that name.
    #[error("unknown {kind} kind `{name}`, expected {}{}", one_of(.known), did_you_mean(.suggestion))]
    Unknown {
        /// Robot, primitive, …
        kind: PluginKind,
        /// The name asked for.
        name: String,
        /// The registered names of that kind.
        known: Vec<String>,
        /// The nearest registered name, if plausible.
        suggestion: Option<String>,
    },
    /// The name is an old spelling of a registered one; files must use the new name.
    #[error("the {kind} kind `{old}` is now called `{new}`: write `kind: \"{new}\"`")]
    Renamed {
        /// Robot, primitive, …
        kind: PluginKind,
        /// The name asked for.
        old: String,
        /// The name it goes by now.
        new: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_param_error_names_its_parameter() {
        let e =
            PluginError::from(ParamError::new("approach", "approach must be ≥ 0").within("grasp"));
        match e {
            PluginError::Invalid { field, message } => {
                assert_eq!(field.as_deref(), Some("grasp.approach"));
                assert_eq!(message, "approach must be ≥ 0");
            }
            PluginError::Params { .. } => unreachable!(),
        }
    }
}
