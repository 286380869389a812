//! One stage of the passes in (x, y) = (b_k, b_{k+1}): the exact two-variable LPs that give
//! the controllable set K_k from K_{k+1} (the backward pass) and the next speeds reachable
//! from a b_k (the forward pass).

use super::{Set, SLACK};
use crate::problem::Row;

/// Bound on x and y that stands for "unbounded" in the stage LPs.
pub(super) const BIG: f64 = 1e30;

/// One stage of the backward pass in (x, y) = (b_k, b_{k+1}): 0 ≤ x ≤ `cap`, y in `next`,
/// and the interval's rows; `unit` is the absolute part of its tolerances on x and y
/// ([`stage_unit`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct Stage<'r> {
    pub(super) rows: &'r [Row],
    pub(super) cap: f64,
    pub(super) next: Set,
    pub(super) unit: f64,
}

/// The scale of b below which a stage's tolerances are absolute: the narrowest width
/// 1/|coefficient| of its rows, at most 1. A bound on b a row gives is good to rounding at the
/// scale of that width, and a row broken by δ in b is broken by δ/width of its right-hand
/// side, so a fixed absolute slack is wrong where the widths are small: with 1e-9, on the S
/// path with ā = 1e-5 rad/s² at N = 3000 (widths about 1e-8), `reachability` broke ā by 14 %,
/// and with ā = 1e-8 by 7.7 times.
pub(super) fn stage_unit(rows: &[Row]) -> f64 {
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
pub(super) fn controllable(stage: &Stage<'_>) -> Option<(Set, Option<f64>)> {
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
pub(super) fn min(a: f64, b: f64) -> f64 {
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
pub(super) const LOWER: f64 = -1.0;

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
pub(super) fn reachable(rows: &[Row], next: Set, x: f64, unit: f64) -> Option<Set> {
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
    use crate::seeded::Seeded;

    #[test]
    fn seidel_agrees_with_fourier_motzkin_on_random_stages() {
        let mut state = Seeded::new(42);
        let mut feasible = 0;
        for case in 0..5000 {
            let m = 1 + case % 20;
            let mut rows = Vec::with_capacity(m);
            for i in 0..m {
                let c = 0.2 + state.unit();
                let (mut start, mut end) = (state.unit() * 4.0 - 1.0, state.unit() * 4.0 - 2.0);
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
                0.5 * state.unit()
            };
            let hi = if case % 7 == 0 {
                f64::INFINITY
            } else {
                lo + 3.0 * state.unit()
            };
            let cap = if case % 4 == 0 {
                BIG
            } else {
                0.1 + 2.0 * state.unit()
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
}
