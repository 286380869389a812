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
