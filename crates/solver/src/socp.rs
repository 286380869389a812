//! Minimum time as a second-order cone program (Verscheure et al., 2009), through Clarabel.

use crate::boundary::{check_not_held_at_rest, fixed_speeds};
use crate::clarabel_io::{self, ClarabelSettings, ExactPasses, Outcome, Scales, Triplets};
use crate::error::SolveError;
use crate::polygon::Polygon;
use crate::problem::Problem;
use crate::profile::{RawProfile, SolveStatus};
use crate::strategy::Strategy;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

const NAME: &str = "socp-min-time";

/// Minimise Σ_k t_k over b_k = λ̇_k², a_k = λ̈ on interval k, c_k ≤ √b_k and the interval
/// times t_k ≥ 2Δλ_k/(c_k + c_{k+1}), subject to b_{k+1} = b_k + 2Δλ_k a_k,
/// every cap and row of the [`Problem`] (of the rows, only those that shape each interval's
/// polygon are posed; the others are implied), and the boundary speeds. Both
/// nonlinear relations are rotated cones, written as 3-dimensional second-order cones:
/// ‖(2c_k, b_k − 1)‖ ≤ b_k + 1 and ‖(2√(2Δλ_k), c_k + c_{k+1} − t_k)‖ ≤ c_k + c_{k+1} + t_k.
///
/// The paper poses d_k = t_k/(2Δλ_k) ≥ 1/(c_k + c_{k+1}) and minimises Σ 2Δλ_k d_k. Posing
/// the times themselves, with unit costs, takes Clarabel fewer iterations to the same optimum:
/// on the S path's eight agreement cases (N = 1000 and 10 000, ā ∈ {1, 5}, both branches;
/// measured on the uniform grid used before the samples moved onto the knots, with a gap
/// tolerance of 1e-9) 18–35 in place of 21–40, and N = 3000 elbow-down at ā = 1 ended
/// `Solved`, not `AlmostSolved`. On today's grid that case ends `Solved` in both forms
/// (33 iterations with the paper's d_k at a gap tolerance of 1e-9, 29 in the times at
/// today's 5e-9). The smoothing QP of [`crate::QpSmooth`] keeps the paper's d_k: with the
/// times, its N = 10 000 elbow-up case at ā = 1 ended `AlmostSolved`.
///
/// A boundary speed that is given fixes b and c there: they enter as constants, not as
/// variables, so that a rest-to-rest problem has no cone pinned at its tip (which would leave
/// the interior-point method at reduced accuracy).
///
/// The variables are posed in units that bring b and λ̈ near unit size where they are far from
/// it (see `Scales` in the crate's Clarabel glue): Clarabel's tolerances are not scale-free.
#[derive(Debug, Clone, Default)]
pub struct SocpMinTime {
    /// Solver settings.
    pub settings: ClarabelSettings,
}

/// b_k and c_k: a variable index, or a constant.
#[derive(Debug, Clone, Copy)]
enum Term {
    Var(usize),
    Const(f64),
}

impl Strategy for SocpMinTime {
    fn name(&self) -> &'static str {
        NAME
    }

    fn executable(&self) -> bool {
        true
    }

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        solve(
            problem,
            &ExactPasses::of(problem),
            &self.settings,
            NAME,
            0.0,
        )
    }
}

