//! The parts of the `mopl` program: plan files, pictures, benchmark statistics and reports, and
//! the subcommands that use them.

pub mod bench;
pub mod benchmarks;
pub mod benchplot;
pub mod boxplot;
pub mod chart;
pub mod commands;
pub mod footprint;
pub mod planfile;
pub mod player;
pub mod report;
pub mod rmr_report;
pub mod roadmap;
#[cfg(feature = "rerun")]
pub mod rrd;
pub mod stats;
pub mod svg;

/// Writes a line to standard output, ignoring failures: a reader that closed the pipe early
/// (`mopl plan … | head`) must not abort the command before it writes its files.
pub fn write_line(args: std::fmt::Arguments) {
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
