//! Minimum time natively: a log-barrier interior-point method in b = λ̇², with Newton steps on
//! a tridiagonal system.

use crate::boundary::{check_not_held_at_rest, fixed_speeds};
use crate::clarabel_io::ExactPasses;
use crate::error::SolveError;
use crate::polygon::Polygon;
use crate::problem::Problem;
use crate::profile::{RawProfile, SolveStatus};
use crate::strategy::Strategy;

const NAME: &str = "barrier-min-time";

/// Minimises the duration Σ_k 2Δλ_k/(√b_k + √b_{k+1}), a convex function of b, over the same
/// rows, caps and boundary speeds as `socp-min-time`, natively: t·T(b) minus the logarithms of
/// every slack, minimised by Newton's method for t growing fiftyfold until the duality-gap
/// bound m/t is below `tol` of the duration (t grows once a point is centred). The Hessian
/// couples only b_k and b_{k+1}, so each Newton step is one tridiagonal solve. The rows'
/// slacks are carried from step to step, which keeps them accurate down to the 1e-14 of large t
/// (recomputed from b, the acceleration rows' nearly opposite coefficients would round them
/// away at N = 30 000). It starts from `reachability`'s profile pulled slightly toward rest,
/// which is strictly inside every row (each holds at b = 0 with slack), or from a profile near
/// rest where that pass stalls.
#[derive(Debug, Clone, Copy)]
pub struct BarrierMinTime {
    /// Relative duality-gap bound at which it stops. Default 1e-10.
    pub tol: f64,
}

impl Default for BarrierMinTime {
    fn default() -> Self {
        Self { tol: 1e-10 }
    }
}

impl Strategy for BarrierMinTime {
    fn name(&self) -> &'static str {
        NAME
    }

    fn executable(&self) -> bool {
        true
    }

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        if !(self.tol > 0.0 && self.tol < 1.0) {
            return Err(SolveError::Native {
                strategy: NAME,
                message: format!("tolerance {} must be in (0, 1)", self.tol),
            });
        }
        let fixed = fixed_speeds(problem)?;
        check_not_held_at_rest(problem, &fixed)?;
        let barrier = Barrier::new(problem, &fixed);
        // reachability's profile is feasible; where its greedy pass stalls, the start is a
        // profile close to rest instead.
        let exact = ExactPasses::of(problem);
        let greedy: Option<Vec<f64>> = exact
            .greedy_start(problem)?
            .map(|lambda_dot| lambda_dot.iter().map(|v| v * v).collect());
        // No profile is shorter than the feasible tops' duration (the largest b of any
        // profile, sample by sample), which bounds how far a start is from the optimum. A
        // forward pass of its own, so it is computed only where a first centring is slow.
        let shortest = || {
            exact
                .feasible_tops(problem)
                .map(|tops| barrier.duration(tops))
        };
        let (b, steps, centred) = barrier.solve(greedy.as_deref(), &shortest, self.tol)?;
        // It poses only the rows that shape each interval's polygon, as the Clarabel
        // strategies do, and its profile is held to all of them the same way: where b is far
        // below the caps (ā = 1e-8 rad/s² on the S path at N = 3000) the polygon's choice left
        // out a row that the profile then broke by 0.09 %.
        let solved: Vec<f64> = b.iter().map(|v| v.max(0.0).sqrt()).collect();
        let (lambda_dot, notes) = exact.held_to_the_rows(problem, &solved);
        Ok(RawProfile {
            lambda_dot,
            // The gap bound holds for a centred point; a last centring cut short by the line
            // search leaves it approximate.
            status: if centred {
                SolveStatus::Solved
            } else {
                SolveStatus::AlmostSolved
            },
            iterations: Some(steps),
            notes,
        })
    }
}

/// Most Newton steps in all.
const MAX_STEPS: u64 = 2000;

/// Growth of t from one centring to the next.
const GROWTH: f64 = 50.0;

/// The first duality-gap bound m/t, relative to the start's duration: 1e-3 (the start is
/// reachability's profile, close to the optimum), and the larger ones tried where the first
/// centring breaks down.
const START_GAPS: [f64; 4] = [1e-3, 1e-2, 1e-1, 1.0];

