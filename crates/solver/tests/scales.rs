//! The Clarabel-backed strategies give the same answers whatever the size of the speeds and
//! accelerations: Clarabel's tolerances are not scale-free, so b and λ̈ far from unit size are
//! rescaled before they are posed. Each case is checked against `barrier-min-time` (native,
//! relative tolerances) and the re-check of the limits between the samples.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::{assert_same_speeds, generated_path, generated_path_on, s_letter, s_path};
use pacer_geometry::{Side, SmoothPath, Span};
use pacer_kinematics::{Branch, JointPath, PlanarArm};
use pacer_solver::{
    ClarabelSettings, Limits, Problem, Profile, Refinement, SocpMinTime, SolveStatus, Strategy,
    StrategyKind, ACCEL_EXCESS, MODEL_ERROR,
};

/// The S curve from λ = `start` to `end` on `n` samples, elbow-up.
fn s_span(start: f64, end: f64, n: usize) -> JointPath {
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = Span::new(start, end).unwrap();
    JointPath::smooth(
        &PlanarArm::course_arm(),
        curve,
        span,
        n,
        Side::Right,
        Branch::ElbowUp,
    )
    .unwrap()
}

/// A 250 m line traced by a 4-link arm 350 m long, on `n` samples.
fn line_path(n: usize) -> JointPath {
    generated_path("line:100,-100,100,150", &[120.0, 100.0, 80.0, 50.0], n)
}

/// ±`vmax` on each of 3 joints, and ±`amax` rest to rest if given.
fn limits(vmax: f64, amax: Option<f64>) -> Limits {
    limits_n(3, vmax, amax)
}

/// ±`vmax` on each of `joints` joints, and ±`amax` rest to rest if given.
fn limits_n(joints: usize, vmax: f64, amax: Option<f64>) -> Limits {
    let rest = amax.map(|_| 0.0);
    let limits = Limits::new(vec![vmax; joints], rest, rest).unwrap();
    match amax {
        Some(a) => limits.with_amax(vec![a; joints]).unwrap(),
        None => limits,
    }
}

fn solve(kind: StrategyKind, problem: &Problem<'_>) -> Profile {
    kind.build().solve(problem).unwrap()
}

/// `socp-min-time` ends `Solved` at the barrier's minimum, and it, `qp-smooth` and `lp-whole`
/// hold every limit (within what the rows allow between the cuts, [`ACCEL_EXCESS`] and
/// [`MODEL_ERROR`]; before the scaling, `socp-min-time` broke v̄ by 9 times).
fn holds(case: &str, path: &JointPath, limits: &Limits) {
    let problem = Problem::new(path, limits).unwrap();
    let barrier = solve(StrategyKind::BarrierMinTime, &problem);
    let socp = solve(StrategyKind::SocpMinTime, &problem);
    assert_eq!(socp.status, SolveStatus::Solved, "{case}");
    let gap = socp.duration / barrier.duration - 1.0;
    // Clarabel's gap tolerance is 5e-9, relative once the cost is scaled to unit size where it
    // is below 1: on the 1 mm span, where the cost was posed as it came (about 2e-3), the gap
    // was 9.6e-7 of the duration.
    assert!(
        gap.abs() < 2e-8,
        "{case}: {} against {}",
        socp.duration,
        barrier.duration
    );
    for p in [
        &barrier,
        &socp,
        &solve(StrategyKind::QpSmooth, &problem),
        &solve(StrategyKind::LpWhole, &problem),
    ] {
        assert!(
            p.duration >= barrier.duration * (1.0 - 1e-6),
            "{case} {}",
            p.strategy
        );
        assert!(
            p.check.worst() <= 1.0 + ACCEL_EXCESS + MODEL_ERROR,
            "{case} {}: {:?}",
            p.strategy,
            p.check
        );
    }
}

/// A 1 mm span at N = 1000: b ≈ 1e-3 and Δλ = 1e-6 m. Posed unscaled, the λ̈ read from b
/// broke ā by 0.1 % (`socp-min-time`) and by 326 % (`qp-smooth`).
#[test]
fn a_millimetre_of_path_holds_the_limits() {
    holds("1 mm", &s_span(1.0, 1.001, 1000), &limits(1.0, Some(1.0)));
}

