//! Acceleration limits and boundary speeds: the native reachability pass against Clarabel's
//! whole-trajectory LP on the same rows, and both against the re-check from the joint path.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::{
    generated_path, limits, near_cusp_sine, s_letter, s_path, traced_points, wiggle_between_knots,
    zero_crossing_line,
};
use pacer_geometry::{PathPoints, Side};
use pacer_kinematics::{Branch, JointPath, PlanarArm};
use pacer_solver::{
    Limits, Problem, SolveError, SolveStatus, Strategy, StrategyKind, ACCEL_EXCESS, MODEL_ERROR,
};

fn smooth(branch: Branch, n: usize) -> JointPath {
    s_path(branch, n)
}

fn rest_to_rest(amax: Option<f64>) -> Limits {
    limits(3, amax, Some(0.0), Some(0.0))
}

#[test]
fn reachability_matches_the_whole_trajectory_lp_and_holds_every_limit() {
    for branch in Branch::BOTH {
        let path = smooth(branch, 1000);
        for amax in [1.0, 5.0] {
            let problem = Problem::new(&path, &rest_to_rest(Some(amax))).unwrap();
            let reach = StrategyKind::Reachability.build().solve(&problem).unwrap();
            let lp = StrategyKind::LpWhole.build().solve(&problem).unwrap();
            assert_eq!(reach.status, SolveStatus::Exact);
            assert_eq!(lp.status, SolveStatus::Solved);
            let gap = (reach.duration - lp.duration).abs() / lp.duration;
            assert!(
                gap < 5e-3,
                "{branch:?} amax {amax}: {} vs {}",
                reach.duration,
                lp.duration
            );
            for p in [&reach, &lp] {
                assert!(
                    p.check.worst() <= 1.0 + 1e-3,
                    "{branch:?} {amax} {}: {:?}",
                    p.strategy,
                    p.check
                );
                assert_eq!(p.lambda_dot[0], 0.0);
                assert_eq!(p.lambda_dot[p.lambda_dot.len() - 1], 0.0);
            }
        }
    }
}

#[test]
fn large_accelerations_approach_the_velocity_only_duration() {
    let path = smooth(Branch::ElbowUp, 1000);
    let velocity_only = Problem::new(&path, &rest_to_rest(None)).unwrap();
    let base = StrategyKind::Reachability
        .build()
        .solve(&velocity_only)
        .unwrap()
        .duration;
    let mut last = f64::INFINITY;
    for amax in [1.0, 5.0, 50.0, 1000.0] {
        let problem = Problem::new(&path, &rest_to_rest(Some(amax))).unwrap();
        let d = StrategyKind::Reachability
            .build()
            .solve(&problem)
            .unwrap()
            .duration;
        assert!(
            d <= last + 1e-9 && d >= base - 1e-9,
            "amax {amax}: {d} (base {base})"
        );
        last = d;
    }
    assert!((last - base) / base < 2e-3, "{last} vs {base}");
}

#[test]
fn velocity_only_reachability_is_the_lp_on_the_course_samples() {
    let path = JointPath::discrete(
        &PlanarArm::course_arm(),
        &s_letter(),
        None,
        Side::Right,
        Branch::ElbowUp,
    )
    .unwrap();
    let problem = Problem::new(&path, &Limits::uniform(3, 1.0).unwrap()).unwrap();
    let reach = StrategyKind::Reachability.build().solve(&problem).unwrap();
    let lp = StrategyKind::LpWhole.build().solve(&problem).unwrap();
    for (a, b) in reach.lambda_dot.iter().zip(&lp.lambda_dot) {
        assert!((a - b).abs() < 1e-6 * b, "{a} vs {b}");
    }
}

/// On the course samples with ā = 1 some acceleration rows couple b_k and b_{k+1} with the
/// same sign (|q″|·2Δλ > |q′| where the S turns): the greedy forward pass is then feasible but
/// slower than the optimum of the same rows (about 6.6 % here), and its profile says so, as
/// lp-whole's largest Σ b_k does. With velocity limits alone every row they meet is a cap,
/// and neither carries such a note.
#[test]
fn reachability_on_a_coarse_grid_is_feasible_and_notes_where_it_may_lose_time() {
    let note = "not guaranteed time-optimal";
    let noted = |p: &pacer_solver::Profile| p.notes.iter().any(|n| n.contains(note));
    for branch in Branch::BOTH {
        let path = JointPath::discrete(
            &PlanarArm::course_arm(),
            &s_letter(),
            None,
            Side::Right,
            branch,
        )
        .unwrap();
        let problem = Problem::new(&path, &rest_to_rest(Some(1.0))).unwrap();
        let reach = StrategyKind::Reachability.build().solve(&problem).unwrap();
        let socp = StrategyKind::SocpMinTime.build().solve(&problem).unwrap();
        assert!(
            socp.duration <= reach.duration * (1.0 + 1e-7),
            "{branch:?}: {} vs {}",
            socp.duration,
            reach.duration
        );
        assert!(
            reach.check.worst() <= 1.0 + 1e-3,
            "{branch:?}: {:?}",
            reach.check
        );
        assert!(noted(&reach), "{branch:?}: {:?}", reach.notes);
        let whole = StrategyKind::LpWhole.build().solve(&problem).unwrap();
        assert!(noted(&whole), "{branch:?}: {:?}", whole.notes);
        assert!(socp.duration <= whole.duration * (1.0 + 1e-7), "{branch:?}");
        let velocity_only = Problem::new(&path, &Limits::uniform(3, 1.0).unwrap()).unwrap();
        for kind in [StrategyKind::Reachability, StrategyKind::LpWhole] {
            let p = kind.build().solve(&velocity_only).unwrap();
            assert!(!noted(&p), "{branch:?} {kind:?}: {:?}", p.notes);
        }
    }
}

