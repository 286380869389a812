//! Clarabel problems as files, to solve again apart from pacer.
//!
//! A Clarabel-backed strategy with [`ClarabelSettings::save_problem`] set writes the problem it
//! hands Clarabel (min ½xᵀPx + qᵀx s.t. Ax + s = b, s ∈ cones, and Clarabel's settings) before
//! Clarabel solves it. The file has the layout of Clarabel's own `save_to_file`, so Clarabel's
//! `load_from_file` reads it too (from Rust, Python or Julia), and it holds the data exactly:
//! serde_json writes every number so that it reads back to the same bits. [`replay`] solves
//! such a file again, with its own settings or with some of them changed. A solve that ends
//! `AlmostSolved` or fails can so be reproduced outside pacer, tried with other tolerances, or
//! sent to whoever maintains the solver.
//!
//! ```
//! use pacer_geometry::{PathPoints, Side, SmoothPath};
//! use pacer_kinematics::{Branch, JointPath, PlanarArm};
//! use pacer_solver::replay::{replay, Overrides};
//! use pacer_solver::{ClarabelSettings, Limits, Problem, SocpMinTime, Strategy};
//!
//! let points = PathPoints::new(vec![[2.0, -0.5], [2.2, 0.0], [2.1, 0.5], [1.9, 1.0]])?;
//! let curve = SmoothPath::fit(&points)?;
//! let span = curve.course_span();
//! let path = JointPath::smooth(&PlanarArm::course_arm(), curve, span, 50, Side::Right, Branch::ElbowUp)?;
//! let limits = Limits::uniform(3, 1.0)?.with_amax(vec![1.0; 3])?;
//! let problem = Problem::new(&path, &limits)?;
//!
//! let file = std::env::temp_dir().join(format!("pacer-doc-{}.json", std::process::id()));
//! let settings = ClarabelSettings { save_problem: Some(file.clone()), ..Default::default() };
//! let solved = SocpMinTime { settings }.solve(&problem)?;
//! let again = replay(&file, &Overrides::default())?;
//! assert_eq!(u64::from(again.iterations), solved.iterations.unwrap_or(0));
//! assert_eq!(again.status, "Solved");
//! # std::fs::remove_file(&file)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::clarabel_io::{ClarabelSettings, KktMethod};
use crate::error::SolveError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The problem as written: Clarabel's field names, borrowed data.
#[derive(Serialize)]
struct ProblemRef<'a> {
    #[serde(rename = "P")]
    p: &'a CscMatrix<f64>,
    q: &'a [f64],
    #[serde(rename = "A")]
    a: &'a CscMatrix<f64>,
    b: &'a [f64],
    cones: &'a [SupportedConeT<f64>],
    settings: DefaultSettings<f64>,
}

/// The problem as read.
#[derive(Deserialize)]
struct ProblemFile {
    #[serde(rename = "P")]
    p: CscMatrix<f64>,
    q: Vec<f64>,
    #[serde(rename = "A")]
    a: CscMatrix<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
    #[serde(default)]
    settings: DefaultSettings<f64>,
}

/// Writes the problem and Clarabel's settings to `path`.
pub(crate) fn save(
    path: &Path,
    (p, q, a, b): (&CscMatrix<f64>, &[f64], &CscMatrix<f64>, &[f64]),
    cones: &[SupportedConeT<f64>],
    settings: &DefaultSettings<f64>,
) -> Result<(), SolveError> {
    let mut settings = settings.clone();
    // JSON has no infinity; Clarabel's own files write the unlimited time as the largest f64.
    if settings.time_limit == f64::INFINITY {
        settings.time_limit = f64::MAX;
    }
    let data = ProblemRef {
        p,
        q,
        a,
        b,
        cones,
        settings,
    };
    let file_error = |message: String| SolveError::ProblemFile {
        path: path.to_path_buf(),
        message,
    };
    let json = serde_json::to_string(&data).map_err(|e| file_error(e.to_string()))?;
    std::fs::write(path, json).map_err(|e| file_error(e.to_string()))
}

/// Settings of a replay that differ from the file's; `None` keeps the file's value.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// Iteration limit.
    pub max_iter: Option<u32>,
    /// Absolute and relative duality-gap tolerance.
    pub tol_gap: Option<f64>,
    /// Feasibility tolerance.
    pub tol_feas: Option<f64>,
    /// KKT factorisation ([`KktMethod::Auto`] picks by the number of variables, as the
    /// strategies do).
    pub kkt: Option<KktMethod>,
    /// Clarabel refines its KKT solves iteratively. A strategy writes its file with the
    /// settings of its first solve, which has no refinement (see [`crate::Refinement`]).
    pub refine: bool,
    /// Clarabel prints its iteration log to standard output.
    pub verbose: bool,
}

