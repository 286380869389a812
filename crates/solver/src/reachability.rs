//! TOPP-RA-style reachability: a backward pass of controllable sets and a forward greedy
//! pass, each stage a 2-variable LP solved exactly, no external solver.

use crate::boundary::fixed_speeds;
use crate::error::SolveError;
use crate::problem::{Problem, Row};
use crate::profile::{RawProfile, SolveStatus};
use crate::strategy::Strategy;
use serde::Serialize;

/// Relative slack allowed when a greedy step meets a bound (rounding, not modelling).
const SLACK: f64 = 1e-9;

/// Stage k works in (x, y) = (b_k, b_{k+1}), where every row of the [`Problem`] is a
/// half-plane or a slab. The backward pass computes the controllable sets K_k = [lo_k, hi_k],
/// the b_k from which the end can still be reached: the extreme x of the stage polygon with
/// y ∈ K_{k+1}, an exact 2-variable LP (Seidel's incremental algorithm). The forward pass then
/// takes, from the start speed, the largest y in K_{k+1} the stage allows. Where every row
/// couples b_k and b_{k+1} with opposite signs (as the acceleration rows do on a fine grid)
/// that is the pointwise-largest feasible profile, hence the time optimum of the rows. Rows
/// that couple them with the same sign break that: the velocity rows inside an interval (where
/// W bends strongly, or a knot falls inside it on a coarse grid), and on a coarse grid the
/// acceleration rows with |q″|·2Δλ > |q′|. Where the profile meets one, a larger b_k has left
/// a smaller b_{k+1}, and the greedy pass can lose time against `socp-min-time` on the same
/// rows: on the S path (ā = 1) about 0.010 % at N = 1000, 0.6 % at N = 300, 7.8 % at N = 100
/// and 6.6 % on the course samples. The profile is still feasible, and [`Strategy::solve`]
/// notes where this happens.
#[derive(Debug, Clone, Copy, Default)]
pub struct Reachability;

/// A controllable set K_k: the values of b = λ̇² at one sample, m²/s², from which the end
/// of the path can still be reached within every limit (TOPP-RA's controllable set). Every
/// profile that holds the rows has b_k in K_k; `reachability`'s greedy pass rides its top.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ControllableSet {
    /// Lowest b, m²/s².
    pub lo: f64,
    /// Highest b, m²/s² (1e30 where no limit bounds the speed).
    pub hi: f64,
}

impl Reachability {
    /// The controllable set of every sample, from the backward pass alone.
    ///
    /// # Errors
    /// [`SolveError::Infeasible`] at the first sample (from the end) from which the end
    /// cannot be reached, and for a boundary speed above the pointwise bound.
    pub fn controllable_sets(
        &self,
        problem: &Problem<'_>,
    ) -> Result<Vec<ControllableSet>, SolveError> {
        Ok(Controllable::of(problem)?
            .sets
            .iter()
            .map(|s| ControllableSet { lo: s.lo, hi: s.hi })
            .collect())
    }
}

/// The controllable set K_k = [lo, hi] of b_k.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Set {
    lo: f64,
    hi: f64,
}

impl Strategy for Reachability {
    fn name(&self) -> &'static str {
        "reachability"
    }

    fn executable(&self) -> bool {
        true
    }

    fn review(&self, problem: &Problem<'_>, lambda_dot: &[f64]) -> Vec<String> {
        let b: Vec<f64> = lambda_dot.iter().map(|v| v * v).collect();
        same_sign_note(problem, &b).into_iter().collect()
    }

    /// # Errors
    /// [`SolveError::Infeasible`] where the backward pass finds the end unreachable or the
    /// forward pass cannot start; [`SolveError::GreedyStalls`] where the greedy profile is at
    /// rest at both ends of an interval whose controllable sets allow speed.
    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        let controllable = Controllable::of(problem)?;
        let lambda_dot = controllable.greedy(problem)?;
        if let Some(k) = controllable.greedy_stall(problem, &lambda_dot) {
            return Err(SolveError::GreedyStalls {
                index: k,
                lambda: problem.lambda()[k],
            });
        }
        Ok(RawProfile {
            lambda_dot,
            status: SolveStatus::Exact,
            iterations: None,
            notes: Vec::new(),
        })
    }
}

