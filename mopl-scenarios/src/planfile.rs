//! The plan file: a trajectory with the scenario, planner and seed that made it, as pretty JSON,
//! its contacts named by their kinds (`mopl-plan/2`); files of the first format are read too.
//!
//! It holds no timing figures, so one scenario and seed give a byte-identical file whatever the
//! machine load or thread count; determinism tests compare these files.

use std::fmt;
use std::path::{Path, PathBuf};

use mopl_core::{Config, Contact, ContactKinds, Segment, Trajectory};
use serde::{Deserialize, Serialize};

/// The value of the `format` field this program writes.
pub const FORMAT: &str = "mopl-plan/2";
/// The first format, whose contacts were `Free`, `Push` and `Hold`; still read.
pub const FORMAT_1: &str = "mopl-plan/1";
/// Largest plan file read (bytes).
pub const MAX_BYTES: u64 = crate::limits::MAX_PLAN_BYTES;

/// What a plan file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanFile {
    /// Always [`FORMAT`] when written.
    pub format: String,
    /// Name of the scenario the plan solves.
    pub scenario: String,
    /// Name of the planner that made it.
    pub planner: String,
    /// Seed of the run.
    pub seed: u64,
    /// The cost the planner claims for it, from planners that optimise one (RMR*); `mopl
    /// validate` recomputes it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost: Option<f64>,
    /// The robot's joints by name, in the order of each waypoint's `robot` values (a URDF's
    /// joint names); absent when the robot names none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joints: Vec<String>,
    /// The plan's segments.
    pub segments: Vec<PlanSegment>,
}

/// One segment as the file writes it: its contact by kind name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanSegment {
    /// The label: the primitive (or planner) that made it.
    pub primitive: String,
    /// The contact kind's name.
    pub contact: String,
    /// The object in contact, for kinds that involve one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object: Option<usize>,
    /// At least two configurations, joined by straight lines.
    pub waypoints: Vec<Config>,
}

/// Why a plan file could not be read.
#[derive(Debug)]
#[non_exhaustive]
pub enum PlanFileError {
    /// The file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        error: std::io::Error,
    },
    /// The file is larger than [`MAX_BYTES`].
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size (bytes).
        bytes: u64,
    },
    /// The file is not valid plan JSON; line and column are serde_json's (1-based).
    Json {
        /// The file.
        path: PathBuf,
        /// Line of the failure.
        line: usize,
        /// Column of the failure.
        column: usize,
        /// serde_json's message.
        message: String,
    },
    /// The `format` field names another format.
    Format {
        /// The file.
        path: PathBuf,
        /// What it says.
        found: String,
    },
}

impl fmt::Display for PlanFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanFileError::Io { path, error } => {
                write!(f, "{}: cannot read the plan: {error}", path.display())
            }
            PlanFileError::TooLarge { path, bytes } => write!(
                f,
                "{}: the plan file has {bytes} bytes, more than the {MAX_BYTES} a plan file may have",
                path.display()
            ),
            PlanFileError::Json {
                path,
                line,
                column,
                message,
            } => write!(
                f,
                "{}:{line}:{column}: not a valid plan file: {message}",
                path.display()
            ),
            PlanFileError::Format { path, found } => write!(
                f,
                "{}: unknown plan format `{found}` (expected `{FORMAT}` or `{FORMAT_1}`)",
                path.display()
            ),
        }
    }
}

impl std::error::Error for PlanFileError {}

/// A segment names a contact kind the problem does not know.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "segment {segment} ({primitive}) is in contact `{contact}`, which the scenario does not \
     declare and no registered plugin does (known: {})", known.join(", ")
)]
pub struct UnknownContact {
    /// The segment's index.
    pub segment: usize,
    /// Its label.
    pub primitive: String,
    /// The contact kind named.
    pub contact: String,
    /// The kinds the problem knows.
    pub known: Vec<String>,
}

/// The names of `robot`'s joints in joint-vector order, as plan files give them; empty when
/// it leaves one unnamed.
pub fn joint_names(robot: &dyn mopl_core::Robot) -> Vec<String> {
    (0..robot.dof())
        .map(|j| robot.joint_name(j).map(str::to_owned))
        .collect::<Option<Vec<String>>>()
        .unwrap_or_default()
}

impl PlanFile {
    /// A plan file for a run; `kinds` names the trajectory's contacts.
    pub fn new(
        scenario: &str,
        planner: &str,
        seed: u64,
        trajectory: &Trajectory,
        kinds: &ContactKinds,
    ) -> PlanFile {
        PlanFile {
            format: FORMAT.to_owned(),
            scenario: scenario.to_owned(),
            planner: planner.to_owned(),
            seed,
            cost: None,
            joints: Vec::new(),
            segments: trajectory
                .segments
                .iter()
                .map(|s| PlanSegment {
                    primitive: s.primitive.clone(),
                    contact: kinds.name(s.contact.kind).to_owned(),
                    object: s.contact.object,
                    waypoints: s.waypoints.clone(),
                })
                .collect(),
        }
    }