/// How a replayed problem ended: Clarabel's own report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Replay {
    /// Variables (columns of A).
    pub variables: usize,
    /// Constraint rows (rows of A).
    pub constraints: usize,
    /// Clarabel's status, as it spells it (`Solved`, `AlmostSolved`, `MaxIterations`, …).
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Primal objective ½xᵀPx + qᵀx, in the file's units.
    pub objective: f64,
    /// Dual objective.
    pub dual_objective: f64,
    /// Primal residual at the end.
    pub primal_residual: f64,
    /// Dual residual at the end.
    pub dual_residual: f64,
    /// Clarabel's solve time, seconds.
    pub solve_time: f64,
    /// The direct solver of the KKT systems (`qdldl` or `faer`).
    pub kkt: String,
    /// Whether Clarabel refined its KKT solves iteratively.
    pub iterative_refinement: bool,
    /// The primal solution x.
    pub x: Vec<f64>,
}

/// Reads a problem file that a strategy wrote (see the module documentation) and solves it
/// again with Clarabel, with the file's settings changed by `overrides`.
///
/// # Errors
/// [`SolveError::ProblemFile`] when the file cannot be read, is not such a problem, holds a
/// number that is not finite, a matrix that is not in Clarabel's form or a cone pacer does
/// not pose; [`SolveError::Setup`] when Clarabel rejects the data or the overrides.
pub fn replay(path: &Path, overrides: &Overrides) -> Result<Replay, SolveError> {
    let file_error = |message: String| SolveError::ProblemFile {
        path: path.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| file_error(e.to_string()))?;
    let mut data: ProblemFile = pacer_geometry::from_json_object(
        &text,
        "an object {\"P\": …, \"q\": […], \"A\": …, \"b\": […], \"cones\": […]}",
    )
    .map_err(|e| {
        file_error(format!(
            "not a Clarabel problem ({e}); pacer trace --save-solver-problem writes one"
        ))
    })?;
    check(&data).map_err(file_error)?;
    let settings = &mut data.settings;
    if settings.time_limit == f64::MAX {
        settings.time_limit = f64::INFINITY;
    }
    settings.verbose = overrides.verbose;
    if overrides.refine {
        settings.iterative_refinement_enable = true;
    }
    if let Some(max_iter) = overrides.max_iter {
        settings.max_iter = max_iter;
    }
    if let Some(tol) = overrides.tol_gap {
        settings.tol_gap_abs = tol;
        settings.tol_gap_rel = tol;
    }
    if let Some(tol) = overrides.tol_feas {
        settings.tol_feas = tol;
    }
    if let Some(kkt) = overrides.kkt {
        let chosen = ClarabelSettings {
            kkt,
            ..ClarabelSettings::default()
        }
        .build("replay", data.q.len())?;
        settings.direct_solve_method = chosen.direct_solve_method;
    }
    let kkt = settings.direct_solve_method.clone();
    let iterative_refinement = settings.iterative_refinement_enable;
    let setup = |e: clarabel::solver::SolverError| SolveError::Setup {
        strategy: "replay",
        message: e.to_string(),
    };
    let mut solver = DefaultSolver::new(
        &data.p,
        &data.q,
        &data.a,
        &data.b,
        &data.cones,
        data.settings.clone(),
    )
    .map_err(setup)?;
    solver.solve();
    let sol = &solver.solution;
    Ok(Replay {
        variables: data.q.len(),
        constraints: data.b.len(),
        status: format!("{:?}", sol.status),
        iterations: sol.iterations,
        objective: sol.obj_val,
        dual_objective: sol.obj_val_dual,
        primal_residual: sol.r_prim,
        dual_residual: sol.r_dual,
        solve_time: sol.solve_time,
        kkt,
        iterative_refinement,
        x: sol.x.clone(),
    })
}