/// The controllable sets K_k of every sample (the backward pass), and for each stage the
/// b_{k+1} at which the top of K_k is reached (where it is bounded). The forward passes run
/// in them: the greedy one of [`Reachability`], and [`Controllable::nearest_feasible`].
pub(crate) struct Controllable {
    sets: Vec<Set>,
    /// Each stage's [`stage_unit`]: the absolute part of its tolerances on b.
    units: Vec<f64>,
    /// From the top of K_k the greedy pass steps to this b_{k+1} without an LP, and stays
    /// consistent with the backward pass where the stage polygon is a sliver that a second
    /// LP at the same x could find empty by rounding.
    peak: Vec<Option<f64>>,
}

/// Where a forward pass steps from the top of K_k: to the backward pass's b_{k+1} there
/// before any LP (the greedy pass), or only where the LP at that x finds the stage empty.
#[derive(Clone, Copy, PartialEq)]
enum Peak {
    First,
    Fallback,
}

impl Controllable {
    /// The backward pass, from the end speed (or the end's cap) to the start.
    ///
    /// # Errors
    /// [`SolveError::Infeasible`] at the first stage (from the end) from which the end cannot
    /// be reached, and for a boundary speed above the pointwise bound.
    pub(crate) fn of(problem: &Problem<'_>) -> Result<Self, SolveError> {
        let n = problem.len();
        let lambda = problem.lambda();
        // A boundary speed above the pointwise bound is infeasible right where it is asked for.
        fixed_speeds(problem)?;
        let mut sets = vec![Set { lo: 0.0, hi: 0.0 }; n];
        sets[n - 1] = match problem.limits().end_speed {
            Some(e) => Set {
                lo: e * e,
                hi: e * e,
            },
            None => Set {
                lo: 0.0,
                hi: problem.cap(n - 1),
            },
        };
        let mut peak: Vec<Option<f64>> = vec![None; n];
        let mut units = vec![1.0; n - 1];
        // K_{k+1} is carried from one stage to the next, not read back from `sets`.
        let mut next = sets[n - 1];
        for k in (0..n - 1).rev() {
            let rows = problem.rows(k);
            units[k] = stage_unit(rows);
            let stage = Stage {
                rows,
                cap: min(problem.cap(k), BIG),
                next,
                unit: units[k],
            };
            (next, peak[k]) = controllable(&stage).ok_or_else(|| SolveError::Infeasible {
                index: k,
                lambda: lambda[k],
                reason: "no profile from here reaches the end within the limits".into(),
            })?;
            sets[k] = next;
        }
        Ok(Self { sets, units, peak })
    }

    /// The greedy forward pass: from the start speed (or the top of K_0), the largest b_{k+1}
    /// the stage allows. λ̇ per sample.
    ///
    /// # Errors
    /// [`SolveError::Infeasible`] for a start speed outside K_0, an unbounded path speed, or
    /// a stage the pass cannot continue from.
    pub(crate) fn greedy(&self, problem: &Problem<'_>) -> Result<Vec<f64>, SolveError> {
        let x = self.start(problem)?.unwrap_or(self.sets[0].hi);
        if !x.is_finite() {
            return Err(SolveError::Infeasible {
                index: 0,
                lambda: problem.lambda()[0],
                reason: "the path speed is unbounded by the limits".into(),
            });
        }
        self.forward(problem, x, Peak::First, |_, range| range.hi)
    }

