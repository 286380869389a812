//! The pieces every Clarabel-backed strategy shares: settings, status mapping, sparse builders.

use crate::error::SolveError;
use crate::problem::Problem;
use crate::profile::SolveStatus;
use crate::reachability::Controllable;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use std::cell::OnceCell;
use std::path::PathBuf;

/// Which sparse factorisation Clarabel uses for its KKT systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KktMethod {
    /// QDLDL below [`FAER_FROM_VARIABLES`] variables, faer's sparse LDLᵀ from there on.
    #[default]
    Auto,
    /// Always QDLDL.
    Qdldl,
    /// Always faer (Clarabel's `faer-sparse` feature).
    Faer,
}

impl std::str::FromStr for KktMethod {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "auto" => Ok(KktMethod::Auto),
            "qdldl" => Ok(KktMethod::Qdldl),
            "faer" => Ok(KktMethod::Faer),
            _ => Err(format!(
                "unknown KKT method '{s}' (expected auto, qdldl or faer)"
            )),
        }
    }
}

/// When Clarabel refines the solution of each KKT system iteratively (its
/// `iterative_refinement_enable`).
///
/// Refinement makes up for the static regularisation of the KKT matrix, and it is costly: on
/// the S path (ā = 1 rad/s², rest-to-rest) it took 47 % of `socp-min-time`'s instructions at
/// N = 1000 (1 080 million with it, 573 million without, under callgrind), for the same
/// status, the same iterations (26 at N = 1000, 33 at N = 10 000) and durations within 1e-10
/// of each other. On hard problems it is needed: on the redundant flow's sharp turn (see
/// `scripts/turn_sweep.py`) `socp-min-time` without it ended up to 1.2e-3 above the optimum,
/// once `AlmostSolved` where it had been `Solved`.
///
/// What it buys shows in the residuals: where a solve ends `AlmostSolved` with both residuals
/// within the full feasibility tolerance and only its duality gap short of the target (below
/// [`KEEP_GAP`]), refinement was not seen to close the gap. In the four such cases of the
/// scale and turn sweeps, solving again with it ended `AlmostSolved` too, with a larger gap
/// in three; on the S path at N = 100 000 (ā = 1) it took 45 iterations more (30 s) to end
/// `AlmostSolved` at a relative gap of 4.3e-8, against the first solve's 7.7e-8, and a
/// duration 9.5e-9 of it away (14.653018506 s, against the first solve's 14.653018645 s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Refinement {
    /// Without refinement first; where Clarabel ends other than `Solved`, the problem is solved
    /// again with it and that solve is the result (its iterations are added to the first's),
    /// except where the first ends `AlmostSolved` on its duality gap alone (see [`KEEP_GAP`]).
    #[default]
    Retry,
    /// Always refine (Clarabel's own default).
    Always,
    /// Never refine.
    Never,
}

/// The duality gap (absolute or relative, as Clarabel measures them) below which a first solve
/// that ends `AlmostSolved` with both residuals within the full feasibility tolerance is kept
/// under [`Refinement::Retry`], not solved again with refinement: with the residuals that
/// small, the cost is within about the gap of the optimum. 200 times [`GAP_TOLERANCE`].
pub const KEEP_GAP: f64 = 1e-6;

/// Problem size from which [`KktMethod::Auto`] picks faer.
pub const FAER_FROM_VARIABLES: usize = 5_000;

/// The default duality-gap tolerance of the Clarabel-backed strategies (absolute and
/// relative), 5e-9; the feasibility tolerance is 1e-9. On the S path at N = 10 000 and 30 000
/// (ā = 1 rad/s², rest-to-rest) the minimum-time SOCP's relative gap levels off at 1.7e-9 and
/// 2.1e-9, where Clarabel's steps stop making progress: with a gap tolerance of 1e-9 it ended
/// `AlmostSolved` there, with durations within 1e-9 of the `Solved` ones.
pub const GAP_TOLERANCE: f64 = 5e-9;