/// The minimum-time SOCP, plus `weight` · Σ_k (a_{k+1} − a_k)² in the objective when the
/// weight is positive (then a QP objective over the same cones, for [`crate::QpSmooth`]).
pub(crate) fn solve(
    problem: &Problem<'_>,
    exact: &ExactPasses,
    settings: &ClarabelSettings,
    name: &'static str,
    weight: f64,
) -> Result<RawProfile, SolveError> {
    let n = problem.len();
    let lambda = problem.lambda();
    let given = fixed_speeds(problem)?;
    // An interval held at rest at both ends is the outcome the other executable strategies
    // report, not a cone (t_k · 0 ≥ 2Δλ_k) Clarabel cannot satisfy.
    check_not_held_at_rest(problem, &given)?;
    let mut fixed: Vec<Option<f64>> = vec![None; n];
    for (k, speed) in given {
        fixed[k] = Some(speed);
    }
    let Scales { b: sb, a: sa, cost } = exact.scales;
    let sc = sb.sqrt();
    // Variables: (b_k, c_k) for every free sample.
    let mut next = 0;
    let mut b_term = Vec::with_capacity(n);
    let mut c_term = Vec::with_capacity(n);
    for f in &fixed {
        match f {
            Some(speed) => {
                b_term.push(Term::Const(speed * speed / sb));
                c_term.push(Term::Const(speed / sc));
            }
            None => {
                b_term.push(Term::Var(next));
                c_term.push(Term::Var(next + 1));
                next += 2;
            }
        }
    }
    // Then λ̈ = a_k and τ_k = t_k/u_k for every interval, in units u_k of time: 1 for the
    // minimum-time SOCP, 2Δλ_k (the paper's d_k) for the smoothing QP (see above).
    let (a0, t0) = (next, next + n - 1);
    let vars = t0 + n - 1;
    let time_unit = |h: f64| if weight > 0.0 { 2.0 * h } else { 1.0 };
    let mut q = vec![0.0; vars];
    for k in 0..n - 1 {
        // Σ t_k = Σ u_k τ̃_k / √s_b: the factor is left out (and put on the weight), and the
        // cost scale put in.
        q[t0 + k] = cost * time_unit(lambda[k + 1] - lambda[k]);
    }
    let mut a = Triplets::with_capacity(4 * problem.row_count() + 14 * n);
    let mut rhs = Vec::with_capacity(2 * problem.row_count() + 8 * n);
    // Constant λ̈ on each interval: b_{k+1} − b_k − 2Δλ_k a_k = 0, in the scaled variables
    // b̃_{k+1} − b̃_k − 2Δλ_k (s_a/s_b) ã_k = 0.
    for k in 0..n - 1 {
        let r = rhs.len();
        let h = lambda[k + 1] - lambda[k];
        let mut bound = 0.0;
        for (term, coeff) in [(b_term[k + 1], 1.0), (b_term[k], -1.0)] {
            match term {
                Term::Var(j) => a.push(r, j, coeff),
                Term::Const(v) => bound -= coeff * v,
            }
        }
        a.push(r, a0 + k, -2.0 * h * sa / sb);
        rhs.push(bound);
    }
    let zero = rhs.len();
    // Limits: start·b_k + end·b_{k+1} ≤ 1, written in (b_k, a_k) as
    // (start + end)·b_k + 2Δλ_k·end·a_k ≤ 1: the acceleration rows' large, nearly
    // opposite coefficients ±q′/(2Δλ ā) become q″/ā and q′/ā, which keeps the KKT systems
    // well conditioned. And b_k ≤ cap_k.
    let (mut polygon, mut halves) = (Polygon::default(), Vec::new());
    for k in 0..n - 1 {
        let h2 = 2.0 * (lambda[k + 1] - lambda[k]) * sa;
        problem.essential_halves(k, &mut polygon, &mut halves);
        for &(start, end) in &halves {
            let r = rhs.len();
            let mut bound = 1.0;
            match b_term[k] {
                Term::Var(j) => a.push(r, j, (start + end) * sb),
                Term::Const(v) => bound -= (start + end) * sb * v,
            }
            a.push(r, a0 + k, h2 * end);
            rhs.push(bound);
        }
    }
    for (k, term) in b_term.iter().enumerate() {
        let cap = problem.solver_cap(k);
        if let (Term::Var(j), true) = (*term, cap.is_finite()) {
            a.push(rhs.len(), j, 1.0);
            rhs.push(cap / sb);
        }
    }
    let nonneg = rhs.len() - zero;
    let mut cones = vec![
        SupportedConeT::ZeroConeT(zero),
        SupportedConeT::NonnegativeConeT(nonneg),
    ];
    // c_k² ≤ b_k:  s = (b_k + 1, 2 c_k, b_k − 1) ∈ SOC(3).
    for k in 0..n {
        if let (Term::Var(bj), Term::Var(cj)) = (b_term[k], c_term[k]) {
            let r = rhs.len();
            a.push(r, bj, -1.0);
            a.push(r + 1, cj, -2.0);
            a.push(r + 2, bj, -1.0);
            rhs.extend([1.0, 0.0, -1.0]);
            cones.push(SupportedConeT::SecondOrderConeT(3));
        }
    }
    // τ_k (c_k + c_{k+1}) ≥ 2Δλ_k/u_k (in the scaled units too, τ̃ = √s_b·τ):
    // s = (c_k + c_{k+1} + τ_k, 2√(2Δλ_k/u_k), c_k + c_{k+1} − τ_k) ∈ SOC(3).
    for k in 0..n - 1 {
        let r = rhs.len();
        let (mut s0, mut s2) = (0.0, 0.0);
        for term in [c_term[k], c_term[k + 1]] {
            match term {
                Term::Var(j) => {
                    a.push(r, j, -1.0);
                    a.push(r + 2, j, -1.0);
                }
                Term::Const(v) => {
                    s0 += v;
                    s2 += v;
                }
            }
        }
        a.push(r, t0 + k, -1.0);
        a.push(r + 2, t0 + k, 1.0);
        let h = lambda[k + 1] - lambda[k];
        rhs.extend([s0, 2.0 * (2.0 * h / time_unit(h)).sqrt(), s2]);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let m = rhs.len();
    let a: CscMatrix<f64> = a.into_csc(m, vars);
    // ½ xᵀPx = weight · Σ (a_{k+1} − a_k)²: P = 2·weight·DᵀD on the a's, upper triangle; in
    // the scaled variables (a = s_a·ã, and the time term multiplied by √s_b),
    // weight·s_a²·√s_b, times the cost scale.
    let mut pt = Triplets::with_capacity(2 * n);
    if weight > 0.0 && n > 2 {
        let weight = weight * sa * sa * sc * cost;
        let intervals = n - 1;
        for j in 0..intervals {
            let ends = usize::from(j > 0) + usize::from(j + 1 < intervals);
            pt.push(a0 + j, a0 + j, 2.0 * weight * ends as f64);
            if j + 1 < intervals {
                pt.push(a0 + j, a0 + j + 1, -2.0 * weight);
            }
        }
    }
    let p = pt.into_csc(vars, vars);
    let run = clarabel_io::run(name, settings, (&p, &q, &a, &rhs), &cones)?;
    match run.outcome {
        Outcome::Usable(status) => {
            let solved: Vec<f64> = b_term
                .iter()
                .map(|t| match *t {
                    Term::Var(j) => (run.x[j] * sb).max(0.0).sqrt(),
                    Term::Const(v) => (v * sb).sqrt(),
                })
                .collect();
            let (lambda_dot, mut notes) = exact.held_to_the_rows(problem, &solved);
            if status == SolveStatus::AlmostSolved && weight == 0.0 {
                notes.push(format!(
                    "Clarabel reached only its reduced tolerances (relative duality gap \
                     {:.1e}), so the duration may be above the minimum of the rows; \
                     barrier-min-time solves the same problem natively",
                    run.gap
                ));
            }
            Ok(RawProfile {
                lambda_dot,
                status,
                iterations: Some(u64::from(run.iterations)),
                notes,
            })
        }
        Outcome::Infeasible => Err(exact.infeasible(name, run.iterations)),
    }
}
