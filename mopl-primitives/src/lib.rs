//! mopl-primitives
