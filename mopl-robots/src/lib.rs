//! mopl-robots
