//! The registry as a third-party crate sees it: duplicate names are refused, and a primitive
//! defined outside the mopl crates is registered, named in a scenario file and built.

use mopl_core::{Config, Primitive, PrimitiveKind, Problem, PropagateCtx, Propagation};
use mopl_scenarios::{
    FactoryCtx, Params, PluginError, PluginKind, Registry, RegistryError, bundled, load_str,
};
use serde::Deserialize;

/// A toy primitive with parameters of its own.
struct Hop {
    name: String,
    reach: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HopParams {
    reach: f64,
}

impl Primitive for Hop {
    fn name(&self) -> &str {
        &self.name
    }
    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transit
    }
    fn is_useful(&self, from: &Config, towards: &Config, _: &Problem) -> bool {
        from.robot_distance(towards) <= self.reach
    }
    fn propagate(&self, _: &Config, _: &Config, _: &mut PropagateCtx) -> Propagation {
        Propagation::default()
    }
}

fn hop_factory(params: &Params<'_>, ctx: &FactoryCtx) -> Result<Box<dyn Primitive>, PluginError> {
    let p: HopParams = params.parse()?;
    if p.reach.is_nan() || p.reach <= 0.0 {
        return Err(PluginError::field(
            "reach",
            format!("reach must be > 0, got {}", p.reach),
        ));
    }
    Ok(Box::new(Hop {
        name: ctx.name.clone(),
        reach: p.reach,
    }))
}

fn registry_with_hop() -> Registry {
    let mut r = Registry::with_defaults();
    r.register_primitive("hop", hop_factory).unwrap();
    r
}

/// The bundled scenario with one more primitive entry.
fn with_primitive(entry: &str) -> String {
    let base = bundled::get("mobile_blocked").unwrap();
    base.replacen(
        "(kind: \"transit\"),",
        &format!("(kind: \"transit\"),\n        {entry},"),
        1,
    )
}

#[test]
fn duplicate_registration_is_an_error() {
    let mut r = Registry::with_defaults();
    let e = r.register_primitive("push", hop_factory).unwrap_err();
    assert_eq!(
        e,
        RegistryError::Duplicate {
            kind: PluginKind::Primitive,
            name: "push".into()
        }
    );
    assert_eq!(
        e.to_string(),
        "a primitive named `push` is already registered"
    );
    r.register_primitive("hop", hop_factory).unwrap();
    assert!(r.register_primitive("hop", hop_factory).is_err());
    assert!(matches!(
        r.register_primitive("", hop_factory),
        Err(RegistryError::EmptyName { .. })
    ));
    // The same name under another kind is fine.
    r.register_robot("push", |_, _| Err(PluginError::field("x", "never built")))
        .unwrap();
}

#[test]
fn a_custom_primitive_builds_from_a_scenario() {
    let text = with_primitive("(kind: \"hop\", name: \"long_hop\", params: (reach: 2.0))");
    let b = load_str(&text, "t.ron", None)
        .unwrap()
        .build(&registry_with_hop())
        .unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = b.problem.primitives.iter().map(|p| p.name()).collect();
    assert_eq!(names, ["transit", "long_hop", "push"]);
    let hop = b.problem.primitive("long_hop").unwrap();
    let mut far = b.problem.start.clone();
    far.robot = vec![-1.9, 1.9];
    assert!(!hop.is_useful(&b.problem.start, &far, &b.problem));
    assert_eq!(b.problem.robot.name(), "planar_base");
}

#[test]
fn unregistered_custom_primitive_is_unknown() {
    let text = with_primitive("(kind: \"hop\", params: (reach: 2.0))");
    let e = load_str(&text, "t.ron", None)
        .unwrap()
        .build(&Registry::with_defaults())
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("primitives[1].kind: unknown primitive kind `hop`"),
        "{e}"
    );
}

#[test]
fn custom_parameter_errors_point_into_the_file() {
    let text = with_primitive("(kind: \"hop\", params: (reech: 2.0))");
    let e = load_str(&text, "t.ron", None)
        .unwrap()
        .build(&registry_with_hop())
        .unwrap_err();
    let m = e.to_string();
    let off = text.find("reech").unwrap();
    let line = text[..off].matches('\n').count() + 1;
    let col = off - text[..off].rfind('\n').unwrap();
    assert!(
        m.starts_with(&format!(
            "t.ron:{line}:{col}: primitives[1].params.reech: unknown field"
        )),
        "{m}"
    );
    assert!(m.ends_with("(did you mean `reach`?)"), "{m}");

    let text = with_primitive("(kind: \"hop\", params: (reach: -2.0))");
    let e = load_str(&text, "t.ron", None)
        .unwrap()
        .build(&registry_with_hop())
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("primitives[1].params.reach: primitive `hop`: reach must be > 0"),
        "{e}"
    );

    // Parameters left out read as `()`: the error is a missing field, at the entry.
    let text = with_primitive("(kind: \"hop\")");
    let e = load_str(&text, "t.ron", None)
        .unwrap()
        .build(&registry_with_hop())
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("primitives[1]: expected field `reach`"),
        "{e}"
    );
}

#[test]
fn duplicate_instance_names_are_an_error() {
    let text = with_primitive("(kind: \"hop\", name: \"transit\", params: (reach: 1.0))");
    let e = load_str(&text, "t.ron", None)
        .unwrap()
        .build(&registry_with_hop())
        .unwrap_err();
    assert!(
        e.to_string().contains(
            "primitives[1].name: expected a name not used before, found `transit`, already used \
             by primitives[0]"
        ),
        "{e}"
    );
}

#[test]
fn factories_can_be_tested_alone() {
    let params = Params::from_ron("(reach: 0.5)").unwrap();
    let hop = hop_factory(&params, &FactoryCtx::new("h", None)).unwrap();
    assert_eq!(hop.name(), "h");
    assert!(hop_factory(&Params::none(), &FactoryCtx::new("h", None)).is_err());
}

/// The serial-chain robot from the built-in KUKA model: seven joints, the tool where the model
/// puts it, and IK through the `Robot` trait.
#[test]
fn builds_the_builtin_kuka_arm() {
    let registry = mopl_scenarios::Registry::with_defaults();
    let factory = registry.robot("serial_chain").unwrap();
    let params = mopl_scenarios::registry::Params::from_ron(
        "(urdf: \"kuka_lwr4\", chain: (tool: ((0.0, 0.0, 0.285), (0.0, 0.0, 0.0))))",
    )
    .unwrap();
    let robot = factory(
        &params,
        &mopl_scenarios::registry::FactoryCtx::new("serial_chain", None),
    )
    .unwrap();
    assert_eq!(robot.dof(), 7);
    let tool = robot.tool_pose(&[0.0; 7]);
    // The arm stretched upwards: base 0.11 + 0.2 + 0.2 + 0.2 + 0.2 + 0.19 + 0.078 + tool 0.285.
    assert!((tool.translation.vector.z - 1.463).abs() < 1e-9, "{tool}");
    assert!(robot.ik().is_some());
}

/// A URDF file that is not there is an error that names the file, not a panic.
#[test]
fn a_missing_urdf_file_is_named() {
    let registry = mopl_scenarios::Registry::with_defaults();
    let factory = registry.robot("serial_chain").unwrap();
    let params =
        mopl_scenarios::registry::Params::from_ron("(urdf: \"no/such/arm.urdf\")").unwrap();
    let err = factory(
        &params,
        &mopl_scenarios::registry::FactoryCtx::new("serial_chain", None),
    )
    .expect_err("a missing file is an error");
    assert!(err.to_string().contains("no/such/arm.urdf"), "{err}");
}
