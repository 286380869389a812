//! Samples where a path cannot be traced, gathered so one error names all of them.

use super::JointState;
use crate::arm::PlanarArm;
use crate::error::KinematicsError;

/// Why one sample failed.
#[derive(Debug, Clone, Copy)]
pub(super) enum Fault {
    /// The wrist is outside the reach of the first n − 1 links (its radius).
    OutOfReach(f64),
    /// The Jacobian is singular there (the wrist radius).
    Singular(f64),
}

impl Fault {
    pub(super) fn from_error(e: KinematicsError) -> Self {
        match e {
            KinematicsError::OutOfReach { wrist_radius, .. } => Fault::OutOfReach(wrist_radius),
            _ => Fault::OutOfReach(f64::NAN),
        }
    }
}

/// Failed samples, gathered so the error names all of them at once.
#[derive(Default)]
pub(super) struct Faults {
    reach: Vec<(usize, f64, f64)>,
    singular: Vec<(usize, f64, f64)>,
}

impl Faults {
    pub(super) fn add(&mut self, k: usize, lambda: f64, fault: Fault) {
        match fault {
            Fault::OutOfReach(r) => self.reach.push((k, lambda, r)),
            Fault::Singular(r) => self.singular.push((k, lambda, r)),
        }
    }

    pub(super) fn single(k: usize, lambda: f64, fault: Fault) -> Self {
        let mut faults = Self::default();
        faults.add(k, lambda, fault);
        faults
    }

    pub(super) fn into_result(self, arm: &PlanarArm) -> Result<(), KinematicsError> {
        match self.reach.is_empty() && self.singular.is_empty() {
            true => Ok(()),
            false => Err(self.error(arm)),
        }
    }

    /// The error for the gathered faults (reach first); call only when there are some.
    pub(super) fn error(self, arm: &PlanarArm) -> KinematicsError {
        let (min_reach, max_reach) = arm.wrist_reach();
        if let (Some(first), Some(last)) = (self.reach.first(), self.reach.last()) {
            let outside = |r: f64| (r - max_reach).max(min_reach - r);
            let worst = self.reach.iter().map(|s| s.2).fold(f64::NAN, |a, r| {
                if a.is_nan() || outside(r) > outside(a) {
                    r
                } else {
                    a
                }
            });
            return KinematicsError::UnreachablePath {
                first_index: first.0,
                last_index: last.0,
                count: self.reach.len(),
                lambda_start: first.1,
                lambda_end: last.1,
                worst_wrist_radius: worst,
                min_reach,
                max_reach,
            };
        }
        let first = self
            .singular
            .first()
            .copied()
            .unwrap_or((0, f64::NAN, f64::NAN));
        let last = self.singular.last().copied().unwrap_or(first);
        KinematicsError::SingularPath {
            first_index: first.0,
            last_index: last.0,
            count: self.singular.len(),
            lambda_start: first.1,
            lambda_end: last.1,
            worst_wrist_radius: first.2,
        }
    }
}

/// Whether a joint moves between the states `prev` and `next` far more than their rates allow
/// (0.5 rad, and four times what q′ explains): they are on either side of a singularity, or of
/// motion too fast for the stretch between them to show.
#[inline]
pub(super) fn jumps(prev: &JointState, next: &JointState) -> bool {
    let h = next.lambda - prev.lambda;
    prev.q
        .iter()
        .zip(next.q.iter())
        .enumerate()
        .any(|(i, (a, b))| {
            let moved = (b - a).abs();
            let allowed = 4.0 * prev.dq[i].abs().max(next.dq[i].abs()) * h + 0.05;
            moved > 0.5 && moved > allowed
        })
}

/// A singularity passed between samples k − 1 and k (`prev` and `next`).
pub(super) fn singular_between(k: usize, prev: &JointState, next: &JointState) -> KinematicsError {
    KinematicsError::SingularPath {
        first_index: k - 1,
        last_index: k,
        count: 2,
        lambda_start: prev.lambda,
        lambda_end: next.lambda,
        worst_wrist_radius: prev.wrist_radius.min(next.wrist_radius),
    }
}
