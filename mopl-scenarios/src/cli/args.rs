//! The command line of the `mopl` program (clap) and [`main`], which runs it with a registry:
//! list the bundled scenarios, check one, plan one, validate a plan file, benchmark a scenario
//! over many seeds, generate scenes for the scaling study.
//!
//! Exit codes: 0 success (a plan found, a plan valid, a benchmark run), 1 no plan or an invalid
//! plan, 2 bad input (arguments, scenario or plan files).

use std::ffi::OsString;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::Registry;
use crate::cli;

/// Multi-modal manipulation planning.
#[derive(Debug, Parser)]
#[command(
    name = "mopl",
    version,
    after_help = "Exit status: 0 success, 1 no plan found or plan invalid, 2 bad input."
)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

/// What one run may spend.
#[derive(Debug, clap::Args)]
struct LimitArgs {
    /// Time budget per run (s); the scenario's own when absent.
    #[arg(long, value_name = "S")]
    timeout: Option<f64>,
    /// Stop a run without a plan after this many iterations.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    max_iterations: Option<u64>,
    /// Stop a run without a plan when its trees hold this many vertices (bounds memory).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..),
          default_value_t = cli::commands::MAX_VERTICES)]
    max_vertices: u64,
}

impl LimitArgs {
    fn limits(&self) -> cli::commands::Limits {
        cli::commands::Limits {
            timeout: self.timeout,
            max_iterations: self.max_iterations,
            max_vertices: Some(self.max_vertices),
        }
    }
}

