//! Minimum time as a second-order cone program (Verscheure et al., 2009), through Clarabel.

use crate::boundary::{check_not_held_at_rest, fixed_speeds};
use crate::clarabel_io::{self, ClarabelSettings, ExactPasses, Outcome, Triplets};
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
/// nonlinear relations are rotated cones, written as 3-dimensional second-order cones, in
/// units of each sample's and each interval's own (see `Units` below): in them c_k² ≤ b_k is
/// ‖(2c_k, b_k − 1)‖ ≤ b_k + 1, and the time cone ‖(2, g_k − τ_k)‖ ≤ g_k + τ_k.
///
/// The paper poses d_k = t_k/(2Δλ_k) ≥ 1/(c_k + c_{k+1}) and minimises Σ 2Δλ_k d_k, and
/// this strategy first posed the times t_k themselves, with unit costs, in one unit of b for
/// every sample. Each interval's time in the unit U_k it takes at the feasible top speeds
/// makes every τ_k near 1; the smoothing QP of [`crate::QpSmooth`] poses the same.
///
/// A boundary speed that is given fixes b and c there: they enter as constants, not as
/// variables, so that a rest-to-rest problem has no cone pinned at its tip (which would leave
/// the interior-point method at reduced accuracy).
///
/// λ̈ is posed in the unit of `Scales` in the crate's Clarabel glue: Clarabel's tolerances are
/// not scale-free.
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

/// The unit of λ̇ at each sample, and of time on each interval, that the SOCP is posed in.
///
/// Clarabel's tolerances are absolute at the scale of the data, and the cones c² ≤ b and
/// t·(c_k + c_{k+1}) ≥ 2Δλ_k have a unit of their own (the constant arm of each rotated cone),
/// so a b far below that unit is solved only to an absolute tolerance that is large next to
/// it. One scale for every sample cannot serve a profile that spans orders of magnitude: near
/// rest, or where a path passes close to a singularity. So each free b_k is posed in the unit
/// e_k² of the largest b_k that any feasible profile can have there (the top of
/// `Controllable::feasible_tops`, which is never below the optimum's), c_k in e_k, and each
/// interval time in the time U_k = 2Δλ_k/(e_k + e_{k+1}) it takes at those speeds (with a
/// given boundary speed standing for e_k there). Every variable of the optimum is then at
/// most about 1 and, where the optimum is near the feasible top, near it. The time cone
/// becomes τ_k·g_k ≥ 1 with t_k = U_k τ_k and g_k = (c_k + c_{k+1})/(e_k + e_{k+1}).
///
/// On a sine traced past a near-singular start (b from 4e-7 to 0.5 m²/s²), one global unit
/// left `socp-min-time` 1.3e-5 above the optimum with Clarabel reporting `Solved` after a
/// refined retry (107 iterations), and `AlmostSolved` at N = 1000; per sample (and with
/// the caps it implies left out) it solves in 37 and 38 iterations to within 1e-8 of
/// `barrier-min-time`. On the S path at N = 100 000 (ā = 1 rad/s²) it ends `Solved` in 41
/// iterations where it ended `AlmostSolved`.
struct Units<'a> {
    /// e_k for a free sample, the given speed for a fixed one.
    speed: Vec<f64>,
    /// U_k.
    time: Vec<f64>,
    /// The feasible top of each sample's b (m²/s²), where the passes give it.
    tops: &'a [f64],
}

/// Relative room above a sample's feasible top beyond which its cap is left out as implied
/// (the feasible tops come from exact stage LPs with a relative slack of 1e-9).
const IMPLIED_CAP: f64 = 1e-6;

/// Longest time, in seconds, at the units' speeds that the objective is posed in as it is.
const TIME_AS_IS: f64 = 1000.0;

/// Fraction of the largest e_k below which a sample's unit is not taken smaller: where the
/// feasible top is 0 (a sample the limits hold at rest), b_k is 0 in any unit.
const UNIT_FLOOR: f64 = 1e-6;