/// Settings of the Clarabel-backed strategies.
#[derive(Debug, Clone, PartialEq)]
pub struct ClarabelSettings {
    /// Iteration limit. Default 200.
    pub max_iter: u32,
    /// Absolute and relative duality-gap tolerance. Default [`GAP_TOLERANCE`].
    pub tol_gap: f64,
    /// Feasibility tolerance. Default 1e-9.
    pub tol_feas: f64,
    /// KKT factorisation. Default [`KktMethod::Auto`].
    pub kkt: KktMethod,
    /// When Clarabel refines its KKT solves iteratively. Default [`Refinement::Retry`].
    pub refinement: Refinement,
    /// Where to write the problem handed to Clarabel, as a JSON file that [`crate::replay`]
    /// and Clarabel's own `load_from_file` read, before Clarabel solves it (so a solve that
    /// fails leaves its file). Only for the strategies that hand Clarabel one problem:
    /// `lp-whole`, `socp-min-time` and `qp-smooth` (its smoothing QP); `lp-per-sample` returns
    /// [`SolveError::NoSolverProblem`]. Default `None`.
    pub save_problem: Option<PathBuf>,
}

impl Default for ClarabelSettings {
    fn default() -> Self {
        Self {
            max_iter: 200,
            tol_gap: GAP_TOLERANCE,
            tol_feas: 1e-9,
            kkt: KktMethod::Auto,
            refinement: Refinement::Retry,
            save_problem: None,
        }
    }
}

impl ClarabelSettings {
    /// Clarabel's own settings for a problem with `variables` unknowns.
    pub(crate) fn build(
        &self,
        strategy: &'static str,
        variables: usize,
    ) -> Result<DefaultSettings<f64>, SolveError> {
        let method = match self.kkt {
            KktMethod::Qdldl => "qdldl",
            KktMethod::Faer => "faer",
            KktMethod::Auto if variables >= FAER_FROM_VARIABLES => "faer",
            KktMethod::Auto => "qdldl",
        };
        DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.max_iter)
            .tol_gap_abs(self.tol_gap)
            .tol_gap_rel(self.tol_gap)
            .tol_feas(self.tol_feas)
            .direct_solve_method(method.to_string())
            .iterative_refinement_enable(self.refinement == Refinement::Always)
            .build()
            .map_err(|e| SolveError::Setup {
                strategy,
                message: e.to_string(),
            })
    }
}

/// How a Clarabel run ended, for a strategy.
pub(crate) enum Outcome {
    /// Usable: solved or almost solved.
    Usable(SolveStatus),
    /// Primal infeasible (certificate found).
    Infeasible,
}

/// Maps Clarabel's status; anything not solved and not a primal-infeasibility certificate is a
/// [`SolveError::Solver`].
fn outcome(
    strategy: &'static str,
    status: SolverStatus,
    iterations: u32,
) -> Result<Outcome, SolveError> {
    match status {
        SolverStatus::Solved => Ok(Outcome::Usable(SolveStatus::Solved)),
        SolverStatus::AlmostSolved => Ok(Outcome::Usable(SolveStatus::AlmostSolved)),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(Outcome::Infeasible)
        }
        other => Err(SolveError::Solver {
            strategy,
            status: format!("{other:?}"),
            iterations,
        }),
    }
}

/// A finished Clarabel run: the primal solution and how it ended.
pub(crate) struct Run {
    pub(crate) x: Vec<f64>,
    pub(crate) outcome: Outcome,
    pub(crate) iterations: u32,
    /// Clarabel's relative duality gap at the end.
    pub(crate) gap: f64,
}