/// Slow limits: with v̄ = 1e-3 rad/s unscaled, `socp-min-time` came out 49 % short of the
/// optimum with q̇ at 9 × v̄.
#[test]
fn slow_limits_give_the_optimum() {
    let path = s_span(0.0, 6.0, 300);
    holds("v̄ = 1e-3, ā = 1", &path, &limits(1e-3, Some(1.0)));
    holds("v̄ = 1e-3", &path, &limits(1e-3, None));
    holds("v̄ = 1, ā = 1e-3", &path, &limits(1.0, Some(1e-3)));
}

/// Fast limits: with v̄ = 100 rad/s (b up to 3e4) unscaled, `socp-min-time` ended `Solved`
/// 7 % above the optimum.
#[test]
fn fast_limits_give_the_optimum() {
    holds("v̄ = 100", &s_span(0.0, 6.0, 1000), &limits(100.0, None));
}

/// Problems in range are posed as they come: a 4-link arm of 350 m on a line, where b
/// reaches 109, ended `AlmostSolved` 0.13 % off the optimum (and `qp-smooth` shorter than it)
/// when b was scaled to unit size. (The line stops at 220 m, short of the flow's sharp turn
/// near 230.8 m, whose many nearly parallel rows leave Clarabel `AlmostSolved` however b is
/// posed.)
#[test]
fn large_speeds_in_range_are_posed_as_they_come() {
    let path = generated_path("line:100,-100,100,120", &[120.0, 100.0, 80.0, 50.0], 200);
    holds("220 m line", &path, &limits_n(4, 0.1, Some(0.01)));
}

/// Where b spans orders of magnitude, Clarabel's tolerance, absolute at the scale of the
/// largest b when one unit of b served every sample, let `socp-min-time` break rows near rest
/// by 1.6 % (the same arm and line at v̄ = 100 rad/s, ā = 1 rad/s², b from 1e-3 to 1e4) while
/// it reported `Solved`, 0.5 % shorter than the optimum. Clarabel's profiles are held to the
/// rows exactly, and with each b_k posed in a unit of its own the SOCP's no longer needs it:
/// it meets them within 1e-6 as it comes, at the optimum.
#[test]
fn clarabel_profiles_are_held_to_the_rows() {
    let path = line_path(300);
    let problem = Problem::new(&path, &limits_n(4, 100.0, Some(1.0))).unwrap();
    let barrier = solve(StrategyKind::BarrierMinTime, &problem);
    for kind in [StrategyKind::SocpMinTime, StrategyKind::LpWhole] {
        let p = solve(kind, &problem);
        let b: Vec<f64> = p.lambda_dot.iter().map(|v| v * v).collect();
        for k in 0..b.len() - 1 {
            assert!(
                b[k] <= problem.cap(k) * (1.0 + 1e-9),
                "{} cap {k}",
                p.strategy
            );
            for row in problem.rows(k) {
                let v = row.start * b[k] + row.end * b[k + 1];
                assert!(v.abs() <= 1.0 + 1e-8, "{} interval {k}: {v}", p.strategy);
            }
        }
        assert!(
            p.duration >= barrier.duration * (1.0 - 1e-9),
            "{}",
            p.strategy
        );
    }
    assert_socp_at_the_optimum(&problem, 1e-8, "v̄ = 100, ā = 1");
}

