//! The `mopl` program as a library (feature `cli`): [`main`] runs it with any registry, so a
//! plugin crate's binary of a few lines is the whole program with every command and flag. Its
//! parts: plan files, pictures, benchmark statistics and reports, and the subcommands that use
//! them.

mod args;
mod bench;
mod benchmarks;
mod charts;
mod check;
mod commands;
mod footprint;
mod merge;
mod player;
mod report;
mod rmr_report;
mod roadmap;
#[cfg(feature = "rerun")]
mod rrd;
mod stats;
mod svg;

pub use args::{main, main_from};

/// Writes a line to standard output, ignoring failures: a reader that closed the pipe early
/// (`mopl plan … | head`) must not abort the command before it writes its files.
pub(crate) fn write_line(args: std::fmt::Arguments) {
    use std::io::Write;
    let _ = writeln!(std::io::stdout().lock(), "{args}");
}

/// `println!` that never panics on a closed standard output.
macro_rules! say {
    ($($t:tt)*) => {
        $crate::cli::write_line(format_args!($($t)*))
    };
}
pub(crate) use say;