    /// The first interval where the greedy profile `lambda_dot` is at rest at both ends while
    /// the controllable sets allow speed at one of them (a sample whose set reaches above rest,
    /// unless a boundary speed fixes it): where [`Reachability`] reports
    /// [`SolveError::GreedyStalls`].
    pub(crate) fn greedy_stall(&self, problem: &Problem<'_>, lambda_dot: &[f64]) -> Option<usize> {
        let n = lambda_dot.len();
        let limits = problem.limits();
        let free = |k: usize| {
            !(k == 0 && limits.start_speed.is_some() || k == n - 1 && limits.end_speed.is_some())
        };
        let allowed = |k: usize| free(k) && self.sets[k].hi > 0.0;
        (0..n - 1)
            .find(|&k| lambda_dot[k] + lambda_dot[k + 1] <= 0.0 && (allowed(k) || allowed(k + 1)))
    }

    /// The profile nearest `lambda_dot` that meets every cap and row exactly, λ̇ per sample:
    /// forward from the start, each b_{k+1} is the target's clamped to the range that the rows
    /// allow from b_k within the controllable set K_{k+1}. Where the target is feasible it
    /// comes back unchanged (up to rounding); where it breaks a row, the profile is lowered
    /// (or raised) just enough there and carries on from that value. The Clarabel-backed
    /// strategies pass their solutions through it: Clarabel's tolerances are absolute at the
    /// scale of the largest variables, and where b spans orders of magnitude (fast in the
    /// middle, at rest at the ends) the rows with large coefficients near rest could be broken
    /// by a few percent while it reported `Solved`.
    ///
    /// # Errors
    /// [`SolveError::Infeasible`] as for [`Reachability`] itself.
    pub(crate) fn nearest_feasible(
        &self,
        problem: &Problem<'_>,
        lambda_dot: &[f64],
    ) -> Result<Vec<f64>, SolveError> {
        let target = |k: usize| lambda_dot[k] * lambda_dot[k];
        let first = self.sets[0];
        let x = self
            .start(problem)?
            .unwrap_or_else(|| target(0).clamp(first.lo, first.hi));
        self.forward(problem, x, Peak::Fallback, |k, range| {
            target(k).clamp(range.lo, range.hi)
        })
    }

    /// b_0 = the start speed squared, if one is given.
    ///
    /// # Errors
    /// [`SolveError::Infeasible`] when it lies outside K_0.
    fn start(&self, problem: &Problem<'_>) -> Result<Option<f64>, SolveError> {
        let Some(s) = problem.limits().start_speed else {
            return Ok(None);
        };
        let (b, first, unit) = (s * s, self.sets[0], self.units[0]);
        if b > first.hi * (1.0 + SLACK) + SLACK * unit
            || b < first.lo * (1.0 - SLACK) - SLACK * unit
        {
            return Err(SolveError::Infeasible {
                index: 0,
                lambda: problem.lambda()[0],
                reason: format!(
                    "start speed {s} m/s is outside the controllable speeds [{:.6}, {:.6}] m/s",
                    first.lo.sqrt(),
                    first.hi.sqrt()
                ),
            });
        }
        Ok(Some(b))
    }

    /// A forward pass from b_0 = `x`: each b_{k+1} is `choose(k + 1, range)` for the range of
    /// b_{k+1} the rows allow from b_k within K_{k+1}, kept in K_{k+1}. λ̇ per sample, with
    /// the given boundary speeds exactly.
    fn forward(
        &self,
        problem: &Problem<'_>,
        mut x: f64,
        peak: Peak,
        choose: impl Fn(usize, Set) -> f64,
    ) -> Result<Vec<f64>, SolveError> {
        let (sets, n) = (&self.sets, problem.len());
        let mut b = Vec::with_capacity(n);
        b.push(x);
        for k in 0..n - 1 {
            let next = sets[k + 1];
            let at_peak = || {
                self.peak[k]
                    .filter(|_| x == sets[k].hi)
                    .map(|y| Set { lo: y, hi: y })
            };
            let lp = || reachable(problem.rows(k), next, x, self.units[k]);
            let range = match peak {
                Peak::First => at_peak().or_else(lp),
                Peak::Fallback => lp().or_else(at_peak),
            }
            .ok_or_else(|| SolveError::Infeasible {
                index: k,
                lambda: problem.lambda()[k],
                reason: "the forward pass left the controllable sets".into(),
            })?;
            x = choose(k + 1, range).clamp(next.lo, next.hi).max(0.0);
            b.push(x);
        }
        let limits = problem.limits();
        if let Some(s) = limits.start_speed {
            b[0] = s * s;
        }
        if let Some(e) = limits.end_speed {
            b[n - 1] = e * e;
        }
        Ok(b.iter().map(|v| v.max(0.0).sqrt()).collect())
    }
}

