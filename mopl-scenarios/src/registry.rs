//! The plugin registry: for each plugin kind (robot, primitive, sampler, metric, index,
//! planner) a map from the name a scenario file writes to a factory that deserializes its own
//! parameters, and the contact kinds plugins declare.
//!
//! Registration is explicit: a program starts from `Registry::with_defaults` (feature
//! `defaults`) or [`Registry::empty`] and adds its own factories and contact kinds; nothing
//! registers itself before `main`.
//!
//! ```
//! # #[cfg(feature = "defaults")] {
//! use mopl_scenarios::{Registry, PluginError};
//! use mopl_primitives::{Transit, TransitParams};
//!
//! let mut registry = Registry::with_defaults();
//! registry
//!     .register_primitive("my_transit", |params, ctx| {
//!         let p: TransitParams = params.parse()?;
//!         Ok(Box::new(Transit::new(ctx.name.clone(), p)))
//!     })
//!     .unwrap();
//! assert!(registry.names(mopl_scenarios::PluginKind::Primitive).contains(&"my_transit"));
//! # }
//! ```

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mopl_core::{ContactKind, IndexBuilder, Metric, Planner, Primitive, Robot, Sampler};
use ron::value::RawValue;
use serde::de::DeserializeOwned;

use crate::error::{PluginError, RegistryError};
use crate::suggest::nearest;

/// The kinds of plugins a scenario names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PluginKind {
    /// A robot model.
    Robot,
    /// A manipulation primitive.
    Primitive,
    /// A sampler of the composed space.
    Sampler,
    /// A metric on the composed space.
    Metric,
    /// A nearest-neighbour index.
    Index,
    /// A planner.
    Planner,
}

impl fmt::Display for PluginKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PluginKind::Robot => "robot",
            PluginKind::Primitive => "primitive",
            PluginKind::Sampler => "sampler",
            PluginKind::Metric => "metric",
            PluginKind::Index => "index",
            PluginKind::Planner => "planner",
        })
    }
}

/// A plugin's parameters as written in the scenario file, not yet deserialized.
#[derive(Debug, Clone, Copy)]
pub struct Params<'a> {
    raw: Option<&'a RawValue>,
    offset: usize,
}

impl<'a> Params<'a> {
    /// Parameters read from a RON text: `raw` (absent = `()`) lies at byte `offset` of that
    /// text, which lets errors be reported at file positions.
    pub fn new(raw: Option<&'a RawValue>, offset: usize) -> Self {
        Params { raw, offset }
    }

    /// Parameters from a standalone RON string (for tests of a factory); positions in errors
    /// are then relative to `ron`.
    pub fn from_ron(ron: &'a str) -> Result<Self, PluginError> {
        let raw = RawValue::from_ron(ron).map_err(|e| PluginError::Params {
            offset: crate::locate::offset_of_position(ron, e.span.start),
            error: e.code,
        })?;
        Ok(Params::new(Some(raw), 0))
    }

    /// No parameters written: factories see `()`.
    pub fn none() -> Self {
        Params::new(None, 0)
    }

    /// The RON text of the parameters, if any were written.
    pub fn raw(&self) -> Option<&'a RawValue> {
        self.raw
    }

    /// Deserializes the parameters into the plugin's own type. Parameters left out of the file
    /// read as `()`, so a type whose fields all have defaults needs none. `Option` fields take
    /// bare values (ron's `implicit_some` is on). Errors carry the position in the file.
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, PluginError> {
        let text = self.raw.map_or("()", RawValue::get_ron);
        crate::load::ron_options()
            .from_str(text)
            .map_err(|e| PluginError::Params {
                // A missing value has no text of its own: report at its parent.
                offset: match self.raw {
                    Some(_) => self.offset + crate::locate::offset_of_position(text, e.span.start),
                    None => self.offset,
                },
                error: e.code,
            })
    }
}

/// What a factory knows about the plugin instance it builds.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct FactoryCtx {
    /// The instance name: the spec's `name`, else its `kind`. Primitives label their segments
    /// with it, and samplers, metrics and planners report it as their `name()`.
    pub name: String,
    /// Directory of the scenario file, for files it refers to (URDF, meshes); `None` for
    /// bundled scenarios and text loaded from memory.
    pub base_dir: Option<PathBuf>,
}

impl FactoryCtx {
    /// A context for the instance `name` of a scenario in `base_dir`.
    pub fn new(name: impl Into<String>, base_dir: Option<&Path>) -> Self {
        FactoryCtx {
            name: name.into(),
            base_dir: base_dir.map(Path::to_path_buf),
        }
    }

    /// `path` resolved against the scenario's directory (unchanged when absolute or when there
    /// is no directory).
    pub fn resolve(&self, path: &Path) -> PathBuf {
        match &self.base_dir {
            Some(dir) if path.is_relative() => dir.join(path),
            _ => path.to_path_buf(),
        }
    }
}