/// Where Clarabel reaches only its reduced tolerances (on the same line at ±10 rad/s and
/// ±1e-3 rad/s² it ends `AlmostSolved`, after the refined retry too) the file says so and
/// points to the native solver; where it ends `Solved` (at ±1 rad/s and ±1 rad/s²) it does not.
#[test]
fn an_almost_solved_socp_points_to_the_barrier() {
    let path = line_path(300);
    for (vmax, amax, status) in [
        (10.0, 1e-3, SolveStatus::AlmostSolved),
        (1.0, 1.0, SolveStatus::Solved),
    ] {
        let problem = Problem::new(&path, &limits_n(4, vmax, Some(amax))).unwrap();
        let socp = solve(StrategyKind::SocpMinTime, &problem);
        assert_eq!(socp.status, status, "v̄ = {vmax}, ā = {amax}");
        let hint = socp
            .notes
            .iter()
            .any(|n| n.contains("barrier-min-time solves"));
        assert_eq!(
            hint,
            socp.status == SolveStatus::AlmostSolved,
            "{:?}",
            socp.notes
        );
        let barrier = solve(StrategyKind::BarrierMinTime, &problem);
        assert_eq!(barrier.status, SolveStatus::Solved);
        assert!(barrier.duration <= socp.duration * (1.0 + 1e-9));
    }
}

/// `socp-min-time` with the default settings but `refinement`, `tol_gap` and `tol_feas`.
fn socp_refined(
    problem: &Problem<'_>,
    refinement: Refinement,
    (tol_gap, tol_feas): (f64, f64),
) -> Profile {
    let strategy = SocpMinTime {
        settings: ClarabelSettings {
            refinement,
            tol_gap,
            tol_feas,
            ..ClarabelSettings::default()
        },
    };
    strategy.solve(problem).unwrap()
}

/// The default, [`Refinement::Retry`], solves without iterative refinement first and again
/// with it where that does not end `Solved`, and reports the second solve with the iterations
/// of both (unless it ends worse than `AlmostSolved` where the first did not: the unit test
/// of `after_retry`). On the line through the redundant flow's sharp turn at ±10 rad/s and
/// ±1e-3 rad/s² (N = 300) the first solve ends `AlmostSolved`, with its primal residual short.
#[test]
fn a_solve_that_ends_short_of_solved_is_retried_with_refinement() {
    let path = line_path(300);
    let problem = Problem::new(&path, &limits_n(4, 10.0, Some(1e-3))).unwrap();
    let barrier = solve(StrategyKind::BarrierMinTime, &problem);
    let defaults = ClarabelSettings::default();
    let tolerances = (defaults.tol_gap, defaults.tol_feas);
    let socp = |refinement| socp_refined(&problem, refinement, tolerances);
    let (never, always, retry) = (
        socp(Refinement::Never),
        socp(Refinement::Always),
        socp(Refinement::Retry),
    );
    assert_eq!(never.status, SolveStatus::AlmostSolved);
    assert_eq!(retry.duration, always.duration);
    assert_eq!(retry.status, always.status);
    assert_eq!(
        retry.iterations,
        Some(never.iterations.unwrap() + always.iterations.unwrap())
    );
    assert!(barrier.duration <= retry.duration * (1.0 + 1e-9));
}

/// Where the first solve ends `AlmostSolved` with both residuals within the full tolerance and
/// only its duality gap short (below `KEEP_GAP`), it is kept: refinement would not close the
/// gap. Asked for a duality gap of 1e-14, below what the SOCP on the S path at N = 300
/// reaches, with residuals within 1e-7, the first solve ends so.
#[test]
fn a_solve_short_only_on_its_gap_is_not_retried() {
    let path = s_path(Branch::ElbowUp, 300);
    let problem = Problem::new(&path, &limits(1.0, Some(1.0))).unwrap();
    let barrier = solve(StrategyKind::BarrierMinTime, &problem);
    let socp = |refinement| socp_refined(&problem, refinement, (1e-14, 1e-7));
    let (never, retry) = (socp(Refinement::Never), socp(Refinement::Retry));
    assert_eq!(never.status, SolveStatus::AlmostSolved);
    assert_eq!(retry.status, SolveStatus::AlmostSolved);
    assert_eq!(retry.iterations, never.iterations);
    assert_eq!(retry.duration, never.duration);
    assert!(barrier.duration <= retry.duration * (1.0 + 1e-9));
    assert!(
        retry.duration <= barrier.duration * (1.0 + 1e-9),
        "{} against {}",
        retry.duration,
        barrier.duration
    );
    assert!(
        retry
            .notes
            .iter()
            .any(|n| n.contains("relative duality gap")),
        "{:?}",
        retry.notes
    );
}

