//! The factories of the plugins that ship with mopl, registered by
//! [`Registry::with_defaults`](crate::Registry::with_defaults).

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use mopl_core::{ContactKind, LinearScanBuilder};
use mopl_planners::rmr::Roadmap;
use mopl_planners::{
    BucketIndexBuilder, FocusSampler, FocusSamplerParams, MoplRrt, MoplRrtParams, Ptr, PtrParams,
    RmrStar, RmrStarParams, SummedMetric,
};
use mopl_primitives::{
    Pickup, PickupParams, Push, PushParams, TransferRigid, TransferRigidParams, Transit,
    TransitParams,
};
use mopl_robots::serial::{IIWA14_URDF, KUKA_LWR4_URDF, MEKA_TORSO_ARM_URDF, PANDA_URDF};
use mopl_robots::{
    Packages, PlanarBase, PlanarBaseParams, RobotError, SerialChain, SerialChainParams,
};
use serde::Deserialize;

use crate::error::{PluginError, RegistryError};
use crate::registry::{PluginKind, Registry};

/// Registers every default plugin into `r`.
pub(crate) fn register(r: &mut Registry) -> Result<(), RegistryError> {
    r.register_contact_kind(ContactKind::push())?;
    r.register_contact_kind(ContactKind::hold())?;
    r.register_index("linear", |params, ctx| {
        let () = params.parse()?;
        Ok(Box::new(LinearScanBuilder::new(ctx.name.clone())))
    })?;
    r.register_index("bucketed", |params, ctx| {
        let () = params.parse()?;
        Ok(Box::new(BucketIndexBuilder::new(ctx.name.clone())))
    })?;
    r.register_robot("planar_base", |params, _ctx| {
        let p: PlanarBaseParams = params.parse()?;
        let robot = PlanarBase::new(p).map_err(robot_error)?;
        Ok(Arc::new(robot))
    })?;
    r.register_robot("serial_chain", |params, ctx| {
        let p: SerialChainSpec = params.parse()?;
        let mut packages = Packages::new();
        for (name, folder) in &p.packages {
            packages = packages.with(name.clone(), ctx.resolve(folder.as_ref()));
        }
        let packages = packages.with_ros_package_path();
        let robot = match builtin_urdf(&p.urdf) {
            Some(text) => SerialChain::from_urdf_str(text, None, p.chain),
            None => {
                SerialChain::from_urdf_file_with(&ctx.resolve(p.urdf.as_ref()), &packages, p.chain)
            }
        };
        Ok(Arc::new(robot.map_err(|e| {
            // A held joint's mistake is the `hold` entry's, a mesh in no mapped package the
            // map's; anything else the URDF's.
            let inner = match &e {
                RobotError::InFile { source, .. } => &**source,
                other => other,
            };
            let field = match inner {
                RobotError::BadHold { .. } => "chain.hold",
                RobotError::MeshNotFound { .. } if !p.packages.is_empty() => "packages",
                _ => "urdf",
            };
            PluginError::Invalid {
                field: Some(field.into()),
                message: e.to_string(),
            }
        })?))
    })?;
    r.register_primitive("transit", |params, ctx| {
        let p: TransitParams = params.parse()?;
        Ok(Box::new(Transit::new(ctx.name.clone(), p)))
    })?;
    r.register_primitive("push", |params, ctx| {
        let p: PushParams = params.parse()?;
        // The nested transit reaches the pushing pose; its segments are labelled `transit`.
        let transit = Transit::new("transit", TransitParams::default());
        Ok(Box::new(Push::new(ctx.name.clone(), p, transit)?))
    })?;
    r.register_primitive("pickup", |params, ctx| {
        let p: PickupParams = params.parse()?;
        // The nested transit reaches the pre-grasp pose; its segments are labelled `transit`.
        let transit = Transit::new("transit", TransitParams::default());
        Ok(Box::new(Pickup::new(ctx.name.clone(), p, transit)?))
    })?;
    r.register_primitive("transfer_rigid", |params, ctx| {
        let p: TransferRigidParams = params.parse()?;
        Ok(Box::new(TransferRigid::new(ctx.name.clone(), p)?))
    })?;
    r.register_sampler("focus", |params, ctx| {
        let p: FocusSamplerParams = params.parse()?;
        Ok(Box::new(FocusSampler::new(ctx.name.clone(), p)?))
    })?;
    r.register_metric("summed", |params, ctx| {
        Ok(Box::new(SummedMetric::new(
            ctx.name.clone(),
            params.parse()?,
        )?))
    })?;
    r.register_planner("mopl_rrt", |params, ctx| {
        let p: MoplRrtParams = params.parse()?;
        Ok(Box::new(MoplRrt::new(ctx.name.clone(), p)?))
    })?;
    r.register_planner("ptr", |params, ctx| {
        let p: PtrParams = params.parse()?;
        Ok(Box::new(Ptr::new(ctx.name.clone(), p)?))
    })?;
    // A scenario's roadmap file is read once per registry: a bench builds its planner again
    // for every run, and the files run to tens of MB.
    let roadmaps: Mutex<HashMap<PathBuf, Arc<Roadmap>>> = Mutex::default();
    r.register_planner("rmr_star", move |params, ctx| {
        let p: RmrStarParams = params.parse()?;
        let file = p.roadmap.clone();
        let planner = RmrStar::new(ctx.name.clone(), p)?;
        Ok(Box::new(match file {
            None => planner,
            Some(f) => {
                let path = match &ctx.base_dir {
                    Some(dir) => dir.join(&f),
                    None => f.into(),
                };
                let mut read = roadmaps.lock().unwrap_or_else(|e| e.into_inner());
                let roadmap = match read.get(&path) {
                    Some(r) => r.clone(),
                    None => {
                        let r = crate::roadmap_file::read_roadmap(&path)
                            .map_err(|e| PluginError::field("roadmap", e))?;
                        let r = Arc::new(r);
                        read.insert(path, r.clone());
                        r
                    }
                };
                planner.with_roadmap(roadmap)
            }
        }))
    })?;
    // The framework, a planner and a sampler all went by `mopl`; each has its own word now.
    r.register_renamed(PluginKind::Planner, "mopl", "mopl_rrt")?;
    r.register_renamed(PluginKind::Sampler, "mopl", "focus")?;
    Ok(())
}