/// The note that the profile may not be time-optimal, where it meets a row that couples b_k
/// and b_{k+1} with the same sign ([`Problem::same_sign_rows_met`], within the rounding
/// [`SLACK`] allows): the greedy forward pass always takes the largest b_{k+1}.
fn same_sign_note(problem: &Problem<'_>, b: &[f64]) -> Option<String> {
    problem.same_sign_rows_met(b, SLACK).map(|(count, k)| {
        format!(
            "reachability: at {count} interval(s), the first at lambda = {:.6} m, the profile \
             meets a row that couples b_k and b_(k+1) with the same sign, where the greedy \
             forward pass is not guaranteed time-optimal (socp-min-time and barrier-min-time \
             solve the same rows to the optimum)",
            problem.lambda()[k]
        )
    })
}

/// Bound on x and y that stands for "unbounded" in the stage LPs.
const BIG: f64 = 1e30;

/// One stage of the backward pass in (x, y) = (b_k, b_{k+1}): 0 ≤ x ≤ `cap`, y in `next`,
/// and the interval's rows; `unit` is the absolute part of its tolerances on x and y
/// ([`stage_unit`]).
#[derive(Debug, Clone, Copy)]
struct Stage<'r> {
    rows: &'r [Row],
    cap: f64,
    next: Set,
    unit: f64,
}

/// The scale of b below which a stage's tolerances are absolute: the narrowest width
/// 1/|coefficient| of its rows, at most 1. A bound on b a row gives is good to rounding at the
/// scale of that width, and a row broken by δ in b is broken by δ/width of its right-hand
/// side, so a fixed absolute slack is wrong where the widths are small: with 1e-9, on the S
/// path with ā = 1e-5 rad/s² at N = 3000 (widths about 1e-8), `reachability` broke ā by 14 %,
/// and with ā = 1e-8 by 7.7 times.
fn stage_unit(rows: &[Row]) -> f64 {
    let mut largest: f64 = 1.0;
    for row in rows {
        largest = max(largest, max(row.start.abs(), row.end.abs()));
    }
    1.0 / largest
}

/// The range of x = b_k from which some y = b_{k+1} meets the stage: its smallest and largest
/// x, each an exact 2-variable LP ([`seidel_extreme`]), and the y at which the largest is
/// reached (`None` where the set or that y is unbounded, or the set was widened to its lower
/// end by rounding).
/// `None` when the stage is empty.
fn controllable(stage: &Stage<'_>) -> Option<(Set, Option<f64>)> {
    let (hi, at) = match max_x_at_top(stage) {
        Some(x) => (x, stage.next.hi),
        None => seidel_extreme(stage, 1.0)?,
    };
    // x = y = 0 meets every row (their right-hand sides are 1 and their lower bounds −1 or
    // none), so when `next` holds 0 the set reaches down to rest.
    let next = stage.next;
    let lo = if next.lo <= 0.0 || reachable(stage.rows, next, 0.0, stage.unit).is_some() {
        0.0
    } else {
        seidel_extreme(stage, -1.0)?.0
    };
    let hi = if hi >= 0.5 * BIG { f64::INFINITY } else { hi };
    let peak = (hi.is_finite() && lo <= hi && at < 0.5 * BIG).then_some(at);
    (lo <= hi * (1.0 + SLACK) + SLACK * stage.unit).then_some((
        Set {
            lo,
            hi: max(hi, lo),
        },
        peak,
    ))
}