/// Builds and runs Clarabel on min ½xᵀPx + qᵀx s.t. Ax + s = b, s ∈ cones, and again with
/// iterative refinement where the settings' [`Refinement::Retry`] asks for it (not where the
/// first solve ends `AlmostSolved` on its duality gap alone, see [`KEEP_GAP`]). Where that
/// second solve ends worse than `AlmostSolved` and the first did not, the first is kept (the
/// second ended `InsufficientProgress` on the redundant flow's sharp turn at v̄ = ā = 100, with
/// one version of the rows of 2026-12-21).
/// A problem file is written with the first solve's settings.
///
/// # Errors
/// [`SolveError::Setup`] when Clarabel rejects the data, [`SolveError::Solver`] when it ends
/// neither solved nor with an infeasibility certificate.
pub(crate) fn run(
    strategy: &'static str,
    settings: &ClarabelSettings,
    problem: (&CscMatrix<f64>, &[f64], &CscMatrix<f64>, &[f64]),
    cones: &[SupportedConeT<f64>],
) -> Result<Run, SolveError> {
    let (p, q, a, b) = problem;
    let save = settings.save_problem.as_deref();
    let refinement = settings.refinement;
    let mut settings = settings.build(strategy, q.len())?;
    if let Some(path) = save {
        crate::replay::save(path, (p, q, a, b), cones, &settings)?;
    }
    let mut attempt = solve_once(strategy, problem, cones, settings.clone())?;
    if refinement == Refinement::Retry
        && attempt.status != SolverStatus::Solved
        && !attempt.gap_only
    {
        settings.iterative_refinement_enable = true;
        let retry = solve_once(strategy, problem, cones, settings)?;
        attempt = after_retry(attempt, retry);
    }
    Ok(Run {
        outcome: outcome(strategy, attempt.status, attempt.iterations)?,
        iterations: attempt.iterations,
        gap: attempt.gap,
        x: attempt.x,
    })
}

/// How one Clarabel solve ended.
struct Attempt {
    status: SolverStatus,
    iterations: u32,
    /// Ended `AlmostSolved` with both residuals within the full tolerance and the gap below
    /// [`KEEP_GAP`].
    gap_only: bool,
    /// The relative duality gap.
    gap: f64,
    x: Vec<f64>,
}

/// The solve to report after a refined `retry` of `first`: the retry, unless it ends worse
/// than `AlmostSolved` where the first did not. Its iterations are both solves'.
fn after_retry(first: Attempt, retry: Attempt) -> Attempt {
    let iterations = first.iterations + retry.iterations;
    let usable = |status| matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved);
    let mut kept = if usable(retry.status) || !usable(first.status) {
        retry
    } else {
        first
    };
    kept.iterations = iterations;
    kept
}

/// One Clarabel solve.
fn solve_once(
    strategy: &'static str,
    problem: (&CscMatrix<f64>, &[f64], &CscMatrix<f64>, &[f64]),
    cones: &[SupportedConeT<f64>],
    settings: DefaultSettings<f64>,
) -> Result<Attempt, SolveError> {
    let (p, q, a, b) = problem;
    let tol_feas = settings.tol_feas;
    let mut solver =
        DefaultSolver::new(p, q, a, b, cones, settings).map_err(|e| SolveError::Setup {
            strategy,
            message: e.to_string(),
        })?;
    solver.solve();
    let info = &solver.info;
    let gap_only = info.status == SolverStatus::AlmostSolved
        && info.res_primal < tol_feas
        && info.res_dual < tol_feas
        && (info.gap_abs < KEEP_GAP || info.gap_rel < KEEP_GAP);
    let gap = info.gap_rel;
    let solution = &mut solver.solution;
    Ok(Attempt {
        status: solution.status,
        iterations: solution.iterations,
        gap_only,
        gap,
        x: std::mem::take(&mut solution.x),
    })
}