    /// The same file, claiming `cost` for its plan.
    pub fn with_cost(self, cost: Option<f64>) -> PlanFile {
        PlanFile { cost, ..self }
    }

    /// The same file, naming `robot`'s joints ([`joint_names`]).
    pub fn with_joints(self, robot: &dyn mopl_core::Robot) -> PlanFile {
        PlanFile {
            joints: joint_names(robot),
            ..self
        }
    }

    /// The trajectory, its contact kinds resolved in `kinds` (a problem's).
    pub fn trajectory(&self, kinds: &ContactKinds) -> Result<Trajectory, UnknownContact> {
        let segments = self
            .segments
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let kind = kinds.id(&s.contact).ok_or_else(|| UnknownContact {
                    segment: i,
                    primitive: s.primitive.clone(),
                    contact: s.contact.clone(),
                    known: kinds.names().iter().map(|n| n.to_string()).collect(),
                })?;
                Ok(Segment {
                    primitive: s.primitive.clone(),
                    contact: Contact {
                        kind,
                        object: s.object,
                    },
                    waypoints: s.waypoints.clone(),
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Trajectory { segments })
    }

    /// The pretty JSON text, ending in a newline.
    pub fn to_json(&self) -> String {
        // Serialising plain data with finite floats cannot fail; a non-finite float would be
        // written as `null` and caught when the file is read back.
        let mut s = serde_json::to_string_pretty(self).expect("plan serialises");
        s.push('\n');
        s
    }

    /// Parses plan JSON of either format; `path` only names the source in errors.
    pub fn from_json(text: &str, path: &Path) -> Result<PlanFile, PlanFileError> {
        let json = |e: serde_json::Error| PlanFileError::Json {
            path: path.to_owned(),
            line: e.line(),
            column: e.column(),
            message: strip_position(&e.to_string()),
        };
        // The format decides how the rest reads; a file without one is read as the current.
        let head: Head = serde_json::from_str(text).map_err(json)?;
        match head.format.as_deref() {
            Some(FORMAT) | None => serde_json::from_str(text).map_err(json),
            Some(FORMAT_1) => serde_json::from_str::<v1::PlanFile>(text)
                .map(v1::PlanFile::upgrade)
                .map_err(json),
            Some(other) => Err(PlanFileError::Format {
                path: path.to_owned(),
                found: other.to_owned(),
            }),
        }
    }

    /// Reads and parses a plan file of at most [`MAX_BYTES`].
    pub fn read(path: &Path) -> Result<PlanFile, PlanFileError> {
        let text = crate::limits::read_text(path, MAX_BYTES, "plan file").map_err(|e| match e {
            Ok(_) => PlanFileError::TooLarge {
                path: path.to_owned(),
                bytes: std::fs::metadata(path).map_or(MAX_BYTES + 1, |m| m.len()),
            },
            Err(error) => PlanFileError::Io {
                path: path.to_owned(),
                error,
            },
        })?;
        PlanFile::from_json(&text, path)
    }

    /// Writes the file.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        std::fs::write(path, self.to_json())
    }
}

/// The `format` field alone; other fields are read once the format is known.
#[derive(Deserialize)]
struct Head {
    #[serde(default)]
    format: Option<String>,
}

/// The first format: the trajectory as the core's types once serialised it.
mod v1 {
    use super::*;

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub(super) struct PlanFile {
        format: String,
        scenario: String,
        planner: String,
        seed: u64,
        #[serde(default)]
        cost: Option<f64>,
        trajectory: Trajectory,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Trajectory {
        segments: Vec<Segment>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Segment {
        primitive: String,
        #[allow(dead_code)]
        kind: Kind,
        contact: Contact,
        waypoints: Vec<Config>,
    }

    #[derive(Deserialize)]
    enum Kind {
        Transit,
        Transfer,
    }

    /// Its three contacts, which are the kinds `free`, `push` and `hold` of today.
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    enum Contact {
        Free,
        Push { object: usize },
        Hold { object: usize },
    }

    impl PlanFile {
        pub(super) fn upgrade(self) -> super::PlanFile {
            let _ = self.format;
            super::PlanFile {
                format: FORMAT.to_owned(),
                scenario: self.scenario,
                planner: self.planner,
                seed: self.seed,
                cost: self.cost,
                joints: Vec::new(),
                segments: self
                    .trajectory
                    .segments
                    .into_iter()
                    .map(|s| {
                        let (contact, object) = match s.contact {
                            Contact::Free => (mopl_core::contact::FREE, None),
                            Contact::Push { object } => ("push", Some(object)),
                            Contact::Hold { object } => ("hold", Some(object)),
                        };
                        PlanSegment {
                            primitive: s.primitive,
                            contact: contact.to_owned(),
                            object,
                            waypoints: s.waypoints,
                        }
                    })
                    .collect(),
            }
        }
    }
}

/// serde_json appends " at line L column C" to its messages; the position is printed in front.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_owned(),
        None => msg.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mopl_core::{ContactKind, ObjectPose};

    fn kinds() -> ContactKinds {
        ContactKinds::new([ContactKind::push(), ContactKind::hold()]).unwrap()
    }

    fn plan() -> PlanFile {
        let a = Config {
            robot: vec![1.9, 1.9],
            objects: vec![ObjectPose::new(-2.0, 0.3, 0.5, 0.0)],
        };
        let mut b = a.clone();
        // Values that need all 17 significant digits to round-trip.
        b.robot = vec![0.1 + 0.2, -1.0 / 3.0];
        b.objects[0].yaw = std::f64::consts::PI / 7.0;
        let push = Contact::with(kinds().id("push").unwrap(), 0);
        let t = Trajectory {
            segments: vec![Segment::line("push", push, a, b)],
        };
        PlanFile::new("mobile_blocked", "mopl_rrt", 7, &t, &kinds())
    }

    #[test]
    fn round_trip_is_exact() {
        let p = plan();
        let text = p.to_json();
        assert!(text.contains("\"contact\": \"push\""), "{text}");
        let back = PlanFile::from_json(&text, Path::new("p.json")).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.to_json(), text);
        let t = back.trajectory(&kinds()).unwrap();
        assert_eq!(
            PlanFile::new("mobile_blocked", "mopl_rrt", 7, &t, &kinds()),
            p
        );
    }

