//! The `list`, `plan` and `validate` subcommands, and the steps they share with `bench`:
//! loading and building a scenario, the time budget, one planning run.

use crate::cli::say;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;

use mopl_core::validate::{ValidationOptions, validate as check};
use mopl_core::{Outcome, OutcomeKind, PlanStats, Planner, Problem, Termination, Trajectory};
use mopl_planners::rmr::{RmrStar, RmrStarParams, Roadmap};

use super::{player, svg};
use crate::planfile::PlanFile;
use crate::roadmap_file::read_roadmap;
use crate::{Built, Params, Registry, Scenario};

/// A message for stderr; the command then exits with 2 (bad input).
pub type Failure = String;

/// The vertex cap of every run: it bounds memory on long runs, far above what a run reaches.
pub const MAX_VERTICES: u64 = 5_000_000;

/// `mopl list`.
pub fn list() -> Result<ExitCode, Failure> {
    for name in crate::bundled::names() {
        say!("{name}");
    }
    Ok(ExitCode::SUCCESS)
}

/// A scenario and the registry its plugin names resolve in.
pub struct Loaded<'r> {
    /// The scenario as read.
    pub scenario: Scenario,
    /// The program's registry.
    pub registry: &'r Registry,
    /// A roadmap read from a file, with the file's name: the scenario's RMR* planner queries
    /// it instead of building its own.
    roadmap: Option<(Arc<Roadmap>, PathBuf)>,
}

