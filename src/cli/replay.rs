//! `pacer replay`.

use clap::Args;
use pacer::solver::replay::{replay, Overrides};
use pacer::solver::KktMethod;
use pacer::PacerError;
use std::path::PathBuf;

/// Arguments of `pacer replay`.
#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// The problem file (`pacer trace --save-solver-problem FILE`).
    file: PathBuf,
    /// Iteration limit (default: the file's).
    #[arg(long)]
    max_iter: Option<u32>,
    /// Absolute and relative duality-gap tolerance (default: the file's).
    #[arg(long, allow_negative_numbers = true)]
    tol_gap: Option<f64>,
    /// Feasibility tolerance (default: the file's).
    #[arg(long, allow_negative_numbers = true)]
    tol_feas: Option<f64>,
    /// KKT factorisation: auto, qdldl or faer (default: the file's).
    #[arg(long)]
    kkt: Option<KktMethod>,
    /// Refine the KKT solves iteratively (pacer's strategies write their files without, as
    /// their first solve runs).
    #[arg(long)]
    refine: bool,
    /// Print Clarabel's iteration log.
    #[arg(long)]
    verbose: bool,
    /// Print the report as JSON, with the solution x.
    #[arg(long)]
    json: bool,
}

/// Returns whether Clarabel ended `Solved`; the caller turns anything else into exit code 1.
pub fn run(args: &ReplayArgs) -> Result<bool, PacerError> {
    for (flag, value) in [("--tol-gap", args.tol_gap), ("--tol-feas", args.tol_feas)] {
        if let Some(v) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(PacerError::Usage(format!(
                "{flag} {v} must be positive and finite"
            )));
        }
    }
    let overrides = Overrides {
        max_iter: args.max_iter,
        tol_gap: args.tol_gap,
        tol_feas: args.tol_feas,
        kkt: args.kkt,
        refine: args.refine,
        verbose: args.verbose,
    };
    let r = replay(&args.file, &overrides)?;
    if args.json {
        super::print_json(&r)?;
    } else {
        super::emit(&format!(
            "{}: {} variables, {} constraints, KKT systems by {}{}\n  {} after {} iterations \
             ({:.3} s): objective {:.9e}, dual objective {:.9e}, primal residual {:.2e}, dual \
             residual {:.2e}\n",
            args.file.display(),
            r.variables,
            r.constraints,
            r.kkt,
            if r.iterative_refinement {
                ", refined"
            } else {
                ""
            },
            r.status,
            r.iterations,
            r.solve_time,
            r.objective,
            r.dual_objective,
            r.primal_residual,
            r.dual_residual
        ))?;
    }
    Ok(r.status == "Solved")
}
