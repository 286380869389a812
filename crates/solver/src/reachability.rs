//! TOPP-RA-style reachability: a backward pass of controllable sets and a forward greedy
//! pass, each stage a 2-variable LP solved exactly, no external solver.

use crate::boundary::fixed_speeds;
use crate::error::SolveError;
use crate::problem::Problem;
use crate::profile::{RawProfile, SolveStatus};
use crate::strategy::Strategy;

/// Relative slack allowed when a greedy step meets a bound (rounding, not modelling).
const SLACK: f64 = 1e-9;

/// At stage k, with x = b_k = λ̇_k² and u = λ̈_k, every row of the [`Problem`] reads
/// A x + B u ≤ 1 (b_{k+1} = x + 2Δλ_k u). The backward pass computes the controllable sets
/// K_k = [lo_k, hi_k] — the b_k from which the end can still be reached — by eliminating u
/// (Fourier–Motzkin on the stage's few inequalities: the exact 2-variable LP). The forward
/// pass then takes, from the start speed, the largest u that keeps b_{k+1} in K_{k+1}. On the
/// same rows it gives the pointwise-largest feasible profile, the one `lp-whole` finds.
#[derive(Debug, Clone, Copy, Default)]
pub struct Reachability;

/// One stage inequality A x + B u ≤ C.
#[derive(Debug, Clone, Copy)]
struct Half {
    a: f64,
    b: f64,
    c: f64,
}

/// The controllable set K_k = [lo, hi] of b_k.
#[derive(Debug, Clone, Copy)]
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

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        let n = problem.len();
        let lambda = problem.lambda();
        let limits = problem.limits();
        // A boundary speed above the pointwise bound is infeasible right where it is asked for.
        fixed_speeds(problem)?;
        let mut sets = vec![
            Set {
                lo: 0.0,
                hi: f64::INFINITY
            };
            n
        ];
        if let Some(e) = limits.end_speed {
            sets[n - 1] = Set {
                lo: e * e,
                hi: e * e,
            };
        }
        // One small buffer for the stage inequalities, reused by every stage of both passes.
        let mut halves: Vec<Half> = Vec::with_capacity(64);
        for k in (0..n - 1).rev() {
            let h = lambda[k + 1] - lambda[k];
            stage(problem, k, h, sets[k + 1], &mut halves);
            sets[k] = controllable(&halves).ok_or_else(|| SolveError::Infeasible {
                index: k,
                lambda: lambda[k],
                reason: "no profile from here reaches the end within the limits".into(),
            })?;
        }
        let first = sets[0];
        let mut x = match limits.start_speed {
            Some(s) => {
                let b = s * s;
                if b > first.hi * (1.0 + SLACK) + SLACK || b < first.lo * (1.0 - SLACK) - SLACK {
                    return Err(SolveError::Infeasible {
                        index: 0,
                        lambda: lambda[0],
                        reason: format!(
                            "start speed {s} m/s is outside the controllable speeds [{:.6}, {:.6}] m/s",
                            first.lo.sqrt(),
                            first.hi.sqrt()
                        ),
                    });
                }
                b
            }
            None => first.hi,
        };
        if !x.is_finite() {
            return Err(SolveError::Infeasible {
                index: 0,
                lambda: lambda[0],
                reason: "the path speed is unbounded by the limits".into(),
            });
        }
        let mut b = Vec::with_capacity(n);
        b.push(x);
        for k in 0..n - 1 {
            let h = lambda[k + 1] - lambda[k];
            stage(problem, k, h, sets[k + 1], &mut halves);
            let u = greedy(&halves, x).ok_or_else(|| SolveError::Infeasible {
                index: k,
                lambda: lambda[k],
                reason: "the forward pass left the controllable sets".into(),
            })?;
            let next = sets[k + 1];
            x = (x + 2.0 * h * u).clamp(next.lo, next.hi).max(0.0);
            b.push(x);
        }
        if let Some(s) = limits.start_speed {
            b[0] = s * s;
        }
        if let Some(e) = limits.end_speed {
            b[n - 1] = e * e;
        }
        Ok(RawProfile {
            lambda_dot: b.iter().map(|v| v.max(0.0).sqrt()).collect(),
            status: SolveStatus::Exact,
            iterations: None,
        })
    }
}

/// The inequalities of stage k in (x, u): lo ≤ x + 2h u ≤ hi for the next controllable set
/// and x ≥ 0 first (they bind most often, which keeps the incremental LP short), then the
/// problem's rows.
fn stage(problem: &Problem<'_>, k: usize, h: f64, next: Set, out: &mut Vec<Half>) {
    out.clear();
    if next.hi.is_finite() {
        out.push(Half {
            a: 1.0,
            b: 2.0 * h,
            c: next.hi,
        });
    }
    out.push(Half {
        a: -1.0,
        b: -2.0 * h,
        c: -next.lo,
    });
    out.push(Half {
        a: -1.0,
        b: 0.0,
        c: 0.0,
    });
    for row in problem.rows(k) {
        out.push(Half {
            a: row.start + row.end,
            b: 2.0 * h * row.end,
            c: 1.0,
        });
    }
}

/// Bound on |x| and |u| that stands for "unbounded" in the stage LPs.
const BIG: f64 = 1e30;

/// The range of x = b_k for which some u satisfies every inequality: the smallest and the
/// largest x of the stage polygon, each an exact 2-variable LP ([`seidel_max_x`]).
fn controllable(halves: &[Half]) -> Option<Set> {
    let hi = seidel_max_x(halves, 1.0)?;
    // x = 0 (at rest, u = 0) is usually feasible; only otherwise is the lower LP needed.
    let lo = match greedy(halves, 0.0) {
        Some(_) => 0.0,
        None => -seidel_max_x(halves, -1.0)?,
    };
    let hi = if hi >= 0.5 * BIG { f64::INFINITY } else { hi };
    (lo <= hi * (1.0 + SLACK) + SLACK).then_some(Set { lo, hi: hi.max(lo) })
}

