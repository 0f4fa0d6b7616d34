//! `Scenario::build`: validates the spec's values, resolves plugin names through the
//! [`Registry`], and assembles the runtime [`Problem`], the planner and the sampler, metric
//! and index it uses; `Scenario::build_problem`, the problem alone, for checking and drawing
//! plans.

use std::collections::HashMap;
use std::fmt;
use std::path::Path;
use std::time::Duration;

use mopl_core::problem::ProblemParts;
use mopl_core::{
    Config, ContactKinds, CoreError, Goal, IndexBuilder, Metric, Object, ObjectGoal, ObjectPose,
    Outcome, PlanContext, Planner, Primitive, Problem, Sampler, TaskError, Termination,
};

use crate::error::{PluginError, RegistryError, ScenarioError};
use crate::load::{Scenario, Source};
use crate::registry::{Factory, FactoryCtx, Params, PluginKind, Registry};
use crate::spec::{PluginSpec, ScenarioSpec};

mod world;

/// Goal tolerance when the file gives none.
const DEFAULT_GOAL_TOLERANCE: f64 = 1e-6;

/// A scenario turned into runtime objects, ready to plan.
pub struct Built {
    /// The task.
    pub problem: Problem,
    /// The sampler the scenario names, when the planner uses one.
    pub sampler: Option<Box<dyn Sampler>>,
    /// The metric the scenario names, when the planner uses one.
    pub metric: Option<Box<dyn Metric>>,
    /// The index the scenario names, if any.
    pub index: Option<Box<dyn IndexBuilder>>,
    /// The planner the scenario names.
    pub planner: Box<dyn Planner>,
    /// The scenario's default planning budget.
    pub timeout: Duration,
}

impl fmt::Debug for Built {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Built")
            .field("problem", &self.problem)
            .field("sampler", &self.sampler.as_ref().map(|s| s.name()))
            .field("metric", &self.metric.as_ref().map(|m| m.name()))
            .field("index", &self.index.as_ref().map(|i| i.name()))
            .field("planner", &self.planner.name())
            .field("timeout", &self.timeout)
            .finish()
    }
}

impl Built {
    /// What one run of the planner is handed: the problem, its plugins, `termination`, `seed`.
    pub fn context(&self, termination: Termination, seed: u64) -> PlanContext<'_> {
        PlanContext {
            problem: &self.problem,
            sampler: self.sampler.as_deref(),
            metric: self.metric.as_deref(),
            index: self.index.as_deref(),
            termination,
            seed,
        }
    }

    /// One run of the planner.
    pub fn plan(&self, termination: Termination, seed: u64) -> Outcome {
        self.planner.plan(&self.context(termination, seed))
    }
}

impl Scenario {
    /// Validates the scenario and builds its problem and plugins with `registry`'s factories.
    /// Errors point at the offending place in the file.
    pub fn build(&self, registry: &Registry) -> Result<Built, ScenarioError> {
        let spec = self.parse()?;
        self.builder(registry).build(&spec)
    }

    /// The problem alone, for checking and drawing plans: the robot, the scene, the goal, the
    /// contact kinds and the labels segments may carry (the primitives' and the planner's
    /// names, their plugins not built). A plan can be validated with it wherever the robot's
    /// plugin is registered, whoever made the plan.
    pub fn build_problem(&self, registry: &Registry) -> Result<Problem, ScenarioError> {
        let spec = self.parse()?;
        let b = self.builder(registry);
        let mut labels: Vec<String> = spec
            .primitives
            .iter()
            .map(|p| p.instance_name().to_owned())
            .collect();
        labels.push(spec.planner.instance_name().to_owned());
        b.problem(&spec, Vec::new(), labels)
    }

    fn builder<'a>(&'a self, registry: &'a Registry) -> Builder<'a> {
        Builder {
            src: Source::new(self.text(), self.origin()),
            text: self.text(),
            registry,
            base_dir: self.base_dir(),
        }
    }
}

struct Builder<'a> {
    src: Source<'a>,
    text: &'a str,
    registry: &'a Registry,
    base_dir: Option<&'a Path>,
}

type R<T> = Result<T, ScenarioError>;

