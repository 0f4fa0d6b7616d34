//! Where the mesh files a URDF names are found: `package://NAME/…` through a package map, the
//! `ROS_PACKAGE_PATH` folders, the package the URDF sits in and pybullet's convention (the
//! whole name beside the URDF); relative names beside the URDF.
//!
//! URDFs come from two traditions. ROS packages name `package://franka_description/meshes/…`
//! and expect a search path of packages; pybullet's models name `package://meshes/…` and keep
//! the meshes beside the URDF. Both load unchanged: the places are tried in a fixed order and
//! the first file that exists wins, so the same scenario finds the same meshes everywhere. A
//! mesh found nowhere is an error that lists every place tried.

use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// How deep below a `ROS_PACKAGE_PATH` folder packages are looked for (a catkin workspace's
/// `src/REPO/PACKAGE` is three levels down).
const CRAWL_DEPTH: usize = 4;
/// Most folders looked at below one search folder: a search path of `/` must not hang a load.
const CRAWL_FOLDERS: usize = 20_000;

/// Where `package://` names lead: packages named in the scenario, and folders that hold
/// packages (the `ROS_PACKAGE_PATH` convention).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Packages {
    named: BTreeMap<String, PathBuf>,
    search: Vec<PathBuf>,
}

impl Packages {
    /// No packages: `package://` names resolve beside the URDF only.
    pub fn new() -> Packages {
        Packages::default()
    }

    /// The package `name` is the folder `root`; it is tried before any search folder.
    pub fn with(mut self, name: impl Into<String>, root: impl Into<PathBuf>) -> Packages {
        self.named.insert(name.into(), root.into());
        self
    }

    /// Packages are looked for below `folder` (a folder of the package's name, or one whose
    /// `package.xml` names it).
    pub fn search_in(mut self, folder: impl Into<PathBuf>) -> Packages {
        self.search.push(folder.into());
        self
    }

    /// The folders of the `ROS_PACKAGE_PATH` environment variable, in its order, as search
    /// folders after those already given.
    pub fn with_ros_package_path(mut self) -> Packages {
        if let Some(path) = std::env::var_os("ROS_PACKAGE_PATH") {
            self.search
                .extend(std::env::split_paths(&path).filter(|p| !p.as_os_str().is_empty()));
        }
        self
    }

    /// The packages named, by name.
    pub fn named(&self) -> &BTreeMap<String, PathBuf> {
        &self.named
    }

    /// The search folders, in order.
    pub fn search(&self) -> &[PathBuf] {
        &self.search
    }
}

/// The mesh `uri` of a URDF in `urdf_dir` (`None`: the URDF came as text, names are taken as
/// they are): the file, or every place looked at when it is in none.
pub(crate) fn find_mesh(
    uri: &str,
    urdf_dir: Option<&Path>,
    packages: &Packages,
) -> Result<PathBuf, Vec<String>> {
    let mut tried = Vec::new();
    let try_at = |p: PathBuf, tried: &mut Vec<String>| {
        if p.is_file() {
            return Some(p);
        }
        let shown = p.display().to_string();
        if !tried.contains(&shown) {
            tried.push(shown);
        }
        None
    };
    let Some(rest) = uri.strip_prefix("package://") else {
        let rel = Path::new(uri.strip_prefix("file://").unwrap_or(uri));
        let p = match urdf_dir {
            Some(d) if rel.is_relative() => d.join(rel),
            _ => rel.to_path_buf(),
        };
        return try_at(p, &mut tried).ok_or(tried);
    };
    let (name, inner) = rest.split_once('/').unwrap_or((rest, ""));
    if let Some(root) = packages.named.get(name)
        && let Some(p) = try_at(root.join(inner), &mut tried)
    {
        return Ok(p);
    }
    for folder in &packages.search {
        match package_below(folder, name) {
            Some(root) => {
                if let Some(p) = try_at(root.join(inner), &mut tried) {
                    return Ok(p);
                }
            }
            None => tried.push(format!(
                "a package `{name}` below {} (none found)",
                folder.display()
            )),
        }
    }
    let Some(dir) = urdf_dir else {
        return try_at(PathBuf::from(rest), &mut tried).ok_or(tried);
    };
    // The URDF inside its own package: an enclosing folder of the package's name.
    let absolute = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
    if let Some(root) = absolute
        .ancestors()
        .find(|a| a.file_name() == Some(OsStr::new(name)))
        && let Some(p) = try_at(root.join(inner), &mut tried)
    {
        return Ok(p);
    }
    // pybullet's models: the whole name beside the URDF (`package://meshes/link0.obj`).
    if let Some(p) = try_at(dir.join(rest), &mut tried) {
        return Ok(p);
    }
    // The URDF's folder as the package's root.
    try_at(dir.join(inner), &mut tried).ok_or(tried)
}