/// Parameters of the `serial_chain` robot: where its URDF is and how to cut the chain from it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SerialChainSpec {
    /// A built-in model's name (`kuka_lwr4`, `meka_torso_arm`, `panda`, `iiwa14`) or a URDF file,
    /// relative to the scenario file.
    urdf: String,
    /// Folders of the packages the URDF's `package://NAME/…` meshes name, by package name,
    /// relative to the scenario file; tried before `ROS_PACKAGE_PATH` and the URDF's folder.
    #[serde(default)]
    packages: BTreeMap<String, String>,
    /// Root, tip, tool frame, base pose, self-collision rule, IK settings.
    #[serde(default)]
    chain: SerialChainParams,
}

/// The robot models the project ships, by name.
fn builtin_urdf(name: &str) -> Option<&'static str> {
    match name {
        "kuka_lwr4" => Some(KUKA_LWR4_URDF),
        "meka_torso_arm" => Some(MEKA_TORSO_ARM_URDF),
        "panda" => Some(PANDA_URDF),
        "iiwa14" => Some(IIWA14_URDF),
        _ => None,
    }
}

/// Robot errors name the field at fault; keep it so the error points at it.
fn robot_error(e: RobotError) -> PluginError {
    let field = match &e {
        RobotError::BadLimits { joint, .. } => Some(joint.clone()),
        RobotError::NotPositive { field, .. } => Some(field.clone()),
        _ => None,
    };
    PluginError::Invalid {
        field,
        message: e.to_string(),
    }
}