/// The movable objects, their start poses and their goals.
struct Objects {
    objects: Vec<Object>,
    starts: Vec<ObjectPose>,
    goals: Vec<ObjectGoal>,
}

impl Builder<'_> {
    fn build(&self, spec: &ScenarioSpec) -> R<Built> {
        self.positive("timeout", spec.timeout)?;
        let timeout = Duration::try_from_secs_f64(spec.timeout).map_err(|_| {
            self.invalid(
                "timeout",
                "a number of seconds that fits a duration",
                spec.timeout,
            )
        })?;
        let primitives = self.primitives(spec)?;
        let planner = self.plugin(
            "planner",
            PluginKind::Planner,
            &spec.planner,
            Registry::planner,
        )?;
        let specs = planner.specs();
        let planner_name = spec.planner.kind.as_str();
        let sampler = self.used(
            "sampler",
            PluginKind::Sampler,
            spec.sampler.as_ref(),
            specs.sampler.then_some("draws samples"),
            !specs.sampler,
            planner_name,
            Registry::sampler,
        )?;
        let mut metric = self.used(
            "metric",
            PluginKind::Metric,
            spec.metric.as_ref(),
            specs.metric.then_some("measures distances"),
            !specs.metric,
            planner_name,
            Registry::metric,
        )?;
        // An index is the planner's own choice unless the scenario makes it.
        let index = self.used(
            "index",
            PluginKind::Index,
            spec.index.as_ref(),
            None,
            !specs.index,
            planner_name,
            Registry::index,
        )?;
        let problem = self.problem(spec, primitives, vec![spec.planner.instance_name().into()])?;
        if let Some(m) = &mut metric {
            m.prepare(&problem);
        }
        planner
            .check(&problem)
            .map_err(|e| self.task_error(planner_name, e))?;
        Ok(Built {
            problem,
            sampler,
            metric,
            index,
            planner,
            timeout,
        })
    }

    /// The plugin of one of the planner's optional inputs: built when the scenario names it;
    /// an error when the planner `needs` one and the scenario names none, or `refuses` one
    /// (uses none) and the scenario names it.
    #[allow(clippy::too_many_arguments)]
    fn used<T>(
        &self,
        path: &str,
        kind: PluginKind,
        spec: Option<&PluginSpec>,
        needs: Option<&str>,
        refuses: bool,
        planner: &str,
        get: impl for<'r> Fn(&'r Registry, &str) -> Result<&'r Factory<T>, RegistryError>,
    ) -> R<Option<T>> {
        match (spec, needs) {
            (Some(_), _) if refuses => Err(ScenarioError::Plugin {
                at: self.src.at(path),
                kind,
                name: spec.map_or(String::new(), |s| s.kind.clone()),
                message: format!(
                    "planner `{planner}` uses no {kind}; leave `{path}` out of the scenario"
                ),
            }),
            (Some(s), _) => self.plugin(path, kind, s, get).map(Some),
            (None, Some(does)) => Err(ScenarioError::Plugin {
                at: self.src.at("planner"),
                kind: PluginKind::Planner,
                name: planner.to_owned(),
                message: format!(
                    "it {does}, so the scenario needs `{path}: (kind: …)`; registered {kind} \
                     kinds: {}",
                    self.registry.names(kind).join(", ")
                ),
            }),
            (None, None) => Ok(None),
        }
    }

    /// The problem of `spec` with `primitives` built and segments labelled `labels` allowed
    /// too.
    fn problem(
        &self,
        spec: &ScenarioSpec,
        primitives: Vec<Box<dyn Primitive>>,
        labels: Vec<String>,
    ) -> R<Problem> {
        let robot = self.plugin("robot", PluginKind::Robot, &spec.robot, Registry::robot)?;
        self.check_links(&*robot)?;
        // Obstacles and objects share one namespace: collision messages name them.
        let mut names = HashMap::new();
        let obstacles = self.obstacles(spec, &mut names)?;
        let objects = self.objects(spec, &mut names)?;
        let supports = self.supports(spec)?;
        let sampling_box = self.sampling_box(spec)?;
        let robot_goal = self.robot_vectors(spec, &*robot)?;
        let tolerance = spec.goal_tolerance.unwrap_or(DEFAULT_GOAL_TOLERANCE);
        self.positive("goal_tolerance", tolerance)?;
        self.positive("resolution", spec.resolution)?;
        let contact_kinds = self.contact_kinds(spec)?;
        let links: Vec<String> = robot.links().iter().map(|l| l.name.clone()).collect();
        Problem::new(ProblemParts {
            name: spec.name.clone(),
            robot,
            obstacles,
            objects: objects.objects,
            supports,
            sampling_box,
            primitives,
            contact_kinds,
            labels,
            start: Config {
                robot: spec.start.clone(),
                objects: objects.starts,
            },
            goal: Goal {
                robot: robot_goal,
                objects: objects.goals,
                tolerance,
            },
            resolution: spec.resolution,
        })
        .map_err(|e| self.core_error(spec, &links, e))
    }

    /// The registry's contact kinds and the file's: a kind declared in both must have the
    /// same rules.
    fn contact_kinds(&self, spec: &ScenarioSpec) -> R<ContactKinds> {
        let mut kinds: Vec<mopl_core::ContactKind> =
            self.registry.contact_kinds().cloned().collect();
        for (i, c) in spec.contacts.iter().enumerate() {
            let path = format!("contacts[{i}]");
            let k = c.kind();
            k.check().map_err(|e| ScenarioError::Invalid {
                at: self.src.at(&format!("{path}.name")),
                expected: "a contact kind name of lowercase letters, digits and `_`".into(),
                found: e.to_string(),
            })?;
            if spec.contacts[..i].iter().any(|o| o.name == c.name) {
                return Err(self.invalid(
                    &format!("{path}.name"),
                    "a contact kind not declared before",
                    format!("`{}` twice", c.name),
                ));
            }
            match kinds.iter().find(|r| r.name == k.name) {
                Some(r) if *r == k => {}
                Some(r) => {
                    return Err(self.invalid(
                        &path,
                        format!(
                            "the rules a registered plugin declares for `{}`: {:?}",
                            r.name, r.object
                        ),
                        format!("{:?}", k.object),
                    ));
                }
                None if k.name == mopl_core::contact::FREE && k.object.is_none() => {}
                None => kinds.push(k),
            }
        }
        ContactKinds::new(kinds).map_err(|e| ScenarioError::Parse {
            at: self.src.at("contacts"),
            message: e.to_string(),
        })
    }

    /// A planner's refusal of the task, at the part of the file it names.
    fn task_error(&self, planner: &str, e: TaskError) -> ScenarioError {
        let path = match &e {
            TaskError::Part { path, .. } => path.clone(),
            TaskError::Param(p) => match &p.param {
                Some(param) => format!("planner.params.{param}"),
                None => "planner.params".into(),
            },
            _ => "planner".into(),
        };
        ScenarioError::Plugin {
            at: self.src.at(&path),
            kind: PluginKind::Planner,
            name: planner.to_owned(),
            message: e.to_string(),
        }
    }

    fn primitives(&self, spec: &ScenarioSpec) -> R<Vec<Box<dyn mopl_core::Primitive>>> {
        let mut names = HashMap::new();
        let mut out = Vec::new();
        for (i, p) in spec.primitives.iter().enumerate() {
            let path = format!("primitives[{i}]");
            // Segments are labelled by instance name, so two instances must not share one.
            self.unique(&mut names, p.instance_name(), &path)?;
            let prim = self.plugin(&path, PluginKind::Primitive, p, Registry::primitive)?;
            if prim.name() != p.instance_name() {
                return Err(ScenarioError::Plugin {
                    at: self.src.at(&path),
                    kind: PluginKind::Primitive,
                    name: p.kind.clone(),
                    message: format!(
                        "the factory named its primitive `{}` instead of `{}` (FactoryCtx::name)",
                        prim.name(),
                        p.instance_name()
                    ),
                });
            }
            out.push(prim);
        }
        Ok(out)
    }

    /// Looks the plugin up and runs its factory; errors point into the plugin's entry.
    fn plugin<T>(
        &self,
        path: &str,
        kind: PluginKind,
        spec: &PluginSpec,
        get: impl for<'r> Fn(&'r Registry, &str) -> Result<&'r Factory<T>, RegistryError>,
    ) -> R<T> {
        let factory = get(self.registry, &spec.kind).map_err(|e| {
            let at = self.src.at(&format!("{path}.kind"));
            match e {
                RegistryError::Unknown {
                    name,
                    known,
                    suggestion,
                    ..
                } => ScenarioError::UnknownPlugin {
                    at,
                    kind,
                    name,
                    known,
                    suggestion,
                },
                other => ScenarioError::Parse {
                    at,
                    message: other.to_string(),
                },
            }
        })?;
        let offset = spec
            .params
            .and_then(|raw| {
                (raw.get_ron().as_ptr() as usize).checked_sub(self.text.as_ptr() as usize)
            })
            .filter(|o| *o <= self.text.len())
            .unwrap_or_else(|| self.src.offset_of(path));
        let params = Params::new(spec.params, offset);
        let ctx = FactoryCtx::new(spec.instance_name(), self.base_dir);
        factory(&params, &ctx).map_err(|e| match e {
            PluginError::Params { offset, error } => self.src.ron_error(offset, &error),
            PluginError::Invalid { field, message } => {
                let at = match field {
                    Some(f) => format!("{path}.params.{f}"),
                    None => format!("{path}.params"),
                };
                ScenarioError::Plugin {
                    at: self.src.at(&at),
                    kind,
                    name: spec.kind.clone(),
                    message,
                }
            }
        })
    }

    fn finite(&self, path: &str, v: f64) -> R<()> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.invalid(path, "a finite number", v))
        }
    }

    fn positive(&self, path: &str, v: f64) -> R<()> {
        if positive(v) {
            Ok(())
        } else {
            Err(self.invalid(path, "a finite number > 0", v))
        }
    }

    fn interval(&self, path: &str, (lo, hi): (f64, f64)) -> R<()> {
        self.finite(&format!("{path}[0]"), lo)?;
        self.finite(&format!("{path}[1]"), hi)?;
        if lo <= hi {
            Ok(())
        } else {
            Err(self.invalid(
                path,
                "an interval (lo, hi) with lo ≤ hi",
                format!("({lo}, {hi})"),
            ))
        }
    }

    fn point(&self, path: &str, p: (f64, f64, f64)) -> R<(f64, f64, f64)> {
        for (k, v) in [p.0, p.1, p.2].into_iter().enumerate() {
            self.finite(&format!("{path}[{k}]"), v)?;
        }
        Ok(p)
    }

    /// A direction: finite and not zero; normalised.
    fn unit_axis(&self, path: &str, p: (f64, f64, f64)) -> R<nalgebra::Unit<mopl_core::Vec3>> {
        let (x, y, z) = self.point(path, p)?;
        nalgebra::Unit::try_new(mopl_core::Vec3::new(x, y, z), 1e-9).ok_or_else(|| {
            self.invalid(
                path,
                "a direction (x, y, z) other than zero",
                format!("({x}, {y}, {z})"),
            )
        })
    }

    fn invalid(
        &self,
        path: &str,
        expected: impl Into<String>,
        found: impl fmt::Display,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            at: self.src.at(path),
            expected: expected.into(),
            found: found.to_string(),
        }
    }

    /// Points a core error at the part of the file most likely at fault: the robot's start when
    /// it names a robot link, else the start pose of an object it names.
    fn core_error(&self, spec: &ScenarioSpec, links: &[String], e: CoreError) -> ScenarioError {
        let text = e.to_string();
        let names = |n: &String| text.contains(&format!("`{n}`"));
        let object = spec.objects.iter().position(|o| names(&o.name));
        let path = match (&e, object) {
            (CoreError::Part { path, .. }, _) => path.clone(),
            (CoreError::StartInCollision { .. }, _) if links.iter().any(names) => "start".into(),
            (_, Some(i)) => format!("objects[{i}].start"),
            (CoreError::NotPositive { what, .. }, None) if what == "resolution" => {
                "resolution".into()
            }
            (CoreError::StartInCollision { .. } | CoreError::OutOfRange { .. }, None) => {
                "start".into()
            }
            _ => String::new(),
        };
        ScenarioError::Problem {
            at: self.src.at(&path),
            source: e,
        }
    }
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}
