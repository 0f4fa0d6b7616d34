//! Tests of reading chains from URDF: every loading error names its joint, link or file, and
//! meshes become convex points or pieces.

use super::*;
use crate::serial::{SerialChain, SerialChainParams};
use mopl_core::{CollisionWorld, Robot, Shape};

fn err(text: &str, p: SerialChainParams) -> RobotError {
    SerialChain::from_urdf_str(text, None, p).unwrap_err()
}

fn two(j1: &str, j2: &str, extra: &str) -> String {
    format!(
        r#"<robot name="x"><link name="a"/><link name="b"/><link name="c"/>{extra}
        <joint name="j1" type="{j1}"><parent link="a"/><child link="b"/>
            <limit lower="-1" upper="1" velocity="1"/></joint>
        <joint name="j2" type="{j2}"><parent link="b"/><child link="c"/>
            <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#
    )
}

#[test]
fn loading_errors() {
    let d = SerialChainParams::default;
    let e = SerialChain::from_urdf_file(Path::new("no/such/robot.urdf"), d()).unwrap_err();
    assert!(
        matches!(&e, RobotError::MissingFile { path, .. } if path.ends_with("robot.urdf")),
        "{e}"
    );
    assert!(matches!(err("<robot", d()), RobotError::UrdfParse { .. }));
    let e = err(&two("revolute", "screw", ""), d());
    assert!(
        matches!(&e, RobotError::UnknownJointType { joint, kind } if joint == "j2" && kind == "screw"),
        "{e}"
    );
    let e = err(&two("floating", "revolute", ""), d());
    assert!(
        matches!(&e, RobotError::UnknownJointType { joint, .. } if joint == "j1"),
        "{e}"
    );
    // Link c under two joints.
    let extra = r#"<joint name="j3" type="fixed"><parent link="a"/><child link="c"/></joint>"#;
    let e = err(&two("revolute", "revolute", extra), d());
    assert!(
        matches!(&e, RobotError::TwoParents { link, .. } if link == "c"),
        "{e}"
    );
    // a → b → c → a: every link has a parent.
    let extra = r#"<joint name="j3" type="fixed"><parent link="c"/><child link="a"/></joint>"#;
    let e = err(&two("revolute", "revolute", extra), d());
    assert!(matches!(e, RobotError::JointCycle { .. }), "{e}");
    // A tip that is not below the root.
    let e = err(
        &two("revolute", "revolute", r#"<link name="lonely"/>"#),
        SerialChainParams {
            root: Some("a".into()),
            tip: Some("lonely".into()),
            ..d()
        },
    );
    assert!(matches!(e, RobotError::NoChain { .. }), "{e}");
    // Two roots: naming the tip is enough to pick one.
    let ok = SerialChain::from_urdf_str(
        &two("revolute", "revolute", r#"<link name="lonely"/>"#),
        None,
        SerialChainParams {
            tip: Some("c".into()),
            ..d()
        },
    );
    assert_eq!(ok.unwrap().dof(), 2);
    // Two roots and nobody named one.
    let e = err(
        &two("revolute", "revolute", r#"<link name="lonely"/>"#),
        d(),
    );
    assert!(matches!(e, RobotError::NoChain { .. }), "{e}");
    let extra = r#"<joint name="j3" type="fixed"><parent link="b"/><child link="ghost"/></joint>"#;
    let e = err(&two("revolute", "revolute", extra), d());
    assert!(
        matches!(&e, RobotError::UnknownLink { link, .. } if link == "ghost"),
        "{e}"
    );
    // Revolute joints need finite limits.
    let text = two("revolute", "revolute", "")
        .replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
    assert!(matches!(err(&text, d()), RobotError::BadLimits { .. }));
}

/// A URDF of one revolute joint whose moving link is the mesh `file` scaled by `scale`; the
/// mesh is named on line 2.
fn one_mesh(file: &str, scale: f64) -> String {
    format!(
        r#"<robot name="m"><link name="a"/><link name="b"><collision>
        <geometry><mesh filename="{file}" scale="{scale} {scale} {scale}"/></geometry></collision></link>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#
    )
}

#[test]
fn mesh_errors_name_link_line_and_file() {
    let with_mesh = |file: &str| one_mesh(file, 1.0);
    let dir = std::env::temp_dir().join(format!("mopl-urdf-dae-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("meshes/hand.dae"), "<COLLADA/>").unwrap();
    let load = |file: &str| {
        SerialChain::from_urdf_str(&with_mesh(file), Some(&dir), SerialChainParams::default())
            .unwrap_err()
    };
    let dae = load("package://p/meshes/hand.dae");
    let none = load("meshes/none.stl");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        matches!(&dae, RobotError::Mesh { link, file, line: Some(2), reason }
            if link == "b" && file == "package://p/meshes/hand.dae" && reason.contains("`.dae`")),
        "{dae}"
    );
    assert!(
        matches!(&none, RobotError::MeshNotFound { link, line: Some(2), searched, .. }
            if link == "b" && searched.len() == 1 && searched[0].ends_with("none.stl")),
        "{none}"
    );
    assert!(
        none.to_string()
            .starts_with("line 2: link `b`: collision mesh"),
        "{none}"
    );
}

#[test]
fn stl_mesh_becomes_convex_points() {
    // A tetrahedron in ASCII STL, in a folder of its own, named through `package://`.
    let dir = std::env::temp_dir().join(format!("mopl-urdf-stl-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let v = ["0 0 0", "1 0 0", "0 1 0", "0 0 1"];
    let mut stl = String::from("solid t\n");
    for f in [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]] {
        stl += "facet normal 0 0 0\nouter loop\n";
        for i in f {
            stl += &format!("vertex {}\n", v[i]);
        }
        stl += "endloop\nendfacet\n";
    }
    stl += "endsolid t\n";
    std::fs::write(dir.join("meshes/tet.stl"), stl).unwrap();
    std::fs::write(dir.join("meshes/bad.stl"), "solid nothing useful").unwrap();
    let text = |file: &str| one_mesh(file, 2.0);
    let p = SerialChainParams::default;
    let r = SerialChain::from_urdf_str(&text("package://pkg/meshes/tet.stl"), Some(&dir), p());
    let e = SerialChain::from_urdf_str(&text("meshes/bad.stl"), Some(&dir), p());
    std::fs::remove_dir_all(&dir).unwrap();
    let r = r.unwrap();
    let Shape::Convex { points } = &r.links()[1].shapes[0].1 else {
        panic!("not convex: {:?}", r.links()[1].shapes);
    };
    assert_eq!(points.len(), 4);
    assert!(points.contains(&[0.0, 0.0, 2.0]));
    assert!(CollisionWorld::new(&r, &[], &[]).is_ok());
    assert!(matches!(e.unwrap_err(), RobotError::Mesh { .. }));
}

#[test]
fn obj_mesh_becomes_one_hull_or_convex_pieces() {
    let dir = std::env::temp_dir().join(format!("mopl-urdf-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("l.obj"), crate::mesh::tests::l_shape_obj()).unwrap();
    let text = &one_mesh("l.obj", 0.1);
    let hull = SerialChain::from_urdf_str(text, Some(&dir), SerialChainParams::default());
    let split = SerialChain::from_urdf_str(
        text,
        Some(&dir),
        SerialChainParams {
            meshes: MeshParams {
                decompose_above: 0.1,
                ..MeshParams::default()
            },
            ..SerialChainParams::default()
        },
    );
    let bad = SerialChain::from_urdf_str(
        text,
        Some(&dir),
        SerialChainParams {
            meshes: MeshParams {
                decompose_above: 2.0,
                ..MeshParams::default()
            },
            ..SerialChainParams::default()
        },
    );
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(hull.unwrap().links()[1].shapes.len(), 1);
    let split = split.unwrap();
    assert!(split.links()[1].shapes.len() >= 2);
    assert!(CollisionWorld::new(&split, &[], &[]).is_ok());
    assert!(bad.unwrap_err().to_string().contains("decompose_above"));
}

#[test]
fn package_meshes_load_unchanged_from_pybullet_and_ros_layouts() {
    let root = std::env::temp_dir().join(format!("mopl-urdf-pkg-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let obj = crate::mesh::tests::l_shape_obj();
    // pybullet's models: `package://meshes/…` beside the URDF.
    std::fs::create_dir_all(root.join("panda/meshes/collision")).unwrap();
    std::fs::write(root.join("panda/meshes/collision/link0.obj"), &obj).unwrap();
    // A ROS package elsewhere, named by the package map.
    std::fs::create_dir_all(root.join("share/franka_description/meshes")).unwrap();
    std::fs::write(root.join("share/franka_description/meshes/link0.obj"), &obj).unwrap();
    let urdf = |file: &str| one_mesh(file, 0.1);
    std::fs::write(
        root.join("panda/pybullet.urdf"),
        urdf("package://meshes/collision/link0.obj"),
    )
    .unwrap();
    std::fs::write(
        root.join("panda/ros.urdf"),
        urdf("package://franka_description/meshes/link0.obj"),
    )
    .unwrap();
    let p = SerialChainParams::default;
    let pybullet = SerialChain::from_urdf_file(&root.join("panda/pybullet.urdf"), p());
    let mapped = SerialChain::from_urdf_file_with(
        &root.join("panda/ros.urdf"),
        &crate::Packages::new().with("franka_description", root.join("share/franka_description")),
        p(),
    );
    let unmapped = SerialChain::from_urdf_file(&root.join("panda/ros.urdf"), p());
    std::fs::remove_dir_all(&root).unwrap();
    assert_eq!(pybullet.unwrap().links()[1].shapes.len(), 1);
    assert_eq!(mapped.unwrap().links()[1].shapes.len(), 1);
    // Unmapped, the message names the file, the line, the name and every place tried.
    let e = unmapped.unwrap_err().to_string();
    assert!(e.contains("ros.urdf: line 2: link `b`: collision mesh `package://franka_description/meshes/link0.obj` not found; looked for "), "{e}");
    assert!(
        e.contains("packages: {\"franka_description\": \"FOLDER\"}"),
        "{e}"
    );
}

mod whole_robot;
