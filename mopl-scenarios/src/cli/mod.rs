//! The parts of the `mopl` program: plan files, pictures, benchmark statistics and reports, and
//! the subcommands that use them.

pub mod bench;
pub mod commands;
pub mod footprint;
pub mod planfile;
pub mod report;
pub mod stats;
pub mod svg;