/// Newton steps the first centring takes before its t is lowered to the start's own gap
/// (see [`Barrier::solve_from`]). Without that, 431 of the 536 solves of the fuzz target's
/// corpus centred within 30 steps (the S path's within 13 to 28), and 12 took more than 100,
/// up to 1 665. Lowered after 30, the corpus takes 9 % fewer steps in all (34 856 against
/// 38 496), at most 467 in one solve (1 741 before), and one solve that did not converge in
/// [`MAX_STEPS`] ends `Solved` in 205; 68 solves take more than 5 steps more than before, up
/// to 1.5 times as many (a lowered t costs later centrings where the tops' bound is loose).
const PATIENCE: usize = 30;

/// Newton decrement λ² = gᵀH⁻¹g below which a point counts as centred (F is then within
/// about λ²/2 of its minimum for this t, T within that over t).
const CENTRED: f64 = 1e-6;

/// The problem in b: one-sided rows start·b_k + end·b_{k+1} ≤ 1 per interval, caps, fixed
/// samples.
struct Barrier {
    h: Vec<f64>,
    /// (start, end) of every row, interval by interval.
    halves: Vec<(f64, f64)>,
    offsets: Vec<usize>,
    caps: Vec<f64>,
    /// A given boundary value of b, or `None` where b is free.
    fixed: Vec<Option<f64>>,
    /// Number of logarithms in the barrier.
    terms: usize,
}

impl Barrier {
    fn new(problem: &Problem<'_>, fixed_speeds: &[(usize, f64)]) -> Self {
        let n = problem.len();
        let lambda = problem.lambda();
        let mut fixed = vec![None; n];
        for &(k, s) in fixed_speeds {
            fixed[k] = Some(s * s);
        }
        let (mut polygon, mut out) = (Polygon::default(), Vec::new());
        let mut halves = Vec::new();
        let mut offsets = vec![0];
        for k in 0..n - 1 {
            problem.essential_halves(k, &mut polygon, &mut out);
            halves.extend_from_slice(&out);
            offsets.push(halves.len());
        }
        let caps: Vec<f64> = (0..n).map(|k| problem.solver_cap(k)).collect();
        let free = fixed.iter().filter(|f| f.is_none()).count();
        let capped = (0..n)
            .filter(|&k| fixed[k].is_none() && caps[k].is_finite())
            .count();
        Self {
            h: lambda.windows(2).map(|w| w[1] - w[0]).collect(),
            terms: halves.len() + free + capped,
            halves,
            offsets,
            caps,
            fixed,
        }
    }

    /// Whether b is strictly inside every row, cap and b > 0 (where free).
    fn inside(&self, b: &[f64]) -> bool {
        self.slacks(b).iter().all(|&slack| slack > 0.0)
            && b.iter()
                .zip(&self.fixed)
                .zip(&self.caps)
                .all(|((&v, f), &c)| f.is_some() || (v > 0.0 && v < c))
    }

    /// The duration of b.
    fn duration(&self, b: &[f64]) -> f64 {
        self.h
            .iter()
            .enumerate()
            .map(|(k, h)| 2.0 * h / (b[k].max(0.0).sqrt() + b[k + 1].max(0.0).sqrt()))
            .sum()
    }

    /// A strictly feasible start: `greedy` (feasible) pulled toward rest, b ↦ (1 − θ)·b on the
    /// free samples, for the first θ of 1e-3, 1e-2, 0.1, 0.5 that is strictly inside.
    fn start(&self, greedy: Option<&[f64]>) -> Option<Vec<f64>> {
        // Every row holds at rest with slack 1: ε·(|start| + |end|) ≤ 1/2 keeps them strict.
        let widest = self
            .halves
            .iter()
            .map(|(s, e)| s.abs() + e.abs())
            .fold(0.0, f64::max);
        let cap = self.caps.iter().copied().fold(f64::INFINITY, f64::min);
        let eps = (0.5 / widest).min(0.5 * cap).min(1.0);
        let near_rest: Vec<f64> = self.fixed.iter().map(|f| f.unwrap_or(eps)).collect();
        let Some(greedy) = greedy else {
            return self.inside(&near_rest).then_some(near_rest);
        };
        // A free sample at rest in the greedy profile is lifted a little (toward the others).
        let floor = greedy
            .iter()
            .zip(&self.fixed)
            .filter(|(v, f)| f.is_none() && **v > 0.0)
            .map(|(v, _)| *v)
            .fold(f64::INFINITY, f64::min);
        [1e-3, 1e-2, 0.1, 0.5]
            .into_iter()
            .map(|theta| {
                greedy
                    .iter()
                    .zip(&self.fixed)
                    .map(|(&v, f)| match f {
                        Some(x) => *x,
                        None if v > 0.0 => (1.0 - theta) * v,
                        None => theta * 1e-3 * floor.min(1.0),
                    })
                    .collect::<Vec<f64>>()
            })
            .chain(std::iter::once(near_rest))
            .find(|b| self.inside(b))
    }

