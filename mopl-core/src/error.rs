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
