//! Errors of the core: misconfiguration found while assembling a problem or a plugin.

use thiserror::Error;

/// What can be wrong with a problem or a plugin's configuration. Failing to find a plan is not an
/// error (see [`crate::Outcome`]).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CoreError {
    /// A vector has the wrong length for the space it belongs to.
    #[error("{what} has {got} coordinates, the space needs {expected}")]
    Dimension {
        /// Which vector.
        what: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A value outside its allowed range.
    #[error("{what} = {value} is outside [{min}, {max}]")]
    OutOfRange {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A number that must be finite and positive is not.
    #[error("{what} must be a finite number > 0, got {value}")]
    NotPositive {
        /// Which number.
        what: String,
        /// The value.
        value: f64,
    },
    /// A body's shape cannot be built.
    #[error("the shape of `{body}`: {source}")]
    Shape {
        /// The body: an obstacle, object or robot link, by name.
        body: String,
        /// What is wrong with the shape.
        source: crate::shape::ShapeError,
    },
    /// The start configuration collides.
    #[error("the start configuration is in collision: {between}")]
    StartInCollision {
        /// The two bodies in contact.
        between: String,
    },
    /// A part of the problem that cannot work, named by its place in the problem's parts
    /// (such as `objects[1].goal` or `supports[0]`), so a loader can point at it.
    #[error("{message}")]
    Part {
        /// The part: a field path into [`ProblemParts`](crate::problem::ProblemParts).
        path: String,
        /// What is wrong.
        message: String,
    },
    /// Some other inconsistency, explained in words.
    #[error("{0}")]
    Invalid(String),
}

/// A plugin parameter that cannot work, named by its path inside the plugin's parameters
/// (`stand_off`, `grasp.approach`), so that a loader can point at it in the file.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{message}")]
pub struct ParamError {
    /// The parameter's path (fields joined by `.`, list items as `[i]`); `None` when no single
    /// parameter is at fault.
    pub param: Option<String>,
    /// What is wrong, in words that make sense without the path.
    pub message: String,
}

impl ParamError {
    /// Parameter `param` is wrong: `message`.
    pub fn new(param: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError {
            param: Some(param.into()),
            message: message.into(),
        }
    }

    /// The parameters are wrong together: `message`.
    pub fn general(message: impl Into<String>) -> Self {
        ParamError {
            param: None,
            message: message.into(),
        }
    }

    /// `param` must be a finite number > 0.
    pub fn positive(param: &str, value: f64) -> Result<(), ParamError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(ParamError::new(
                param,
                format!("{param} must be a finite number > 0, got {value}"),
            ))
        }
    }

    /// `param` must be a finite number ≥ 0.
    pub fn non_negative(param: &str, value: f64) -> Result<(), ParamError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(ParamError::new(
                param,
                format!("{param} must be a finite number >= 0, got {value}"),
            ))
        }
    }

    /// The same error for parameters nested under `outer` (`grasp` + `approach` →
    /// `grasp.approach`; a general error becomes one of `outer`).
    pub fn within(self, outer: &str) -> Self {
        ParamError {
            param: Some(match self.param {
                Some(p) if p.starts_with('[') => format!("{outer}{p}"),
                Some(p) => format!("{outer}.{p}"),
                None => outer.to_owned(),
            }),
            message: self.message,
        }
    }
}

/// Why a planner cannot take a problem.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum TaskError {
    /// A part of the problem does not fit the planner: `path` names it as
    /// [`CoreError::Part`] does (`objects[0].shape`, `primitives`, `supports`).
    #[error("{message}")]
    Part {
        /// The part.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// One of the planner's own parameters does not fit the problem.
    #[error(transparent)]
    Param(#[from] ParamError),
}

impl TaskError {
    /// Part `path` of the problem does not fit: `message`.
    pub fn part(path: impl Into<String>, message: impl Into<String>) -> Self {
        TaskError::Part {
            path: path.into(),
            message: message.into(),
        }
    }
}
