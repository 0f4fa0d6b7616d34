//! Errors raised while building robots from their parameters.

use thiserror::Error;

/// What is wrong with a robot's description.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum RobotError {
    /// A joint's lower limit is above its upper limit, or a limit is not finite.
    #[error("joint `{joint}`: limits [{min}, {max}] are not an interval")]
    BadLimits {
        /// The joint.
        joint: String,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A size that must be positive is not.
    #[error("`{field}` must be a finite number > 0, got {value}")]
    NotPositive {
        /// The field.
        field: String,
        /// The value.
        value: f64,
    },
}