/// The root of the package `name` at or below `folder`: a folder of that name that holds a
/// `package.xml`, or any folder whose `package.xml` names the package; breadth first, in name
/// order, so the nearest wins and the answer does not depend on the file system's listing.
fn package_below(folder: &Path, name: &str) -> Option<PathBuf> {
    let mut level = vec![folder.to_path_buf()];
    let mut seen = 0;
    for _ in 0..=CRAWL_DEPTH {
        let mut next = Vec::new();
        for dir in level {
            if is_package(&dir, name) {
                return Some(dir);
            }
            seen += 1;
            if seen > CRAWL_FOLDERS {
                return None;
            }
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            let mut subs: Vec<PathBuf> = entries
                .filter_map(Result::ok)
                .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
                .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
                .map(|e| e.path())
                .collect();
            subs.sort();
            next.extend(subs);
        }
        level = next;
    }
    None
}

/// Does `dir` hold the package `name`? Its `package.xml` says so, or, without one, the
/// folder's name does (ROS_PACKAGE_PATH folders are often the package itself).
fn is_package(dir: &Path, name: &str) -> bool {
    let manifest = dir.join("package.xml");
    match crate::limits::read_bounded(&manifest, 1 << 20, "package manifest") {
        Ok(bytes) => {
            let text = String::from_utf8_lossy(&bytes);
            text.split_once("<name>")
                .and_then(|(_, r)| r.split_once("</name>"))
                .is_some_and(|(n, _)| n.trim() == name)
        }
        Err(_) => !manifest.exists() && dir.file_name() == Some(OsStr::new(name)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder tree with the given files (relative paths), removed by the caller.
    fn tree(tag: &str, files: &[&str]) -> PathBuf {
        let root = std::env::temp_dir().join(format!("mopl-pkg-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        for f in files {
            let p = root.join(f);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            let text = if f.ends_with("package.xml") {
                MANIFEST
            } else {
                "x"
            };
            std::fs::write(&p, text).unwrap();
        }
        root
    }

    const MANIFEST: &str = "<package><name>franka_description</name></package>";

    #[test]
    fn pybullet_names_resolve_beside_the_urdf() {
        let root = tree("pybullet", &["panda/meshes/collision/link0.obj"]);
        let dir = root.join("panda");
        let found = find_mesh(
            "package://meshes/collision/link0.obj",
            Some(&dir),
            &Packages::new(),
        );
        std::fs::remove_dir_all(&root).unwrap();
        assert_eq!(found.unwrap(), dir.join("meshes/collision/link0.obj"));
    }

    #[test]
    fn the_package_map_and_the_search_path_find_ros_packages() {
        let root = tree(
            "ros",
            &[
                "ws/src/franka_ros/franka_description/package.xml",
                "ws/src/franka_ros/franka_description/meshes/hand.stl",
                "mapped/meshes/hand.stl",
                "robots/panda.urdf",
            ],
        );
        let uri = "package://franka_description/meshes/hand.stl";
        let urdf_dir = root.join("robots");
        let mapped = Packages::new().with("franka_description", root.join("mapped"));
        let searched = Packages::new().search_in(root.join("ws"));
        let a = find_mesh(uri, Some(&urdf_dir), &mapped);
        let b = find_mesh(uri, Some(&urdf_dir), &searched);
        let c = find_mesh(uri, Some(&urdf_dir), &Packages::new());
        std::fs::remove_dir_all(&root).unwrap();
        assert_eq!(a.unwrap(), root.join("mapped/meshes/hand.stl"));
        assert_eq!(
            b.unwrap(),
            root.join("ws/src/franka_ros/franka_description/meshes/hand.stl")
        );
        // Found nowhere: every place tried is listed.
        let tried = c.unwrap_err();
        assert!(tried.len() >= 2, "{tried:?}");
        assert!(
            tried
                .iter()
                .any(|t| t.ends_with("franka_description/meshes/hand.stl")),
            "{tried:?}"
        );
    }

    #[test]
    fn a_urdf_inside_its_package_finds_its_meshes() {
        let root = tree(
            "inside",
            &[
                "franka_description/robots/panda.urdf",
                "franka_description/meshes/hand.stl",
            ],
        );
        let dir = root.join("franka_description/robots");
        let found = find_mesh(
            "package://franka_description/meshes/hand.stl",
            Some(&dir),
            &Packages::new(),
        );
        std::fs::remove_dir_all(&root).unwrap();
        let found = found.unwrap();
        assert!(
            found.ends_with("franka_description/meshes/hand.stl"),
            "{}",
            found.display()
        );
    }

    #[test]
    fn relative_and_file_names_resolve_beside_the_urdf() {
        let root = tree("relative", &["meshes/a.stl"]);
        let a = find_mesh("meshes/a.stl", Some(&root), &Packages::new());
        let b = find_mesh("file://meshes/a.stl", Some(&root), &Packages::new());
        let c = find_mesh("meshes/b.stl", Some(&root), &Packages::new());
        std::fs::remove_dir_all(&root).unwrap();
        assert_eq!(a.unwrap(), root.join("meshes/a.stl"));
        assert_eq!(b.unwrap(), root.join("meshes/a.stl"));
        assert_eq!(
            c.unwrap_err(),
            [root.join("meshes/b.stl").display().to_string()]
        );
    }
}