/// The largest x of the stage when it is found on its top edge y = hi of `next`, as it is
/// wherever the stage is limited by the velocity cap at its start or by braking: one pass
/// over the rows. At y = hi the cap and the rows give x ≤ x_u; if the bound setting x_u does
/// not tighten as y falls (its slope in y is non-negative; the cap's is 0), no lower y allows
/// a larger x, and x_u is the optimum. `None` when that is not certain (or the top edge is
/// infeasible): the caller then runs the full LP.
fn max_x_at_top(stage: &Stage<'_>) -> Option<f64> {
    let y = stage.next.hi;
    if !y.is_finite() {
        return None;
    }
    // Two independent running bounds (each with the slope of its tightest row), merged at the
    // end, halve the dependency chain.
    let (mut lo, mut hi, mut slope) = ([0.0_f64; 2], [stage.cap; 2], [0.0; 2]);
    for (j, row) in stage.rows.iter().enumerate() {
        // −1 ≤ p·x + end·y ≤ 1 as |1/p| − e·y ≥ x ≥ −|1/p| − e·y with e = end/p, the slope
        // of both bounds in y being −e: only e·y waits for y.
        let inv = 1.0 / row.start;
        let (width, e) = (inv.abs(), row.end * inv);
        if width + e.abs() < f64::INFINITY {
            let ey = e * y;
            let (up, down) = (width - ey, -width - ey);
            let c = j & 1;
            if up < hi[c] {
                hi[c] = up;
                slope[c] = -e;
            }
            lo[c] = max(lo[c], down);
        } else {
            // No x in the row (or too little to divide by): it must hold at this y.
            if !holds(row.end * y, LOWER, 1.0) {
                return None;
            }
        }
    }
    let c = usize::from(hi[1] < hi[0]);
    let (lo, hi, slope) = (max(lo[0], lo[1]), hi[c], slope[c]);
    let feasible = lo <= hi + SLACK * (stage.unit + hi.abs());
    (feasible && slope >= 0.0 && hi < BIG).then_some(max(hi, lo))
}

/// The x-range a ≤ p·x + r ≤ b puts on x, applied to [lo, hi]; `false` when it cannot hold.
/// A p too small to divide by (zero or subnormal) counts as zero: |p·x| < 1e-277 for x below
/// [`BIG`].
#[inline]
fn narrow(p: f64, r: f64, lower: f64, upper: f64, lo: &mut f64, hi: &mut f64) -> bool {
    let inv = 1.0 / p;
    if inv.is_finite() {
        let (a, b) = ((upper - r) * inv, (lower - r) * inv);
        let (up, down) = if p > 0.0 { (a, b) } else { (b, a) };
        *hi = min(*hi, up);
        *lo = max(*lo, down);
    } else {
        return holds(r, lower, upper);
    }
    true
}

/// The y-range −1 ≤ start·x + end·y ≤ 1 puts on y at this x, applied to [lo, hi]: with
/// s = start/end, |1/end| − s·x ≥ y ≥ −|1/end| − s·x, where only s·x waits for x. `false`
/// when it cannot hold at this x.
#[inline(always)]
fn narrow_y(row: &Row, x: f64, lo: &mut f64, hi: &mut f64) -> bool {
    let inv = 1.0 / row.end;
    let (width, s) = (inv.abs(), row.start * inv);
    if width + s.abs() < f64::INFINITY {
        let sx = s * x;
        *hi = min(*hi, width - sx);
        *lo = max(*lo, -width - sx);
        true
    } else {
        // No y in the row (or too little to divide by): it must hold at this x.
        holds(row.start * x, LOWER, 1.0)
    }
}

/// lower ≤ r ≤ upper up to the rounding [`SLACK`] allows: a row whose variable drops out.
#[inline]
fn holds(r: f64, lower: f64, upper: f64) -> bool {
    let tol = SLACK * (1.0 + r.abs());
    r <= upper + tol && r >= lower - tol
}

/// The smaller of two numbers that are never NaN here (one instruction, unlike `f64::min`).
#[inline]
fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// The larger of two numbers that are never NaN here.
#[inline]
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The lower bound of every row.
const LOWER: f64 = -1.0;

