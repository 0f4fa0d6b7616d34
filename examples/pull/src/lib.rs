//! A mopl plugin written outside the mopl workspace: a new kind of manipulation, the `pull`
//! primitive for a holonomic base, with a contact kind of its own, and the crate's own `mopl`
//! program (`src/main.rs`).
//!
//! The key decision: nothing in the mopl crates changes, and the validator still judges every
//! pull by itself. The primitive ([`Pull`]) implements `mopl_core::Primitive`; the contact kind
//! ([`contact_kind`]) is declared from rules the validator knows (the object slides along one
//! straight line on its support, the tool touching it from ahead: a push's rules with the
//! other side), so no code of this crate runs when a plan is checked. [`register`] adds both
//! to a `mopl_scenarios::Registry`, and a scenario names the primitive like a built-in one:
//!
//! ```ron
//! primitives: [(kind: "transit"), (kind: "pull", params: (stand_off: 0.41))],
//! ```
//!
//! ```
//! let mut registry = mopl_scenarios::Registry::empty();
//! mopl_pull::register(&mut registry).unwrap();
//! assert!(registry.names(mopl_scenarios::PluginKind::Primitive).contains(&"pull"));
//! assert!(registry.contact_kinds().any(|k| k.name == "pull"));
//! ```

pub mod pull;

use mopl_core::contact::{ContactKind, Motion, ObjectRules, Side, Touch, When};
use mopl_scenarios::{Params, Registry, RegistryError};

pub use pull::{Pull, PullParams};

/// The name scenario files give the primitive's kind, and the name of its contact kind.
pub const KIND: &str = "pull";

/// The contact kind of a pull: the object slides along the straight line from where the
/// segment starts it to where it ends it, never back, on one support, keeping its height and
/// yaw; one of the robot's tool links touches it throughout, ahead of its centre along the
/// motion.
pub fn contact_kind() -> ContactKind {
    ContactKind::with_object(
        KIND,
        ObjectRules {
            motion: Motion::Slides { straight: true },
            touch: Some(Touch {
                when: When::Throughout,
                side: Side::Ahead,
            }),
        },
    )
}

/// Registers the `pull` primitive and its contact kind; fails when a name is taken.
pub fn register(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.register_contact_kind(contact_kind())?;
    registry.register_primitive(KIND, |params: &Params<'_>, ctx| {
        // The factory deserializes its own parameters; errors point into the scenario file.
        let p: PullParams = params.parse()?;
        Ok(Box::new(Pull::new(ctx.name.clone(), p)?))
    })
}
