//! The check of the cubic Hermite model of q′ inside each piece against the limits, and the
//! exact joint states that cut a piece where the model may be off.

use super::cuts::Cut;
use super::hermite::{joint_model, model_fourth, Fourth};
use super::rate_coefficient;
use super::rows::{Env, RowsBound};
use crate::error::SolveError;
use pacer_kinematics::{JointPath, JointState, KnotState};

/// Relative error (of v̄_i and ā_i) the cubic Hermite model of q′ may leave in the velocity
/// bound and the acceleration rows built from it inside a piece. Where the estimate is larger,
/// the piece is cut into sub-pieces at exact joint states.
pub const MODEL_ERROR: f64 = 1e-4;

/// Most sub-pieces a piece is cut into at exact joint states in one round of
/// [`exact_states`].
const MAX_EXACT_SPLITS: usize = 128;

/// The error at which [`exact_states`] cuts a sub-piece again: ten times [`MODEL_ERROR`], which
/// the first cut aims at with an estimate that may be off by a few times either way. What it
/// catches is a first cut off by orders of magnitude (3.4 × ā broken between the sub-pieces of
/// a near-cusp), not the estimate's spread, which cut again to [`MODEL_ERROR`] made some
/// problems many times larger (and slower) for no change the validator can see.
const RECUT_ERROR: f64 = 10.0 * MODEL_ERROR;

/// The rounding of the exact joint states, relative to their largest |q′_j|: a model of q′
/// that is off by less at a midpoint is taken as exact. The closed-form states round at about
/// 1e-15, the redundant flow's at up to about 1e-10 (its integration, near a sharp turn); read
/// as q⁽⁵⁾ (÷ L⁴), that rounding made sub-pieces of a few nanometres on a 4-link arm's line
/// look off by ā itself, and cut them without end.
const MODEL_NOISE: f64 = 1e-9;

/// The shortest sub-piece, as a fraction of its interval, that [`exact_states`] cuts again.
const MIN_SUB_PIECE: f64 = 1e-10;

/// Most exact joint states at which [`Problem::new`](super::Problem::new) cuts one piece of an
/// interval (between two samples, or a sample and a knot) for the cubic model of q′ to hold
/// on each sub-piece. A joint path that needs more there turns too fast for any grid near it
/// (a cusp of the path, where the tool normal swings round within micrometres of λ), and
/// posing the problem fails with [`SolveError::Unresolved`].
pub const MAX_EXACT_STATES: usize = 1 << 14;

/// What [`model_check`] carries from one interval to the next: the last piece of the interval
/// and the first of the next, where the one runs on into the other (no knot at the sample
/// between).
#[derive(Clone, Copy)]
pub(super) struct Carry<const N: usize> {
    last: Option<Fourth<N>>,
    next_first: Option<Fourth<N>>,
}

impl<const N: usize> Carry<N> {
    pub(super) const NONE: Self = Self {
        last: None,
        next_first: None,
    };
}

/// The first piece of interval `k1`, from sample k1 to the first knot in the interval or to
/// its end (as [`cut_points`](super::cuts::cut_points) cuts it); `later_knots` starts at the knots of interval k1.
fn first_piece<const N: usize>(
    states: &[JointState],
    later_knots: &[KnotState],
    k1: usize,
) -> Fourth<N> {
    let h = states[k1 + 1].lambda - states[k1].lambda;
    let (end, fraction) = match later_knots.first() {
        Some(knot) if knot.interval == k1 && knot.fraction < 1.0 - 1e-12 => {
            (&knot.before, knot.fraction)
        }
        Some(knot) if knot.interval == k1 => (&knot.before, 1.0),
        _ => (&states[k1 + 1], 1.0),
    };
    model_fourth(&states[k1], end, fraction * h)
}

