//! Scenario files for mopl: RON spec types, the loader, the registry of plugin factories and
//! the bundled scenarios.
//!
//! The key decision: configuration happens in two stages. [`load()`] reads a file into a
//! [`Scenario`] whose text is checked against the plain [`spec`] types (syntax, field names,
//! types); [`Scenario::build`] then validates values, resolves plugin names through an explicit
//! [`Registry`] and builds the runtime objects ([`Built`]). Plugin parameters stay raw RON
//! until their factory deserializes them, so a third-party plugin brings its own parameter type
//! and no mopl crate changes. Every error names the file, line, column and spec path.
//!
//! ```
//! # #[cfg(feature = "defaults")] {
//! let scenario = mopl_scenarios::load("mobile_blocked").unwrap();
//! let built = scenario.build(&mopl_scenarios::Registry::with_defaults()).unwrap();
//! assert_eq!(built.problem.objects.len(), 4);
//! # }
//! ```
//!
//! This is the only mopl crate that knows RON or reads files.
//!
//! Features: without any (`default-features = false`), the loader, the registry, plan files and
//! the conformance runner, on mopl-core alone: what a crate that registers plugins needs.
//! `defaults` adds the plugins of mopl-robots, mopl-primitives and mopl-planners
//! (`Registry::with_defaults`); `cli` (on by default) the whole `mopl` program as a library,
//! [`cli::main`], so a plugin crate's binary of a few lines is `mopl` with its plugins.

pub mod bundled;
pub mod conformance;
pub mod error;
pub mod generate;
pub mod limits;
pub mod planfile;
pub mod registry;
#[cfg(feature = "defaults")]
pub mod roadmap_file;
pub mod spec;

#[cfg(feature = "cli")]
pub mod cli;

mod build;
mod check;
#[cfg(feature = "defaults")]
mod defaults;
mod load;
mod locate;
mod suggest;

pub use build::Built;
pub use check::{Located, describe_robot};
pub use error::{Location, PluginError, RegistryError, ScenarioError};
pub use load::{Scenario, load, load_path, load_str};
pub use registry::{
    Factory, FactoryCtx, IndexFactory, MetricFactory, Params, PlannerFactory, PluginKind,
    PrimitiveFactory, Registry, RobotFactory, SamplerFactory,
};
pub use suggest::{edit_distance, nearest};
