//! The Clarabel-backed strategies give the same answers whatever the size of the speeds and
//! accelerations: Clarabel's tolerances are not scale-free, so b and λ̈ far from unit size are
//! rescaled before they are posed. Each case is checked against `barrier-min-time` (native,
//! relative tolerances) and the re-check of the limits between the samples.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::s_letter;
use pacer_geometry::{Side, SmoothPath, Span};
use pacer_kinematics::{Branch, JointPath, PlanarArm};
use pacer_solver::{Limits, Problem, Profile, SolveStatus, StrategyKind};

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

/// ±`vmax` on every joint, and ±`amax` rest to rest if given.
fn limits(vmax: f64, amax: Option<f64>) -> Limits {
    let rest = amax.map(|_| 0.0);
    let limits = Limits::new(vec![vmax; 3], rest, rest).unwrap();
    match amax {
        Some(a) => limits.with_amax(vec![a; 3]).unwrap(),
        None => limits,
    }
}

fn solve(kind: StrategyKind, problem: &Problem<'_>) -> Profile {
    kind.build().solve(problem).unwrap()
}

/// `socp-min-time` ends `Solved` at the barrier's minimum, and it, `qp-smooth` and `lp-whole`
/// hold every limit.
fn holds(case: &str, path: &JointPath, limits: &Limits) {
    let problem = Problem::new(path, limits).unwrap();
    let barrier = solve(StrategyKind::BarrierMinTime, &problem);
    let socp = solve(StrategyKind::SocpMinTime, &problem);
    assert_eq!(socp.status, SolveStatus::Solved, "{case}");
    let gap = socp.duration / barrier.duration - 1.0;
    // Clarabel's gap tolerance (1e-9) is absolute where its cost is below 1: on the 1 mm span
    // that is about 4e-7 of the duration.
    assert!(
        gap.abs() < 1e-6,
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
            p.check.worst() <= 1.0 + 1e-4,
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

/// `lp-per-sample` is the ratio bound for any v̄ (with 1e-9 rad/s unscaled it was 27 % off).
#[test]
fn the_per_sample_lp_is_the_ratio_bound_at_any_speed() {
    let path = s_span(0.0, 6.0, 100);
    for vmax in [1e-9, 1.0, 1e4] {
        let problem = Problem::new(&path, &limits(vmax, None)).unwrap();
        let ratio = solve(StrategyKind::Ratio, &problem);
        let lp = solve(StrategyKind::LpPerSample, &problem);
        for (k, (a, b)) in ratio.lambda_dot.iter().zip(&lp.lambda_dot).enumerate() {
            assert!(
                (a - b).abs() <= 1e-7 * a,
                "v̄ = {vmax}, sample {k}: {a} against {b}"
            );
        }
    }
}