    proptest::proptest! {
        #[test]
        fn any_finite_float_round_trips(bits in proptest::num::u64::ANY) {
            let v = f64::from_bits(bits);
            proptest::prop_assume!(v.is_finite());
            let mut p = plan();
            p.segments[0].waypoints[1].robot[0] = v;
            let back = PlanFile::from_json(&p.to_json(), Path::new("p.json")).unwrap();
            proptest::prop_assert_eq!(
                back.segments[0].waypoints[1].robot[0].to_bits(),
                v.to_bits()
            );
        }
    }

    #[test]
    fn a_file_of_the_first_format_reads_as_it_meant() {
        let text = r#"{"format": "mopl-plan/1", "scenario": "s", "planner": "mopl", "seed": 3,
            "trajectory": {"segments": [
              {"primitive": "transit", "kind": "Transit", "contact": "Free",
               "waypoints": [{"robot": [0.0], "objects": []}, {"robot": [1.0], "objects": []}]},
              {"primitive": "carry", "kind": "Transfer", "contact": {"Hold": {"object": 0}},
               "waypoints": [{"robot": [1.0], "objects": []}, {"robot": [2.0], "objects": []}]}
            ]}}"#;
        let p = PlanFile::from_json(text, Path::new("old.json")).unwrap();
        assert_eq!(p.format, FORMAT);
        assert_eq!(
            p.segments
                .iter()
                .map(|s| (s.contact.as_str(), s.object))
                .collect::<Vec<_>>(),
            [("free", None), ("hold", Some(0))]
        );
        let t = p.trajectory(&kinds()).unwrap();
        assert_eq!(
            t.segments[1].contact,
            Contact::with(kinds().id("hold").unwrap(), 0)
        );
    }

    #[test]
    fn an_unknown_contact_kind_is_named() {
        let mut p = plan();
        p.segments[0].contact = "tow".into();
        let e = p.trajectory(&kinds()).unwrap_err();
        assert_eq!(e.contact, "tow");
        assert!(e.to_string().contains("known: free, push, hold"), "{e}");
    }

    #[test]
    fn malformed_json_names_file_line_and_column() {
        let e = PlanFile::from_json(
            "{\n  \"format\": \"mopl-plan/2\",\n  oops\n}",
            Path::new("x.json"),
        )
        .unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("x.json:3:3: "), "{s}");
        assert!(!s.contains(" at line "), "{s}");
    }

    #[test]
    fn other_format_is_refused() {
        let text = plan().to_json().replace(FORMAT, "mopl-plan/9");
        let e = PlanFile::from_json(&text, Path::new("x.json")).unwrap_err();
        assert!(matches!(e, PlanFileError::Format { .. }), "{e}");
    }

    #[test]
    fn an_over_large_or_over_deep_file_is_refused() {
        let dir = std::env::temp_dir().join(format!("mopl-planfile-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let big = dir.join("big.json");
        let f = std::fs::File::create(&big).unwrap();
        // Sparse: no disk is written for the hole.
        f.set_len(MAX_BYTES + 10).unwrap();
        drop(f);
        let e = PlanFile::read(&big).unwrap_err();
        assert!(matches!(e, PlanFileError::TooLarge { .. }), "{e}");
        assert!(
            e.to_string().contains("big.json") && e.to_string().contains("268435456"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
        // Deep JSON, at the top and where the head reads past it (an unknown field's value):
        // refused with the file's name, never a stack overflow.
        let nest = |n: usize| format!("{}{}", "[".repeat(n), "]".repeat(n));
        for deep in [
            nest(200_000),
            format!(
                "{{\"cost\": {}, \"format\": \"mopl-plan/2\"}}",
                nest(200_000)
            ),
        ] {
            let e = PlanFile::from_json(&deep, Path::new("deep.json")).unwrap_err();
            assert!(matches!(e, PlanFileError::Json { .. }), "{e}");
            assert!(e.to_string().starts_with("deep.json:1:"), "{e}");
        }
    }
}
