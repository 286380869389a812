//! The native minimum-time solver (`barrier-min-time`) against Clarabel's SOCP on the same
//! rows: the same optimum on coarse and fine grids, with boundary speeds, with velocity
//! limits alone, and where `reachability`'s greedy pass (its usual start) stalls.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::{generated_path, limits, s_path, traced_points};
use pacer_geometry::{PathPoints, Side};
use pacer_kinematics::Branch;
use pacer_solver::{BarrierMinTime, Limits, Problem, SolveError, Strategy, StrategyKind};

/// ±1 rad/s and the course arm's three joints.
fn limits3(amax: Option<f64>, start: Option<f64>, end: Option<f64>) -> Limits {
    limits(3, amax, start, end)
}

/// Both durations, after checking the barrier's against the SOCP's to `rel` and its profile
/// against the re-check.
fn against_socp(problem: &Problem<'_>, rel: f64, case: &str) -> (f64, f64) {
    let barrier = BarrierMinTime::default().solve(problem).unwrap();
    let socp = StrategyKind::SocpMinTime.build().solve(problem).unwrap();
    assert!(
        (barrier.duration - socp.duration).abs() <= rel * socp.duration,
        "{case}: barrier {} socp {}",
        barrier.duration,
        socp.duration
    );
    assert!(
        barrier.check.worst() <= 1.0 + 1e-3,
        "{case}: {:?}",
        barrier.check
    );
    (barrier.duration, socp.duration)
}

#[test]
fn the_barrier_reaches_the_socp_optimum_on_coarse_and_fine_grids() {
    for n in [50, 100, 300, 1000] {
        for branch in Branch::BOTH {
            let path = s_path(branch, n);
            for amax in [1.0, 5.0] {
                let problem =
                    Problem::new(&path, &limits3(Some(amax), Some(0.0), Some(0.0))).unwrap();
                let case = format!("N = {n} {branch:?} amax {amax}");
                let (barrier, _) = against_socp(&problem, 1e-8, &case);
                // On coarse grids reachability's greedy pass is several per cent longer.
                let greedy = StrategyKind::Reachability.build().solve(&problem).unwrap();
                assert!(barrier <= greedy.duration * (1.0 + 1e-9), "{case}");
            }
        }
    }
}

#[test]
fn the_barrier_holds_boundary_speeds_and_velocity_limits_alone() {
    let path = s_path(Branch::ElbowUp, 400);
    let moving = Problem::new(&path, &limits3(Some(2.0), Some(0.05), Some(0.02))).unwrap();
    against_socp(&moving, 1e-8, "moving ends");
    let p = BarrierMinTime::default().solve(&moving).unwrap();
    assert!((p.lambda_dot[0] - 0.05).abs() < 1e-12 && (p.lambda_dot[399] - 0.02).abs() < 1e-12);
    // Velocity limits alone, free ends. The velocity rows inside the intervals where W bends
    // strongly couple b_k and b_{k+1} with the same sign, so lp-whole's max Σ b_k is not the
    // minimum time here (0.13 % longer at N = 400): the SOCP is the reference.
    let free = Problem::new(&path, &limits3(None, None, None)).unwrap();
    let (barrier, _) = against_socp(&free, 1e-8, "velocity limits alone");
    let whole = StrategyKind::LpWhole.build().solve(&free).unwrap();
    assert!(barrier <= whole.duration, "{barrier} vs {}", whole.duration);
}

#[test]
fn the_barrier_starts_near_rest_where_the_greedy_pass_stalls() {
    // A line traced by a 4-link arm on 30 samples: reachability's greedy pass comes to rest
    // one interval before the end (as from 23 to 35 samples), lp-whole's max Σ b leaves a
    // sample nearly at rest.
    let path = generated_path("line:1.0,-1.0,1.0,1.5", &[1.2, 1.0, 0.8, 0.5], 30);
    let problem = Problem::new(&path, &limits(4, Some(1.0), Some(0.0), Some(0.0))).unwrap();
    let greedy = StrategyKind::Reachability.build().solve(&problem);
    assert!(
        matches!(greedy, Err(SolveError::GreedyStalls { index: 28, .. })),
        "{greedy:?}"
    );
    let message = greedy.unwrap_err().to_string();
    assert!(message.contains("barrier-min-time"), "{message}");
    let (barrier, _) = against_socp(&problem, 1e-8, "line, 4 links, N = 30");
    assert!(barrier > 13.0 && barrier < 13.5, "{barrier}");
}