    /// Minimises the duration from `greedy`: the profile of b, the Newton steps taken, and
    /// whether the last centring ended centred. Where the first centring breaks down (the
    /// Newton system loses its arithmetic before any point is centred: a start near rows with
    /// large, nearly parallel coefficients, as in a redundant arm's sharp turn), it starts again
    /// from the next of [`START_GAPS`], farther from the boundary.
    fn solve(
        &self,
        greedy: Option<&[f64]>,
        shortest: &dyn Fn() -> Option<f64>,
        tol: f64,
    ) -> Result<(Vec<f64>, u64, bool), SolveError> {
        let mut steps = 0;
        for &gap in &START_GAPS {
            if let Some(done) = self.solve_from(greedy, shortest, tol, gap, &mut steps)? {
                return Ok(done);
            }
        }
        Err(SolveError::Native {
            strategy: NAME,
            message: format!(
                "no convergence after {steps} Newton steps (the first centring broke down from \
                 every start)"
            ),
        })
    }

    /// As [`solve`](Self::solve) with the first duality-gap bound `start_gap` of the start's
    /// duration, counting Newton steps in `steps`; `None` where the first centring breaks down.
    ///
    /// A first centring not done after [`PATIENCE`] steps lowers t, once, to where the gap
    /// bound m/t is the point's own relative gap 1 − S/T to S = `shortest()`, a duration
    /// no profile is below (at most T itself). The first t assumes a start within 1e-3 of the
    /// optimum, which the greedy profile is where it is the optimum. Where it is not (rows that
    /// couple b_k and b_{k+1} with the same sign, on a near-cusp), it can be tens of percent
    /// longer: t·(T − T*) is then hundreds of times m, the barrier's own scale, and damped
    /// Newton steps took up to 1 700 steps to centre, or more than [`MAX_STEPS`]. With t so
    /// lowered, t·(T − T*) ≤ m.
    fn solve_from(
        &self,
        greedy: Option<&[f64]>,
        shortest: &dyn Fn() -> Option<f64>,
        tol: f64,
        start_gap: f64,
        steps: &mut u64,
    ) -> Result<Option<(Vec<f64>, u64, bool)>, SolveError> {
        let n = self.fixed.len();
        let mut b = self.start(greedy).ok_or_else(|| SolveError::Native {
            strategy: NAME,
            message: "no strictly feasible start near the reachability profile or rest (the \
                      limits leave no room around the boundary speeds)"
                .into(),
        })?;
        let m = self.terms as f64;
        // t begins where the duality-gap bound m/t is `start_gap` of the start's duration.
        let mut t = m / (start_gap * self.duration(&b).max(f64::MIN_POSITIVE));
        let (mut grad, mut diag, mut off, mut step) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut trial = vec![0.0; n];
        // The rows' slacks, kept up to date step by step rather than recomputed from b: the
        // acceleration rows' nearly opposite coefficients would leave a recomputed slack
        // with a rounding error far above the slacks of large t.
        let mut slack = self.slacks(&b);
        // The point of the last centring.
        let mut last: Option<Vec<f64>> = None;
        let mut lowered = false;
        loop {
            let mut previous = f64::INFINITY;
            let mut taken = 0;
            // Centre for this t: until centred, or stuck where the line search finds no
            // decrease (rounding); t grows only then.
            let centred = loop {
                self.derivatives(t, &b, &slack, &mut grad, &mut diag, &mut off);
                solve_tridiagonal(&diag, &off, &grad, &mut step);
                // Newton decrement λ² = gᵀH⁻¹g; the step is −H⁻¹g.
                let decrement: f64 = grad.iter().zip(&step).map(|(g, s)| g * s).sum();
                *steps += 1;
                taken += 1;
                if last.is_none() && !lowered && taken > PATIENCE {
                    lowered = true;
                    let duration = self.duration(&b);
                    let own = shortest()
                        .filter(|s| s.is_finite() && *s >= 0.0)
                        .map_or(1.0, |s| (1.0 - s / duration).min(1.0));
                    if own * t * duration > m {
                        t = m / (own * duration);
                        previous = f64::INFINITY;
                        continue;
                    }
                }
                if *steps > MAX_STEPS {
                    return match last {
                        Some(b) => Ok(Some((b, *steps, false))),
                        None => Err(SolveError::Native {
                            strategy: NAME,
                            message: format!("no convergence after {steps} Newton steps"),
                        }),
                    };
                }
                if !decrement.is_finite() {
                    // At the limit of the arithmetic: the last centred point, short of tol.
                    return Ok(last.map(|b| (b, *steps, false)));
                }
                // Centred, or at the rounding floor of the decrement (it no longer halves).
                if decrement < CENTRED || (decrement < 1e-3 && decrement > 0.5 * previous) {
                    break true;
                }
                previous = decrement;
                // The longest step that stays inside, then backtracking on the barrier.
                let mut alpha = (0.99 * self.max_step(&b, &slack, &step)).min(1.0);
                while self.decrease(t, &b, &slack, &step, alpha) < 0.25 * alpha * decrement {
                    alpha *= 0.5;
                    if alpha < 1e-20 {
                        break;
                    }
                }
                if alpha < 1e-20 {
                    break false;
                }
                for k in 0..n {
                    trial[k] = b[k] - alpha * step[k];
                }
                std::mem::swap(&mut b, &mut trial);
                for k in 0..self.h.len() {
                    for i in self.offsets[k]..self.offsets[k + 1] {
                        let (s, e) = self.halves[i];
                        slack[i] += alpha * (s * step[k] + e * step[k + 1]);
                    }
                }
            };
            // Centred where the gap bound m/t is within tol of the duration: done. Else the
            // next t, at most 1 % past the one that meets it (so that the duration's fall in
            // the last centring cannot ask for another).
            let target = m / (tol * self.duration(&b));
            if t >= target {
                return Ok(Some((b, *steps, centred)));
            }
            last = Some(b.clone());
            t = (t * GROWTH).min(1.01 * target);
        }
    }

