//! Errors raised while building robots from their parameters.

use thiserror::Error;

/// What is wrong with a robot's description.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum RobotError {
    /// A joint's lower limit is above its upper limit, or a limit is not finite.
    #[error("joint `{joint}`: limits [{min}, {max}] are not an interval")]
    BadLimits {
        /// The joint.
        joint: String,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A size that must be positive is not.
    #[error("{field} must be a finite number > 0, got {value}")]
    NotPositive {
        /// The field.
        field: String,
        /// The value.
        value: f64,
    },
    /// A robot description file could not be read.
    #[error("cannot read `{path}`: {reason}")]
    MissingFile {
        /// The file.
        path: std::path::PathBuf,
        /// What the system said.
        reason: String,
    },
    /// The URDF text is not well-formed or does not follow the URDF schema.
    #[error("URDF parse error: {reason}")]
    UrdfParse {
        /// What the parser said.
        reason: String,
    },
    /// A joint names a link the URDF does not define.
    #[error("joint `{joint}` names the unknown link `{link}`")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints: the joints do not form a tree.
    #[error("link `{link}` has two parent joints, `{first}` and `{second}`")]
    TwoParents {
        /// The link.
        link: String,
        /// One parent joint.
        first: String,
        /// The other parent joint.
        second: String,
    },
    /// The joints form a cycle through `link`.
    #[error("the joints form a cycle through link `{link}`")]
    JointCycle {
        /// A link on the cycle.
        link: String,
    },
    /// The chain's root or tip cannot be determined, or the tip is not below the root.
    #[error("no chain from `{root}` to `{tip}`: {reason}")]
    NoChain {
        /// The root link (or what was asked for).
        root: String,
        /// The tip link (or what was asked for).
        tip: String,
        /// Why.
        reason: String,
    },
    /// A joint type that serial chains do not support (or that URDF does not know).
    #[error(
        "joint `{joint}` has unsupported type `{kind}` (known: revolute, continuous, prismatic, fixed)"
    )]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// Its type as written.
        kind: String,
    },
    /// A collision mesh that cannot be used.
    #[error("{}link `{link}`: collision mesh `{file}`: {reason}", at_line(.line))]
    Mesh {
        /// The link.
        link: String,
        /// The mesh file as written in the URDF.
        file: String,
        /// The URDF line that names it.
        line: Option<usize>,
        /// Why it cannot be used.
        reason: String,
    },
    /// A collision mesh that is in none of the places a URDF's mesh may be.
    #[error(
        "{}link `{link}`: collision mesh `{uri}` not found; looked for {}{}",
        at_line(.line), .searched.join(", "), package_hint(.uri)
    )]
    MeshNotFound {
        /// The link.
        link: String,
        /// The mesh's name as written in the URDF.
        uri: String,
        /// The URDF line that names it.
        line: Option<usize>,
        /// Every place looked at, in order.
        searched: Vec<String>,
    },
    /// A joint value of `hold` that cannot be used.
    #[error("hold: joint `{joint}`: {reason}{}", held_list(.known))]
    BadHold {
        /// The joint named.
        joint: String,
        /// Why the value cannot be held.
        reason: String,
        /// The joints that can be held.
        known: Vec<String>,
    },
    /// The URDF defines two links, or two joints, of one name.
    #[error("the URDF defines {what} `{name}` twice")]
    Duplicate {
        /// `link` or `joint`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// The chain has no joint that moves: there is nothing to plan for.
    #[error("the chain from `{root}` to `{tip}` has no moving joint: nothing to plan for")]
    NoMovingJoint {
        /// The root link.
        root: String,
        /// The tip link.
        tip: String,
    },
    /// What is wrong with the robot description in a file.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong with it.
        source: Box<RobotError>,
    },
    /// A chain parameter out of its range.
    #[error("{0}")]
    BadParams(String),
}

fn at_line(line: &Option<usize>) -> String {
    line.map_or(String::new(), |l| format!("line {l}: "))
}

/// A `package://` name that was not found is most often a package the scenario did not map.
fn package_hint(uri: &str) -> String {
    match uri
        .strip_prefix("package://")
        .and_then(|r| r.split_once('/'))
    {
        Some((name, _)) => format!(
            " (map the package in the scenario, `packages: {{\"{name}\": \"FOLDER\"}}`, or put \
             its parent folder on ROS_PACKAGE_PATH)"
        ),
        None => String::new(),
    }
}

fn held_list(known: &[String]) -> String {
    if known.is_empty() {
        String::new()
    } else {
        format!(" (joints that can be held: {})", known.join(", "))
    }
}