/// `lp-per-sample` is the ratio bound for any v̄ (with 1e-9 rad/s unscaled it was 27 % off).
#[test]
fn the_per_sample_lp_is_the_ratio_bound_at_any_speed() {
    let path = s_span(0.0, 6.0, 100);
    for vmax in [1e-9, 1.0, 1e4] {
        let problem = Problem::new(&path, &limits(vmax, None)).unwrap();
        let ratio = solve(StrategyKind::Ratio, &problem);
        let lp = solve(StrategyKind::LpPerSample, &problem);
        let what = format!("v̄ = {vmax}");
        assert_same_speeds(&ratio.lambda_dot, &lp.lambda_dot, 1e-7, &what);
    }
}

/// On the 250 m line at v̄ = 0.1 rad/s and ā = 1e-3 rad/s² (N = 1000), the barrier's first
/// centring from reachability's profile broke down in the flow's sharp turn, where the rows'
/// coefficients reach 1e5 and lie nearly parallel: the Newton system lost its arithmetic
/// before any point was centred. It now starts again farther from the boundary and ends
/// `Solved`, below reachability's duration and within the limits.
#[test]
fn the_barrier_starts_again_where_its_first_centring_breaks_down() {
    let path = line_path(1000);
    let problem = Problem::new(&path, &limits_n(4, 0.1, Some(1e-3))).unwrap();
    let barrier = solve(StrategyKind::BarrierMinTime, &problem);
    let reachability = solve(StrategyKind::Reachability, &problem);
    assert_eq!(barrier.status, SolveStatus::Solved);
    assert!(barrier.duration <= reachability.duration);
    assert!(barrier.check.worst() <= 1.0 + 1e-4, "{:?}", barrier.check);
}

/// Path speeds above `MAX_PATH_SPEED` are an error at the first sample that allows one, also
/// where (q′/v̄)² underflows. Before, with velocity limits alone on the S path,
/// `barrier-min-time` broke v̄ by 0.7 % at v̄ = 1e6 rad/s and by 20 % at 1e7 (b passed the
/// 1e12 that stands for an unbounded b), and at 1e15 `reachability` called the speed unbounded
/// while `socp-min-time` returned a profile 1e12 times too slow.
#[test]
fn path_speeds_beyond_the_largest_are_an_error_at_their_sample() {
    use pacer_solver::{SolveError, MAX_PATH_SPEED};
    let path = s_span(0.0, 6.0, 300);
    for vmax in [1e6, 1e15, 1e200] {
        match Problem::new(&path, &limits(vmax, None)) {
            Err(SolveError::SpeedOutOfRange {
                index,
                lambda,
                bound,
            }) => {
                let dq = &path.states()[index].dq;
                let expected = (0..3).map(|i| vmax / dq[i].abs()).fold(f64::MAX, f64::min);
                assert_eq!(index, 0, "v̄ = {vmax}");
                assert_eq!(lambda, path.states()[0].lambda);
                assert!(bound > MAX_PATH_SPEED && bound.is_finite(), "{bound}");
                assert!((bound / expected - 1.0).abs() < 1e-12, "{bound} {expected}");
            }
            other => panic!("v̄ = {vmax}: {other:?}"),
        }
    }
    // Fast limits in range: the minimum-time strategies hold them, and the SOCP is at the
    // barrier's minimum. `qp-smooth` holds them too, within its time budget: its fixed default
    // weight of before (0.01) dominated the time at these speeds, and Clarabel failed.
    let problem = Problem::new(&path, &limits(5e4, None)).unwrap();
    let barrier = solve(StrategyKind::BarrierMinTime, &problem);
    for kind in [
        StrategyKind::BarrierMinTime,
        StrategyKind::SocpMinTime,
        StrategyKind::LpWhole,
        StrategyKind::Reachability,
        StrategyKind::QpSmooth,
    ] {
        let p = solve(kind, &problem);
        assert!(
            p.check.worst() <= 1.0 + 1e-4,
            "{}: {:?}",
            p.strategy,
            p.check
        );
        assert!(
            p.duration >= barrier.duration * (1.0 - 1e-6),
            "{}",
            p.strategy
        );
        if kind == StrategyKind::SocpMinTime {
            assert!(p.duration <= barrier.duration * (1.0 + 1e-6));
        }
        if kind == StrategyKind::QpSmooth {
            let budget = pacer_solver::DEFAULT_TIME_BUDGET;
            assert!(
                p.duration <= barrier.duration * (1.0 + budget),
                "{}",
                p.duration
            );
        }
    }
}

