//! Joint limits and boundary speeds.

use crate::error::{SolveError, CHECKED_LIMIT_VALUES, LIMIT_VALUES};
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
    /// [`SolveError::BadLimit`] unless `vmax` is finite and not negative.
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
        let limits = Self {
            vmax,
            amax: None,
            start_speed,
            end_speed,
        };
        limits.check()?;
        Ok(limits)
    }

    /// Checks the values (the fields are public, so a `Limits` may not have come through
    /// [`Self::new`]): every limit finite and not negative (a zero limit is a joint that must
    /// not move, infeasible wherever the path moves it), every boundary speed finite and not
    /// negative.
    ///
    /// # Errors
    /// [`SolveError::BadLimit`], [`SolveError::BadBoundarySpeed`].
    pub fn check(&self) -> Result<(), SolveError> {
        check_each(&self.vmax, "velocity", LIMIT_VALUES, not_negative)?;
        if let Some(amax) = &self.amax {
            check_each(amax, "acceleration", LIMIT_VALUES, not_negative)?;
        }
        for (which, speed) in [("start", self.start_speed), ("end", self.end_speed)] {
            if let Some(value) = speed {
                if !not_negative(value) {
                    return Err(SolveError::BadBoundarySpeed { which, value });
                }
            }
        }
        Ok(())
    }

    /// As [`Self::check`], and every limit positive: what a trajectory is checked against.
    ///
    /// # Errors
    /// [`SolveError::BadLimit`], [`SolveError::BadBoundarySpeed`].
    pub fn check_positive(&self) -> Result<(), SolveError> {
        self.check()?;
        let positive = |v: f64| v > 0.0;
        check_each(&self.vmax, "velocity", CHECKED_LIMIT_VALUES, positive)?;
        if let Some(amax) = &self.amax {
            check_each(amax, "acceleration", CHECKED_LIMIT_VALUES, positive)?;
        }
        Ok(())
    }

    /// The same limits with acceleration limits ā_i (rad/s², one per joint).
    ///
    /// # Errors
    /// [`SolveError::BadLimit`] unless every ā_i is finite and not negative;
    /// [`SolveError::AccelerationLimitCount`] when there are not as many as velocity limits.
    pub fn with_amax(mut self, amax: Vec<f64>) -> Result<Self, SolveError> {
        check_each(&amax, "acceleration", LIMIT_VALUES, not_negative)?;
        if amax.len() != self.vmax.len() {
            return Err(SolveError::AccelerationLimitCount {
                velocity: self.vmax.len(),
                acceleration: amax.len(),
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

/// Finite and not negative: what a limit or a boundary speed must be to pose a problem.
fn not_negative(value: f64) -> bool {
    value.is_finite() && value >= 0.0
}

/// Every limit `ok`.
///
/// # Errors
/// [`SolveError::BadLimit`] naming the first joint that is not, and what it `need`s to be.
fn check_each(
    limits: &[f64],
    which: &'static str,
    need: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<(), SolveError> {
    match limits.iter().enumerate().find(|(_, &v)| !ok(v)) {
        Some((joint, &value)) => Err(SolveError::BadLimit {
            joint,
            value,
            which,
            need,
        }),
        None => Ok(()),
    }
}