/// 1/384 and 1/249: the cubic Hermite model's largest errors on q′ and q″ are q⁽⁵⁾L⁴/384 and
/// q⁽⁵⁾L³/249 (the latter rounded down from 24·6√3 = 249.4).
const INV_384: f64 = 1.0 / 384.0;
const INV_249: f64 = 1.0 / 249.0;

/// The pieces of interval k (as indices of its `cuts`' windows) where the cubic Hermite model
/// of q′ may put the velocity bound or the acceleration rows off by more than
/// [`MODEL_ERROR`], each with the number of sub-pieces it needs.
///
/// On a piece of length L the model's error is q⁽⁵⁾/24 · (tL)²((1 − t)L)², at most
/// q⁽⁵⁾L⁴/384 on q′ (at the midpoint) and q⁽⁵⁾L³/249 on q″. q⁽⁵⁾ is estimated from the jump
/// of the model's q⁗ to a neighbouring piece across a sample that is not a knot: the two
/// models' q⁗ at their common end are off by ±q⁽⁵⁾L/2 each, so the jump is q⁽⁵⁾(L + L′)/2.
/// A piece without such a neighbour (knots or path ends on both sides) is compared with the
/// exact joint state at its midpoint. The estimate is doubled (q⁽⁵⁾ varies along the piece),
/// and turned into a bound on each limit with λ̇² ≤ B, the larger velocity bound at the
/// interval's samples (lowered, where a piece fails with it, to the bound that the
/// acceleration rows at the interval's ends set, [`RowsBound`]), and
/// |λ̈| ≤ (1 + B·max_j |q″_j|/ā_j)/max_j |q′_j|/ā_j from the acceleration rows at the piece's
/// start. The error falls at least as L³: a piece over the limit is cut into
/// ⌈∛(estimate/MODEL_ERROR)⌉ sub-pieces, at most [`MAX_EXACT_SPLITS`], which
/// [`exact_states`] checks in turn.
///
/// `carry` brings interval k − 1's pieces in and takes interval k's out; `later_knots`
/// starts at interval k + 1's knots; `rows_bound` is interval k's, computed at its first use.
/// Also returns the bound B on λ̇² the estimates took, for [`exact_states`].
///
/// # Errors
/// [`SolveError::Kinematics`] when the exact state at a midpoint cannot be found.
pub(super) fn model_check<const N: usize>(
    env: &Env<'_, N>,
    path: &JointPath,
    k: usize,
    cuts: &[Cut<'_>],
    carry: &mut Carry<N>,
    later_knots: &[KnotState],
    rows_bound: &mut RowsBound,
) -> Result<(Vec<(usize, usize)>, f64), SolveError> {
    let states = env.states;
    let h = states[k + 1].lambda - states[k].lambda;
    let pieces = cuts.len() - 1;
    // The last piece runs on into interval k + 1 unless a knot sits at sample k + 1.
    let runs_on = std::ptr::eq(cuts[pieces].before, &states[k + 1]) && k + 2 < states.len();
    let Carry {
        last: left,
        next_first: own_first,
    } = std::mem::replace(carry, Carry::NONE);
    // λ̇² ≤ B within the interval (b is linear over it): the larger velocity bound at its
    // samples, lowered to `rows_bound` where a piece fails with it.
    let mut b_max = env.sample_w[k].max(env.sample_w[k + 1]);
    let mut out = Vec::new();
    for j in 0..pieces {
        let (a, b) = (cuts[j].after, cuts[j + 1].before);
        let len = (cuts[j + 1].fraction - cuts[j].fraction) * h;
        if len <= 0.0 {
            continue;
        }
        let piece = match own_first {
            Some(first) if j == 0 && left.is_some() => first,
            _ => model_fourth::<N>(a, b, len),
        };
        let mut neighbours: [Option<Fourth<N>>; 2] = [None, None];
        if j == 0 {
            neighbours[0] = left;
        }
        if j + 1 == pieces && runs_on {
            let next = first_piece::<N>(states, later_knots, k + 1);
            neighbours[1] = Some(next);
            *carry = Carry {
                last: Some(piece),
                next_first: Some(next),
            };
        }
        let (weights, best) = error_weights(env, a, len, b_max);
        let rate: [f64; N] = if neighbours.iter().any(Option::is_some) {
            // Within the limit, multiplied through by the lengths: no division on the
            // common path.
            let within = neighbours
                .iter()
                .flatten()
                .all(|other| within_limit(&piece, other, &weights, best));
            if within {
                continue;
            }
            jump_rates(&piece, &neighbours)
        } else {
            let mid = 0.5 * (cuts[j].fraction + cuts[j + 1].fraction);
            midpoint_rates::<N>(a, b, &path.state_in_interval(k, mid)?, len, true)
        };
        let mut worst = largest_error(&rate, &weights, best);
        if worst > MODEL_ERROR && rows_bound.of_end_rows(env, cuts) < b_max {
            b_max = rows_bound.of_end_rows(env, cuts);
            let (weights, best) = error_weights(env, a, len, b_max);
            worst = largest_error(&rate, &weights, best);
        }
        if worst > MODEL_ERROR {
            out.push((j, splits_for(worst)));
        }
    }
    Ok((out, b_max))
}

/// 2·q⁽⁵⁾ per joint as the model's error at the midpoint of a piece from `a` to `b`, `len`
/// long, measured against the `exact` state there: the error of q′ is q⁽⁵⁾L⁴/384 at the
/// midpoint and, `with_q2`, the error of q″ (bounded by q⁽⁵⁾L³/249) gives a second estimate,
/// and the larger is taken. Where q⁽⁵⁾ changes sign along the piece, the error of q′ is odd
/// about the midpoint and vanishes there while that of q″ is largest there: on a fuzz case
/// whose spline wiggles between two knots (`data/wiggle_between_knots.json`), q′ was off by
/// 1e-3 rad/m at the midpoint and by 0.31 rad/m at the quarter points, q″ by 0.55 % at the
/// midpoint, and `reachability`'s profile broke ā by 0.44 % between the rows. The first
/// check of a piece between two knots compares both; the re-check of the sub-pieces in
/// [`exact_states`] compares q′ alone: with q″ as well, the redundant line of the scale tests
/// needed more than [`MAX_EXACT_STATES`] in the flow's sharp turn. An error within
/// [`MODEL_NOISE`] of the largest |q′_j| (of q′) or |q″_j| (of q″) there counts as none.
fn midpoint_rates<const N: usize>(
    a: &JointState,
    b: &JointState,
    exact: &JointState,
    len: f64,
    with_q2: bool,
) -> [f64; N] {
    let inv_len = 1.0 / len;
    let of_rate = 2.0 * 384.0 * inv_len * inv_len * inv_len * inv_len;
    let of_accel = 2.0 * 249.0 * inv_len * inv_len * inv_len;
    let (dq, d2q) = (exact.dq.head::<N>(), exact.d2q.head::<N>());
    let largest = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let (floor, floor2) = (MODEL_NOISE * largest(&dq), MODEL_NOISE * largest(&d2q));
    std::array::from_fn(|i| {
        let (model, model2) = joint_model::<N>(a, b, i, len).cubic().at(0.5, inv_len);
        let error = (dq[i] - model).abs();
        let error2 = (d2q[i] - model2).abs();
        let rate = if error <= floor { 0.0 } else { error * of_rate };
        let accel = if !with_q2 || error2 <= floor2 {
            0.0
        } else {
            error2 * of_accel
        };
        rate.max(accel)
    })
}

/// W = 1/c, the velocity bound on λ̇² at a state ([`rate_coefficient`]).
fn velocity_bound<const N: usize>(env: &Env<'_, N>, state: &JointState) -> f64 {
    1.0 / rate_coefficient(&state.dq.head::<N>()[..], &env.inv_v).0
}

/// The number of sub-pieces a piece needs for an estimated relative error `worst`, where it
/// is above [`MODEL_ERROR`]: the error falls at least as L³.
fn splits_for(worst: f64) -> usize {
    if worst.is_finite() {
        ((worst / MODEL_ERROR).cbrt().ceil() as usize).clamp(2, MAX_EXACT_SPLITS)
    } else {
        MAX_EXACT_SPLITS
    }
}

/// The largest relative error of the joints, from their `rate` (2·q⁽⁵⁾) and
/// [`error_weights`]; NaN (an unbounded speed) counts as too large.
fn largest_error<const N: usize>(rate: &[f64; N], weights: &[f64; N], best: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..N {
        let e = rate[i] * weights[i] / best;
        if e.is_nan() && rate[i] != 0.0 {
            worst = f64::INFINITY;
        } else if e > worst {
            worst = e;
        }
    }
    worst
}

/// Per joint, the relative error (of v̄_i or ā_i, whichever is larger) per unit of 2·q⁽⁵⁾ on a
/// piece `len` long starting at `a`, times `best`; and `best` (the largest |q′_j|/ā_j there, or
/// 1 with velocity limits alone). The velocity ratio's error is L⁴/384·√B/v̄_i, the
/// acceleration's (|λ̈|·L⁴/384 + B·L³/249)/ā_i, with λ̇² ≤ `b_max` = B and
/// |λ̈| ≤ (1 + B·max_j |q″_j|/ā_j)/best, from the acceleration rows at the piece's start
/// (plain maxima, no branch on which joint sets them).
#[inline(always)]
fn error_weights<const N: usize>(
    env: &Env<'_, N>,
    a: &JointState,
    len: f64,
    b_max: f64,
) -> ([f64; N], f64) {
    let l3 = len * len * len;
    let l4 = l3 * len;
    let velocity = l4 * INV_384 * b_max.sqrt();
    match &env.inv_a {
        Some(inv_a) => {
            let (a_dq, a_d2q) = (a.dq.head::<N>(), a.d2q.head::<N>());
            let (mut best, mut bend) = (0.0_f64, 0.0_f64);
            for j in 0..N {
                best = best.max(a_dq[j].abs() * inv_a[j]);
                bend = bend.max(a_d2q[j].abs() * inv_a[j]);
            }
            let num = 1.0 + bend * b_max;
            let accel = num * l4 * INV_384 + best * b_max * l3 * INV_249;
            let weights =
                std::array::from_fn(|i| (velocity * env.inv_v[i] * best).max(accel * inv_a[i]));
            (weights, best)
        }
        None => (std::array::from_fn(|i| velocity * env.inv_v[i]), 1.0),
    }
}

/// Whether the error estimated from the jump between `piece` and `other` is within
/// [`MODEL_ERROR`] on every joint, given [`error_weights`]: 2·q⁽⁵⁾ = 4|q⁗ − q⁗′|/(L + L′),
/// tested multiplied through by L³L′³(L + L′)·best. An underflow or NaN is not within.
#[inline(always)]
fn within_limit<const N: usize>(
    piece: &Fourth<N>,
    other: &Fourth<N>,
    weights: &[f64; N],
    best: f64,
) -> bool {
    let ((p, l), (q, m)) = (piece, other);
    let (l3, m3) = (l * l * l, m * m * m);
    let limit = MODEL_ERROR * best * l3 * m3 * (l + m);
    (0..N).all(|i| 4.0 * (p[i] * m3 - q[i] * l3).abs() * weights[i] <= limit)
}

/// 2·q⁽⁵⁾ per joint from the jumps of q⁗ to the `neighbours` there are (the larger).
fn jump_rates<const N: usize>(piece: &Fourth<N>, neighbours: &[Option<Fourth<N>>; 2]) -> [f64; N] {
    let (p, l) = piece;
    let mut rate = [0.0_f64; N];
    for (q, m) in neighbours.iter().flatten() {
        let (inv_l3, inv_m3) = (1.0 / (l * l * l), 1.0 / (m * m * m));
        let scale = 4.0 / (l + m);
        for i in 0..N {
            let r = (p[i] * inv_l3 - q[i] * inv_m3).abs() * scale;
            rate[i] = if r > rate[i] { r } else { rate[i] };
        }
    }
    rate
}

/// The exact joint states at which the pieces `refine` lists (index, sub-pieces) are cut, with
/// the piece each belongs to and its fraction of interval k, in order.
///
/// A piece is first cut evenly into the sub-pieces its estimate asks for. Where q′ swings on a
/// scale finer than that cut (a near-cusp of the path, which turns the tool normal round
/// within a millimetre of λ), the estimate, made at the grid's scale, asks for far too few.
/// So each sub-piece is then checked as the pieces are, by the jumps of its model's q⁗ to its
/// neighbours in the piece (λ̇² bounded by `b_max`, the bound of [`model_check`], and by the
/// velocity bound at the sub-piece's ends, which the rows at the cuts impose). One that fails
/// is measured against the exact state at its midpoint, and where its model is off by more
/// than [`RECUT_ERROR`] there it is halved at that state; until none is, or it is shorter
/// than [`MIN_SUB_PIECE`].
///
/// # Errors
/// [`SolveError::Kinematics`] when a state cannot be found; [`SolveError::Unresolved`] when
/// a piece needs more than `max_states` ([`MAX_EXACT_STATES`] when posing a problem).
pub(super) fn exact_states<const N: usize>(
    env: &Env<'_, N>,
    path: &JointPath,
    k: usize,
    cuts: &[Cut<'_>],
    refine: &[(usize, usize)],
    b_max: f64,
    max_states: usize,
) -> Result<Vec<(usize, f64, JointState)>, SolveError> {
    let h = env.states[k + 1].lambda - env.states[k].lambda;
    let mut out = Vec::new();
    for &(j, pieces) in refine {
        let (sa, sb) = (cuts[j].fraction, cuts[j + 1].fraction);
        let mut inner = Vec::with_capacity(pieces - 1);
        for m in 1..pieces {
            let s = sa + (sb - sa) * m as f64 / pieces as f64;
            inner.push((s, path.state_in_interval(k, s)?));
        }
        loop {
            let ends = |m: usize| -> (f64, &JointState) {
                match m {
                    0 => (sa, cuts[j].after),
                    m if m > inner.len() => (sb, cuts[j + 1].before),
                    m => (inner[m - 1].0, &inner[m - 1].1),
                }
            };
            let models: Vec<Fourth<N>> = (0..=inner.len())
                .map(|m| {
                    let ((s0, a), (s1, b)) = (ends(m), ends(m + 1));
                    model_fourth::<N>(a, b, (s1 - s0) * h)
                })
                .collect();
            // The sub-pieces that fail the estimate from the jumps and, measured at their
            // midpoints against the exact state there, are off by more than RECUT_ERROR
            // indeed: each is halved at that state.
            let mut halves = Vec::new();
            for (m, piece) in models.iter().enumerate() {
                // The rows at the cuts hold b to the velocity bound there, and b is linear.
                let ((s0, a), (s1, b)) = (ends(m), ends(m + 1));
                let local = b_max.min(velocity_bound(env, a).max(velocity_bound(env, b)));
                let (weights, best) = error_weights(env, a, piece.1, local);
                let neighbours = [
                    m.checked_sub(1).map(|n| models[n]),
                    models.get(m + 1).copied(),
                ];
                let within = neighbours
                    .iter()
                    .flatten()
                    .all(|other| within_limit(piece, other, &weights, best));
                if within || s1 - s0 <= MIN_SUB_PIECE {
                    continue;
                }
                let mid = 0.5 * (s0 + s1);
                let exact = path.state_in_interval(k, mid)?;
                let rate = midpoint_rates::<N>(a, b, &exact, piece.1, false);
                if largest_error(&rate, &weights, best) > RECUT_ERROR {
                    halves.push((m, (mid, exact)));
                }
            }
            if halves.is_empty() {
                break;
            }
            if inner.len() + halves.len() > max_states {
                let lambda = env.states[k].lambda;
                return Err(SolveError::Unresolved {
                    index: k,
                    from: lambda + sa * h,
                    to: lambda + sb * h,
                    states: max_states,
                });
            }
            let mut next = Vec::with_capacity(inner.len() + halves.len());
            let mut pending = halves.into_iter().peekable();
            for m in 0..=inner.len() {
                if m > 0 {
                    next.push(inner[m - 1]);
                }
                if let Some((_, state)) = pending.next_if(|(i, _)| *i == m) {
                    next.push(state);
                }
            }
            inner = next;
        }
        out.extend(inner.into_iter().map(|(s, state)| (j, s, state)));
    }
    Ok(out)
}

/// `cuts` with the exact states of [`exact_states`] as further cuts (one state on both sides).
pub(super) fn with_exact_cuts<'c>(
    cuts: &[Cut<'c>],
    extra: &'c [(usize, f64, JointState)],
) -> Vec<Cut<'c>> {
    let mut out = Vec::with_capacity(cuts.len() + extra.len());
    let mut rest = extra.iter().peekable();
    for (j, cut) in cuts.iter().enumerate() {
        out.push(*cut);
        while let Some((_, fraction, state)) = rest.next_if(|e| e.0 == j) {
            out.push(Cut {
                fraction: *fraction,
                before: state,
                after: state,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::hermite::model_fourth;
    use pacer_kinematics::{JointState, Joints};

    /// A one-joint state with q′ = `dq`, q″ = `d2q` (the rest unused here).
    fn state(dq: f64, d2q: f64) -> JointState {
        JointState {
            lambda: 0.0,
            q: Joints::from_fn(1, |_| 0.0),
            dq: Joints::from_fn(1, |_| dq),
            d2q: Joints::from_fn(1, |_| d2q),
            task_rate: [0.0; 3],
            point: [0.0; 2],
            normal: [1.0, 0.0],
            wrist_radius: 1.0,
        }
    }

    #[test]
    fn the_jump_of_the_model_fourth_derivative_measures_the_fifth() {
        // q′ = f(λ) a quartic: f⁽⁴⁾ = q⁽⁵⁾ = 24·c4 everywhere. Two pieces [0, L] and [L, L + M]
        // meeting at L: their cubic Hermite models' q⁗ differ by q⁽⁵⁾(L + M)/2, and the model's
        // q′ at the midpoint of a piece is off by q⁽⁵⁾L⁴/384: the closed forms model_check uses.
        let c = [0.3, -1.1, 0.7, 2.0, 1.7];
        let f = |x: f64| c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4])));
        let df = |x: f64| c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * 4.0 * c[4]));
        let fifth = 24.0 * c[4];
        let (l, m) = (0.3, 0.5);
        let at = |x: f64| state(f(x), df(x));
        let (p, pl) = model_fourth::<1>(&at(0.0), &at(l), l);
        let (q, qm) = model_fourth::<1>(&at(l), &at(l + m), m);
        let jump = q[0] / (qm * qm * qm) - p[0] / (pl * pl * pl);
        assert!((jump - fifth * (l + m) / 2.0).abs() < 1e-9, "{jump}");
        let (a, b) = (at(0.0), at(l));
        let model = 0.5 * (a.dq[0] + b.dq[0]) + 0.125 * l * (a.d2q[0] - b.d2q[0]);
        let error = f(0.5 * l) - model;
        assert!(
            (error.abs() - fifth * l.powi(4) / 384.0).abs() < 1e-12,
            "{error}"
        );
    }
}