/// Seidel's incremental 2-D LP: the point (x, y) of extreme σ·x (σ = ±1) over the stage (y
/// capped at [`BIG`]), ties broken toward larger y. When a row cuts off the
/// current optimum, the new one lies on the violated side's line and is found by a 1-D LP
/// against the rows before it. `None` when the polygon is empty.
fn seidel_extreme(stage: &Stage<'_>, sigma: f64) -> Option<(f64, f64)> {
    let rows = stage.rows;
    let y_hi = stage.next.hi.min(BIG);
    let (y_lo, x_hi) = (stage.next.lo, stage.cap);
    let (mut x, mut y) = (if sigma > 0.0 { x_hi } else { 0.0 }, y_hi);
    for (j, row) in rows.iter().enumerate() {
        let v = row.start * x + row.end * y;
        let low = LOWER;
        let tol = SLACK * (1.0 + v.abs());
        let target = if v > 1.0 + tol {
            1.0
        } else if v < low - tol {
            low
        } else {
            continue;
        };
        // On the row's line, y = sl·x + rl where its y coefficient is not too small to divide
        // by (relative to its x coefficient), x fixed otherwise.
        let (sl, rl) = (-row.start / row.end, target / row.end);
        if sl.is_finite() && rl.is_finite() {
            // The box and each earlier row bound x.
            let (mut lo, mut hi) = (0.0, x_hi);
            if !narrow(sl, rl, y_lo, y_hi, &mut lo, &mut hi) {
                return None;
            }
            for q in &rows[..j] {
                let p = q.start + q.end * sl;
                if !narrow(p, q.end * rl, LOWER, 1.0, &mut lo, &mut hi) {
                    return None;
                }
            }
            if lo > hi + SLACK * (stage.unit + hi.abs()) {
                return None;
            }
            x = if sigma > 0.0 { hi.max(lo) } else { lo.min(hi) };
            y = sl * x + rl;
        } else if (target / row.start).is_finite() {
            // x = target/start fixed; take the largest y the box and earlier rows allow.
            x = target / row.start;
            let (mut lo, mut hi) = (y_lo, y_hi);
            if x < -SLACK * stage.unit || x > x_hi {
                return None;
            }
            for q in &rows[..j] {
                if !narrow(q.end, q.start * x, LOWER, 1.0, &mut lo, &mut hi) {
                    return None;
                }
            }
            if lo > hi + SLACK * (stage.unit + hi.abs()) {
                return None;
            }
            y = hi.max(lo);
        } else {
            return None;
        }
    }
    Some((x, y))
}

/// The range of y in `next` that every row allows at this x, to the tolerance of `unit`
/// ([`stage_unit`]); `None` when there is none.
fn reachable(rows: &[Row], next: Set, x: f64, unit: f64) -> Option<Set> {
    // Two independent running bounds, one for each row of a pair, merged at the end: half
    // the dependency chain, kept in registers.
    let (mut lo0, mut hi0, mut lo1, mut hi1) = (next.lo, next.hi, next.lo, next.hi);
    let pairs = rows.chunks_exact(2);
    if let [row] = pairs.remainder() {
        if !narrow_y(row, x, &mut lo0, &mut hi0) {
            return None;
        }
    }
    for pair in pairs {
        if !(narrow_y(&pair[0], x, &mut lo0, &mut hi0) && narrow_y(&pair[1], x, &mut lo1, &mut hi1))
        {
            return None;
        }
    }
    let (lo, hi) = (max(lo0, lo1), min(hi0, hi1));
    let tol = SLACK * (unit + lo.abs().max(hi.abs()).min(1e300));
    (hi.is_finite() && lo <= hi + tol).then_some(Set {
        lo: min(lo, hi),
        hi: hi.max(lo),
    })
}

