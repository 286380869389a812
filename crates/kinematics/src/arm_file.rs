//! The arm description file: `{"links": [...], "joint_limits": [[lo, hi], ...], "seed": [...]}`.

use crate::arm::{JointRange, PlanarArm};
use crate::error::KinematicsError;
use serde::Deserialize;

/// The fields of an arm file, as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArm {
    links: Vec<f64>,
    #[serde(default)]
    joint_limits: Option<Vec<[f64; 2]>>,
    #[serde(default)]
    seed: Option<Vec<f64>>,
}

/// An arm read from JSON, and the configuration that starts its iterative IK.
///
/// ```json
/// {"links": [1.0, 1.0, 0.8, 0.5],
///  "joint_limits": [[-3.2, 3.2], [-2.6, 2.6], [-2.6, 2.6], [-2.6, 2.6]],
///  "seed": [0.3, -0.6, -0.6, -0.6]}
/// ```
///
/// `links` (metres) is required; `joint_limits` (radians, one `[lower, upper]` per joint) and
/// `seed` (radians, one per joint; arms of more than 3 links only) are optional. Unknown fields
/// are errors, so a misspelt key is not silently ignored.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmFile {
    /// The arm, with its joint limits.
    pub arm: PlanarArm,
    /// Seed of the iterative IK at the first sample of a redundant arm's path.
    pub seed: Option<Vec<f64>>,
}

impl ArmFile {
    /// Reads an arm description.
    ///
    /// # Errors
    /// [`KinematicsError::ArmJson`] for malformed JSON, wrong types or unknown fields; the
    /// arm's own errors ([`KinematicsError::BadLink`], [`KinematicsError::BadJointRange`],
    /// [`KinematicsError::WrongJointCount`], …); [`KinematicsError::NonFinite`] for a seed value
    /// and [`KinematicsError::SeedNotUsed`] for a seed given to a 3-link arm.
    pub fn from_json_str(text: &str) -> Result<Self, KinematicsError> {
        let raw: RawArm = pacer_geometry::from_json_object(
            text,
            "an arm object {\"links\": [...], \"joint_limits\": [[lo, hi], ...], \"seed\": [...]}",
        )
        .map_err(|e| KinematicsError::ArmJson {
            line: e.line,
            column: e.column,
            message: e.message,
        })?;
        let mut arm = PlanarArm::new(raw.links)?;
        if let Some(limits) = raw.joint_limits {
            let ranges = limits
                .iter()
                .map(|&[lower, upper]| JointRange { lower, upper })
                .collect();
            arm = arm.with_joint_limits(ranges)?;
        }
        if let Some(seed) = &raw.seed {
            if arm.joints() == 3 {
                return Err(KinematicsError::SeedNotUsed { links: 3 });
            }
            if seed.len() != arm.joints() {
                return Err(KinematicsError::WrongJointCount {
                    expected: arm.joints(),
                    got: seed.len(),
                });
            }
            if let Some(&value) = seed.iter().find(|v| !v.is_finite()) {
                return Err(KinematicsError::NonFinite {
                    what: "seed angle",
                    value,
                });
            }
        }
        Ok(Self {
            arm,
            seed: raw.seed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_links_limits_and_seed() {
        let f = ArmFile::from_json_str(
            r#"{"links": [1, 1, 0.8, 0.5], "joint_limits": [[-3, 3], [-2, 2], [-2, 2], [-2, 2]],
                "seed": [0.3, -0.6, -0.6, -0.6]}"#,
        )
        .unwrap();
        assert_eq!(f.arm.links(), &[1.0, 1.0, 0.8, 0.5]);
        assert_eq!(
            f.arm.joint_limits().unwrap()[1],
            JointRange {
                lower: -2.0,
                upper: 2.0
            }
        );
        assert_eq!(f.seed.as_deref(), Some(&[0.3, -0.6, -0.6, -0.6][..]));
        let plain = ArmFile::from_json_str(r#"{"links": [1.5, 1.5, 0.5]}"#).unwrap();
        assert_eq!(plain.arm, PlanarArm::course_arm());
    }

    #[test]
    fn bad_files_name_what_is_wrong() {
        let err = |text: &str| ArmFile::from_json_str(text).unwrap_err();
        assert!(matches!(
            err("{\"links\": [1, 2"),
            KinematicsError::ArmJson { .. }
        ));
        // A bare list is not an arm file: serde alone reads it as the fields in order, and
        // `[[1.5, 1.5, 0.5]]` passed for the links.
        assert_eq!(
            err("[[1.5, 1.5, 0.5]]").to_string(),
            "invalid arm JSON at line 1, column 1: invalid type: sequence, expected an arm \
             object {\"links\": [...], \"joint_limits\": [[lo, hi], ...], \"seed\": [...]}"
        );
        assert!(err(r#"{"links": [1, 1], "lenghts": 2}"#)
            .to_string()
            .contains("unknown field"));
        assert!(matches!(
            err(r#"{"links": ["a"]}"#),
            KinematicsError::ArmJson { .. }
        ));
        assert_eq!(
            err(r#"{"links": [1, 0, 1]}"#),
            KinematicsError::BadLink {
                index: 1,
                value: 0.0
            }
        );
        assert_eq!(
            err(r#"{"links": [1, 1, 1], "joint_limits": [[-1, 1], [2, 1], [-1, 1]]}"#),
            KinematicsError::BadJointRange {
                joint: 1,
                lower: 2.0,
                upper: 1.0
            }
        );
        assert_eq!(
            err(r#"{"links": [1, 1, 1], "joint_limits": [[-1, 1]]}"#),
            KinematicsError::WrongJointCount {
                expected: 3,
                got: 1
            }
        );
        assert_eq!(
            err(r#"{"links": [1, 1, 1], "seed": [0, 0, 0]}"#),
            KinematicsError::SeedNotUsed { links: 3 }
        );
        assert_eq!(
            err(r#"{"links": [1, 1, 1, 1], "seed": [0, 0]}"#),
            KinematicsError::WrongJointCount {
                expected: 4,
                got: 2
            }
        );
        assert!(matches!(
            err(r#"{"links": [1, 1, 1, 1, 1, 1, 1, 1, 1]}"#),
            KinematicsError::TooManyLinks { got: 9, max: 8 }
        ));
    }
}