    /// Each row's slack 1 − start·b_k − end·b_{k+1}, interval by interval.
    fn slacks(&self, b: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.halves.len());
        for k in 0..self.h.len() {
            for &(s, e) in &self.halves[self.offsets[k]..self.offsets[k + 1]] {
                out.push(1.0 - s * b[k] - e * b[k + 1]);
            }
        }
        out
    }

    /// F(b) − F(b − α·step) for F = t·T − Σ log(slacks), summed term by term from the changes
    /// themselves (no difference of two large sums): a time term changes by
    /// 2Δλ(δu + δw)/((u + w)(u′ + w′)) with δu = α·step/(u + u′), a slack σ by ln(1 + δσ/σ).
    /// −∞ where the trial point leaves (α is below the largest step, so only by rounding).
    fn decrease(&self, t: f64, b: &[f64], slack: &[f64], step: &[f64], alpha: f64) -> f64 {
        let root = |v: f64| v.max(0.0).sqrt();
        let mut time = 0.0;
        let mut logs = 0.0;
        for (k, &h) in self.h.iter().enumerate() {
            let (b0, b1) = (b[k], b[k + 1]);
            let (n0, n1) = (b0 - alpha * step[k], b1 - alpha * step[k + 1]);
            let (u, w, u2, w2) = (root(b0), root(b1), root(n0), root(n1));
            // u − u′ = (b − b′)/(u + u′), 0 where both are 0.
            let du = if u + u2 > 0.0 {
                alpha * step[k] / (u + u2)
            } else {
                0.0
            };
            let dw = if w + w2 > 0.0 {
                alpha * step[k + 1] / (w + w2)
            } else {
                0.0
            };
            // T falls by 2h/(u + w) − 2h/(u′ + w′) = −2h(du + dw)/((u + w)(u′ + w′)).
            time -= 2.0 * h * (du + dw) / ((u + w) * (u2 + w2));
            for i in self.offsets[k]..self.offsets[k + 1] {
                let (s, e) = self.halves[i];
                let change = alpha * (s * step[k] + e * step[k + 1]);
                let ratio = change / slack[i];
                if ratio <= -1.0 {
                    return f64::NEG_INFINITY;
                }
                logs += ratio.ln_1p();
            }
        }
        for (k, &v) in b.iter().enumerate() {
            if self.fixed[k].is_none() {
                let change = -alpha * step[k];
                if change / v <= -1.0 {
                    return f64::NEG_INFINITY;
                }
                logs += (change / v).ln_1p();
                let c = self.caps[k];
                if c.is_finite() {
                    let r = -change / (c - v);
                    if r <= -1.0 {
                        return f64::NEG_INFINITY;
                    }
                    logs += r.ln_1p();
                }
            }
        }
        // F falls by t·(T − T′) + Σ ln(σ′/σ).
        t * time + logs
    }

    /// The largest α with b − α·step strictly inside every row, cap and b > 0 (∞ when the
    /// step never leaves).
    fn max_step(&self, b: &[f64], slack: &[f64], step: &[f64]) -> f64 {
        let mut alpha = f64::INFINITY;
        let mut limit = |slack: f64, rate: f64| {
            // slack − α·rate > 0 with rate = the slack's decrease per unit α.
            if rate > 0.0 {
                alpha = alpha.min(slack / rate);
            }
        };
        for k in 0..self.h.len() {
            for i in self.offsets[k]..self.offsets[k + 1] {
                let (s, e) = self.halves[i];
                limit(slack[i], -(s * step[k] + e * step[k + 1]));
            }
        }
        for (k, &v) in b.iter().enumerate() {
            if self.fixed[k].is_none() {
                limit(v, step[k]);
                if self.caps[k].is_finite() {
                    limit(self.caps[k] - v, -step[k]);
                }
            }
        }
        alpha
    }

    /// Gradient and Hessian (diagonal, and the super-diagonal `off[k]` between k and k + 1)
    /// of t·T(b) − Σ log(slacks); rows of fixed samples are identity with zero gradient.
    fn derivatives(
        &self,
        t: f64,
        b: &[f64],
        slack: &[f64],
        grad: &mut [f64],
        diag: &mut [f64],
        off: &mut [f64],
    ) {
        grad.fill(0.0);
        diag.fill(0.0);
        off.fill(0.0);
        for (k, &h) in self.h.iter().enumerate() {
            let (u, w) = (b[k].max(0.0).sqrt(), b[k + 1].max(0.0).sqrt());
            let sum = u + w;
            let (s2, s3) = (sum * sum, sum * sum * sum);
            if u > 0.0 {
                grad[k] -= t * h / (u * s2);
                diag[k] += t * (h / (2.0 * u * u * u * s2) + h / (u * u * s3));
            }
            if w > 0.0 {
                grad[k + 1] -= t * h / (w * s2);
                diag[k + 1] += t * (h / (2.0 * w * w * w * s2) + h / (w * w * s3));
            }
            if u > 0.0 && w > 0.0 {
                off[k] += t * h / (u * w * s3);
            }
            for i in self.offsets[k]..self.offsets[k + 1] {
                let (s, e) = self.halves[i];
                let inv = 1.0 / slack[i];
                let inv2 = inv * inv;
                grad[k] += s * inv;
                grad[k + 1] += e * inv;
                diag[k] += s * s * inv2;
                diag[k + 1] += e * e * inv2;
                off[k] += s * e * inv2;
            }
        }
        for (k, &v) in b.iter().enumerate() {
            if self.fixed[k].is_some() {
                grad[k] = 0.0;
                diag[k] = 1.0;
                off[k] = 0.0;
                if k > 0 {
                    off[k - 1] = 0.0;
                }
                continue;
            }
            grad[k] -= 1.0 / v;
            diag[k] += 1.0 / (v * v);
            let c = self.caps[k];
            if c.is_finite() {
                let inv = 1.0 / (c - v);
                grad[k] += inv;
                diag[k] += inv * inv;
            }
        }
    }
}