impl<'a> Units<'a> {
    fn of(problem: &Problem<'_>, exact: &'a ExactPasses, fixed: &[Option<f64>]) -> Self {
        let lambda = problem.lambda();
        let tops = exact.feasible_tops(problem).unwrap_or_default();
        let top = |k: usize| tops.get(k).copied().filter(|b| b.is_finite() && *b > 0.0);
        let largest = (0..fixed.len()).filter_map(top).fold(0.0, f64::max).sqrt();
        let floor = if largest > 0.0 {
            UNIT_FLOOR * largest
        } else {
            1.0
        };
        let speed: Vec<f64> = fixed
            .iter()
            .enumerate()
            .map(|(k, f)| match f {
                Some(speed) => *speed,
                None => top(k).map_or(floor, |b| b.sqrt().max(floor)),
            })
            .collect();
        let time = (0..fixed.len() - 1)
            .map(|k| 2.0 * (lambda[k + 1] - lambda[k]) / (speed[k] + speed[k + 1]))
            .collect();
        Self { speed, time, tops }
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
    let units = Units::of(problem, exact, &fixed);
    let e = &units.speed;
    let sa = exact.scales.a;
    // Variables: (b_k, c_k) for every free sample, in units e_k² and e_k; a given speed
    // enters as a constant (b and c in m²/s² and m/s), so that a rest-to-rest problem has no
    // cone pinned at its tip.
    let mut next = 0;
    let (mut b_term, mut c_term) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for f in &fixed {
        match f {
            Some(speed) => {
                b_term.push(Term::Const(speed * speed));
                c_term.push(Term::Const(*speed));
            }
            None => {
                b_term.push(Term::Var(next));
                c_term.push(Term::Var(next + 1));
                next += 2;
            }
        }
    }
    // Then λ̈ = s_a·ã_k and t_k = U_k·τ_k for every interval.
    let (a0, t0) = (next, next + n - 1);
    let vars = t0 + n - 1;
    // The objective is the time in seconds where the time at the units' speeds (never above
    // the optimum's) is between 1 and TIME_AS_IS, and in units of that time otherwise (which
    // changes no minimiser): Clarabel's duality gap is only relative above 1, and its dual
    // residual's tolerance grows with the cost. (At v̄ = 1e-6 rad/s on the S path, durations
    // of 1e7 s, it ended `AlmostSolved` 1.5e-7 above the optimum in seconds.)
    let unit_time: f64 = units.time.iter().sum();
    let cost =
        if unit_time.is_finite() && unit_time > 0.0 && !(1.0..=TIME_AS_IS).contains(&unit_time) {
            1.0 / unit_time
        } else {
            1.0
        };
    let mut q = vec![0.0; vars];
    for (k, u) in units.time.iter().enumerate() {
        q[t0 + k] = cost * u;
    }
    let mut a = Triplets::with_capacity(4 * problem.row_count() + 14 * n);
    let mut rhs = Vec::with_capacity(2 * problem.row_count() + 8 * n);
    // Constant λ̈ on each interval: b_{k+1} − b_k − 2Δλ_k a_k = 0, divided by the interval's
    // mean unit of b.
    for k in 0..n - 1 {
        let r = rhs.len();
        let h = lambda[k + 1] - lambda[k];
        let per_b = 4.0 / (e[k] + e[k + 1]).powi(2);
        let mut bound = 0.0;
        for (j, coeff) in [(k + 1, per_b), (k, -per_b)] {
            match b_term[j] {
                Term::Var(v) => a.push(r, v, coeff * e[j] * e[j]),
                Term::Const(b) => bound -= coeff * b,
            }
        }
        a.push(r, a0 + k, -2.0 * h * sa * per_b);
        rhs.push(bound);
    }
    let zero = rhs.len();
    // Limits: start·b_k + end·b_{k+1} ≤ 1, written in (b_k, a_k) as
    // (start + end)·b_k + 2Δλ_k·end·a_k ≤ 1: the acceleration rows' large, nearly
    // opposite coefficients ±q′/(2Δλ ā) become q″/ā and q′/ā, which keeps the KKT systems
    // well conditioned. And b_k ≤ cap_k, where the cap is not implied (below).
    let (mut polygon, mut halves) = (Polygon::default(), Vec::new());
    for k in 0..n - 1 {
        let h2 = 2.0 * (lambda[k + 1] - lambda[k]) * sa;
        problem.essential_halves(k, &mut polygon, &mut halves);
        for &(start, end) in &halves {
            let r = rhs.len();
            let mut bound = 1.0;
            match b_term[k] {
                Term::Var(v) => a.push(r, v, (start + end) * e[k] * e[k]),
                Term::Const(b) => bound -= (start + end) * b,
            }
            a.push(r, a0 + k, h2 * end);
            rhs.push(bound);
        }
    }
    for (k, term) in b_term.iter().enumerate() {
        let cap = problem.solver_cap(k);
        // A cap above the largest b_k of any profile that meets every cap and row cannot
        // bind: the others imply it. Left out, it sets no scale of its own (in the units of
        // b_k it can be up to 1e3).
        let implied = units
            .tops
            .get(k)
            .is_some_and(|top| cap > top * (1.0 + IMPLIED_CAP));
        if let (Term::Var(v), true) = (*term, cap.is_finite() && !implied) {
            a.push(rhs.len(), v, 1.0);
            rhs.push(cap / (e[k] * e[k]));
        }
    }
    let nonneg = rhs.len() - zero;
    let mut cones = vec![
        SupportedConeT::ZeroConeT(zero),
        SupportedConeT::NonnegativeConeT(nonneg),
    ];
    // c_k² ≤ b_k (in the units of sample k):  s = (b_k + 1, 2 c_k, b_k − 1) ∈ SOC(3).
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
    // τ_k·g_k ≥ 1 with g_k = (c_k + c_{k+1})/(e_k + e_{k+1}):
    // s = (g_k + τ_k, 2, g_k − τ_k) ∈ SOC(3).
    for k in 0..n - 1 {
        let r = rhs.len();
        let per_c = 1.0 / (e[k] + e[k + 1]);
        let mut g = 0.0;
        for j in [k, k + 1] {
            match c_term[j] {
                Term::Var(v) => {
                    a.push(r, v, -per_c * e[j]);
                    a.push(r + 2, v, -per_c * e[j]);
                }
                Term::Const(c) => g += per_c * c,
            }
        }
        a.push(r, t0 + k, -1.0);
        a.push(r + 2, t0 + k, 1.0);
        rhs.extend([g, 2.0, g]);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let m = rhs.len();
    let a: CscMatrix<f64> = a.into_csc(m, vars);
    // ½ xᵀPx = weight · Σ (a_{k+1} − a_k)²: P = 2·weight·DᵀD on the a's, upper triangle; in
    // the scaled λ̈ (a = s_a·ã), weight·s_a², times the cost scale.
    let mut pt = Triplets::with_capacity(2 * n);
    if weight > 0.0 && n > 2 {
        let weight = weight * sa * sa * cost;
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
                .enumerate()
                .map(|(k, t)| match *t {
                    Term::Var(v) => (run.x[v] * e[k] * e[k]).max(0.0).sqrt(),
                    Term::Const(b) => b.sqrt(),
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