/// What Clarabel would panic on rather than report, and what pacer never writes.
fn check(data: &ProblemFile) -> Result<(), String> {
    for (name, matrix) in [("P", &data.p), ("A", &data.a)] {
        matrix
            .check_format()
            .map_err(|e| format!("matrix {name} is not in compressed-column form: {e:?}"))?;
        if let Some(i) = matrix.nzval.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "matrix {name} has the value {} at entry {i}",
                matrix.nzval[i]
            ));
        }
    }
    let p = &data.p;
    if let Some(col) = (0..p.n).find(|&col| {
        p.rowval[p.colptr[col]..p.colptr[col + 1]]
            .iter()
            .any(|&r| r > col)
    }) {
        return Err(format!("matrix P has an entry below the diagonal in column {col}; Clarabel takes its upper triangle"));
    }
    for (name, v) in [("q", &data.q), ("b", &data.b)] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!("{name}[{i}] is {}", v[i]));
        }
    }
    for (i, cone) in data.cones.iter().enumerate() {
        match cone {
            SupportedConeT::ZeroConeT(_) | SupportedConeT::NonnegativeConeT(_) => {}
            SupportedConeT::SecondOrderConeT(d) if *d >= 2 => {}
            SupportedConeT::SecondOrderConeT(d) => {
                return Err(format!(
                    "cone {i} is a second-order cone of dimension {d}; it needs at least 2"
                ));
            }
            other => {
                return Err(format!(
                    "cone {i} is {other:?}; pacer replays the zero, non-negative and \
                     second-order cones its strategies pose"
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

    use super::*;
    use serde_json::{json, Value};

    /// min x subject to x ≥ 1, written by [`save`] and read back as JSON.
    fn tiny(name: &str) -> (std::path::PathBuf, Value) {
        let path =
            std::env::temp_dir().join(format!("pacer-replay-{}-{name}.json", std::process::id()));
        let a = CscMatrix::new_from_triplets(1, 1, vec![0], vec![0], vec![-1.0]);
        let p = CscMatrix::zeros((1, 1));
        let settings = ClarabelSettings::default().build("test", 1).unwrap();
        save(
            &path,
            (&p, &[1.0], &a, &[-1.0]),
            &[SupportedConeT::NonnegativeConeT(1)],
            &settings,
        )
        .unwrap();
        let value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        (path, value)
    }

    /// The message of replaying `value` (which must fail) from a file.
    fn failure(name: &str, value: &Value) -> String {
        let (path, _) = tiny(name);
        std::fs::write(&path, value.to_string()).unwrap();
        let e = replay(&path, &Overrides::default()).unwrap_err();
        std::fs::remove_file(&path).unwrap();
        assert!(matches!(e, SolveError::ProblemFile { .. }), "{e:?}");
        e.to_string()
    }

    #[test]
    fn a_saved_problem_solves_again_and_keeps_its_infinite_time_limit() {
        let (path, value) = tiny("ok");
        assert_eq!(value["settings"]["time_limit"], json!(f64::MAX));
        let r = replay(&path, &Overrides::default()).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(
            (r.status.as_str(), r.variables, r.constraints),
            ("Solved", 1, 1)
        );
        assert!((r.x[0] - 1.0).abs() < 1e-8 && (r.objective - 1.0).abs() < 1e-8);
    }

    #[test]
    fn files_that_clarabel_would_panic_on_are_errors_that_say_why() {
        let (path, good) = tiny("good");
        std::fs::remove_file(&path).unwrap();
        let mut bad = good.clone();
        bad["A"]["rowval"] = json!([5]);
        assert!(failure("rowval", &bad).contains("matrix A is not in compressed-column form"));
        let mut bad = good.clone();
        bad["P"] = json!({"m": 2, "n": 2, "colptr": [0, 1, 1], "rowval": [1], "nzval": [1.0]});
        bad["q"] = json!([1.0, 0.0]);
        assert!(failure("lower", &bad).contains("below the diagonal in column 0"));
        let mut bad = good.clone();
        bad["cones"] = json!([{"SecondOrderConeT": 1}]);
        assert!(failure("soc", &bad).contains("second-order cone of dimension 1"));
        let mut bad = good.clone();
        bad["cones"] = json!([{"ExponentialConeT": []}]);
        assert!(failure("exp", &bad).contains("cone 0 is ExponentialConeT"));
        let mut bad = good.clone();
        bad["q"] = json!(["x"]);
        assert!(failure("q", &bad).contains("not a Clarabel problem"));
        // Dimensions that do not match are Clarabel's own check.
        let mut bad = good;
        bad["b"] = json!([1.0, 2.0]);
        let (path, _) = tiny("dims");
        std::fs::write(&path, bad.to_string()).unwrap();
        let e = replay(&path, &Overrides::default()).unwrap_err();
        std::fs::remove_file(&path).unwrap();
        assert!(
            matches!(
                e,
                SolveError::Setup {
                    strategy: "replay",
                    ..
                }
            ),
            "{e:?}"
        );
    }
}
