//! Joint position limits along a traced path.

use super::JointState;
use crate::arm::PlanarArm;
use crate::error::KinematicsError;
use std::f64::consts::TAU;

/// Shifts every joint of the path by the whole number of turns that brings its first value into
/// the joint's range (the nearest such shift), then checks every sample against the ranges.
///
/// # Errors
/// [`KinematicsError::JointLimit`] naming the joint and the first sample outside its range.
pub(super) fn apply(arm: &PlanarArm, states: &mut [JointState]) -> Result<(), KinematicsError> {
    let Some(ranges) = arm.joint_limits() else {
        return Ok(());
    };
    let Some(first) = states.first() else {
        return Ok(());
    };
    let error = |joint: usize, index: usize, st: &JointState| KinematicsError::JointLimit {
        joint,
        index,
        lambda: st.lambda,
        value: st.q[joint],
        lower: ranges[joint].lower,
        upper: ranges[joint].upper,
    };
    let mut shifts = vec![0.0; ranges.len()];
    for (i, range) in ranges.iter().enumerate() {
        let q0 = first.q[i];
        // Turns m with lower ≤ q0 + 2πm ≤ upper, nearest to zero.
        let lo = ((range.lower - q0) / TAU).ceil() as i64;
        let hi = ((range.upper - q0) / TAU).floor() as i64;
        if lo > hi {
            return Err(error(i, 0, first));
        }
        shifts[i] = TAU * (0i64.clamp(lo, hi)) as f64;
    }
    for st in states.iter_mut() {
        for (q, shift) in st.q.iter_mut().zip(&shifts) {
            *q += shift;
        }
    }
    for (k, st) in states.iter().enumerate() {
        if let Some(i) = (0..ranges.len()).find(|&i| !ranges[i].contains(st.q[i])) {
            return Err(error(i, k, st));
        }
    }
    Ok(())
}