/// A factory: builds one plugin instance of type `T` from its parameters.
pub type Factory<T> = Box<dyn Fn(&Params<'_>, &FactoryCtx) -> Result<T, PluginError> + Send + Sync>;
/// Builds a robot.
pub type RobotFactory = Factory<Arc<dyn Robot>>;
/// Builds a primitive.
pub type PrimitiveFactory = Factory<Box<dyn Primitive>>;
/// Builds a sampler.
pub type SamplerFactory = Factory<Box<dyn Sampler>>;
/// Builds a metric.
pub type MetricFactory = Factory<Box<dyn Metric>>;
/// Builds a nearest-neighbour index builder.
pub type IndexFactory = Factory<Box<dyn IndexBuilder>>;
/// Builds a planner.
pub type PlannerFactory = Factory<Box<dyn Planner>>;

/// Factories of one kind, sorted by name so that listings are stable, and the old names some
/// of them went by.
struct Table<T> {
    kind: PluginKind,
    map: BTreeMap<String, Factory<T>>,
    renamed: BTreeMap<String, String>,
}

impl<T> Table<T> {
    fn new(kind: PluginKind) -> Self {
        Table {
            kind,
            map: BTreeMap::new(),
            renamed: BTreeMap::new(),
        }
    }

    fn insert(&mut self, name: String, f: Factory<T>) -> Result<(), RegistryError> {
        if name.is_empty() {
            return Err(RegistryError::EmptyName { kind: self.kind });
        }
        if self.map.contains_key(&name) || self.renamed.contains_key(&name) {
            return Err(RegistryError::Duplicate {
                kind: self.kind,
                name,
            });
        }
        self.map.insert(name, f);
        Ok(())
    }

    fn rename(&mut self, old: String, new: String) -> Result<(), RegistryError> {
        if old.is_empty() {
            return Err(RegistryError::EmptyName { kind: self.kind });
        }
        if self.map.contains_key(&old) || self.renamed.contains_key(&old) {
            return Err(RegistryError::Duplicate {
                kind: self.kind,
                name: old,
            });
        }
        self.renamed.insert(old, new);
        Ok(())
    }

    fn get(&self, name: &str) -> Result<&Factory<T>, RegistryError> {
        if let Some(new) = self.renamed.get(name) {
            return Err(RegistryError::Renamed {
                kind: self.kind,
                old: name.to_string(),
                new: new.clone(),
            });
        }
        self.map.get(name).ok_or_else(|| RegistryError::Unknown {
            kind: self.kind,
            name: name.to_string(),
            known: self.map.keys().cloned().collect(),
            suggestion: nearest(name, self.map.keys().map(String::as_str)),
        })
    }

    fn names(&self) -> Vec<&str> {
        self.map.keys().map(String::as_str).collect()
    }
}

/// Name → factory, one map per plugin kind, and the declared contact kinds.
pub struct Registry {
    robots: Table<Arc<dyn Robot>>,
    primitives: Table<Box<dyn Primitive>>,
    samplers: Table<Box<dyn Sampler>>,
    metrics: Table<Box<dyn Metric>>,
    indexes: Table<Box<dyn IndexBuilder>>,
    planners: Table<Box<dyn Planner>>,
    contact_kinds: BTreeMap<String, ContactKind>,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Registry")
            .field("robots", &self.robots.names())
            .field("primitives", &self.primitives.names())
            .field("samplers", &self.samplers.names())
            .field("metrics", &self.metrics.names())
            .field("indexes", &self.indexes.names())
            .field("planners", &self.planners.names())
            .field(
                "contact_kinds",
                &self.contact_kinds.keys().collect::<Vec<_>>(),
            )
            .finish()
    }
}

#[cfg(feature = "defaults")]
impl Default for Registry {
    /// The same as [`Registry::with_defaults`].
    fn default() -> Self {
        Registry::with_defaults()
    }
}

impl Registry {
    /// A registry with no factories and no contact kind besides `free`.
    pub fn empty() -> Self {
        Registry {
            robots: Table::new(PluginKind::Robot),
            primitives: Table::new(PluginKind::Primitive),
            samplers: Table::new(PluginKind::Sampler),
            metrics: Table::new(PluginKind::Metric),
            indexes: Table::new(PluginKind::Index),
            planners: Table::new(PluginKind::Planner),
            contact_kinds: BTreeMap::new(),
        }
    }

