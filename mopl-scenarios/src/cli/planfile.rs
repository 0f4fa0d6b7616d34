//! The plan file: a trajectory with the scenario, planner and seed that made it, as pretty JSON.
//!
//! It holds no timing figures, so one scenario and seed give a byte-identical file whatever the
//! machine load or thread count; determinism tests compare these files.

use std::fmt;
use std::path::{Path, PathBuf};

use mopl_core::Trajectory;
use serde::{Deserialize, Serialize};

/// The value of the `format` field this program writes and reads.
pub const FORMAT: &str = "mopl-plan/1";

/// What a plan file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanFile {
    /// Always [`FORMAT`].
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
    /// The plan.
    pub trajectory: Trajectory,
}

/// Why a plan file could not be read.
#[derive(Debug)]
pub enum PlanFileError {
    /// The file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        error: std::io::Error,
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
                "{}: unknown plan format `{found}` (expected `{FORMAT}`)",
                path.display()
            ),
        }
    }
}

impl std::error::Error for PlanFileError {}

impl PlanFile {
    /// A plan file for a run.
    pub fn new(scenario: &str, planner: &str, seed: u64, trajectory: Trajectory) -> PlanFile {
        PlanFile {
            format: FORMAT.to_owned(),
            scenario: scenario.to_owned(),
            planner: planner.to_owned(),
            seed,
            cost: None,
            trajectory,
        }
    }

    /// The same file, claiming `cost` for its plan.
    pub fn with_cost(self, cost: Option<f64>) -> PlanFile {
        PlanFile { cost, ..self }
    }

    /// The pretty JSON text, ending in a newline.
    pub fn to_json(&self) -> String {
        // Serialising plain data with finite floats cannot fail; a non-finite float would be
        // written as `null` and caught when the file is read back.
        let mut s = serde_json::to_string_pretty(self).expect("plan serialises");
        s.push('\n');
        s
    }

    /// Parses plan JSON; `path` only names the source in errors.
    pub fn from_json(text: &str, path: &Path) -> Result<PlanFile, PlanFileError> {
        let plan: PlanFile = serde_json::from_str(text).map_err(|e| PlanFileError::Json {
            path: path.to_owned(),
            line: e.line(),
            column: e.column(),
            message: strip_position(&e.to_string()),
        })?;
        if plan.format != FORMAT {
            return Err(PlanFileError::Format {
                path: path.to_owned(),
                found: plan.format,
            });
        }
        Ok(plan)
    }

    /// Reads and parses a plan file.
    pub fn read(path: &Path) -> Result<PlanFile, PlanFileError> {
        let text = std::fs::read_to_string(path).map_err(|error| PlanFileError::Io {
            path: path.to_owned(),
            error,
        })?;
        PlanFile::from_json(&text, path)
    }

    /// Writes the file.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        std::fs::write(path, self.to_json())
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
    use mopl_core::{Config, Contact, ObjectPose, PrimitiveKind, Segment};

    fn plan() -> PlanFile {
        let a = Config {
            robot: vec![1.9, 1.9],
            objects: vec![ObjectPose::new(-2.0, 0.3, 0.5, 0.0)],
        };
        let mut b = a.clone();
        // Values that need all 17 significant digits to round-trip.
        b.robot = vec![0.1 + 0.2, -1.0 / 3.0];
        b.objects[0].yaw = std::f64::consts::PI / 7.0;
        PlanFile::new(
            "mobile_blocked",
            "mopl",
            7,
            Trajectory {
                segments: vec![Segment::line(
                    "push",
                    PrimitiveKind::Transfer,
                    Contact::Push { object: 0 },
                    a,
                    b,
                )],
            },
        )
    }

    #[test]
    fn round_trip_is_exact() {
        let p = plan();
        let text = p.to_json();
        let back = PlanFile::from_json(&text, Path::new("p.json")).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.to_json(), text);
    }

    proptest::proptest! {
        #[test]
        fn any_finite_float_round_trips(bits in proptest::num::u64::ANY) {
            let v = f64::from_bits(bits);
            proptest::prop_assume!(v.is_finite());
            let mut p = plan();
            p.trajectory.segments[0].waypoints[1].robot[0] = v;
            let back = PlanFile::from_json(&p.to_json(), Path::new("p.json")).unwrap();
            proptest::prop_assert_eq!(
                back.trajectory.segments[0].waypoints[1].robot[0].to_bits(),
                v.to_bits()
            );
        }
    }

    #[test]
    fn malformed_json_names_file_line_and_column() {
        let e = PlanFile::from_json(
            "{\n  \"format\": \"mopl-plan/1\",\n  oops\n}",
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
}
