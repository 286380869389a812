//! The velocity-only strategies on the shipped S-letter path, against each other and against
//! closed forms.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::{assert_same_speeds, s_letter};
use pacer_geometry::{Side, SmoothPath};
use pacer_kinematics::{Branch, JointPath, PlanarArm};
use pacer_solver::{Limits, Problem, SolveError, SolveStatus, StrategyKind};

fn paths(branch: Branch) -> Vec<JointPath> {
    let arm = PlanarArm::course_arm();
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = curve.course_span();
    vec![
        JointPath::discrete(&arm, &s_letter(), None, Side::Right, branch).unwrap(),
        JointPath::smooth(&arm, curve, span, 400, Side::Right, branch).unwrap(),
    ]
}

fn limits() -> Limits {
    Limits::uniform(3, 1.0).unwrap()
}

#[test]
fn lp_per_sample_equals_the_ratio_bound_at_every_sample() {
    for branch in Branch::BOTH {
        for path in paths(branch) {
            let problem = Problem::new(&path, &limits()).unwrap();
            let ratio = StrategyKind::Ratio.build().solve(&problem).unwrap();
            let lp = StrategyKind::LpPerSample.build().solve(&problem).unwrap();
            assert_eq!(lp.status, SolveStatus::Solved);
            let what = format!("{branch:?}, ratio against lp-per-sample");
            assert_same_speeds(&ratio.lambda_dot, &lp.lambda_dot, 1e-6, &what);
        }
    }
}

#[test]
fn ratio_is_the_closed_form_bound_with_its_active_joint() {
    for path in paths(Branch::ElbowUp) {
        let problem = Problem::new(&path, &limits()).unwrap();
        let ratio = StrategyKind::Ratio.build().solve(&problem).unwrap();
        for (k, s) in path.states().iter().enumerate() {
            let bound = (0..3)
                .map(|i| 1.0 / s.dq[i].abs())
                .fold(f64::INFINITY, f64::min);
            assert!((ratio.lambda_dot[k] - bound).abs() <= 1e-14 * bound);
            let i = problem.active_joints()[k];
            assert!((1.0 / s.dq[i].abs() - bound).abs() <= 1e-14 * bound);
        }
        // At the samples the bound is exactly at the limit; between them it is not held.
        assert!((ratio.check.at_samples - 1.0).abs() < 1e-12);
    }
}

#[test]
fn pointwise_bound_breaks_the_limits_between_course_samples() {
    let path = &paths(Branch::ElbowUp)[0];
    let problem = Problem::new(path, &limits()).unwrap();
    let ratio = StrategyKind::Ratio.build().solve(&problem).unwrap();
    assert!(ratio.check.between_samples > 1.1, "{:?}", ratio.check);
}

#[test]
fn lp_whole_respects_whole_intervals_and_is_slower_than_the_bound() {
    for branch in Branch::BOTH {
        for path in paths(branch) {
            let problem = Problem::new(&path, &limits()).unwrap();
            let ratio = StrategyKind::Ratio.build().solve(&problem).unwrap();
            let whole = StrategyKind::LpWhole.build().solve(&problem).unwrap();
            assert_eq!(whole.status, SolveStatus::Solved);
            assert!(whole.duration >= ratio.duration);
            assert!(
                whole.check.between_samples <= 1.0 + 1e-3,
                "{:?}",
                whole.check
            );
            for (a, b) in whole.lambda_dot.iter().zip(&ratio.lambda_dot) {
                assert!(*a <= b * (1.0 + 1e-7));
            }
        }
    }
}

#[test]
fn lp_whole_on_the_course_samples_has_the_closed_form_solution() {
    // With q′ constant per interval, interval k asks b_k ≤ U_k and b_{k+1} ≤ U_k, U_k = 1/c_k:
    // the LP's optimum is b_k = min(U_{k−1}, U_k).
    let path = &paths(Branch::ElbowDown)[0];
    let problem = Problem::new(path, &limits()).unwrap();
    let whole = StrategyKind::LpWhole.build().solve(&problem).unwrap();
    let u: Vec<f64> = (0..problem.len()).map(|k| problem.bound(k)).collect();
    let n = u.len();
    for k in 0..n {
        let expected = match k {
            0 => u[0],
            _ if k == n - 1 => u[n - 2].min(u[n - 1]),
            _ => u[k - 1].min(u[k]),
        };
        assert!(
            (whole.lambda_dot[k] - expected).abs() < 1e-6 * expected,
            "sample {k}"
        );
    }
}

#[test]
fn boundary_speeds_are_held_or_reported_infeasible() {
    let path = &paths(Branch::ElbowUp)[1];
    let rest = Limits::new(vec![1.0; 3], Some(0.0), Some(0.0)).unwrap();
    let problem = Problem::new(path, &rest).unwrap();
    for kind in StrategyKind::ALL {
        let p = kind.build().solve(&problem).unwrap();
        assert_eq!(p.lambda_dot[0], 0.0, "{kind:?}");
        assert_eq!(p.lambda_dot[p.lambda_dot.len() - 1], 0.0, "{kind:?}");
        assert!(p.duration.is_finite());
    }
    let fast = Limits::new(vec![1.0; 3], Some(50.0), None).unwrap();
    let problem = Problem::new(path, &fast).unwrap();
    for kind in StrategyKind::ALL {
        match kind.build().solve(&problem) {
            Err(SolveError::Infeasible { index: 0, .. }) => {}
            other => panic!("{kind:?}: {other:?}"),
        }
    }
}