/// Sparse matrix from (row, column, value) triplets.
#[derive(Debug, Default)]
pub(crate) struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl Triplets {
    pub(crate) fn with_capacity(n: usize) -> Self {
        Self {
            rows: Vec::with_capacity(n),
            cols: Vec::with_capacity(n),
            vals: Vec::with_capacity(n),
        }
    }

    pub(crate) fn push(&mut self, row: usize, col: usize, val: f64) {
        if val != 0.0 {
            self.rows.push(row);
            self.cols.push(col);
            self.vals.push(val);
        }
    }

    /// The m × n matrix, repeated entries added. The triplets are bucketed by column in the
    /// order they were pushed (a counting sort), and a column is sorted by row only where it
    /// is not already: the strategies push each column's rows in increasing order, and
    /// Clarabel's own `new_from_triplets` (a comparison sort of every triplet) took half of
    /// `socp-min-time`'s work outside Clarabel at N = 1000.
    pub(crate) fn into_csc(self, m: usize, n: usize) -> CscMatrix<f64> {
        let mut start = vec![0; n + 1];
        for &c in &self.cols {
            start[c + 1] += 1;
        }
        for j in 0..n {
            start[j + 1] += start[j];
        }
        let mut fill = start.clone();
        let mut entries = vec![(0, 0.0); self.vals.len()];
        for ((&r, &c), &v) in self.rows.iter().zip(&self.cols).zip(&self.vals) {
            entries[fill[c]] = (r, v);
            fill[c] += 1;
        }
        let mut colptr = Vec::with_capacity(n + 1);
        colptr.push(0);
        let (mut rowval, mut nzval) = (
            Vec::with_capacity(entries.len()),
            Vec::with_capacity(entries.len()),
        );
        for j in 0..n {
            let column = &mut entries[start[j]..start[j + 1]];
            if !column.is_sorted_by_key(|e| e.0) {
                column.sort_by_key(|e| e.0);
            }
            let first = rowval.len();
            for &(r, v) in column.iter() {
                match (rowval.last(), nzval.last_mut()) {
                    (Some(&last), Some(sum)) if rowval.len() > first && last == r => *sum += v,
                    _ => {
                        rowval.push(r);
                        nzval.push(v);
                    }
                }
            }
            colptr.push(rowval.len());
        }
        CscMatrix::new(m, n, colptr, rowval, nzval)
    }
}

/// The units a Clarabel-backed strategy poses its problem in: b = `b`·b̃ (`lp-whole`; the
/// SOCP and the smoothing QP pose each b_k in a unit of its own, see `socp::Units`) and
/// λ̈ = `a`·ã (the SOCP and the smoothing QP; `lp-whole` has no λ̈).
///
/// Clarabel's tolerances are not scale-free. Its feasibility and gap tests are relative to the
/// size of the data and the variables, but never below 1, so variables far below 1 (a short
/// path, slow limits) are solved only to an absolute tolerance that is large next to them: on a
/// 1 mm span at N = 1000 (b ≈ 1e-3, Δλ = 1e-6 m) the λ̈ read from b broke ā by 0.1 %
/// (`socp-min-time`) and by 326 % (`qp-smooth`). And its dual residual's tolerance grows with
/// the variables while the cost (the time) shrinks as the speeds grow: with v̄ = 100 rad/s on the
/// S path (b up to 3e4) `socp-min-time` ended `Solved` 7 % above the optimum.
#[derive(Clone, Copy)]
pub(crate) struct Scales {
    pub(crate) b: f64,
    pub(crate) a: f64,
}

/// Largest λ̇² posed as it is: above this b is scaled down to unit size.
const B_AS_IS: f64 = 1000.0;

/// Largest |λ̈| posed as it is: above this λ̈ is scaled down to unit size.
const A_AS_IS: f64 = 1000.0;

impl Scales {
    /// From `reachability`'s greedy profile `greedy` (λ̇ per sample; unit scales where that
    /// pass finds none): b is scaled by its largest λ̇² where that is below 1 or above
    /// [`B_AS_IS`], λ̈ by its largest |λ̈| where that is below 1 or above [`A_AS_IS`];
    /// otherwise they are posed as they are. Any rescaling moves Clarabel's iterates, so
    /// problems in range are left alone: b scaled by its largest value on the S path, 1.4,
    /// turned one of the N = 10 000 agreement cases `AlmostSolved`, and a 4-link arm on a
    /// 250 m line, where b reaches 109, ended `AlmostSolved` 0.13 % off the optimum when b was
    /// scaled at 100.
    fn of(problem: &Problem<'_>, greedy: Option<&[f64]>) -> Self {
        let Some(greedy) = greedy else {
            return Self { b: 1.0, a: 1.0 };
        };
        let lambda = problem.lambda();
        let b: Vec<f64> = greedy.iter().map(|v| v * v).collect();
        let b_max = b.iter().copied().fold(0.0, f64::max);
        let a_max = b
            .windows(2)
            .zip(lambda.windows(2))
            .map(|(b, l)| ((b[1] - b[0]) / (2.0 * (l[1] - l[0]))).abs())
            .fold(0.0, f64::max);
        let usable = |x: f64| x.is_finite() && x > 0.0;
        let b = if usable(b_max) && !(1.0..=B_AS_IS).contains(&b_max) {
            b_max
        } else {
            1.0
        };
        let a = if usable(a_max) && !(1.0..=A_AS_IS).contains(&a_max) {
            a_max
        } else {
            1.0
        };
        Self { b, a }
    }
}