    /// A registry with the plugins of the mopl crates (feature `defaults`): robots
    /// `planar_base` and `serial_chain`; primitives `transit`, `push`, `pickup` and
    /// `transfer_rigid`; contact kinds `push` and `hold`; sampler `focus`; metric `summed`;
    /// indexes `linear` and `bucketed`; planners `mopl_rrt`, `rmr_star` and `ptr`. The
    /// sampler and planner once called `mopl` are refused under that name with the new one.
    #[cfg(feature = "defaults")]
    pub fn with_defaults() -> Self {
        let mut r = Registry::empty();
        crate::defaults::register(&mut r)
            .unwrap_or_else(|e| unreachable!("default plugin names are distinct: {e}"));
        r
    }

    /// Registers a robot factory under `name`; a name already taken is an error.
    pub fn register_robot<F>(&mut self, name: impl Into<String>, f: F) -> Result<(), RegistryError>
    where
        F: Fn(&Params<'_>, &FactoryCtx) -> Result<Arc<dyn Robot>, PluginError>
            + Send
            + Sync
            + 'static,
    {
        self.robots.insert(name.into(), Box::new(f))
    }

    /// Registers a primitive factory under `name`; a name already taken is an error.
    pub fn register_primitive<F>(
        &mut self,
        name: impl Into<String>,
        f: F,
    ) -> Result<(), RegistryError>
    where
        F: Fn(&Params<'_>, &FactoryCtx) -> Result<Box<dyn Primitive>, PluginError>
            + Send
            + Sync
            + 'static,
    {
        self.primitives.insert(name.into(), Box::new(f))
    }

    /// Registers a sampler factory under `name`; a name already taken is an error.
    pub fn register_sampler<F>(
        &mut self,
        name: impl Into<String>,
        f: F,
    ) -> Result<(), RegistryError>
    where
        F: Fn(&Params<'_>, &FactoryCtx) -> Result<Box<dyn Sampler>, PluginError>
            + Send
            + Sync
            + 'static,
    {
        self.samplers.insert(name.into(), Box::new(f))
    }

    /// Registers a metric factory under `name`; a name already taken is an error.
    pub fn register_metric<F>(&mut self, name: impl Into<String>, f: F) -> Result<(), RegistryError>
    where
        F: Fn(&Params<'_>, &FactoryCtx) -> Result<Box<dyn Metric>, PluginError>
            + Send
            + Sync
            + 'static,
    {
        self.metrics.insert(name.into(), Box::new(f))
    }

    /// Registers a nearest-neighbour index factory under `name`; a name already taken is an
    /// error.
    pub fn register_index<F>(&mut self, name: impl Into<String>, f: F) -> Result<(), RegistryError>
    where
        F: Fn(&Params<'_>, &FactoryCtx) -> Result<Box<dyn IndexBuilder>, PluginError>
            + Send
            + Sync
            + 'static,
    {
        self.indexes.insert(name.into(), Box::new(f))
    }

    /// Declares a contact kind: problems built with this registry know it, and the validator
    /// checks its rules. Its name must be new (`free` is always there).
    pub fn register_contact_kind(&mut self, kind: ContactKind) -> Result<(), RegistryError> {
        kind.check()?;
        if kind.name == mopl_core::contact::FREE || self.contact_kinds.contains_key(&kind.name) {
            return Err(RegistryError::ContactKind(
                mopl_core::contact::ContactKindError::Duplicate { name: kind.name },
            ));
        }
        self.contact_kinds.insert(kind.name.clone(), kind);
        Ok(())
    }

    /// The declared contact kinds (besides `free`), sorted by name.
    pub fn contact_kinds(&self) -> impl Iterator<Item = &ContactKind> {
        self.contact_kinds.values()
    }

    /// Registers a planner factory under `name`; a name already taken is an error.
    pub fn register_planner<F>(
        &mut self,
        name: impl Into<String>,
        f: F,
    ) -> Result<(), RegistryError>
    where
        F: Fn(&Params<'_>, &FactoryCtx) -> Result<Box<dyn Planner>, PluginError>
            + Send
            + Sync
            + 'static,
    {
        self.planners.insert(name.into(), Box::new(f))
    }

    /// The robot factory named `name`; unknown names list the known ones.
    pub fn robot(&self, name: &str) -> Result<&RobotFactory, RegistryError> {
        self.robots.get(name)
    }

    /// The primitive factory named `name`; unknown names list the known ones.
    pub fn primitive(&self, name: &str) -> Result<&PrimitiveFactory, RegistryError> {
        self.primitives.get(name)
    }

    /// The sampler factory named `name`; unknown names list the known ones.
    pub fn sampler(&self, name: &str) -> Result<&SamplerFactory, RegistryError> {
        self.samplers.get(name)
    }

    /// The metric factory named `name`; unknown names list the known ones.
    pub fn metric(&self, name: &str) -> Result<&MetricFactory, RegistryError> {
        self.metrics.get(name)
    }

    /// The index factory named `name`; unknown names list the known ones.
    pub fn index(&self, name: &str) -> Result<&IndexFactory, RegistryError> {
        self.indexes.get(name)
    }

    /// The planner factory named `name`; unknown names list the known ones.
    pub fn planner(&self, name: &str) -> Result<&PlannerFactory, RegistryError> {
        self.planners.get(name)
    }

    /// Retires the name `old` of a plugin of `kind` now registered as `new`: a scenario that
    /// still writes `old` is refused with an error naming `new`, rather than told the name is
    /// unknown. `old` must not be registered itself.
    pub fn register_renamed(
        &mut self,
        kind: PluginKind,
        old: impl Into<String>,
        new: impl Into<String>,
    ) -> Result<(), RegistryError> {
        let (old, new) = (old.into(), new.into());
        match kind {
            PluginKind::Robot => self.robots.rename(old, new),
            PluginKind::Primitive => self.primitives.rename(old, new),
            PluginKind::Sampler => self.samplers.rename(old, new),
            PluginKind::Metric => self.metrics.rename(old, new),
            PluginKind::Index => self.indexes.rename(old, new),
            PluginKind::Planner => self.planners.rename(old, new),
        }
    }

    /// The registered names of one kind, sorted.
    pub fn names(&self, kind: PluginKind) -> Vec<&str> {
        match kind {
            PluginKind::Robot => self.robots.names(),
            PluginKind::Primitive => self.primitives.names(),
            PluginKind::Sampler => self.samplers.names(),
            PluginKind::Metric => self.metrics.names(),
            PluginKind::Index => self.indexes.names(),
            PluginKind::Planner => self.planners.names(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "defaults")]
    #[test]
    fn defaults_are_registered() {
        let r = Registry::with_defaults();
        assert_eq!(r.names(PluginKind::Robot), ["planar_base", "serial_chain"]);
        assert_eq!(
            r.names(PluginKind::Primitive),
            ["pickup", "push", "transfer_rigid", "transit"]
        );
        assert_eq!(r.names(PluginKind::Sampler), ["focus"]);
        assert_eq!(r.names(PluginKind::Metric), ["summed"]);
        assert_eq!(
            r.names(PluginKind::Planner),
            ["mopl_rrt", "ptr", "rmr_star"]
        );
        assert_eq!(r.names(PluginKind::Index), ["bucketed", "linear"]);
        let kinds: Vec<&str> = r.contact_kinds().map(|k| k.name.as_str()).collect();
        assert_eq!(kinds, ["hold", "push"]);
        assert!(Registry::empty().names(PluginKind::Robot).is_empty());
    }

    #[test]
    fn contact_kinds_are_declared_once() {
        let mut r = Registry::empty();
        r.register_contact_kind(ContactKind::push()).unwrap();
        assert!(r.register_contact_kind(ContactKind::push()).is_err());
        assert!(r.register_contact_kind(ContactKind::free()).is_err());
        let bad = ContactKind {
            name: "No Good".into(),
            ..ContactKind::hold()
        };
        assert!(r.register_contact_kind(bad).is_err());
    }

    #[cfg(feature = "defaults")]
    #[test]
    fn unknown_names_list_known_ones() {
        let r = Registry::with_defaults();
        let e = r.primitive("pushh").err().unwrap();
        assert_eq!(
            e.to_string(),
            "unknown primitive kind `pushh`, expected `pickup`, `push`, `transfer_rigid` or `transit` (did you mean `push`?)"
        );
    }

    #[cfg(feature = "defaults")]
    #[test]
    fn old_names_are_refused_with_the_new_one() {
        let r = Registry::with_defaults();
        let e = r.planner("mopl").err().unwrap();
        assert_eq!(
            e.to_string(),
            "the planner kind `mopl` is now called `mopl_rrt`: write `kind: \"mopl_rrt\"`"
        );
        assert!(
            r.sampler("mopl")
                .err()
                .unwrap()
                .to_string()
                .contains("`focus`")
        );
        let mut r = r;
        assert!(r.register_renamed(PluginKind::Planner, "ptr", "x").is_err());
        assert!(
            r.register_renamed(PluginKind::Planner, "mopl", "x")
                .is_err()
        );
        assert!(r.register_planner("mopl", |_, _| unreachable!()).is_err());
    }

    #[test]
    fn params_errors_are_positioned() {
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct P {
            a: f64,
        }
        let p = Params::from_ron("(\n  b: 1)").unwrap();
        match p.parse::<P>().unwrap_err() {
            PluginError::Params { offset, error } => {
                assert_eq!(offset, 4);
                assert!(matches!(error, ron::Error::NoSuchStructField { .. }));
            }
            e => panic!("{e}"),
        }
        assert!(Params::none().parse::<P>().is_err());
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Empty {}
        assert!(Params::none().parse::<Empty>().is_ok());
    }
}
