//! A bound on b = λ̇² over each interval from the problem relaxed to its rows at the cuts:
//! what the rows inside the pieces take where the bound of each interval's own end rows is
//! far above any profile's b.
//!
//! The rows inside a piece (the bend check's acceleration rows, the velocity rows between the
//! cuts) need a bound B on b over the interval: the bend check adds the more rows the larger B
//! is, and a velocity row that allows more than B is left out as implied. They take the
//! velocity caps at the interval's samples or, where lower, the largest b that the
//! acceleration rows at its two ends allow ([`super::rows::RowsBound`]). Where one joint's ā
//! is far below the others' that bound can still be orders of magnitude above what any
//! profile reaches: a fast joint's λ̈ can cancel the slow joint's q″b at a state, but not
//! along a whole interval. On the S path at N = 1000 with v̄ = 1000 rad/s and
//! ā = (1000, 1000, 0.1) rad/s² the problem had 99 868 rows, against 7 139 at ±1 rad/s and
//! ±1 rad/s².
//!
//! Every profile of the posed problem meets the relaxed one (the acceleration rows at every
//! cut of the samples and knots, and the velocity caps at the samples), whose feasible tops
//! (the largest b_k of any of its profiles, [`Controllable::feasible_tops`]) therefore bound
//! b_k for every posed profile; b is linear over an interval, so the larger of its two ends'
//! tops bounds b over all of it. With it the S path case above has 36 394 rows.
//!
//! The model check of q′ inside each piece keeps the bound of the end rows. Its estimate of
//! the model's error is made at the grid's scale; with the tops as its bound it passed, on a
//! fuzz case near a singularity (N = 8), a model whose velocity row then held b near 1e-16,
//! and the optimum came out 238 times longer. Tried again on 2026-12-25, after the check
//! compared q″ at the midpoints of pieces between knots, on a 701-unit fuzz corpus: first
//! 209 of 555 `barrier-min-time` optima came out longer, up to 15.5 times (velocity rows that
//! held b far below W where q′ passes near zero, since fixed in `velocity.rs`); then, with
//! that fix, durations within ±0.6 % of the end rows' bound's, but a worst acceleration ratio
//! of 1.00086 against 1.00031, above the 1 + `ACCEL_EXCESS` + `MODEL_ERROR` the rows promise.
//! So the model check keeps the end rows' bound.
//!
//! The relaxed problem costs a backward and a forward pass over its rows, about half of
//! set-up on the S path at N = 1000, where it would save few rows. So set-up computes it only
//! once the rows inside the pieces pass [`INSIDE_ROWS`], and poses that interval's rows again,
//! and every later interval's, with it.

use super::cuts::cut_points;
use super::rows::{cut_rows, Env};
use super::Problem;
use crate::limits::Limits;
use crate::reachability::Controllable;
use pacer_kinematics::JointPath;

/// Rows inside the pieces, as a multiple of the 2·joints rows per interval at the samples,
/// past which set-up computes the relaxed problem's tops: once the pieces hold more rows than
/// the samples, the tops cost less than the rows they save cost set-up and every strategy.
/// The S path (N = 1000, v̄ = 1 rad/s, ā = 1 rad/s²) has 1 145 rows inside its pieces against
/// 5 994 at the samples, and is posed without them.
pub(super) const INSIDE_ROWS: usize = 1;

/// Relative room above the relaxed tops (stage LPs with a relative slack of 1e-9).
const TOP_ROOM: f64 = 1e-6;

/// What set-up takes each interval's bound on b from.
pub(super) enum Tops {
    /// Not computed yet.
    NotYet,
    /// Each sample's relaxed feasible top.
    Relaxed(Vec<f64>),
    /// Tried and not available (the relaxed problem has no profile, or its passes failed):
    /// the posed problem has none either, which the strategies report where they find it.
    Unavailable,
}

impl Tops {
    /// The bound on b over interval k: the larger of its ends' tops, with room, or infinite.
    pub(super) fn over(&self, k: usize) -> f64 {
        match self {
            Tops::Relaxed(tops) => tops[k].max(tops[k + 1]) * (1.0 + TOP_ROOM),
            _ => f64::INFINITY,
        }
    }

    /// The tops of the relaxed problem: the acceleration rows at every interval's cuts and
    /// the velocity bound W_k at each sample, for `path` under `limits` on the samples of
    /// `env` (λ_k, and c_k with its bounding joint, as the posed problem has them).
    pub(super) fn relaxed<const N: usize>(
        env: &Env<'_, N>,
        path: &JointPath,
        limits: &Limits,
        lambda: &[f64],
        sample_coeff: &[f64],
        active: &[usize],
    ) -> Self {
        let Some(inv_a) = env.inv_a.as_ref() else {
            return Tops::Unavailable;
        };
        let (states, knots) = (env.states, path.knots());
        let intervals = states.len() - 1;
        let mut rows = Vec::with_capacity(2 * N * intervals + 2 * N * knots.len());
        let mut offsets = Vec::with_capacity(intervals + 1);
        offsets.push(0);
        let mut cuts = Vec::with_capacity(8);
        let mut next_knot = 0;
        for k in 0..intervals {
            let from = next_knot;
            while next_knot < knots.len() && knots[next_knot].interval == k {
                next_knot += 1;
            }
            cut_points(states, k, &knots[from..next_knot], false, &mut cuts);
            let inv_2h = 0.5 / (lambda[k + 1] - lambda[k]);
            cut_rows(inv_a, inv_2h, &cuts, &mut rows);
            offsets.push(rows.len());
        }
        let relaxed = Problem {
            path,
            limits: limits.clone(),
            lambda: lambda.to_vec(),
            sample_coeff: sample_coeff.to_vec(),
            active: active.to_vec(),
            caps: env.sample_w.to_vec(),
            rows,
            offsets,
            inv_amax: inv_a.to_vec(),
        };
        let tops = Controllable::of(&relaxed)
            .and_then(|sets| sets.feasible_tops(&relaxed))
            .ok()
            .filter(|tops| tops.iter().all(|t| *t >= 0.0 && t.is_finite()));
        tops.map_or(Tops::Unavailable, Tops::Relaxed)
    }
}
