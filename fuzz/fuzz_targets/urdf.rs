//! Fuzz target `urdf`: arbitrary text through the URDF loader of `mopl-robots`
//! (`SerialChain::from_urdf_str`), then the loaded chain's kinematics. Any input may be refused
//! with an error; none may panic.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mopl_core::{Iso3, Robot};
use mopl_robots::{SerialChain, SerialChainParams};

fuzz_target!(|data: &[u8]| {
    // URDF is text; the loader takes `&str`, so bytes that are not UTF-8 never reach it.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // No base directory: mesh names then resolve against the working directory, and any file
    // they name (or fail to name) may only give an error.
    let Ok(chain) = SerialChain::from_urdf_str(text, None, SerialChainParams::default()) else {
        return;
    };
    // A chain that loads but panics on first use is as much a finding as a loader panic: run the
    // forward kinematics, the Jacobian and the motion bound once, between the joint limits.
    let lo: Vec<f64> = chain.limits().iter().map(|l| l.min).collect();
    let hi: Vec<f64> = chain.limits().iter().map(|l| l.max).collect();
    let mid: Vec<f64> = lo.iter().zip(&hi).map(|(a, b)| 0.5 * (a + b)).collect();
    let mut poses = vec![Iso3::identity(); chain.links().len()];
    chain.link_poses(&mid, &mut poses);
    let _ = chain.tool_pose(&mid);
    let _ = chain.jacobian(&mid);
    let _ = chain.max_displacement(&lo, &hi);
});