/// The range of x for which some y meets the stage, by eliminating y
/// pairwise (Fourier–Motzkin, O(m²)): the reference the tests hold [`controllable`] to.
#[cfg(test)]
fn project(stage: &Stage<'_>) -> Option<Set> {
    let next = stage.next;
    // Every constraint as a x + b y ≤ c.
    let mut halves: Vec<(f64, f64, f64)> = vec![(-1.0, 0.0, 0.0), (0.0, -1.0, -next.lo)];
    if stage.cap < BIG {
        halves.push((1.0, 0.0, stage.cap));
    }
    if next.hi.is_finite() {
        halves.push((0.0, 1.0, next.hi));
    }
    for r in stage.rows {
        halves.extend(r.halves().map(|(a, b)| (a, b, 1.0)));
    }
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    for &(pa, pb, pc) in &halves {
        if pb == 0.0 {
            if !narrow(pa, 0.0, f64::NEG_INFINITY, pc, &mut lo, &mut hi) {
                return None;
            }
        } else if pb > 0.0 {
            // y ≤ (c_p − a_p x)/b_p against every y ≥ (c_q − a_q x)/b_q (b_q < 0).
            for &(qa, qb, qc) in halves.iter().filter(|q| q.1 < 0.0) {
                let (a, c) = (pb * qa - qb * pa, pb * qc - qb * pc);
                if !narrow(a, 0.0, f64::NEG_INFINITY, c, &mut lo, &mut hi) {
                    return None;
                }
            }
        }
    }
    let tol = SLACK * (1.0 + lo.abs());
    (lo <= hi + tol).then_some(Set { lo, hi: hi.max(lo) })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small seeded generator for the random stages.
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn seidel_agrees_with_fourier_motzkin_on_random_stages() {
        let mut state = 42;
        let mut feasible = 0;
        for case in 0..5000 {
            let m = 1 + case % 20;
            let mut rows = Vec::with_capacity(m);
            for i in 0..m {
                let c = 0.2 + lcg(&mut state);
                let (mut start, mut end) =
                    (lcg(&mut state) * 4.0 - 1.0, lcg(&mut state) * 4.0 - 2.0);
                match i % 5 {
                    1 => end = 0.0,   // a pure bound on x, as a velocity row at s = 0
                    3 => start = 0.0, // a pure bound on y, as a velocity row at s = 1
                    _ => {}
                }
                // Now and then a coefficient too small to divide by (subnormal).
                match (case + i) % 23 {
                    7 => start *= 1e-310,
                    13 => end *= 1e-310,
                    _ => {}
                }
                rows.push(Row {
                    start: start / c,
                    end: end / c,
                });
            }
            let lo = if case % 3 == 0 {
                0.0
            } else {
                0.5 * lcg(&mut state)
            };
            let hi = if case % 7 == 0 {
                f64::INFINITY
            } else {
                lo + 3.0 * lcg(&mut state)
            };
            let cap = if case % 4 == 0 {
                BIG
            } else {
                0.1 + 2.0 * lcg(&mut state)
            };
            let stage = Stage {
                rows: &rows,
                cap,
                next: Set { lo, hi },
                unit: stage_unit(&rows),
            };
            let reference = project(&stage);
            let fast = controllable(&stage).map(|(set, peak)| {
                if let Some(y) = peak {
                    // The top of the set is reached at (hi, y): a point of the stage, in
                    // `next`, with no larger y at that x.
                    let tol = 1e-9 * (1.0 + y.abs());
                    assert!(
                        y >= stage.next.lo - tol && y <= stage.next.hi + tol,
                        "case {case}"
                    );
                    for row in stage.rows {
                        let v = row.start * set.hi + row.end * y;
                        let tol = 1e-8 * (1.0 + v.abs());
                        assert!(v <= 1.0 + tol && v >= LOWER - tol, "case {case}: {v}");
                    }
                    let largest =
                        reachable(stage.rows, stage.next, set.hi, stage.unit).map(|s| s.hi);
                    assert!(
                        largest.is_none_or(|g| g <= y + 1e-7 * (1.0 + y.abs())),
                        "case {case}"
                    );
                }
                set
            });
            match (reference, fast) {
                (Some(r), Some(f)) => {
                    feasible += 1;
                    let same = |x: f64, y: f64| {
                        (x.is_infinite() && y.is_infinite())
                            || (x - y).abs() <= 1e-9 * (1.0 + x.abs())
                    };
                    assert!(
                        same(r.hi, f.hi) && same(r.lo, f.lo),
                        "case {case}: {r:?} vs {f:?}"
                    );
                }
                (None, None) => {}
                other => panic!("case {case}: {other:?}"),
            }
        }
        assert!(feasible > 1000, "{feasible}");
    }

    #[test]
    fn greedy_takes_the_largest_next_speed() {
        // |x/4 + y/2| ≤ 1, |x − y| ≤ 1, y ∈ [0, 10].
        let rows = [
            Row {
                start: 0.25,
                end: 0.5,
            },
            Row {
                start: -1.0,
                end: 1.0,
            },
        ];
        let (next, unit) = (Set { lo: 0.0, hi: 10.0 }, stage_unit(&rows));
        assert_eq!(reachable(&rows, next, 1.0, unit).map(|s| s.hi), Some(1.5));
        assert_eq!(reachable(&rows, next, 0.0, unit).map(|s| s.hi), Some(1.0));
        assert_eq!(
            reachable(&rows, Set { lo: 2.5, hi: 10.0 }, 0.0, unit).map(|s| s.hi),
            None
        );
    }

    /// An arc traced by the course arm on 200 samples, ±1 rad/s and ±1 rad/s², rest to rest.
    fn arc_problem_parts() -> (pacer_kinematics::JointPath, crate::Limits) {
        use pacer_geometry::{PathGen, Side, SmoothPath};
        use pacer_kinematics::{Branch, JointPath, PlanarArm};
        let points = "arc:0.5,0.3,1.0,0.2,2.5"
            .parse::<PathGen>()
            .unwrap()
            .points()
            .unwrap();
        let curve = SmoothPath::fit(&points).unwrap();
        let span = curve.course_span();
        let path = JointPath::smooth(
            &PlanarArm::course_arm(),
            curve,
            span,
            200,
            Side::Right,
            Branch::ElbowUp,
        )
        .unwrap();
        let limits = crate::Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))
            .unwrap()
            .with_amax(vec![1.0; 3])
            .unwrap();
        (path, limits)
    }

    #[test]
    fn the_nearest_feasible_profile_keeps_feasible_ones_and_repairs_the_others() {
        let (path, limits) = arc_problem_parts();
        let problem = Problem::new(&path, &limits).unwrap();
        let fastest = Reachability.speeds(&problem).unwrap().lambda_dot;
        let sets = Controllable::of(&problem).unwrap();
        // Feasible profiles come back as they are: the greedy one, and one at half its speed.
        let slower: Vec<f64> = fastest.iter().map(|v| 0.5 * v).collect();
        for profile in [&fastest, &slower] {
            let held = sets.nearest_feasible(&problem, profile).unwrap();
            for (k, (a, b)) in profile.iter().zip(&held).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-12 * a.max(1e-300),
                    "sample {k}: {a} → {b}"
                );
            }
        }
        // 5 % too fast breaks the caps and rows; the repaired profile meets them all, keeps the
        // rest-to-rest ends, and is no faster than the target anywhere.
        let target: Vec<f64> = fastest.iter().map(|v| 1.05 * v).collect();
        let held = sets.nearest_feasible(&problem, &target).unwrap();
        assert_eq!((held[0], held[held.len() - 1]), (0.0, 0.0));
        let b: Vec<f64> = held.iter().map(|v| v * v).collect();
        for k in 0..b.len() - 1 {
            assert!(held[k] <= target[k] * (1.0 + 1e-12), "sample {k}");
            assert!(b[k] <= problem.cap(k) * (1.0 + 1e-9), "cap {k}");
            for row in problem.rows(k) {
                let v = row.start * b[k] + row.end * b[k + 1];
                assert!(
                    (LOWER - 1e-8..=1.0 + 1e-8).contains(&v),
                    "interval {k}: {v}"
                );
            }
        }
        assert!(held.iter().zip(&target).any(|(h, t)| h < &(t * 0.999)));
    }
}