impl<'r> Loaded<'r> {
    /// Loads a bundled scenario by name or a .ron file by path, without building it.
    pub fn read(registry: &'r Registry, arg: &str) -> Result<Loaded<'r>, Failure> {
        Ok(Loaded {
            scenario: crate::load(arg).map_err(|e| e.to_string())?,
            registry,
            roadmap: None,
        })
    }

    /// Loads a scenario and checks that it builds and that its goal can be reached at all
    /// (`mopl check`'s errors end the command before it plans).
    pub fn new(registry: &'r Registry, arg: &str) -> Result<Loaded<'r>, Failure> {
        let loaded = Loaded::read(registry, arg)?;
        let built = loaded.build()?;
        super::check::preflight(&loaded.scenario, &built)?;
        Ok(loaded)
    }

    /// The problem alone, as validating and drawing plans need it.
    pub fn problem(&self) -> Result<Problem, Failure> {
        self.scenario
            .build_problem(self.registry)
            .map_err(|e| e.to_string())
    }

    /// The same scenario, its RMR* planner querying the roadmap in `path`; checks that the
    /// roadmap was built for this scene.
    pub fn with_roadmap(mut self, path: &Path) -> Result<Loaded<'r>, Failure> {
        let roadmap = read_roadmap(path)?;
        self.roadmap = Some((Arc::new(roadmap), path.to_path_buf()));
        self.build()?;
        Ok(self)
    }

    /// A fresh problem, sampler, metric and planner: the collision counters start at 0.
    pub fn build(&self) -> Result<Built, Failure> {
        let mut built = self
            .scenario
            .build(self.registry)
            .map_err(|e| e.to_string())?;
        if let Some((roadmap, path)) = &self.roadmap {
            let planner = self.rmr_star()?.with_roadmap(roadmap.clone());
            planner
                .check(&built.problem)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            built.planner = Box::new(planner);
        }
        Ok(built)
    }

    /// The scenario's planner as RMR* (which alone has roadmaps to save and load).
    pub fn rmr_star(&self) -> Result<RmrStar, Failure> {
        let spec = self.scenario.spec();
        if spec.planner.kind != "rmr_star" {
            return Err(format!(
                "{}: the planner is `{}`; roadmaps are RMR*'s (planner kind `rmr_star`)",
                self.scenario.origin(),
                spec.planner.kind
            ));
        }
        let params: RmrStarParams = Params::new(spec.planner.params, 0)
            .parse()
            .map_err(|e| format!("{}: planner.params: {e}", self.scenario.origin()))?;
        RmrStar::new(spec.planner.instance_name(), params)
            .map_err(|e| format!("{}: planner: {e}", self.scenario.origin()))
    }

    /// The scenario's name, as plan files record it.
    pub fn name(&self) -> &str {
        self.scenario.name()
    }
}

/// What one run may spend: time, and optionally iterations and tree vertices.
#[derive(Debug, Clone, Copy)]
pub struct Budget {
    /// Wall-clock time.
    pub timeout: Duration,
    /// Iterations of the planner's loop, when capped.
    pub max_iterations: Option<u64>,
    /// Vertices of the search trees: a run stops there, which bounds its memory.
    pub max_vertices: u64,
}

/// The budget limits as given on the command line (`--timeout`, `--max-iterations`,
/// `--max-vertices`).
#[derive(Debug, Clone, Copy, Default)]
pub struct Limits {
    /// Seconds; the scenario's own when absent.
    pub timeout: Option<f64>,
    /// Iteration cap; none when absent.
    pub max_iterations: Option<u64>,
    /// Vertex cap; [`MAX_VERTICES`] when absent.
    pub max_vertices: Option<u64>,
}

impl Limits {
    /// The budget of runs of `built`: `--timeout` when given (finite and > 0), else the
    /// scenario's; the caps as given.
    pub fn budget(&self, built: &Built) -> Result<Budget, Failure> {
        let timeout = match self.timeout {
            None => built.timeout,
            Some(s) if s.is_finite() && s > 0.0 => {
                Duration::try_from_secs_f64(s).map_err(|e| format!("--timeout {s}: {e}"))?
            }
            Some(s) => {
                return Err(format!(
                    "--timeout must be a number of seconds > 0, got {s}"
                ));
            }
        };
        Ok(Budget {
            timeout,
            max_iterations: self.max_iterations,
            max_vertices: self.max_vertices.unwrap_or(MAX_VERTICES),
        })
    }
}

/// One planning run of `built` with `seed` within `budget`.
pub fn run(built: &Built, budget: &Budget, seed: u64) -> Outcome {
    built.plan(
        Termination {
            time_limit: Some(budget.timeout),
            max_iterations: budget.max_iterations,
            max_vertices: Some(budget.max_vertices),
        },
        seed,
    )
}

/// Why a run ended, in words; a planner whose budget applies per phase says which ran out.
pub fn describe(kind: OutcomeKind, stats: &PlanStats, budget: &Budget) -> String {
    let t = budget.timeout.as_secs_f64();
    match kind {
        OutcomeKind::Solved => "solved".into(),
        OutcomeKind::TimedOut => match &stats.timed_out_in {
            Some(phase) => format!("no plan within {t} s of its {phase} phase"),
            None => format!("no plan within {t} s"),
        },
        OutcomeKind::IterationLimit => format!(
            "no plan within {} iterations",
            budget.max_iterations.unwrap_or_default()
        ),
        OutcomeKind::VertexLimit => format!("no plan within {} vertices", budget.max_vertices),
        OutcomeKind::Exhausted => "no plan found: the roadmap does not join start and goal".into(),
    }
}

/// The summary of a run: the figures every planner reports, the planner's own extras (times
/// in seconds), and for a plan its contacts and primitives by name.
fn summary(s: &PlanStats, solved: bool) -> String {
    let mut lines = vec![
        format!("  time             {:.3} s", s.total_s),
        format!("  iterations       {}", s.iterations),
        format!("  vertices         {}", s.vertices),
    ];
    // A planner's own figures: times (named `…_s`) in seconds, the others as counts.
    for (name, v) in &s.extras {
        lines.push(match name.strip_suffix("_s") {
            Some(_) => format!("  {name:<16} {v:.3} s"),
            None => format!("  {name:<16} {v}"),
        });
    }
    if let (true, Some(cost)) = (solved, s.cost) {
        lines.push(format!("  cost             {cost:.4}"));
    }
    if solved {
        let counts = |m: &std::collections::BTreeMap<String, u64>| {
            m.iter()
                .map(|(k, n)| format!("{n} {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        lines.push(format!("  path vertices    {}", s.path_vertices));
        lines.push(format!("  path length      {:.3} m", s.path_length_m));
        lines.push(format!("  contacts         {}", counts(&s.contacts)));
        lines.push(format!("  primitives       {}", counts(&s.primitives)));
    }
    lines.join("\n")
}

/// What a run without a plan saw, for its summary: how near the search came to the goal, what
/// each primitive did, and the pairs of bodies most often in the way (from the problem's
/// world when the planner reports no search of its own).
pub fn why_no_plan(s: &PlanStats, problem: &Problem) -> Vec<String> {
    let mut lines = Vec::new();
    let report = s.search.clone().unwrap_or_else(|| mopl_core::SearchReport {
        collisions: problem.world.top_collisions(5),
        ..Default::default()
    });
    let mut near: Vec<String> = report
        .nearest_goal
        .iter()
        .map(|(name, d)| format!("{name} {d:.3} m"))
        .collect();
    if let Some(g) = report.robot_goal_gap {
        near.push(format!("the robot {g:.3} (joint space)"));
    }
    if !near.is_empty() {
        lines.push(format!("  nearest to goal  {}", near.join(", ")));
    }
    for t in &report.primitives {
        lines.push(format!(
            "  {:<16} {} asked, {} useful, {} tried: {} IK failed, {} no motion, {} blocked, \
             {} cut short, {} whole",
            t.name,
            t.asked,
            t.useful,
            t.tried,
            t.ik_failed,
            t.no_motion,
            t.blocked,
            t.cut_short,
            t.whole
        ));
    }
    if !report.collisions.is_empty() {
        let pairs: Vec<String> = report
            .collisions
            .iter()
            .map(|(a, b, n)| format!("{a}–{b} {n}"))
            .collect();
        lines.push(format!("  in the way       {}", pairs.join(", ")));
    }
    lines
}

/// What `mopl plan` was asked.
pub struct PlanArgs {
    /// Scenario name or path.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Time, iteration and vertex limits.
    pub limits: Limits,
    /// Plan file to write.
    pub out: Option<PathBuf>,
    /// Pictures to write.
    pub pictures: Pictures,
    /// An RMR* roadmap file to query.
    pub roadmap: Option<PathBuf>,
}

/// `mopl plan`: exit 0 with a plan, 1 without.
pub fn plan(registry: &Registry, a: &PlanArgs) -> Result<ExitCode, Failure> {
    a.pictures.available()?;
    let mut loaded = Loaded::new(registry, &a.scenario)?;
    if let Some(path) = &a.roadmap {
        loaded = loaded.with_roadmap(path)?;
    }
    let built = loaded.build()?;
    let budget = a.limits.budget(&built)?;
    let outcome = run(&built, &budget, a.seed);
    let planner = built.planner.name();
    say!(
        "{}: {} (planner {planner}, seed {})",
        loaded.name(),
        describe(outcome.kind, &outcome.stats, &budget),
        a.seed
    );
    say!("{}", summary(&outcome.stats, outcome.solved()));
    if !outcome.solved() {
        for line in why_no_plan(&outcome.stats, &built.problem) {
            say!("{line}");
        }
    }
    let plan = outcome.trajectory.as_ref().filter(|_| outcome.solved());
    // Every plan is checked by the independent validator before it is reported as one.
    let verdict = plan.map(|t| {
        let tc = built.planner.transition_cost();
        verify(&built.problem, tc, t, outcome.stats.cost)
    });
    match &verdict {
        Some(Ok(what)) => say!("  validated        {what}"),
        Some(Err(why)) => eprintln!("the plan is invalid (a bug in the planner): {why}"),
        None => {}
    }
    if let Some(path) = &a.out {
        match plan {
            Some(t) => {
                PlanFile::new(
                    loaded.name(),
                    planner,
                    a.seed,
                    t,
                    &built.problem.contact_kinds,
                )
                .with_cost(outcome.stats.cost)
                .with_joints(&*built.problem.robot)
                .write(path)
                .map_err(|e| format!("{}: cannot write the plan: {e}", path.display()))?;
                say!("plan written to {}", path.display());
            }
            None => eprintln!("no plan, so {} was not written", path.display()),
        }
    }
    let title = format!("{} · {planner} · seed {}", loaded.name(), a.seed);
    a.pictures.write(&built.problem, plan, &title)?;
    Ok(match verdict {
        Some(Ok(_)) => ExitCode::SUCCESS,
        _ => ExitCode::from(1),
    })
}

/// The pictures of a plan a command was asked for.
#[derive(Debug, Default)]
pub struct Pictures {
    /// Top view (SVG).
    pub svg: Option<PathBuf>,
    /// Side view (SVG).
    pub side_svg: Option<PathBuf>,
    /// The 3-D player page (HTML).
    pub html: Option<PathBuf>,
    /// A recording for the Rerun viewer (feature `rerun`).
    pub rrd: Option<PathBuf>,
}

impl Pictures {
    fn none(&self) -> bool {
        self.svg.is_none() && self.side_svg.is_none() && self.html.is_none() && self.rrd.is_none()
    }

    /// Writes those asked for; `title` heads the player page.
    fn write(
        &self,
        problem: &Problem,
        plan: Option<&Trajectory>,
        title: &str,
    ) -> Result<(), Failure> {
        save(&self.svg, "picture", || svg::render(problem, plan))?;
        save(&self.side_svg, "side view", || {
            svg::render_side(problem, plan)
        })?;
        save(&self.html, "player", || {
            player::render(problem, plan, title)
        })?;
        self.record(problem, plan, title)
    }

    #[cfg(feature = "rerun")]
    fn record(
        &self,
        problem: &Problem,
        plan: Option<&Trajectory>,
        title: &str,
    ) -> Result<(), Failure> {
        if let Some(path) = &self.rrd {
            super::rrd::record(&player::scene(problem, plan, title), path)?;
            say!("recording written to {}", path.display());
        }
        Ok(())
    }

    #[cfg(not(feature = "rerun"))]
    fn record(&self, _: &Problem, _: Option<&Trajectory>, _: &str) -> Result<(), Failure> {
        Ok(())
    }

    /// Can this build write them all? Without the `rerun` feature a recording asked for is a
    /// clear error, before any planning.
    fn available(&self) -> Result<(), Failure> {
        match &self.rrd {
            Some(path) if cfg!(not(feature = "rerun")) => Err(format!(
                "{}: this mopl was built without Rerun support; build it with \
                 `cargo build --release -p mopl-scenarios --features rerun`",
                path.display()
            )),
            _ => Ok(()),
        }
    }
}

/// Writes `make()` to `path` when there is one, saying so; the error names the file.
fn save(path: &Option<PathBuf>, what: &str, make: impl FnOnce() -> String) -> Result<(), Failure> {
    if let Some(path) = path {
        std::fs::write(path, make())
            .map_err(|e| format!("{}: cannot write the {what}: {e}", path.display()))?;
        say!("{what} written to {}", path.display());
    }
    Ok(())
}

/// `mopl view`: draws a saved plan into the pictures asked for (after validating it, so that a
/// picture never shows a plan the scenario does not accept without saying so).
pub fn view(
    registry: &Registry,
    scenario: &str,
    plan_path: &Path,
    pictures: &Pictures,
) -> Result<ExitCode, Failure> {
    pictures.available()?;
    if pictures.none() {
        return Err(
            "nothing to draw: give --html PLAYER.html, --svg PICTURE.svg, --side-svg SIDE.svg \
             or --rrd PLAN.rrd"
                .into(),
        );
    }
    let loaded = Loaded::read(registry, scenario)?;
    let problem = loaded.problem()?;
    let file = PlanFile::read(plan_path).map_err(|e| e.to_string())?;
    let trajectory = file
        .trajectory(&problem.contact_kinds)
        .map_err(|e| format!("{}: {e}", plan_path.display()))?;
    if let Err(why) = check(&problem, &trajectory, &ValidationOptions::default()) {
        eprintln!(
            "warning: {} is not a valid plan of `{}`: {why}",
            plan_path.display(),
            loaded.name()
        );
    }
    let title = format!("{} · {} · seed {}", loaded.name(), file.planner, file.seed);
    pictures.write(&problem, Some(&trajectory), &title)?;
    Ok(ExitCode::SUCCESS)
}

/// `mopl validate`: exit 0 when the plan is valid, 1 when not. It builds the problem alone
/// (robot, scene, goal, contact kinds, labels), not the primitives, sampler, metric or
/// planner: only to recompute a claimed cost does it build the planner, for its transition
/// cost.
pub fn validate(
    registry: &Registry,
    scenario: &str,
    plan_path: &Path,
) -> Result<ExitCode, Failure> {
    let loaded = Loaded::read(registry, scenario)?;
    let problem = loaded.problem()?;
    let file = PlanFile::read(plan_path).map_err(|e| e.to_string())?;
    if file.scenario != loaded.name() {
        eprintln!(
            "warning: {} was made for scenario `{}`, checking it against `{}`",
            plan_path.display(),
            file.scenario,
            loaded.name()
        );
    }
    let named = crate::planfile::joint_names(&*problem.robot);
    let verdict = match file.trajectory(&problem.contact_kinds) {
        // A plan for another robot (or the same joints in another order) is refused by name.
        _ if !file.joints.is_empty() && file.joints != named => Err(format!(
            "the plan's joints are [{}], the scenario's robot's [{}]",
            file.joints.join(", "),
            named.join(", ")
        )),
        Err(e) => Err(e.to_string()),
        Ok(t) => {
            let transition_cost = match file.cost {
                Some(_) => loaded.build()?.planner.transition_cost(),
                None => None,
            };
            verify(&problem, transition_cost, &t, file.cost)
        }
    };
    match verdict {
        Ok(what) => {
            say!("valid: {what}");
            Ok(ExitCode::SUCCESS)
        }
        Err(why) => {
            say!("invalid: {why}");
            Ok(ExitCode::from(1))
        }
    }
}

/// The validator's verdict on `trajectory` in `problem`, and on its `claimed` cost when the
/// planner has a transition cost: what was checked, or why it fails. A cost claimed by a
/// planner without a transition cost is a failure too.
fn verify(
    problem: &Problem,
    transition_cost: Option<f64>,
    trajectory: &Trajectory,
    claimed: Option<f64>,
) -> Result<String, String> {
    let r = check(problem, trajectory, &ValidationOptions::default()).map_err(|v| v.to_string())?;
    let cost = match (claimed, transition_cost) {
        (Some(claimed), Some(tc)) => {
            let c =
                mopl_core::cost::check_cost(trajectory, tc, claimed).map_err(|e| e.to_string())?;
            format!(", cost {c:.6} as claimed")
        }
        (Some(claimed), None) => {
            return Err(format!(
                "the plan claims a cost of {claimed}, but the scenario's planner optimises none"
            ));
        }
        (None, _) => String::new(),
    };
    Ok(format!(
        "{} segments, {} checks{cost}",
        r.segments, r.checks
    ))
}

/// `mopl generate FAMILY --objects N` or `--seed K`: the scenario text, printed or written to
/// `out`.
pub fn generate(
    registry: &Registry,
    family: &str,
    objects: Option<usize>,
    seed: Option<u64>,
    out: Option<&Path>,
) -> Result<ExitCode, Failure> {
    let text = match (family, objects, seed) {
        ("mobile_blocked", Some(n), None) => crate::generate::mobile_blocked(n)?,
        ("mobile_blocked", _, _) => {
            return Err("mobile_blocked scenes take --objects N (and no --seed)".to_owned());
        }
        (f, None, Some(k)) if crate::generate::CAGE_FAMILIES.contains(&f) => {
            crate::generate::cage(f, k, registry)?
        }
        (f, _, _) if crate::generate::CAGE_FAMILIES.contains(&f) => {
            return Err(format!("{f} instances take --seed K (and no --objects)"));
        }
        (other, _, _) => {
            return Err(format!(
                "unknown scene family `{other}`, expected `mobile_blocked`, {}",
                crate::generate::CAGE_FAMILIES.join(", ")
            ));
        }
    };
    match out {
        Some(path) => std::fs::write(path, text)
            .map_err(|e| format!("{}: cannot write the scenario: {e}", path.display()))?,
        None => print!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}