/// What a solver-backed strategy (the Clarabel ones and `barrier-min-time`) takes from
/// `reachability`'s exact passes, computed once per problem: the controllable sets, to hold its
/// profile to the rows, the greedy profile in them, and the [`Scales`] from that profile.
pub(crate) struct ExactPasses {
    sets: Result<Controllable, SolveError>,
    /// The greedy forward pass's λ̇ per sample (or the error of either pass).
    greedy: Result<Vec<f64>, SolveError>,
    /// The feasible tops, computed on first use (`qp-smooth` asks twice, the others never).
    tops: OnceCell<Option<Vec<f64>>>,
    /// The units to pose the problem in.
    pub(crate) scales: Scales,
}

impl ExactPasses {
    /// The backward pass and, where it succeeds, the greedy forward pass.
    pub(crate) fn of(problem: &Problem<'_>) -> Self {
        let sets = Controllable::of(problem);
        let greedy = match &sets {
            Ok(s) => s.greedy(problem),
            Err(e) => Err(e.clone()),
        };
        Self {
            scales: Scales::of(problem, greedy.as_deref().ok()),
            sets,
            greedy,
            tops: OnceCell::new(),
        }
    }

    /// The largest feasible b per sample (`Controllable::feasible_tops`), where the backward
    /// pass succeeds; `problem` is the one these passes were made of.
    pub(crate) fn feasible_tops(&self, problem: &Problem<'_>) -> Option<&[f64]> {
        self.tops
            .get_or_init(|| {
                let sets = self.sets.as_ref().ok()?;
                sets.feasible_tops(problem).ok()
            })
            .as_deref()
    }

    /// `reachability`'s profile (λ̇ per sample) as a start for another solver: `None` where
    /// its greedy pass stalls ([`SolveError::GreedyStalls`] from `reachability` itself).
    ///
    /// # Errors
    /// The error of the backward or the greedy pass, as `reachability` reports it.
    pub(crate) fn greedy_start(&self, problem: &Problem<'_>) -> Result<Option<&[f64]>, SolveError> {
        let greedy = self.greedy.as_deref().map_err(Clone::clone)?;
        let sets = self.sets.as_ref().map_err(Clone::clone)?;
        Ok(sets
            .greedy_stall(problem, greedy)
            .is_none()
            .then_some(greedy))
    }

    /// What a strategy reports where Clarabel ends with an infeasibility certificate after
    /// `iterations`: the exact passes' own error where they fail too, as `reachability`
    /// reports it (the sample from which the end can no longer be reached, or a start speed
    /// outside the controllable speeds), so that every strategy locates an infeasible problem
    /// alike; a [`SolveError::Solver`] where the exact passes find a profile.
    pub(crate) fn infeasible(&self, strategy: &'static str, iterations: u32) -> SolveError {
        match &self.greedy {
            Err(e) => e.clone(),
            Ok(_) => SolveError::Solver {
                strategy,
                status: "a certificate of infeasibility, though reachability's exact passes \
                         find a profile,"
                    .into(),
                iterations,
            },
        }
    }