#[test]
fn the_barrier_reports_an_interval_held_at_rest() {
    let path = s_path(Branch::ElbowUp, 2);
    let problem = Problem::new(&path, &limits3(Some(1.0), Some(0.0), Some(0.0))).unwrap();
    assert!(matches!(
        BarrierMinTime::default().solve(&problem),
        Err(SolveError::Stalls { index: 0, .. })
    ));
}

#[test]
fn a_tolerance_outside_zero_to_one_is_an_error() {
    let path = s_path(Branch::ElbowUp, 50);
    let problem = Problem::new(&path, &limits3(Some(1.0), Some(0.0), Some(0.0))).unwrap();
    for tol in [0.0, -1e-9, 1.0, f64::NAN] {
        assert!(matches!(
            BarrierMinTime { tol }.solve(&problem),
            Err(SolveError::Native { .. })
        ));
    }
    let p = BarrierMinTime { tol: 1e-6 }.solve(&problem).unwrap();
    let exact = BarrierMinTime::default().solve(&problem).unwrap();
    assert!(p.duration >= exact.duration && p.duration <= exact.duration * (1.0 + 1e-6));
}

#[test]
fn the_barrier_solves_fine_grids_where_the_socp_ends_almost_solved() {
    // At N = 30 000 Clarabel ends AlmostSolved (its primal residual rises at the end). The
    // barrier keeps the rows' slacks step by step, not recomputed from b, and ends Solved:
    // at or below reachability's duration (the greedy profile is near-optimal this fine).
    let path = s_path(Branch::ElbowUp, 30_000);
    let problem = Problem::new(&path, &limits3(Some(1.0), Some(0.0), Some(0.0))).unwrap();
    let barrier = BarrierMinTime::default().solve(&problem).unwrap();
    assert_eq!(barrier.status, pacer_solver::SolveStatus::Solved);
    let greedy = StrategyKind::Reachability.build().solve(&problem).unwrap();
    assert!(barrier.duration <= greedy.duration * (1.0 + 1e-10));
    assert!(
        barrier.duration >= greedy.duration * (1.0 - 1e-6),
        "{}",
        barrier.duration
    );
    assert!(barrier.check.worst() <= 1.0 + 1e-3, "{:?}", barrier.check);
}

#[test]
fn the_barrier_centres_quickly_where_the_greedy_profile_is_far_from_the_optimum() {
    // A zigzag of 12 points (a fuzz case): rows coupling b_k and b_(k+1) with the same sign
    // leave reachability's greedy profile 2.5 times the optimum. Started with t set for a
    // start within 1e-3 of it, the first centring took 1 609 Newton steps (1 656 in all);
    // with t lowered after 30 steps it takes 159.
    let points = PathPoints::from_json_str(
        r#"{"points": [[0.3723, 1.9852], [0.564, 2.1587], [0.7556, 1.6515], [0.9472, 2.4534],
            [1.1388, 1.4183], [1.3304, 2.6072], [1.522, 1.3558], [1.7136, 2.5736],
            [1.9053, 1.4829], [2.0969, 2.3628], [2.2885, 1.7612], [2.4801, 2.0383]]}"#,
    )
    .unwrap();
    let links = [1.76, 1.76, 0.6941176470588236];
    let path = traced_points(&points, &links, 35, Side::Left, Branch::ElbowUp);
    let limits = Limits::new(vec![196.84194472866113; 3], Some(0.0), Some(0.0))
        .unwrap()
        .with_amax(vec![142.21361511653376; 3])
        .unwrap();
    let problem = Problem::new(&path, &limits).unwrap();
    let greedy = StrategyKind::Reachability.build().solve(&problem).unwrap();
    let (barrier, socp) = against_socp(&problem, 1e-8, "zigzag, N = 35");
    assert!(
        greedy.duration > 2.0 * socp,
        "{} vs {socp}",
        greedy.duration
    );
    let p = BarrierMinTime::default().solve(&problem).unwrap();
    assert_eq!(p.status, pacer_solver::SolveStatus::Solved);
    let steps = p.iterations.unwrap();
    assert!(steps < 400, "{steps} Newton steps");
    assert!((barrier - 15.9305).abs() < 1e-4, "{barrier}");
}
