//! A 4-link (redundant) arm on the S-letter path: every strategy runs on its minimum-norm joint
//! path, the executable ones agree and hold the limits, and the per-sample Jacobian LP, free to
//! use the null space, is never below the ratio bound of the flow.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::s_letter;
use pacer_geometry::{Side, SmoothPath};
use pacer_kinematics::{Branch, JointPath, PlanarArm};
use pacer_solver::trajectory::{self, RunInfo};
use pacer_solver::validate::{validate, ValidateSettings};
use pacer_solver::{Limits, Problem, StrategyKind};

fn path(branch: Branch, samples: usize) -> JointPath {
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = curve.course_span();
    let arm = PlanarArm::new(vec![1.2, 1.0, 0.8, 0.5]).unwrap();
    JointPath::smooth(&arm, curve, span, samples, Side::Right, branch).unwrap()
}

#[test]
fn executable_strategies_agree_on_a_redundant_arm_and_pass_the_validator() {
    for branch in Branch::BOTH {
        let path = path(branch, 1000);
        let limits = Limits::new(vec![1.0; 4], Some(0.0), Some(0.0))
            .unwrap()
            .with_amax(vec![2.0; 4])
            .unwrap();
        let problem = Problem::new(&path, &limits).unwrap();
        let mut durations = Vec::new();
        for kind in [
            StrategyKind::Reachability,
            StrategyKind::LpWhole,
            StrategyKind::SocpMinTime,
        ] {
            let profile = kind.build().solve(&problem).unwrap();
            let info = RunInfo {
                path_source: "test".into(),
                dt: 0.01,
                point_times: pacer_solver::trajectory::PointTimes::Uniform,
                executable: true,
                notes: Vec::new(),
            };
            let file = trajectory::build(&problem, &profile, &info).unwrap();
            assert_eq!(file.joint_names.len(), 4);
            let report =
                validate(&file, Some(&path), &limits, &ValidateSettings::default()).unwrap();
            assert!(
                report.passed(),
                "{kind:?} {branch:?}: {:?}",
                report.failures
            );
            durations.push(profile.duration);
        }
        let best = durations.iter().copied().fold(f64::INFINITY, f64::min);
        for d in &durations {
            assert!((d - best) / best < 5e-3, "{durations:?}");
        }
        // The SOCP is the optimum of the discretised problem.
        assert!(durations[2] <= best * (1.0 + 1e-6), "{durations:?}");
    }
}

#[test]
fn the_per_sample_lp_uses_the_null_space_and_is_never_below_the_ratio_bound() {
    let path = path(Branch::ElbowUp, 200);
    let limits = Limits::uniform(4, 1.0).unwrap();
    let problem = Problem::new(&path, &limits).unwrap();
    let ratio = StrategyKind::Ratio.build().solve(&problem).unwrap();
    let lp = StrategyKind::LpPerSample.build().solve(&problem).unwrap();
    let mut higher = 0;
    for (r, l) in ratio.lambda_dot.iter().zip(&lp.lambda_dot) {
        assert!(*l >= r * (1.0 - 1e-6), "{l} < {r}");
        if *l > r * 1.01 {
            higher += 1;
        }
    }
    // With a fourth joint the task is redundant: somewhere the LP does strictly better.
    assert!(higher > 0);
    // Limits for the wrong joint count are refused.
    assert!(Problem::new(&path, &Limits::uniform(3, 1.0).unwrap()).is_err());
}

/// The largest |q̇_i|/v̄ over exact joint states, 400 per interval, of a profile in which b is
/// linear in λ on each interval.
fn worst_speed_between_samples(path: &JointPath, lambda_dot: &[f64], vmax: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..path.len() - 1 {
        let (b0, b1) = (lambda_dot[k].powi(2), lambda_dot[k + 1].powi(2));
        for j in 0..=400 {
            let s = f64::from(j) / 400.0;
            let state = path.state_in_interval(k, s).unwrap();
            let speed = (b0 + s * (b1 - b0)).sqrt();
            for i in 0..path.joints() {
                worst = worst.max(state.dq[i].abs() * speed / vmax);
            }
        }
    }
    worst
}

#[test]
fn the_velocity_rows_hold_where_the_bounding_joint_changes_inside_an_interval() {
    // From a random sweep: a 6-link arm on a short sine, velocity limits alone, N = 100. In
    // interval 63 the joint that bounds the speed changes, and the last one's bound bends
    // strongly: the dip of the bound below its chord, looked for at the quarter points alone,
    // came out a third short, and `reachability`'s profile broke v̄ by 0.18 % there.
    let path = common::generated_path(
        "sine:-2.0713,-1.1163,0.3005,0.0291,0.3569,29",
        &[1.018, 0.765, 0.501, 0.884, 0.655, 0.818],
        100,
    );
    let vmax = 1.138;
    let limits = Limits::new(vec![vmax; 6], None, None).unwrap();
    let problem = Problem::new(&path, &limits).unwrap();
    for kind in [
        StrategyKind::Reachability,
        StrategyKind::LpWhole,
        StrategyKind::SocpMinTime,
        StrategyKind::BarrierMinTime,
    ] {
        let profile = kind.build().solve(&problem).unwrap();
        let worst = worst_speed_between_samples(&path, &profile.lambda_dot, vmax);
        // The rows are conservative up to the model's error, MODEL_ERROR = 1e-4.
        assert!(worst <= 1.0 + 1e-4, "{}: {worst}", kind.name());
    }
}
