//! A mopl plugin written outside the mopl workspace: the `sidestep` primitive, a transit that
//! moves a robot one joint at a time (an L-shaped path for a planar base).
//!
//! The key decision: nothing in the mopl crates changes. The primitive implements the public
//! `mopl_core::Primitive` trait, [`register`] adds its factory to a `mopl_scenarios::Registry`
//! under [`KIND`], and a scenario file names it like any built-in primitive:
//!
//! ```ron
//! primitives: [(kind: "sidestep", params: (order: Random))],
//! ```
//!
//! A program that plans such scenarios starts from `Registry::with_defaults()` and calls
//! [`register`] before building them:
//!
//! ```
//! let mut registry = mopl_scenarios::Registry::with_defaults();
//! mopl_sidestep::register(&mut registry).unwrap();
//! assert!(registry.names(mopl_scenarios::PluginKind::Primitive).contains(&"sidestep"));
//! ```

pub mod sidestep;

use mopl_scenarios::{Params, Registry, RegistryError};

pub use sidestep::{LegOrder, Sidestep, SidestepParams};

/// The name scenario files give the primitive's kind.
pub const KIND: &str = "sidestep";

/// Registers the `sidestep` primitive; fails when the name is taken.
pub fn register(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.register_primitive(KIND, |params: &Params<'_>, ctx| {
        // The factory deserializes its own parameters; errors point into the scenario file.
        let p: SidestepParams = params.parse()?;
        Ok(Box::new(Sidestep::new(ctx.name.clone(), p)))
    })
}