    /// A Clarabel profile (λ̇ per sample) held to the caps and rows exactly, by
    /// [`Controllable::nearest_feasible`], with the given boundary speeds exactly, and a note
    /// for the file header where that moved it by more than 1e-6 relative at some sample
    /// (Clarabel's tolerances let it break a row by more there). Where the exact pass finds
    /// no profile (rounding in a sliver of a stage, or a problem Clarabel called feasible by
    /// its tolerances), Clarabel's own profile is kept, with a note that says so; the
    /// re-check and the validator judge it.
    pub(crate) fn held_to_the_rows(
        &self,
        problem: &Problem<'_>,
        solved: &[f64],
    ) -> (Vec<f64>, Vec<String>) {
        // The given boundary speeds first, exactly: the solver holds them only to its
        // tolerance (near rest, √ of a b within it of 0 is about 1e-6 m/s), and a change
        // there would say nothing about the rows.
        let mut solved = solved.to_vec();
        let (limits, last) = (problem.limits(), solved.len() - 1);
        if let Some(s) = limits.start_speed {
            solved[0] = s;
        }
        if let Some(e) = limits.end_speed {
            solved[last] = e;
        }
        let held = self
            .sets
            .as_ref()
            .map_err(SolveError::to_string)
            .and_then(|sets| {
                sets.nearest_feasible(problem, &solved)
                    .map_err(|e| e.to_string())
            });
        let held = match held {
            Ok(held) => held,
            Err(e) => {
                return (
                    solved,
                    vec![format!(
                        "the solver's profile could not be held to the rows exactly ({e}); it \
                         is returned as the solver left it"
                    )],
                );
            }
        };
        let (mut worst, mut at) = (0.0_f64, 0);
        for (k, (a, b)) in solved.iter().zip(&held).enumerate() {
            let change = (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
            if change > worst {
                (worst, at) = (change, k);
            }
        }
        let notes = if worst > 1e-6 {
            vec![format!(
                "the solver's profile broke the rows within its tolerances; held to them \
                 exactly (largest change of the path speed {:.3e} relative, at sample {at}, \
                 lambda = {:.6} m)",
                worst,
                problem.lambda()[at]
            )]
        } else {
            Vec::new()
        };
        (held, notes)
    }
}

#[cfg(test)]
mod tests {
    use super::{after_retry, Attempt, Triplets};
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::SolverStatus;

    #[test]
    fn triplets_make_the_matrix_clarabel_makes_of_them() {
        // Columns out of order, rows out of order within a column, repeated entries, empty
        // columns and rows: against Clarabel's own constructor.
        let mut state = 12345_u64;
        let mut draw = |below: usize| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as usize % below
        };
        for (m, n, count) in [(1, 1, 3), (7, 5, 40), (30, 40, 200), (3, 9, 0)] {
            let (mut ours, mut rows, mut cols, mut vals) =
                (Triplets::default(), vec![], vec![], vec![]);
            for _ in 0..count {
                let (r, c, v) = (draw(m), draw(n), draw(1000) as f64 - 499.5);
                ours.push(r, c, v);
                rows.push(r);
                cols.push(c);
                vals.push(v);
            }
            let (got, want) = (
                ours.into_csc(m, n),
                CscMatrix::new_from_triplets(m, n, rows, cols, vals),
            );
            assert_eq!((got.m, got.n), (want.m, want.n));
            assert_eq!(got.colptr, want.colptr);
            assert_eq!(got.rowval, want.rowval);
            assert_eq!(got.nzval, want.nzval);
        }
    }

    fn ended(status: SolverStatus, iterations: u32) -> Attempt {
        Attempt {
            status,
            iterations,
            gap_only: false,
            gap: 1e-7,
            x: vec![f64::from(iterations)],
        }
    }

    #[test]
    fn a_retry_is_kept_unless_it_ends_worse_than_almost_solved_where_the_first_did_not() {
        use SolverStatus::{AlmostSolved, InsufficientProgress, MaxIterations, Solved};
        // (first, retry, which is kept)
        for (first, retry, keeps_retry) in [
            (AlmostSolved, Solved, true),
            (AlmostSolved, AlmostSolved, true),
            (InsufficientProgress, AlmostSolved, true),
            (MaxIterations, InsufficientProgress, true),
            (AlmostSolved, InsufficientProgress, false),
            (AlmostSolved, MaxIterations, false),
        ] {
            let kept = after_retry(ended(first, 30), ended(retry, 40));
            assert_eq!(kept.iterations, 70);
            let (status, x) = if keeps_retry {
                (retry, 40.0)
            } else {
                (first, 30.0)
            };
            assert_eq!(
                (kept.status, kept.x[0]),
                (status, x),
                "{first:?} then {retry:?}"
            );
        }
    }
}