/// Solves the symmetric tridiagonal system (diagonal `diag`, super- and sub-diagonal `off`)
/// for `rhs` into `x`, by LDLᵀ (the matrix is positive definite).
fn solve_tridiagonal(diag: &[f64], off: &[f64], rhs: &[f64], x: &mut [f64]) {
    let n = diag.len();
    let mut d = vec![0.0; n];
    let mut l = vec![0.0; n];
    d[0] = diag[0];
    x[0] = rhs[0];
    for k in 1..n {
        l[k] = off[k - 1] / d[k - 1];
        d[k] = diag[k] - l[k] * off[k - 1];
        x[k] = rhs[k] - l[k] * x[k - 1];
    }
    x[n - 1] /= d[n - 1];
    for k in (0..n - 1).rev() {
        x[k] = x[k] / d[k] - l[k + 1] * x[k + 1];
    }
}

#[cfg(test)]
mod tests {
    use super::{solve_tridiagonal, Barrier};

    #[test]
    fn the_tridiagonal_solve_inverts_the_matrix() {
        // Diagonally dominant, hence positive definite.
        let n = 7;
        let diag: Vec<f64> = (0..n).map(|k| 4.0 + (k as f64).sin()).collect();
        let off: Vec<f64> = (0..n).map(|k| 0.5 + 0.3 * (k as f64).cos()).collect();
        let rhs: Vec<f64> = (0..n).map(|k| 1.0 - 0.2 * k as f64).collect();
        let mut x = vec![0.0; n];
        solve_tridiagonal(&diag, &off, &rhs, &mut x);
        for k in 0..n {
            let mut y = diag[k] * x[k];
            if k > 0 {
                y += off[k - 1] * x[k - 1];
            }
            if k + 1 < n {
                y += off[k] * x[k + 1];
            }
            assert!(
                (y - rhs[k]).abs() < 1e-13,
                "row {k}: {y} against {}",
                rhs[k]
            );
        }
    }