#[test]
fn duration_is_the_sum_of_interval_times() {
    let path = &paths(Branch::ElbowUp)[0];
    let problem = Problem::new(path, &limits()).unwrap();
    let p = StrategyKind::LpWhole.build().solve(&problem).unwrap();
    let mut t = 0.0;
    for k in 0..p.lambda.len() - 1 {
        t += 2.0 * (p.lambda[k + 1] - p.lambda[k]) / (p.lambda_dot[k] + p.lambda_dot[k + 1]);
        let a = (p.lambda_dot[k + 1].powi(2) - p.lambda_dot[k].powi(2))
            / (2.0 * (p.lambda[k + 1] - p.lambda[k]));
        assert!((p.lambda_ddot[k] - a).abs() < 1e-12);
    }
    assert!((t - p.duration).abs() < 1e-12);
}

#[test]
fn bad_limits_are_typed_errors() {
    assert_eq!(
        Limits::uniform(3, -1.0),
        Err(SolveError::BadLimit {
            joint: 0,
            value: -1.0,
            which: "velocity",
            need: pacer_solver::LIMIT_VALUES,
        })
    );
    assert!(Limits::new(vec![1.0, f64::NAN, 1.0], None, None).is_err());
    assert!(Limits::new(vec![1.0; 3], Some(-1.0), None).is_err());
    let limits = Limits::uniform(3, 1.0).unwrap();
    assert!(matches!(
        limits.clone().with_amax(vec![1.0, -1.0, 1.0]),
        Err(SolveError::BadLimit {
            joint: 1,
            which: "acceleration",
            ..
        })
    ));
    assert!(matches!(
        limits.with_amax(vec![1.0; 2]),
        Err(SolveError::AccelerationLimitCount {
            velocity: 3,
            acceleration: 2
        })
    ));
    let path = &paths(Branch::ElbowUp)[0];
    assert!(matches!(
        Problem::new(path, &Limits::uniform(2, 1.0).unwrap()),
        Err(SolveError::LimitCount {
            expected: 3,
            got: 2
        })
    ));
    // The fields are public: limits that did not come through `Limits::new` are checked too.
    let raw = Limits {
        vmax: vec![1.0, f64::NAN, 1.0],
        amax: None,
        start_speed: None,
        end_speed: None,
    };
    assert!(matches!(
        Problem::new(path, &raw),
        Err(SolveError::BadLimit { joint: 1, .. })
    ));
    let raw = Limits {
        vmax: vec![1.0; 3],
        amax: Some(vec![1.0, -2.0, 1.0]),
        start_speed: Some(0.0),
        end_speed: Some(0.0),
    };
    assert!(matches!(
        Problem::new(path, &raw),
        Err(SolveError::BadLimit {
            joint: 1,
            which: "acceleration",
            ..
        })
    ));
}

/// A zero limit holds its joint still, so feasibility is lost at the first sample where the
/// path moves that joint: an outcome with that λ, from `Problem::new`, for every strategy
/// alike. Before, a zero limit was refused as bad input, and one set through the public fields
/// gave a duration that ignored it (ā = 0 on joint 2: 10.53 s from `socp-min-time`).
#[test]
fn a_zero_limit_is_infeasible_where_the_path_first_moves_its_joint() {
    let path = &paths(Branch::ElbowUp)[0];
    let first_move = |i: usize| path.states().iter().position(|s| s.dq[i] != 0.0).unwrap();
    let zero_v = Limits::new(vec![1.0, 0.0, 1.0], None, None).unwrap();
    let zero_a = Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))
        .and_then(|l| l.with_amax(vec![1.0, 1.0, 0.0]))
        .unwrap();
    for (limits, joint, which) in [(&zero_v, 1, "velocity"), (&zero_a, 2, "acceleration")] {
        let k = first_move(joint);
        match Problem::new(path, limits) {
            Err(SolveError::Infeasible {
                index,
                lambda,
                reason,
            }) => {
                assert_eq!(index, k);
                assert_eq!(lambda, path.states()[k].lambda);
                assert!(
                    reason.contains(&format!("joint {} has a zero {which} limit", joint + 1)),
                    "{reason}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
    // From a moving start a zero ā would keep the joint's velocity: not posed, and said so.
    let moving = Limits::new(vec![1.0; 3], Some(0.1), Some(0.0))
        .and_then(|l| l.with_amax(vec![1.0, 0.0, 1.0]))
        .unwrap();
    assert_eq!(
        Problem::new(path, &moving).err(),
        Some(SolveError::ZeroAccelerationInMotion { joint: 1 })
    );
    // A trajectory is not checked against a zero limit.
    assert!(matches!(
        zero_v.check_positive(),
        Err(SolveError::BadLimit {
            joint: 1,
            need: pacer_solver::CHECKED_LIMIT_VALUES,
            ..
        })
    ));
}
