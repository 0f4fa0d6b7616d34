//! Scenarios embedded in the library (and so in the `mopl` binary), so that they load by name
//! from any directory.

/// Name → RON text, in the order `names` lists them.
const BUNDLED: &[(&str, &str)] = &[
    (
        "mobile_blocked",
        include_str!("../scenarios/mobile_blocked.ron"),
    ),
    (
        "mobile_blocked_3",
        include_str!("../scenarios/mobile_blocked_3.ron"),
    ),
    ("kuka_table", include_str!("../scenarios/kuka_table.ron")),
    (
        "kuka_cabinet",
        include_str!("../scenarios/kuka_cabinet.ron"),
    ),
    (
        "meka_cleanup",
        include_str!("../scenarios/meka_cleanup.ron"),
    ),
    ("rmr_cube_1", include_str!("../scenarios/rmr_cube_1.ron")),
    ("rmr_cube_2", include_str!("../scenarios/rmr_cube_2.ron")),
    ("rmr_cube_3", include_str!("../scenarios/rmr_cube_3.ron")),
    ("rmr_cube_4", include_str!("../scenarios/rmr_cube_4.ron")),
    ("rmr_cube_5", include_str!("../scenarios/rmr_cube_5.ron")),
    ("rmr_cube_6", include_str!("../scenarios/rmr_cube_6.ron")),
    ("rmr_cube_7", include_str!("../scenarios/rmr_cube_7.ron")),
    ("ptr_cube_2", include_str!("../scenarios/ptr_cube_2.ron")),
    ("panda_cage", include_str!("../scenarios/panda_cage.ron")),
    ("iiwa_cage", include_str!("../scenarios/iiwa_cage.ron")),
];

/// The names of the bundled scenarios.
pub fn names() -> impl Iterator<Item = &'static str> {
    BUNDLED.iter().map(|(name, _)| *name)
}

/// The RON text of the bundled scenario `name`.
pub fn get(name: &str) -> Option<&'static str> {
    BUNDLED
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}
