//! TOPP-RA-style reachability: a backward pass of controllable sets and a forward greedy
//! pass, each stage a 2-variable LP solved exactly, no external solver.

mod stage;

use crate::boundary::fixed_speeds;
use crate::error::SolveError;
use crate::problem::Problem;
use crate::profile::{RawProfile, SolveStatus};
use crate::strategy::{same_sign_note, Strategy};
use serde::Serialize;
use stage::{controllable, min, reachable, stage_unit, Stage, BIG};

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
        // Within the rounding SLACK allows: the greedy pass always takes the largest b_{k+1}.
        same_sign_note(
            "reachability",
            "the greedy forward pass",
            problem,
            lambda_dot,
            SLACK,
        )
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
/// before any LP (the greedy pass, from exactly the top), or only where the LP at that x
/// finds the stage empty (from within rounding of the top: [`Controllable::nearest_feasible`]
/// clamps a solver's b_k, which can land an ulp below it).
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

    /// The largest b_k of any profile that meets every cap and row, per sample: the top of
    /// F_k = R_k ∩ K_k, where R_k are the speeds reachable from the start (a forward pass of
    /// the same exact stage LPs, with b_k and b_{k+1} swapped) and K_k the controllable sets.
    /// Where rounding leaves a stage's forward set empty, K_k's top stands for it.
    pub(crate) fn feasible_tops(&self, problem: &Problem<'_>) -> Result<Vec<f64>, SolveError> {
        let n = problem.len();
        let sets = &self.sets;
        let first = match self.start(problem)? {
            Some(b) => Set { lo: b, hi: b },
            None => sets[0],
        };
        let mut tops = Vec::with_capacity(n);
        tops.push(first.hi);
        let (mut here, mut swapped) = (first, Vec::new());
        for k in 0..n - 1 {
            swapped.clear();
            swapped.extend(problem.rows(k).iter().map(|r| crate::problem::Row {
                start: r.end,
                end: r.start,
            }));
            let next = sets[k + 1];
            let stage = Stage {
                rows: &swapped,
                cap: min(next.hi, BIG),
                next: here,
                unit: self.units[k],
            };
            here = match controllable(&stage) {
                Some((reached, _)) if reached.lo <= next.hi && reached.hi >= next.lo => Set {
                    lo: reached.lo.max(next.lo),
                    hi: reached.hi.min(next.hi),
                },
                _ => next,
            };
            tops.push(here.hi);
        }
        Ok(tops)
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
            // x ≤ sets[k].hi: from within `below` of the top, the peak's b_{k+1}.
            let at_peak = |below: f64| {
                self.peak[k]
                    .filter(|_| x >= sets[k].hi - below)
                    .map(|y| Set { lo: y, hi: y })
            };
            let lp = || reachable(problem.rows(k), next, x, self.units[k]);
            let range = match peak {
                Peak::First => at_peak(0.0).or_else(lp),
                Peak::Fallback => lp().or_else(|| at_peak(SLACK * (self.units[k] + sets[k].hi))),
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

#[cfg(test)]
mod tests {
    use super::stage::LOWER;
    use super::*;

    /// An arc traced by the course arm on 200 samples, ±1 rad/s and ±1 rad/s², rest to rest.
    fn arc_problem_parts() -> (pacer_kinematics::JointPath, crate::Limits) {
        use pacer_geometry::Side;
        use pacer_kinematics::Branch;
        let links = [1.5, 1.5, 0.5];
        let path = crate::traced::traced(
            "arc:0.5,0.3,1.0,0.2,2.5",
            &links,
            200,
            Side::Right,
            Branch::ElbowUp,
        );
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

    #[test]
    fn the_nearest_feasible_profile_steps_from_just_below_a_top_where_the_stage_is_a_sliver() {
        // The S path at N = 1000 with v̄ = 1000 rad/s and ā = (1000, 1000, 0.1) rad/s²: at
        // several stages the top of K_k is a vertex of nearly parallel rows, which an LP at
        // that b_k finds empty by rounding. The greedy profile steps from it to the backward
        // pass's b_{k+1}; a target an ulp below the top (as Clarabel's solution came to one, at
        // sample 260) must be held the same way, not end "left the controllable sets".
        let path = crate::traced::s_path(pacer_kinematics::Branch::ElbowUp, 1000);
        let limits = crate::Limits::new(vec![1000.0; 3], Some(0.0), Some(0.0))
            .unwrap()
            .with_amax(vec![1000.0, 1000.0, 0.1])
            .unwrap();
        let problem = Problem::new(&path, &limits).unwrap();
        let sets = Controllable::of(&problem).unwrap();
        let greedy = sets.greedy(&problem).unwrap();
        let slivers = (0..problem.len() - 1)
            .filter(|&k| {
                let top = sets.sets[k].hi;
                reachable(problem.rows(k), sets.sets[k + 1], top, sets.units[k]).is_none()
            })
            .count();
        assert!(slivers > 0, "no stage where the LP at the top is empty");
        let below: Vec<f64> = greedy
            .iter()
            .map(|v| v * (1.0 - 2.0 * f64::EPSILON))
            .collect();
        let held = sets.nearest_feasible(&problem, &below).unwrap();
        for (k, (a, b)) in below.iter().zip(&held).enumerate() {
            assert!(
                (a - b).abs() <= 1e-6 * a.max(1e-300),
                "sample {k}: {a} → {b}"
            );
        }
    }

    /// The largest b_k of any feasible profile, by an LP over the whole profile (Clarabel:
    /// maximise b_k under every cap and row, at rest at both ends).
    fn largest_feasible_b(problem: &Problem<'_>, k: usize) -> f64 {
        use crate::clarabel_io::Triplets;
        use clarabel::algebra::CscMatrix;
        use clarabel::solver::{
            DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
        };
        let n = problem.len();
        let mut triplets = Triplets::with_capacity(4 * problem.row_count() + 2 * n);
        let mut rhs = Vec::new();
        let mut push = |entries: &[(usize, f64)], bound: f64| {
            for &(j, v) in entries {
                triplets.push(rhs.len(), j, v);
            }
            rhs.push(bound);
        };
        push(&[(0, 1.0)], 0.0);
        push(&[(n - 1, 1.0)], 0.0);
        for j in 0..n {
            push(&[(j, -1.0)], 0.0);
            if problem.cap(j).is_finite() {
                push(&[(j, 1.0)], problem.cap(j));
            }
        }
        for j in 0..n - 1 {
            for row in problem.rows(j) {
                for (start, end) in row.halves() {
                    push(&[(j, start), (j + 1, end)], 1.0);
                }
            }
        }
        let m = rhs.len();
        let a = triplets.into_csc(m, n);
        let mut q = vec![0.0; n];
        q[k] = -1.0;
        let cones = [
            SupportedConeT::ZeroConeT(2),
            SupportedConeT::NonnegativeConeT(m - 2),
        ];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-12)
            .tol_gap_rel(1e-12)
            .build()
            .unwrap();
        let p = CscMatrix::zeros((n, n));
        let mut solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings).unwrap();
        solver.solve();
        assert!(
            matches!(
                solver.solution.status,
                SolverStatus::Solved | SolverStatus::AlmostSolved
            ),
            "{:?}",
            solver.solution.status
        );
        solver.solution.x[k]
    }

    #[test]
    fn the_feasible_tops_are_the_largest_b_of_any_feasible_profile() {
        let (path, limits) = arc_problem_parts();
        let problem = Problem::new(&path, &limits).unwrap();
        let sets = Controllable::of(&problem).unwrap();
        let tops = sets.feasible_tops(&problem).unwrap();
        assert_eq!(tops.len(), problem.len());
        assert_eq!((tops[0], tops[tops.len() - 1]), (0.0, 0.0));
        // Never below a feasible profile, nor above the controllable sets.
        let greedy = sets.greedy(&problem).unwrap();
        for (k, (top, v)) in tops.iter().zip(&greedy).enumerate() {
            assert!(*top >= v * v * (1.0 - 1e-12), "sample {k}");
            assert!(*top <= sets.sets[k].hi, "sample {k}");
        }
        // Near the ends, where the speeds are small, and further in.
        for k in [1, 2, 3, 10, 60, 120, 196, 197, 198] {
            let lp = largest_feasible_b(&problem, k);
            assert!(
                (tops[k] - lp).abs() <= 1e-6 * lp,
                "sample {k}: {} against the LP's {lp}",
                tops[k]
            );
        }
        // From rest, one interval on: the controllable set alone allows 86 times more.
        assert!(tops[1] < 0.1 * sets.sets[1].hi);
    }
}
