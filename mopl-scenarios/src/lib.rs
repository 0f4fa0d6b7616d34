//! mopl-scenarios