/// Seidel's incremental 2-D LP: the largest σ·x over {(x, u) : a x + b u ≤ c for every half}
/// inside the box |x|, |u| ≤ [`BIG`], ties broken toward larger u. When a half cuts off the
/// current optimum, the new one lies on its line and is found by a 1-D LP against the halves
/// before it. `None` when the polygon is empty.
fn seidel_max_x(halves: &[Half], sigma: f64) -> Option<f64> {
    // Work in (y, u) with y = σ x: the halves become (σ a) y + b u ≤ c.
    let (mut y, mut u) = (BIG, BIG);
    for (j, p) in halves.iter().enumerate() {
        let pa = sigma * p.a;
        if pa * y + p.b * u <= p.c + SLACK * (1.0 + p.c.abs()) {
            continue;
        }
        // Optimum on the line pa·y + b·u = c, against the box and halves[..j].
        if p.b != 0.0 {
            // u = (c − pa y)/b; each earlier half bounds y.
            let (mut lo, mut hi) = (-BIG, BIG);
            let mut cut = |qa: f64, qb: f64, qc: f64| -> Option<()> {
                let a = qa - qb * pa / p.b;
                let c = qc - qb * p.c / p.b;
                if a > 0.0 {
                    hi = hi.min(c / a);
                } else if a < 0.0 {
                    lo = lo.max(c / a);
                } else if c < -SLACK * (1.0 + c.abs()) {
                    return None;
                }
                Some(())
            };
            // Box: |u| ≤ BIG.
            cut(0.0, 1.0, BIG)?;
            cut(0.0, -1.0, BIG)?;
            for q in &halves[..j] {
                cut(sigma * q.a, q.b, q.c)?;
            }
            if lo > hi + SLACK * (1.0 + hi.abs()) {
                return None;
            }
            y = hi.max(lo);
            u = (p.c - pa * y) / p.b;
        } else if pa != 0.0 {
            // y = c/pa fixed; take the largest u the earlier halves allow.
            y = p.c / pa;
            let (mut lo, mut hi) = (-BIG, BIG);
            for q in &halves[..j] {
                let rest = q.c - sigma * q.a * y;
                if q.b > 0.0 {
                    hi = hi.min(rest / q.b);
                } else if q.b < 0.0 {
                    lo = lo.max(rest / q.b);
                } else if rest < -SLACK * (1.0 + rest.abs()) {
                    return None;
                }
            }
            if lo > hi + SLACK * (1.0 + hi.abs()) {
                return None;
            }
            u = hi.max(lo);
        } else if p.c < -SLACK {
            return None;
        }
    }
    Some(y)
}

/// The range of x for which some u satisfies every inequality, by eliminating u pairwise
/// (Fourier–Motzkin, O(m²)): the reference the tests hold [`controllable`] to.
#[cfg(test)]
fn project(halves: &[Half]) -> Option<Set> {
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    for p in halves {
        if p.b == 0.0 {
            bound_x(p.a, p.c, &mut lo, &mut hi)?;
        } else if p.b > 0.0 {
            // Upper bound u ≤ (c_p − a_p x)/b_p against every lower bound
            // u ≥ (c_q − a_q x)/b_q (b_q < 0): (b_p a_q − b_q a_p) x ≤ b_p c_q − b_q c_p.
            for q in halves.iter().filter(|q| q.b < 0.0) {
                bound_x(
                    p.b * q.a - q.b * p.a,
                    p.b * q.c - q.b * p.c,
                    &mut lo,
                    &mut hi,
                )?;
            }
        }
    }
    let tol = SLACK * (1.0 + lo.abs());
    (lo <= hi + tol).then_some(Set { lo, hi: hi.max(lo) })
}

/// Applies a x ≤ c to [lo, hi]; `None` when it cannot hold for any x.
#[cfg(test)]
fn bound_x(a: f64, c: f64, lo: &mut f64, hi: &mut f64) -> Option<()> {
    if a > 0.0 {
        *hi = hi.min(c / a);
    } else if a < 0.0 {
        *lo = lo.max(c / a);
    } else if c < -SLACK {
        return None;
    }
    Some(())
}

/// The largest u with every inequality at this x; `None` when the u-range is empty.
fn greedy(halves: &[Half], x: f64) -> Option<f64> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for p in halves {
        let rest = p.c - p.a * x;
        if p.b > 0.0 {
            hi = hi.min(rest / p.b);
        } else if p.b < 0.0 {
            lo = lo.max(rest / p.b);
        } else if rest < -SLACK * (1.0 + (p.a * x).abs()) {
            return None;
        }
    }
    let tol = SLACK * (1.0 + lo.abs().max(hi.abs()).min(1e300));
    (hi.is_finite() && lo <= hi + tol).then_some(hi.max(lo))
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
            let m = 3 + case % 20;
            let mut halves = vec![Half {
                a: -1.0,
                b: 0.0,
                c: 0.0,
            }];
            for i in 0..m {
                let (a, mut b) = (lcg(&mut state) * 4.0 - 1.0, lcg(&mut state) * 4.0 - 2.0);
                if i % 4 == 1 {
                    b = 0.0; // a pure bound on x, as the velocity rows at s = 0 are
                }
                halves.push(Half {
                    a,
                    b,
                    c: 0.2 + lcg(&mut state),
                });
            }
            let reference = project(&halves);
            let fast = controllable(&halves);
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
        assert!(feasible > 1000);
    }
}