#[derive(Debug, Subcommand)]
enum ReportKind {
    /// Table I of the MOPL paper: the paper's figures beside mopl's, one table per report.
    Table1 {
        /// Reports of scenarios that Table I has.
        #[arg(required = true)]
        reports: Vec<PathBuf>,
    },
    /// Success rate and time against the number of objects, and their chart.
    Scaling {
        /// Reports of scenes that differ in their number of objects.
        #[arg(required = true)]
        reports: Vec<PathBuf>,
        /// Where the chart goes.
        #[arg(long, value_name = "CHART.svg")]
        svg: PathBuf,
    },
    /// Joins the --json reports of a campaign's shards (`mopl bench --shard I/N`) into the
    /// report the campaign run on one machine writes, and prints its table.
    Merge {
        /// One report per shard, in any order.
        #[arg(required = true)]
        reports: Vec<PathBuf>,
        /// Write the joined report to this file.
        #[arg(long, value_name = "OUT.json")]
        out: Option<PathBuf>,
    },
    /// Section VI of the RMR* paper: success, cost and times against n, and Table II.
    Rmr {
        /// The directory scripts/rmr_sweep.sh writes (`n<N>/`, `rmr_raw/`, `ptr/`, `ptr_raw/`).
        dir: PathBuf,
        /// Where the charts go.
        #[arg(long, value_name = "DIR")]
        figures: PathBuf,
    },
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Lists the bundled scenarios, one per line.
    List,
    /// Plans one run and prints a summary.
    Plan {
        /// A bundled scenario's name or the path of a .ron file.
        scenario: String,
        /// Seed of the run's random generator.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[command(flatten)]
        limits: LimitArgs,
        /// Write the plan to this file (JSON).
        #[arg(long, value_name = "PLAN.json")]
        out: Option<PathBuf>,
        /// Draw the scenario and the plan, seen from above, into this SVG file.
        #[arg(long, value_name = "PICTURE.svg")]
        svg: Option<PathBuf>,
        /// Write a page that shows the scene in 3-D and plays the plan (one self-contained
        /// HTML file).
        #[arg(long, value_name = "PLAYER.html")]
        html: Option<PathBuf>,
        /// Draw the scenario and the plan seen from the side (x to the right, z up), for arm
        /// scenes, into this SVG file.
        #[arg(long, value_name = "SIDE.svg")]
        side_svg: Option<PathBuf>,
        /// Record the plan for the Rerun viewer into this file (needs the `rerun` feature).
        #[arg(long, value_name = "PLAN.rrd")]
        rrd: Option<PathBuf>,
        /// Query this RMR* roadmap (from `mopl roadmap`) instead of building one.
        #[arg(long, value_name = "ROADMAP.json")]
        roadmap: Option<PathBuf>,
    },
    /// Builds the RMR* roadmap of a scenario's scene and writes it to a file, for `plan` and
    /// `bench` to query with `--roadmap` (any task in the same scene can use it).
    Roadmap {
        /// A bundled scenario's name or the path of a .ron file; its planner must be RMR*.
        scenario: String,
        /// Seed of the roadmap's random draws.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Where the roadmap goes (JSON).
        #[arg(long, value_name = "ROADMAP.json")]
        out: PathBuf,
    },
    /// Draws a saved plan: a 3-D player page, a top view, or both.
    View {
        /// A bundled scenario's name or the path of a .ron file.
        scenario: String,
        /// The plan file, as `mopl plan --out` writes it.
        plan: PathBuf,
        /// Write a page that shows the scene in 3-D and plays the plan.
        #[arg(long, value_name = "PLAYER.html")]
        html: Option<PathBuf>,
        /// Draw the scenario and the plan, seen from above, into this SVG file.
        #[arg(long, value_name = "PICTURE.svg")]
        svg: Option<PathBuf>,
        /// Draw them seen from the side (x to the right, z up) into this SVG file.
        #[arg(long, value_name = "SIDE.svg")]
        side_svg: Option<PathBuf>,
        /// Record the plan for the Rerun viewer into this file (needs the `rerun` feature).
        #[arg(long, value_name = "PLAN.rrd")]
        rrd: Option<PathBuf>,
    },
    /// Checks a scenario without planning: prints the robot's joints in order, the joints
    /// held off the chain and the self-collision pairs left out, and finds goals no plan can
    /// reach (a robot goal in collision, an object goal inside an obstacle or on no support,
    /// an object out of a grasp's reach); exit 2 on an error.
    Check {
        /// A bundled scenario's name or the path of a .ron file.
        scenario: String,
    },
    /// Checks a plan file against a scenario with the independent validator.
    Validate {
        /// A bundled scenario's name or the path of a .ron file.
        scenario: String,
        /// The plan file, as `mopl plan --out` writes it.
        plan: PathBuf,
    },
    /// Writes a generated scenario: MOBILE BLOCKED with a given number of objects, or an
    /// instance of a sphere-cage family of narrow passages.
    Generate {
        /// The family: `mobile_blocked` (needs --objects), `iiwa_cage` or `panda_cage` (--seed).
        family: String,
        /// Movable objects in a mobile_blocked scene (1 to 8).
        #[arg(long)]
        objects: Option<usize>,
        /// The instance of a cage family (0 is the bundled scenario).
        #[arg(long)]
        seed: Option<u64>,
        /// Write the scenario to this file instead of printing it.
        #[arg(long, value_name = "SCENARIO.ron")]
        out: Option<PathBuf>,
    },
    /// Turns `mopl bench --json` reports into BENCHMARKS.md sections (Markdown on stdout).
    Report {
        #[command(subcommand)]
        report: ReportKind,
    },
    /// Runs many seeds in parallel and prints Table-I figures over the solved runs.
    Bench {
        /// A bundled scenario's name or the path of a .ron file.
        scenario: String,
        /// Number of runs (seeds seed0 .. seed0 + runs - 1).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        runs: u64,
        #[command(flatten)]
        limits: LimitArgs,
        /// First seed.
        #[arg(long, default_value_t = 1)]
        seed0: u64,
        /// Worker threads; all cores when absent.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        threads: Option<u64>,
        /// Runs at a time; one per worker thread when absent. `--jobs 1` gives each run all
        /// the threads, so that its times are those of a planner with the machine to itself.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        jobs: Option<u64>,
        /// Write the figures as JSON to this file.
        #[arg(long, value_name = "OUT.json")]
        json: Option<PathBuf>,
        /// Write each run's plan to DIR/seed-N.json (N the seed).
        #[arg(long, value_name = "DIR")]
        plans: Option<PathBuf>,
        /// Draw box plots of the solved runs' search time and path length, and the share of
        /// runs solved against time, into this SVG file.
        #[arg(long, value_name = "PLOT.svg")]
        svg: Option<PathBuf>,
        /// Every run queries this RMR* roadmap (from `mopl roadmap`) instead of building one.
        #[arg(long, value_name = "ROADMAP.json")]
        roadmap: Option<PathBuf>,
        /// Run shard I of N (I from 0): of the runs, every Nth from the Ith. `mopl report
        /// merge` joins the shards' --json reports into the whole campaign's.
        #[arg(long, value_name = "I/N", value_parser = parse_shard)]
        shard: Option<(u64, u64)>,
    },
}

