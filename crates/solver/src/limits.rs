//! Joint limits and boundary speeds.

use crate::error::SolveError;
use serde::{Deserialize, Serialize};

/// Per-joint velocity limits v̄_i, optional acceleration limits ā_i, and optional path speeds
/// at the ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// v̄_i, rad/s, one per joint.
    pub vmax: Vec<f64>,
    /// ā_i, rad/s², one per joint; no acceleration limits when `None`.
    #[serde(default)]
    pub amax: Option<Vec<f64>>,
    /// λ̇ at the first sample, m/s; free when `None`.
    pub start_speed: Option<f64>,
    /// λ̇ at the last sample, m/s; free when `None`.
    pub end_speed: Option<f64>,
}

impl Limits {
    /// The same velocity limit for `joints` joints, free boundary speeds.
    ///
    /// # Errors
    /// [`SolveError::BadLimit`] unless `vmax` is positive and finite.
    pub fn uniform(joints: usize, vmax: f64) -> Result<Self, SolveError> {
        Self::new(vec![vmax; joints], None, None)
    }

    /// Checked limits.
    ///
    /// # Errors
    /// [`SolveError::BadLimit`], [`SolveError::BadBoundarySpeed`].
    pub fn new(
        vmax: Vec<f64>,
        start_speed: Option<f64>,
        end_speed: Option<f64>,
    ) -> Result<Self, SolveError> {
        check_positive(&vmax, "velocity")?;
        for (which, speed) in [("start", start_speed), ("end", end_speed)] {
            if let Some(value) = speed {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(SolveError::BadBoundarySpeed { which, value });
                }
            }
        }
        Ok(Self {
            vmax,
            amax: None,
            start_speed,
            end_speed,
        })
    }

    /// The same limits with acceleration limits ā_i (rad/s², one per joint).
    ///
    /// # Errors
    /// [`SolveError::BadLimit`] unless every ā_i is positive and finite;
    /// [`SolveError::LimitCount`] when there are not as many as velocity limits.
    pub fn with_amax(mut self, amax: Vec<f64>) -> Result<Self, SolveError> {
        check_positive(&amax, "acceleration")?;
        if amax.len() != self.vmax.len() {
            return Err(SolveError::LimitCount {
                expected: self.vmax.len(),
                got: amax.len(),
            });
        }
        self.amax = Some(amax);
        Ok(self)
    }

    /// Checks the limit count against the arm's joints.
    ///
    /// # Errors
    /// [`SolveError::LimitCount`].
    pub fn for_joints(&self, joints: usize) -> Result<&Self, SolveError> {
        let amax_len = self.amax.as_ref().map_or(joints, Vec::len);
        if amax_len != joints {
            return Err(SolveError::LimitCount {
                expected: joints,
                got: amax_len,
            });
        }
        if self.vmax.len() == joints {
            Ok(self)
        } else {
            Err(SolveError::LimitCount {
                expected: joints,
                got: self.vmax.len(),
            })
        }
    }
}

/// Every limit positive and finite.
///
/// # Errors
/// [`SolveError::BadLimit`] naming the first joint that is not.
fn check_positive(limits: &[f64], which: &'static str) -> Result<(), SolveError> {
    match limits
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && **v > 0.0))
    {
        Some((joint, &value)) => Err(SolveError::BadLimit {
            joint,
            value,
            which,
        }),
        None => Ok(()),
    }
}