/// Two samples, both held at rest: the profile can never leave the first, and every executable
/// strategy says so with the same outcome.
#[test]
fn rest_at_both_ends_of_one_interval_stalls_for_every_strategy() {
    let path = smooth(Branch::ElbowUp, 2);
    let problem = Problem::new(&path, &rest_to_rest(Some(1.0))).unwrap();
    for kind in StrategyKind::ALL {
        let strategy = kind.build();
        if !strategy.executable() {
            continue;
        }
        match strategy.solve(&problem) {
            Err(SolveError::Stalls { index: 0, lambda }) => assert_eq!(lambda, 0.0),
            other => panic!("{}: {other:?}", strategy.name()),
        }
    }
}

#[test]
fn unreachable_boundary_speeds_are_outcomes_with_a_place() {
    let path = smooth(Branch::ElbowUp, 300);
    let fast_end = Limits::new(vec![1.0; 3], Some(0.0), Some(5.0))
        .unwrap()
        .with_amax(vec![2.0; 3])
        .unwrap();
    let problem = Problem::new(&path, &fast_end).unwrap();
    match StrategyKind::Reachability.build().solve(&problem) {
        Err(SolveError::Infeasible { index, lambda, .. }) => {
            assert_eq!(index, 299);
            assert!((lambda - path.span().end).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    let fast_start = Limits::new(vec![1.0; 3], Some(3.0), None).unwrap();
    let problem = Problem::new(&path, &fast_start).unwrap();
    for kind in StrategyKind::ALL {
        match kind.build().solve(&problem) {
            Err(SolveError::Infeasible { index: 0, .. }) => {}
            other => panic!("{kind:?}: {other:?}"),
        }
    }
}

/// An end speed within the velocity bound at the end but out of reach under ā: every
/// executable strategy reports the sample from which the end can no longer be reached, the
/// same one (the Clarabel ones take it from the exact passes once Clarabel finds the problem
/// infeasible, rather than a guess at the start or the end).
#[test]
fn an_unreachable_end_speed_is_located_alike_by_every_strategy() {
    let path = smooth(Branch::ElbowUp, 300);
    let slow = Limits::new(vec![1.0; 3], Some(0.0), None)
        .unwrap()
        .with_amax(vec![1e-3; 3])
        .unwrap();
    let bound = Problem::new(&path, &slow).unwrap().bound(299);
    let limits = Limits::new(vec![1.0; 3], Some(0.0), Some(0.5 * bound))
        .unwrap()
        .with_amax(vec![1e-3; 3])
        .unwrap();
    let problem = Problem::new(&path, &limits).unwrap();
    let at = match StrategyKind::Reachability.build().solve(&problem) {
        Err(SolveError::Infeasible { index, lambda, .. }) => (index, lambda),
        other => panic!("{other:?}"),
    };
    assert!(at.0 > 0 && at.0 < 299, "{at:?}");
    for kind in StrategyKind::ALL {
        let strategy = kind.build();
        if !strategy.executable() {
            continue;
        }
        match strategy.solve(&problem) {
            Err(SolveError::Infeasible { index, lambda, .. }) => {
                assert_eq!((index, lambda), at, "{}", strategy.name())
            }
            other => panic!("{}: {other:?}", strategy.name()),
        }
    }
}

#[test]
fn every_strategy_reports_its_name_and_executability() {
    for kind in StrategyKind::ALL {
        let s: Box<dyn Strategy> = kind.build();
        assert_eq!(s.name(), kind.name());
        assert_eq!(kind.name().parse::<StrategyKind>().unwrap(), kind);
        let executable = !matches!(kind, StrategyKind::Ratio | StrategyKind::LpPerSample);
        assert_eq!(s.executable(), executable);
    }
    assert!("fastest".parse::<StrategyKind>().is_err());
}

/// An independent estimate of the continuous minimum time, from below: the collocation
/// scheme of TOPP-RA (each limit only at the samples, on (b_k, λ̈_k) with the forward
/// difference λ̈_k = (b_{k+1} − b_k)/(2Δλ_k)), solved by its two passes in closed form on a fine
/// grid. It uses neither the rows of [`Problem`] nor any of the strategies. Limits are v̄ and
/// ā on every joint, rest to rest.
fn collocation_duration(path: &JointPath, vmax: f64, amax: f64) -> f64 {
    /// c + m·b as (c, m).
    type Affine = (f64, f64);
    let states = path.states();
    let n = states.len();
    // At each sample, per joint, x = db/dλ = 2λ̈ lies in [lo, hi], each affine in b; and b is
    // at most `top` (the velocity limit, and lo ≤ hi).
    let mut bounds: Vec<Vec<(Affine, Affine)>> = Vec::with_capacity(n);
    let mut top = vec![f64::INFINITY; n];
    for (k, st) in states.iter().enumerate() {
        let mut rows = Vec::new();
        for i in 0..path.joints() {
            let (d, dd) = (st.dq[i], st.d2q[i]);
            if d == 0.0 {
                if dd != 0.0 {
                    top[k] = top[k].min(amax / dd.abs());
                }
                continue;
            }
            top[k] = top[k].min(vmax * vmax / (d * d));
            // |q′ x/2 + q″ b| ≤ ā ⇔ x between 2(−ā − q″b)/q′ and 2(ā − q″b)/q′.
            let (up, down) = (
                (2.0 * amax / d, -2.0 * dd / d),
                (-2.0 * amax / d, -2.0 * dd / d),
            );
            rows.push(if d > 0.0 { (down, up) } else { (up, down) });
        }
        for &(lo, _) in &rows {
            for &(_, hi) in &rows {
                // lo_i(b) ≤ hi_j(b): both hold at b = 0.
                if lo.1 > hi.1 {
                    top[k] = top[k].min((hi.0 - lo.0) / (lo.1 - hi.1));
                }
            }
        }
        bounds.push(rows);
    }
    // Backward: the largest b_k from which some x in range reaches at most b_{k+1}.
    let mut controllable = vec![0.0; n];
    for k in (0..n - 1).rev() {
        let h = states[k + 1].lambda - states[k].lambda;
        let mut b = top[k];
        for &(lo, _) in &bounds[k] {
            let slope = 1.0 + h * lo.1;
            if slope > 0.0 {
                b = b.min((controllable[k + 1] - h * lo.0) / slope);
            }
        }
        controllable[k] = b.max(0.0);
    }
    // Forward: the largest x in range, held to the controllable sets.
    let (mut b, mut time) = (0.0_f64, 0.0);
    for k in 0..n - 1 {
        let h = states[k + 1].lambda - states[k].lambda;
        let x = bounds[k]
            .iter()
            .map(|&(_, hi)| hi.0 + hi.1 * b)
            .fold(f64::INFINITY, f64::min);
        let next = controllable[k + 1].min(b + h * x).max(0.0);
        time += 2.0 * h / (b.sqrt() + next.sqrt());
        b = next;
    }
    time
}

/// The convergence test: as N grows, the durations fall toward the continuous
/// optimum, every profile holds the limits between the samples, and they stay above the
/// collocation estimate on a fine grid (which breaks the limits between its samples, so it
/// approaches the optimum from below). Before the knots were samples, the durations levelled
/// off 1.2 % above it (14.83 s at N = 30 000, against 14.652 s), held back at the knots.
#[test]
fn durations_converge_to_the_continuous_optimum_from_the_feasible_side() {
    let limits = rest_to_rest(Some(1.0));
    let reference = collocation_duration(&smooth(Branch::ElbowUp, 100_000), 1.0, 1.0);
    let mut last_gap = f64::INFINITY;
    for n in [1000, 3000, 10000, 30000] {
        let path = smooth(Branch::ElbowUp, n);
        let problem = Problem::new(&path, &limits).unwrap();
        let p = StrategyKind::Reachability.build().solve(&problem).unwrap();
        assert!(p.check.worst() <= 1.0 + 1e-3, "N = {n}: {:?}", p.check);
        let gap = p.duration - reference;
        assert!(
            gap > 0.0,
            "N = {n}: {} below the estimate {reference}",
            p.duration
        );
        // Refining by about 3× shrinks the gap about 3× (2.9, 3.0 and 2.5 here: the
        // estimate's own error, about 1e-3 s, shows at the end).
        assert!(gap < last_gap / 2.0, "N = {n}: gap {gap} after {last_gap}");
        last_gap = gap;
    }
    assert!(last_gap < 5e-4 * reference, "gap {last_gap} at N = 30000");
}

/// The agreement test: on both branches and ā ∈ {1, 5} rad/s², rest to rest, the
/// executable strategies (`qp-smooth` at its default time budget, 0.05 %) agree within
/// 0.5 % at N = 1000 and 0.05 % at N = 10000, the SOCP
/// (the optimum of the discretised problem) is the shortest up to solver tolerance and ends
/// `Solved`, and every profile holds the limits when re-checked from the joint path.
#[test]
fn executable_strategies_agree_and_the_socp_is_the_shortest() {
    for (n, within) in [(1000, 5e-3), (10_000, 5e-4)] {
        for branch in Branch::BOTH {
            let path = smooth(branch, n);
            for amax in [1.0, 5.0] {
                let problem = Problem::new(&path, &rest_to_rest(Some(amax))).unwrap();
                let socp = StrategyKind::SocpMinTime.build().solve(&problem).unwrap();
                assert_eq!(
                    socp.status,
                    SolveStatus::Solved,
                    "{branch:?} {amax} N = {n}"
                );
                for kind in [
                    StrategyKind::Reachability,
                    StrategyKind::LpWhole,
                    StrategyKind::BarrierMinTime,
                    StrategyKind::QpSmooth,
                ] {
                    let p = kind.build().solve(&problem).unwrap();
                    let case = format!("{branch:?} ā = {amax} N = {n} {}", p.strategy);
                    assert!(
                        socp.duration <= p.duration * (1.0 + 1e-7),
                        "{case}: {} vs {}",
                        socp.duration,
                        p.duration
                    );
                    assert!(p.duration <= socp.duration * (1.0 + within), "{case}");
                    assert!(p.check.worst() <= 1.0 + 1e-3, "{case}: {:?}", p.check);
                }
                assert!(socp.check.worst() <= 1.0 + 1e-3, "{:?}", socp.check);
            }
        }
    }
}

/// On the uniform grid used before the samples moved onto the knots, with a gap tolerance of
/// 1e-9, this case ended `AlmostSolved` with the paper's variables (d_k = t_k/(2Δλ_k), costs
/// 2Δλ_k) and `Solved` in the interval times. On today's grid both forms end `Solved` (33 iterations
/// with the paper's variables at a gap tolerance of 1e-9, 29 in the times at 5e-9), so the test no longer tells the forms apart: it holds the SOCP `Solved` on
/// this case and at the native optimum.
#[test]
fn the_socp_in_interval_times_ends_solved_at_n_3000() {
    let path = smooth(Branch::ElbowDown, 3000);
    let problem = Problem::new(&path, &rest_to_rest(Some(1.0))).unwrap();
    let socp = StrategyKind::SocpMinTime.build().solve(&problem).unwrap();
    assert_eq!(socp.status, SolveStatus::Solved, "{:?}", socp.iterations);
    let barrier = StrategyKind::BarrierMinTime
        .build()
        .solve(&problem)
        .unwrap();
    let gap = (socp.duration - barrier.duration).abs() / barrier.duration;
    assert!(gap < 1e-7, "{} vs {}", socp.duration, barrier.duration);
}

#[test]
fn qp_smooth_trades_time_for_a_gentler_path_acceleration() {
    use pacer_solver::QpSmooth;
    let path = smooth(Branch::ElbowUp, 1000);
    let problem = Problem::new(&path, &rest_to_rest(Some(1.0))).unwrap();
    let fastest = StrategyKind::SocpMinTime.build().solve(&problem).unwrap();
    let roughness = |p: &pacer_solver::Profile| -> f64 {
        let a = &p.lambda_ddot[..p.lambda_ddot.len() - 1];
        a.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum()
    };
    // Weight 0 is the minimum-time problem itself.
    let zero = QpSmooth::new(0.0).unwrap().solve(&problem).unwrap();
    assert!((zero.duration - fastest.duration).abs() < 1e-6 * fastest.duration);
    let mut last = (fastest.duration, roughness(&fastest));
    for weight in [0.01, 1.0] {
        let p = QpSmooth::new(weight).unwrap().solve(&problem).unwrap();
        let now = (p.duration, roughness(&p));
        // At 1e-9 instead of its own tolerances it ended `AlmostSolved` here (W = 0.01).
        assert_eq!(p.status, SolveStatus::Solved, "W = {weight}");
        assert!(
            now.0 > last.0 && now.1 < last.1,
            "W = {weight}: {now:?} after {last:?}"
        );
        assert!(p.check.worst() <= 1.0 + 1e-3, "{:?}", p.check);
        assert!(
            p.notes.iter().any(|n| n.contains("gives up")),
            "{:?}",
            p.notes
        );
        last = now;
    }
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let err = QpSmooth::new(bad).unwrap_err();
        assert!(
            matches!(err, SolveError::BadSmoothWeight { value } if value.to_bits() == bad.to_bits()),
            "{err:?}"
        );
        assert!(!err.to_string().contains("Clarabel"), "{err}");
        let err = QpSmooth::within(bad).unwrap_err();
        assert!(
            matches!(err, SolveError::BadSmoothBudget { value } if value.to_bits() == bad.to_bits()),
            "{err:?}"
        );
    }
}

/// A time budget c sets W = c·T*/S* from the minimum-time profile, and the smooth profile
/// then takes at most (1 + c)·T* (it minimises T + W·S, and T* + W·S* = (1 + c)·T*): on both
/// branches at ā ∈ {1, 5}, for the default budget and two larger ones, the time given up is
/// within the budget and grows with it, and Σ(Δλ̈)² falls.
#[test]
fn qp_smooth_gives_up_at_most_its_time_budget() {
    use pacer_solver::{QpSmooth, SmoothWeight, DEFAULT_TIME_BUDGET};
    assert_eq!(
        QpSmooth::default().weight(),
        SmoothWeight::TimeBudget(DEFAULT_TIME_BUDGET)
    );
    let roughness = |p: &pacer_solver::Profile| -> f64 {
        let a = &p.lambda_ddot[..p.lambda_ddot.len() - 1];
        a.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum()
    };
    for branch in Branch::BOTH {
        let path = smooth(branch, 1000);
        for amax in [1.0, 5.0] {
            let problem = Problem::new(&path, &rest_to_rest(Some(amax))).unwrap();
            let fastest = StrategyKind::SocpMinTime.build().solve(&problem).unwrap();
            let mut last = (0.0, roughness(&fastest));
            for budget in [DEFAULT_TIME_BUDGET, 1e-2, 1e-1] {
                let case = format!("{branch:?} ā = {amax} budget {budget}");
                let p = QpSmooth::within(budget).unwrap().solve(&problem).unwrap();
                let given_up = p.duration / fastest.duration - 1.0;
                let rough = roughness(&p);
                assert_eq!(p.status, SolveStatus::Solved, "{case}");
                assert!(
                    given_up > last.0 && given_up <= budget,
                    "{case}: {given_up}"
                );
                assert!(rough < last.1, "{case}: {rough} after {}", last.1);
                assert!(p.check.worst() <= 1.0 + 1e-3, "{case}: {:?}", p.check);
                let note = format!("from a time budget of {} %", 100.0 * budget);
                assert!(p.notes.iter().any(|n| n.contains(&note)), "{:?}", p.notes);
                last = (given_up, rough);
            }
        }
    }
    // One interval has no change of λ̈ to weigh (S* = 0): the budget's weight would be
    // infinite, so the smoothing QP is the minimum-time problem, and the note says so.
    let path = smooth(Branch::ElbowUp, 2);
    let problem = Problem::new(&path, &limits(3, Some(1.0), Some(0.01), Some(0.01))).unwrap();
    let fastest = StrategyKind::SocpMinTime.build().solve(&problem).unwrap();
    let p = QpSmooth::default().solve(&problem).unwrap();
    assert!(
        (p.duration / fastest.duration - 1.0).abs() < 1e-7,
        "{}",
        p.duration
    );
    assert!(
        p.notes.iter().any(|n| n.contains("nothing to smooth")),
        "{:?}",
        p.notes
    );
}

/// Regressions (issue 3), both on coarse grids, where every row was met and ā still passed
/// between the samples:
/// - q′ and q″ bend inside the pieces between the cuts, and rows at the cuts alone let the
///   acceleration pass ā by up to 0.15 % (N = 400, ā = 1, near the S's top hairpin). The rows
///   inside bending pieces hold it.
/// - On very coarse grids the pieces are long enough that the cubic Hermite model of q′ those
///   rows come from was itself off: 0.17 % (N = 100, elbow-up, `socp-min-time`) and 0.30 %
///   (N = 50, elbow-down, `reachability`). Pieces where the model's estimated error could
///   pass `MODEL_ERROR` are now cut at exact joint states.
#[test]
fn coarse_grids_hold_every_limit_between_the_samples() {
    for n in [50, 100, 200, 400, 700] {
        for branch in Branch::BOTH {
            let path = smooth(branch, n);
            for amax in [1.0, 5.0] {
                let problem = Problem::new(&path, &rest_to_rest(Some(amax))).unwrap();
                for kind in [
                    StrategyKind::Reachability,
                    StrategyKind::LpWhole,
                    StrategyKind::SocpMinTime,
                ] {
                    let p = kind.build().solve(&problem).unwrap();
                    let worst = p.check.worst();
                    assert!(
                        worst <= 1.0 + 1e-3,
                        "N = {n} {branch:?} amax {amax} {kind:?}: {:?}",
                        p.check
                    );
                }
            }
        }
    }
}

/// A sine of 2.5 waves drawn through 11 points, on 15 to 30 samples: the joints swing on a
/// scale finer than the grid (q″ up to about 5 000 rad/m²), and the cubic Hermite model of q′
/// is off by more than q′ itself on some pieces. With at most 16 exact sub-pieces per piece
/// (until 2026-12-21) the files of `socp-min-time` failed the validator at N = 15 to 30 (ā
/// broken by 1.2 % at N = 20), and `reachability`'s own re-check found 1.0017 × ā at N = 30;
/// the estimate asks for more, and a piece now takes up to 128.
#[test]
fn a_path_that_swings_faster_than_the_grid_is_cut_finely_enough() {
    let limits = Limits::new(vec![4.014, 2.655, 2.187], Some(0.287), Some(0.0))
        .and_then(|l| l.with_amax(vec![7.124, 4.731, 4.57]))
        .unwrap();
    for n in [15, 20, 30] {
        let path = generated_path(
            "sine:0.826,0.695,0.770,0.177,0.314,11",
            &[1.51, 1.572, 0.579],
            n,
        );
        let problem = Problem::new(&path, &limits).unwrap();
        for kind in [
            StrategyKind::Reachability,
            StrategyKind::SocpMinTime,
            StrategyKind::BarrierMinTime,
        ] {
            let p = kind.build().solve(&problem).unwrap();
            assert!(
                p.check.worst() <= 1.0 + 1e-3,
                "N = {n} {kind:?}: {:?}",
                p.check
            );
        }
    }
}

#[test]
fn reachability_stays_in_its_controllable_sets_on_a_very_fine_grid() {
    // At N = 100 000 some stages are slivers: the largest b_k is a vertex where two rows meet
    // at a tiny angle, and a second LP at that x (the forward pass's) found it empty by
    // rounding ("the forward pass left the controllable sets"). The forward pass now steps to
    // the b_{k+1} at which the backward pass reached the vertex.
    let path = smooth(Branch::ElbowUp, 100_000);
    let problem = Problem::new(&path, &rest_to_rest(Some(1.0))).unwrap();
    let raw = StrategyKind::Reachability.build().speeds(&problem).unwrap();
    let b: Vec<f64> = raw.lambda_dot.iter().map(|v| v * v).collect();
    let mut worst: f64 = 0.0;
    for k in 0..problem.len() - 1 {
        assert!(b[k] <= problem.cap(k) * (1.0 + 1e-9), "cap at sample {k}");
        for row in problem.rows(k) {
            worst = worst.max((row.start * b[k] + row.end * b[k + 1]).abs());
        }
    }
    assert!(worst <= 1.0 + 1e-6, "worst row {worst}");
    let lambda = problem.lambda();
    let duration: f64 = (0..problem.len() - 1)
        .map(|k| 2.0 * (lambda[k + 1] - lambda[k]) / (raw.lambda_dot[k] + raw.lambda_dot[k + 1]))
        .sum();
    // Converging from above: below the 14.6554 s of N = 30 000, and above the continuous
    // optimum (about 14.652 s; see durations_converge_to_the_continuous_optimum_from_the_feasible_side).
    assert!(duration > 14.651 && duration < 14.6554, "{duration}");
}

/// Small acceleration limits, where b lies far below the velocity caps:
/// - `reachability`'s tolerances on b scale with each stage's rows: with a fixed absolute slack
///   of 1e-9 it broke ā by 14 % on the S path with ā = 1e-5 rad/s² at N = 3000 (rows about
///   1e-8 wide in b) and by 7.7 times with ā = 1e-8, and came out shorter than the optimum;
/// - `barrier-min-time`'s profile is held to every row: at ā = 1e-8 one that the choice of the
///   rows shaping each interval had left out was broken by 0.09 %.
///
/// Both are held within what the rows allow between the cuts: [`ACCEL_EXCESS`] for the bend
/// of q̈ between two rows and [`MODEL_ERROR`] for the model of q′ they are built from (the
/// worst is 1.5e-4, at ā = 1e-5).
#[test]
fn small_acceleration_limits_are_held() {
    let path = smooth(Branch::ElbowUp, 3000);
    for amax in [1e-5, 1e-8] {
        let problem = Problem::new(&path, &rest_to_rest(Some(amax))).unwrap();
        let reach = StrategyKind::Reachability.build().solve(&problem).unwrap();
        let barrier = StrategyKind::BarrierMinTime
            .build()
            .solve(&problem)
            .unwrap();
        for p in [&reach, &barrier] {
            let case = format!("ā = {amax} {}", p.strategy);
            let allowed = 1.0 + ACCEL_EXCESS + MODEL_ERROR;
            assert!(p.check.worst() <= allowed, "{case}: {:?}", p.check);
        }
        let socp = StrategyKind::SocpMinTime.build().solve(&problem).unwrap();
        // Clarabel's own accuracy at these scales is about 1e-6 of the duration.
        let gap = reach.duration / socp.duration - 1.0;
        assert!((-1e-5..1e-4).contains(&gap), "ā = {amax}: {gap}");
        assert!(
            barrier.duration <= reach.duration * (1.0 + 1e-9),
            "ā = {amax}"
        );
    }
}

/// The note that a solver's profile had to be held to the rows reports real changes, not the
/// given boundary speeds: rest to rest, the solver leaves λ̇_0 near 1e-6 m/s (the square root
/// of a b_0 within its tolerance of 0), which came back as 0 and counted as a change of 100 %.
#[test]
fn holding_a_solver_profile_to_the_rows_does_not_count_the_given_end_speeds() {
    let path = smooth(Branch::ElbowUp, 300);
    let problem = Problem::new(&path, &rest_to_rest(Some(1.0))).unwrap();
    for kind in [StrategyKind::LpWhole, StrategyKind::SocpMinTime] {
        let p = kind.build().solve(&problem).unwrap();
        assert_eq!((p.lambda_dot[0], *p.lambda_dot.last().unwrap()), (0.0, 0.0));
        assert!(
            !p.notes.iter().any(|n| n.contains("held to them")),
            "{}: {:?}",
            p.strategy,
            p.notes
        );
    }
}

/// A file in the system's temporary directory that is removed when dropped.
struct TempFile(std::path::PathBuf);

impl TempFile {
    fn new(name: &str) -> Self {
        Self(std::env::temp_dir().join(format!("pacer-{}-{name}.json", std::process::id())))
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// The problem a Clarabel-backed strategy writes is the one it solved: pacer's replay and
/// Clarabel's own reader take the file to the same status in the same iterations, and the
/// SOCP's objective (Σ t_k, in seconds where the time at the feasible top speeds is between 1
/// and 1000 s, as here) is the profile's duration.
#[test]
fn a_saved_solver_problem_replays_to_the_same_solve() {
    use clarabel::solver::{DefaultSolver, IPSolver, SolverJSONReadWrite};
    use pacer_solver::replay::{replay, Overrides};
    use pacer_solver::{ClarabelSettings, LpWhole, QpSmooth, SocpMinTime};

    let path = smooth(Branch::ElbowUp, 300);
    let problem = Problem::new(&path, &rest_to_rest(Some(1.0))).unwrap();
    let settings = |file: &TempFile, defaults: ClarabelSettings| ClarabelSettings {
        save_problem: Some(file.0.clone()),
        ..defaults
    };
    // The strategy's profile, and the replay of the problem it saved to `file`.
    let solve_and_replay = |strategy: &dyn Strategy, file: &TempFile| {
        let profile = strategy.solve(&problem).unwrap();
        (profile, replay(&file.0, &Overrides::default()).unwrap())
    };
    let file = TempFile::new("socp");
    let socp = SocpMinTime {
        settings: settings(&file, ClarabelSettings::default()),
    };
    let (socp, again) = solve_and_replay(&socp, &file);
    assert_eq!(again.status, "Solved");
    assert_eq!(Some(u64::from(again.iterations)), socp.iterations);
    assert!(
        (again.objective - socp.duration).abs() <= 1e-6 * socp.duration,
        "objective {} against duration {}",
        again.objective,
        socp.duration
    );
    let mut clarabel =
        DefaultSolver::<f64>::load_from_file(&mut std::fs::File::open(&file.0).unwrap(), None)
            .unwrap();
    clarabel.solve();
    assert_eq!(clarabel.solution.iterations, again.iterations);
    assert_eq!(clarabel.solution.x, again.x);

    let file = TempFile::new("lp");
    let lp = LpWhole {
        settings: settings(&file, ClarabelSettings::default()),
    };
    let (lp, again) = solve_and_replay(&lp, &file);
    assert_eq!(Some(u64::from(again.iterations)), lp.iterations);
    assert_eq!(
        (again.status.as_str(), again.variables),
        ("Solved", problem.len())
    );

    // qp-smooth writes its smoothing QP, not the minimum-time reference it also solves.
    let file = TempFile::new("qp");
    let mut qp = QpSmooth::default();
    qp.settings = settings(&file, qp.settings);
    let (smoothed, again) = solve_and_replay(&qp, &file);
    let total = smoothed.iterations.unwrap();
    assert!(
        again.iterations > 0 && u64::from(again.iterations) < total,
        "{} of {total}",
        again.iterations
    );
    // The same file with a tighter iteration limit ends otherwise, as Clarabel says.
    let short = Overrides {
        max_iter: Some(3),
        ..Overrides::default()
    };
    assert_eq!(replay(&file.0, &short).unwrap().status, "MaxIterations");
}

#[test]
fn lp_per_sample_saves_no_solver_problem() {
    let path = smooth(Branch::ElbowUp, 50);
    let problem = Problem::new(&path, &rest_to_rest(None)).unwrap();
    let file = TempFile::new("per-sample");
    let strategy = pacer_solver::LpPerSample {
        settings: pacer_solver::ClarabelSettings {
            save_problem: Some(file.0.clone()),
            ..Default::default()
        },
    };
    assert_eq!(
        strategy.speeds(&problem).unwrap_err(),
        SolveError::NoSolverProblem {
            strategy: "lp-per-sample"
        }
    );
    assert!(!file.0.exists());
}

/// Velocity limits that do not bind pose the same problem, at the same cost. Inside each
/// interval the set-up bounds b by the acceleration rows at its ends as well as by the
/// velocity caps. With the caps alone, which grow as v̄², a loose v̄ made the checks inside the
/// pieces cut nearly every one into rows it did not need: on this path at ā = 1 rad/s² and
/// N = 1000, 30 319 rows at v̄ = 10 rad/s and 843 193 at 1e4 (the durations drifting by 1e-6
/// with them), where `qp-smooth` then ended `MaxIterations` and `socp-min-time`
/// `AlmostSolved`. And the rows that shape each interval are picked in a box bounded by the
/// same rows: in the box of the caps alone, 1e8 above the profile, `barrier-min-time` broke a
/// row left out by 3.8e-6.
#[test]
fn loose_velocity_limits_pose_the_same_problem() {
    let path = smooth(Branch::ElbowUp, 1000);
    let pose = |vmax: f64| {
        let limits = Limits::new(vec![vmax; 3], Some(0.0), Some(0.0))
            .and_then(|l| l.with_amax(vec![1.0; 3]))
            .unwrap();
        Problem::new(&path, &limits).unwrap()
    };
    let loose = pose(10.0);
    let reach = StrategyKind::Reachability.build().solve(&loose).unwrap();
    for vmax in [100.0, 1e4] {
        let problem = pose(vmax);
        assert_eq!(problem.row_count(), loose.row_count(), "v̄ = {vmax}");
        let same = StrategyKind::Reachability.build().solve(&problem).unwrap();
        assert!(
            (same.duration / reach.duration - 1.0).abs() < 1e-12,
            "v̄ = {vmax}: {} against {}",
            same.duration,
            reach.duration
        );
    }
    let problem = pose(1e4);
    for kind in [
        StrategyKind::SocpMinTime,
        StrategyKind::QpSmooth,
        StrategyKind::BarrierMinTime,
    ] {
        let p = kind.build().solve(&problem).unwrap();
        assert_eq!(p.status, SolveStatus::Solved, "{}", p.strategy);
        assert!(
            p.duration >= reach.duration * (1.0 - 5e-3),
            "{}",
            p.strategy
        );
        let allowed = 1.0 + ACCEL_EXCESS + MODEL_ERROR;
        assert!(p.check.worst() <= allowed, "{}: {:?}", p.strategy, p.check);
        if kind == StrategyKind::BarrierMinTime {
            assert!(
                p.notes.iter().all(|n| !n.contains("held to them")),
                "{:?}",
                p.notes
            );
        }
    }
}

#[test]
fn a_near_cusp_of_the_curve_is_posed_and_solved_within_the_limits() {
    // `data/near_cusp_sine.json` on a small arm (a fuzz case). Until 2026-12-22 each point's
    // arc length inside the near-cusp piece came from its own share of Gauss–Legendre panels,
    // so λ was off by amounts that changed from point to point (up to 1.8e-9 m): q(λ) was not
    // smooth at that scale, the model check never found a model that held, and posing ended
    // in `SolveError::Unresolved` after 16 384 exact states and 8 s.
    let path = traced_points(
        &near_cusp_sine(),
        &[0.38, 0.38, 0.085_294_117_647_058_83],
        162,
        Side::Right,
        Branch::ElbowDown,
    );
    let limits = Limits::new(
        vec![0.017_190_722, 0.010_054_608, 0.017_190_722],
        Some(0.0),
        Some(0.0),
    )
    .unwrap()
    .with_amax(vec![0.001_915_812_2; 3])
    .unwrap();
    let problem = Problem::new(&path, &limits).unwrap();
    let greedy = StrategyKind::Reachability.build().solve(&problem).unwrap();
    let barrier = StrategyKind::BarrierMinTime
        .build()
        .solve(&problem)
        .unwrap();
    for p in [&greedy, &barrier] {
        assert!(
            p.check.worst() <= 1.0 + 1e-3,
            "{}: {:?}",
            p.strategy,
            p.check
        );
    }
    assert!(barrier.duration <= greedy.duration * (1.0 + 1e-9));
}

/// `points` traced elbow-down on `n` samples by the arm of two fuzz cases (links 1.35333,
/// 1.35333, 0.514706 m), the tool on the right-hand normal.
fn slow_arm_path(points: &PathPoints, n: usize) -> JointPath {
    traced_points(
        points,
        &[
            1.353_333_333_333_333_3,
            1.353_333_333_333_333_3,
            0.514_705_882_352_941_2,
        ],
        n,
        Side::Right,
        Branch::ElbowDown,
    )
}

/// Those fuzz cases' limits: ±0.01 rad/s and ±0.001 rad/s² on each joint, rest to rest.
fn slow_limits() -> Limits {
    Limits::new(vec![0.01; 3], Some(0.0), Some(0.0))
        .unwrap()
        .with_amax(vec![0.001; 3])
        .unwrap()
}

#[test]
fn a_model_off_at_its_quarter_points_is_cut_where_it_holds_at_its_midpoint() {
    // `data/wiggle_between_knots.json` (a fuzz case): on the interval between two knots the
    // model of q′ held at its midpoint (1e-3 rad/m off) and was off by 0.31 rad/m at the
    // quarter points, so the model check, comparing q′ alone at the midpoint, kept it; its
    // rows let `reachability` break ā by 0.44 % at N = 40 and 61. Its q″ is 0.55 % off at the
    // midpoint, which the check now compares too.
    let path_for = |n| slow_arm_path(&wiggle_between_knots(), n);
    let limits = slow_limits();
    for n in [40, 61] {
        let path = path_for(n);
        let problem = Problem::new(&path, &limits).unwrap();
        for kind in [StrategyKind::Reachability, StrategyKind::BarrierMinTime] {
            let p = kind.build().solve(&problem).unwrap();
            assert!(
                p.check.worst() <= 1.0 + ACCEL_EXCESS + MODEL_ERROR,
                "N = {n}, {}: {:?}",
                p.strategy,
                p.check
            );
        }
    }
}

#[test]
fn where_every_q_prime_changes_sign_inside_an_interval_coarse_grids_stay_near_the_optimum() {
    // `data/zero_crossing_line.json` (a fuzz case): at N = 121 every q′ changes sign inside
    // one interval. W = min v̄²/q′² is unbounded there and steep beside it, and its velocity
    // rows held b at 1e-4 of W: the optimum came out 885 s at N = 121 and 618 s at N = 241,
    // against 191 s at N = 481. Now 202 s and 193 s.
    let limits = slow_limits();
    let solve = |n| {
        let path = slow_arm_path(&zero_crossing_line(), n);
        let problem = Problem::new(&path, &limits).unwrap();
        let p = StrategyKind::BarrierMinTime
            .build()
            .solve(&problem)
            .unwrap();
        assert!(
            p.check.worst() <= 1.0 + ACCEL_EXCESS + MODEL_ERROR,
            "N = {n}: {:?}",
            p.check
        );
        p.duration
    };
    let fine = solve(481);
    for n in [121, 241] {
        let coarse = solve(n);
        assert!(
            coarse >= fine * (1.0 - 1e-3) && coarse <= 1.1 * fine,
            "N = {n}: {coarse} s against {fine} s at N = 481"
        );
    }
}
