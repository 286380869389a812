//! Joint angles carried from turn to turn along the curve, where a joint moves far between two
//! samples.

use super::faults::{singular_between, Faults};
use super::{closed_form, JointState};
use crate::analytic::{Arm3R, Branch};
use crate::angle::unwrap_near;
use crate::arm::PlanarArm;
use crate::error::KinematicsError;
use pacer_geometry::{Side, SmoothPath};

/// Most halvings of an interval in [`unwrap_along`]: pieces down to 2⁻²⁰ of it.
pub(super) const MAX_JUMP_HALVINGS: u32 = 20;

/// Interval k of a closed-form trace over which some joint moves by more than
/// [`SETTLED_STEP`]: by a large but smooth motion, by motion the samples do not resolve (a tool
/// that turns by more than they show on a coarse grid), or past a singularity (the wrist
/// through the base, for one). Sample k + 1 is unwrapped along the curve from sample k
/// ([`unwrap_along`]), and every later sample is shifted by the same whole turns, since a joint
/// may have turned by more than π between them.
///
/// # Errors
/// [`KinematicsError::SingularPath`] at samples k and k + 1 for a singularity, and the reach
/// or singularity error at them of a state between them that the IK cannot find.
pub(super) fn follow_interval(
    arm3: &Arm3R,
    arm: &PlanarArm,
    curve: &SmoothPath,
    (side, branch): (Side, Branch),
    k: usize,
    states: &mut [JointState],
) -> Result<(), KinematicsError> {
    // A state between the samples that the IK cannot find is reported at both of them.
    let (before, after) = (states[k].lambda, states[k + 1].lambda);
    let state = |lambda: f64| -> Result<JointState, KinematicsError> {
        let g = curve.eval(lambda)?;
        closed_form::state(arm3, &g, side, branch).map_err(|fault| {
            let mut faults = Faults::single(k, before, fault);
            faults.add(k + 1, after, fault);
            faults.error(arm)
        })
    };
    let mut end = states[k + 1];
    if !unwrap_along(&states[k], &mut end, state)? {
        return Err(singular_between(k + 1, &states[k], &states[k + 1]));
    }
    // Sample k + 1 unwrapped along the pieces: shift it and the later samples by the turns
    // that adds.
    let turns: Vec<f64> = end
        .q
        .iter()
        .zip(states[k + 1].q.iter())
        .map(|(a, b)| a - b)
        .collect();
    for st in &mut states[k + 1..] {
        for (v, t) in st.q.iter_mut().zip(&turns) {
            *v += t;
        }
    }
    Ok(())
}

/// `to`, a closed-form state further along the curve than `from`, unwrapped along the curve
/// from it: the stretch is halved at exact states (`state` at a λ) until every piece is
/// [`settled`], and each piece's end is unwrapped next to its start. `false` when a piece 2⁻²⁰
/// of the stretch long is still not settled (a singularity, where a joint flips).
///
/// # Errors
/// The error of `state` at a λ where the IK fails.
pub(super) fn unwrap_along(
    from: &JointState,
    to: &mut JointState,
    state: impl Fn(f64) -> Result<JointState, KinematicsError>,
) -> Result<bool, KinematicsError> {
    // Pieces still to follow, as their end states; each starts where the last one ended.
    let mut reached = *from;
    let mut pending = vec![(*to, 0)];
    while let Some((mut end, depth)) = pending.pop() {
        unwrap_after(&mut end, &reached);
        if settled(&reached, &end) {
            reached = end;
            continue;
        }
        if depth == MAX_JUMP_HALVINGS {
            return Ok(false);
        }
        let mid = state(0.5 * (reached.lambda + end.lambda))?;
        pending.push((end, depth + 1));
        pending.push((mid, depth + 1));
    }
    to.q = reached.q;
    Ok(true)
}

/// Every joint of `st` moved by whole turns to within π of its value at `prev`.
#[inline]
pub(super) fn unwrap_after(st: &mut JointState, prev: &JointState) {
    for (v, p) in st.q.iter_mut().zip(prev.q.iter()) {
        *v = unwrap_near(*v, *p);
    }
}

/// Most a joint may move between two states, rad, for the nearest turn to be taken as its
/// own without following the curve between them (by the values, and by the rates at both).
pub(super) const SETTLED_STEP: f64 = 0.5;

/// Whether `next` (unwrapped next to `prev`) is certainly on the turn of `prev`: no joint
/// moves by more than [`SETTLED_STEP`] between them, by their values or by the mean of their
/// rates over the stretch.
#[inline]
pub(super) fn settled(prev: &JointState, next: &JointState) -> bool {
    let h = next.lambda - prev.lambda;
    (0..prev.q.len()).all(|i| {
        (next.q[i] - prev.q[i]).abs() <= SETTLED_STEP
            && (0.5 * (prev.dq[i] + next.dq[i]) * h).abs() <= SETTLED_STEP
    })
}