/// `I/N` with N ≥ 1 and I < N.
fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    let bad = || {
        format!("expected I/N with 0 ≤ I < N (as `--shard 0/4` … `--shard 3/4`), found `{text}`")
    };
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (u64, u64) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The whole `mopl` program with the plugins of `registry`: parses the process's arguments and
/// runs the command. A plugin crate's binary is
///
/// ```no_run
/// fn main() -> std::process::ExitCode {
///     let mut registry = mopl_scenarios::Registry::with_defaults();
///     // my_plugins::register(&mut registry).expect("names are free");
///     mopl_scenarios::cli::main(registry)
/// }
/// ```
pub fn main(registry: Registry) -> ExitCode {
    main_from(registry, std::env::args_os())
}

/// As [`main`], with the arguments given (the first is the program's name). Exit status 0, 1
/// or 2 and nothing else: a panic, which is a bug, is reported as one and exits 2.
pub fn main_from(registry: Registry, args: impl IntoIterator<Item = OsString>) -> ExitCode {
    let args: Vec<OsString> = args.into_iter().collect();
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(registry, args))) {
        Ok(code) => code,
        Err(_) => {
            // The panic hook has printed the message and where it happened.
            eprintln!("mopl: internal error (a bug in mopl or a plugin; please report it)");
            ExitCode::from(2)
        }
    }
}

fn run(registry: Registry, args: Vec<OsString>) -> ExitCode {
    let args = match Args::try_parse_from(args) {
        Ok(a) => a,
        Err(e) => {
            // Help and version go to stdout with 0; usage errors to stderr with 2.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let registry = &registry;
    let result = match args.command {
        Command::List => cli::commands::list(),
        Command::Plan {
            scenario,
            seed,
            limits,
            out,
            svg,
            html,
            side_svg,
            rrd,
            roadmap,
        } => cli::commands::plan(
            registry,
            &cli::commands::PlanArgs {
                scenario,
                seed,
                limits: limits.limits(),
                out,
                pictures: cli::commands::Pictures {
                    svg,
                    side_svg,
                    html,
                    rrd,
                },
                roadmap,
            },
        ),
        Command::View {
            scenario,
            plan,
            html,
            svg,
            side_svg,
            rrd,
        } => cli::commands::view(
            registry,
            &scenario,
            &plan,
            &cli::commands::Pictures {
                svg,
                side_svg,
                html,
                rrd,
            },
        ),
        Command::Roadmap {
            scenario,
            seed,
            out,
        } => cli::roadmap::build(registry, &scenario, seed, &out),
        Command::Validate { scenario, plan } => cli::commands::validate(registry, &scenario, &plan),
        Command::Check { scenario } => {
            cli::commands::Loaded::read(registry, &scenario).and_then(|loaded| {
                let built = loaded.build()?;
                cli::check::check(&loaded, &built)
            })
        }
        Command::Report { report } => match report {
            ReportKind::Table1 { reports } => cli::benchmarks::table1(&reports).map(|md| {
                print!("{md}");
                ExitCode::SUCCESS
            }),
            ReportKind::Rmr { dir, figures } => cli::rmr_report::rmr(&dir, &figures).map(|md| {
                print!("{md}");
                ExitCode::SUCCESS
            }),
            ReportKind::Merge { reports, out } => cli::merge::merge_files(&reports, out.as_deref()),
            ReportKind::Scaling { reports, svg } => {
                cli::benchmarks::scaling(&reports, &svg).map(|md| {
                    print!("{md}");
                    ExitCode::SUCCESS
                })
            }
        },
        Command::Generate {
            family,
            objects,
            seed,
            out,
        } => cli::commands::generate(registry, &family, objects, seed, out.as_deref()),
        Command::Bench {
            scenario,
            runs,
            limits,
            seed0,
            threads,
            jobs,
            json,
            plans,
            svg,
            roadmap,
            shard,
        } => cli::bench::bench(
            registry,
            &cli::bench::BenchArgs {
                scenario,
                runs,
                limits: limits.limits(),
                seed0,
                threads: threads.map(|t| t as usize),
                jobs: jobs.map(|j| j as usize),
                json,
                plans,
                svg,
                roadmap,
                shard,
            },
        ),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // Messages start with the file position where there is one, as compilers print them.
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}
