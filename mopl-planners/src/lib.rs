//! mopl-planners
