//! The pieces every Clarabel-backed strategy shares: settings, status mapping, sparse builders.

use crate::error::SolveError;
use crate::profile::SolveStatus;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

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

/// Problem size from which [`KktMethod::Auto`] picks faer.
pub const FAER_FROM_VARIABLES: usize = 5_000;

/// Settings of the Clarabel-backed strategies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClarabelSettings {
    /// Iteration limit. Default 200.
    pub max_iter: u32,
    /// Absolute and relative duality-gap tolerance. Default 1e-9.
    pub tol_gap: f64,
    /// Feasibility tolerance. Default 1e-9.
    pub tol_feas: f64,
    /// KKT factorisation. Default [`KktMethod::Auto`].
    pub kkt: KktMethod,
}

impl Default for ClarabelSettings {
    fn default() -> Self {
        Self {
            max_iter: 200,
            tol_gap: 1e-9,
            tol_feas: 1e-9,
            kkt: KktMethod::Auto,
        }
    }
}

impl ClarabelSettings {
    /// Clarabel's own settings for a problem with `variables` unknowns.
    fn build(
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
}

/// Builds and runs Clarabel on min ½xᵀPx + qᵀx s.t. Ax + s = b, s ∈ cones.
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
    let settings = settings.build(strategy, q.len())?;
    let mut solver =
        DefaultSolver::new(p, q, a, b, cones, settings).map_err(|e| SolveError::Setup {
            strategy,
            message: e.to_string(),
        })?;
    solver.solve();
    let sol = &solver.solution;
    Ok(Run {
        outcome: outcome(strategy, sol.status, sol.iterations)?,
        iterations: sol.iterations,
        x: sol.x.clone(),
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

    pub(crate) fn into_csc(self, m: usize, n: usize) -> CscMatrix<f64> {
        CscMatrix::new_from_triplets(m, n, self.rows, self.cols, self.vals)
    }
}