/// A sine whose start the arm passes close to a singularity (|q′| up to 4e3 times the ratio
/// bound's 1/v̄ there): the optimum's b runs from 4e-7 m²/s² near the start to 0.5, and three
/// intervals near rest take 28 of its 39 s. Posed in one unit of b for every sample, Clarabel's
/// absolute tolerance at the scale of the largest b left `socp-min-time` 1.3e-5 above the
/// optimum at N = 300 (`Solved` after a refined retry, 107 iterations), and `AlmostSolved`
/// at N = 1000. With each b_k in the unit of its feasible top it ends `Solved` at the optimum.
#[test]
fn a_profile_that_spans_orders_of_magnitude_is_solved_to_its_optimum() {
    let limits = Limits::new(vec![1.859, 0.51, 2.393], Some(0.0), Some(0.0))
        .unwrap()
        .with_amax(vec![6.088, 8.487, 3.143])
        .unwrap();
    for n in [300, 1000] {
        let path = generated_path_on(
            "sine:0.844,0.643,1.013,0.281,0.379,23",
            &[1.167, 1.42, 0.201],
            n,
            Side::Left,
        );
        let problem = Problem::new(&path, &limits).unwrap();
        let barrier = solve(StrategyKind::BarrierMinTime, &problem);
        let b: Vec<f64> = barrier.lambda_dot.iter().map(|v| v * v).collect();
        let inner = &b[1..n - 1];
        let low = inner.iter().copied().fold(f64::INFINITY, f64::min);
        let high = inner.iter().copied().fold(0.0, f64::max);
        assert!(low < 1e-5 * high, "N = {n}: b from {low} to {high}");
        assert_socp_at_the_optimum(&problem, 1e-8, &format!("N = {n}"));
    }
}

/// A cap above the largest b of any feasible profile at its sample is implied by the other
/// caps and the rows, and `socp-min-time` leaves it out: posed, in the units of b_k, it was
/// up to 1e3 against rows of unit size, and on the S path at N = 50 (elbow-down, per-joint
/// limits with a tight ā on the wrist) Clarabel's profile broke the rows by enough to be held
/// to them (6.3e-5 in λ̇), 3.9e-6 above the optimum. Without those caps it is within 3e-8.
#[test]
fn caps_the_rows_imply_are_left_out() {
    let path = s_path(Branch::ElbowDown, 50);
    let limits = Limits::new(vec![1.225, 2.859, 4.407], Some(0.0), Some(0.0))
        .unwrap()
        .with_amax(vec![9.172, 6.128, 0.195])
        .unwrap();
    let problem = Problem::new(&path, &limits).unwrap();
    assert_socp_at_the_optimum(&problem, 1e-7, "S path, N = 50");
}

/// `socp-min-time` ends `Solved` within `rel` of `barrier-min-time`'s optimum, with a profile
/// that needed no holding to the rows.
fn assert_socp_at_the_optimum(problem: &Problem<'_>, rel: f64, case: &str) {
    let barrier = solve(StrategyKind::BarrierMinTime, problem);
    let socp = solve(StrategyKind::SocpMinTime, problem);
    assert_eq!(socp.status, SolveStatus::Solved, "{case}");
    assert!(
        (socp.duration - barrier.duration).abs() <= rel * barrier.duration,
        "{case}: {} against {}",
        socp.duration,
        barrier.duration
    );
    assert!(
        !socp.notes.iter().any(|n| n.contains("held to them")),
        "{case}: {:?}",
        socp.notes
    );
}