    /// A three-sample problem by hand: rows on both intervals, a cap, the first sample fixed.
    fn small() -> Barrier {
        Barrier {
            h: vec![0.1, 0.2],
            halves: vec![(0.5, 0.8), (-0.3, 0.4), (0.2, 0.9)],
            offsets: vec![0, 2, 3],
            caps: vec![f64::INFINITY, 0.9, 1.2],
            fixed: vec![Some(0.04), None, None],
            terms: 3 + 2 + 2,
        }
    }

    /// t·T(b) − Σ log(slacks), directly.
    fn value(p: &Barrier, t: f64, b: &[f64]) -> f64 {
        let mut logs = 0.0;
        for k in 0..p.h.len() {
            for &(s, e) in &p.halves[p.offsets[k]..p.offsets[k + 1]] {
                logs += (1.0 - s * b[k] - e * b[k + 1]).ln();
            }
        }
        for k in 0..b.len() {
            if p.fixed[k].is_none() {
                logs += b[k].ln();
                if p.caps[k].is_finite() {
                    logs += (p.caps[k] - b[k]).ln();
                }
            }
        }
        t * p.duration(b) - logs
    }

    #[test]
    fn the_decrease_and_the_derivatives_match_the_barrier_itself() {
        let p = small();
        let (t, b) = (3.0, vec![0.04, 0.3, 0.5]);
        assert!(p.inside(&b));
        let step = vec![0.0, 0.05, -0.08];
        for alpha in [1e-3, 0.1, 1.0] {
            let trial: Vec<f64> = b.iter().zip(&step).map(|(v, s)| v - alpha * s).collect();
            let direct = value(&p, t, &b) - value(&p, t, &trial);
            let summed = p.decrease(t, &b, &p.slacks(&b), &step, alpha);
            assert!(
                (direct - summed).abs() < 1e-12,
                "α = {alpha}: {direct} vs {summed}"
            );
        }
        // Gradient and Hessian against central differences.
        let n = b.len();
        let (mut g, mut d, mut o) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        p.derivatives(t, &b, &p.slacks(&b), &mut g, &mut d, &mut o);
        let eps = 1e-6;
        let at = |k: usize, delta: f64| {
            let mut c = b.clone();
            c[k] += delta;
            c
        };
        for k in 1..n {
            let fd = (value(&p, t, &at(k, eps)) - value(&p, t, &at(k, -eps))) / (2.0 * eps);
            assert!(
                (fd - g[k]).abs() < 1e-6 * (1.0 + g[k].abs()),
                "g[{k}]: {fd} vs {}",
                g[k]
            );
            let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
            let (mut dd, mut oo) = (vec![0.0; n], vec![0.0; n]);
            p.derivatives(
                t,
                &at(k, eps),
                &p.slacks(&at(k, eps)),
                &mut gp,
                &mut dd,
                &mut oo,
            );
            p.derivatives(
                t,
                &at(k, -eps),
                &p.slacks(&at(k, -eps)),
                &mut gm,
                &mut dd,
                &mut oo,
            );
            let hkk = (gp[k] - gm[k]) / (2.0 * eps);
            assert!(
                (hkk - d[k]).abs() < 1e-5 * (1.0 + d[k].abs()),
                "H[{k}][{k}]: {hkk} vs {}",
                d[k]
            );
            if k + 1 < n {
                let hk1 = (gp[k + 1] - gm[k + 1]) / (2.0 * eps);
                assert!(
                    (hk1 - o[k]).abs() < 1e-5 * (1.0 + o[k].abs()),
                    "H[{k}][{}]",
                    k + 1
                );
            }
        }
        // The fixed sample's row is the identity, with no gradient.
        assert_eq!((g[0], d[0], o[0]), (0.0, 1.0, 0.0));
    }
}
