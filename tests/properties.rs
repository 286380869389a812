//! Properties over random inputs, seeded and replayable: FK/IK round trips on random arms,
//! q′ and q″ against finite differences on random paths, and every executable strategy's
//! trajectory passing the validator on random reachable paths with random limits.
//!
//! The seed is fixed; `PACER_PROPTEST_SEED=N` replays another one and
//! `PACER_PROPTEST_CASES=N` changes the number of cases. A failure prints the seed and the
//! smallest failing input, which is then the regression case to add below.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use pacer::geometry::{Grid, PathGen, Side, SmoothPath};
use pacer::kinematics::angle::wrap;
use pacer::kinematics::{
    iterative, Arm3R, Branch, IterativeMethod, IterativeSettings, JointPath, PlanarArm,
};
use pacer::solver::validate::{validate, ValidateSettings};
use pacer::solver::{Limits, StrategyKind};
use pacer::Study;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::f64::consts::PI;

/// The seed every property starts from unless `PACER_PROPTEST_SEED` says otherwise.
const SEED: u64 = 20261215;

fn env_number(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

/// A runner with the seed and case count of the environment (or the defaults).
fn runner(default_cases: u32) -> TestRunner {
    let seed = env_number("PACER_PROPTEST_SEED").unwrap_or(SEED);
    let cases = env_number("PACER_PROPTEST_CASES").map_or(default_cases, |c| c as u32);
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    eprintln!("proptest seed {seed}, {cases} cases (PACER_PROPTEST_SEED, PACER_PROPTEST_CASES)");
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

/// Runs `test` over `strategy`; a failure panics with the seed and the minimal input.
fn check<S: Strategy>(
    default_cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    if let Err(e) = runner(default_cases).run(&strategy, test) {
        panic!(
            "{e} (seed {})",
            env_number("PACER_PROPTEST_SEED").unwrap_or(SEED)
        );
    }
}

fn links3() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.2f64..2.0, 3)
}

#[test]
fn closed_form_ik_inverts_forward_kinematics_on_random_3r_arms() {
    check(
        256,
        (links3(), prop::array::uniform3(-PI..PI)),
        |(links, q)| {
            // Away from the straight-elbow singularity the branch is the sign of q₂.
            prop_assume!(q[1].sin().abs() > 1e-3);
            let arm = PlanarArm::new(links).unwrap();
            let arm3 = Arm3R::try_from(&arm).unwrap();
            let pose = arm.forward(&q).unwrap();
            let branch = if q[1] < 0.0 {
                Branch::ElbowUp
            } else {
                Branch::ElbowDown
            };
            for solution in [
                arm3.ik_algebraic(&pose, branch).unwrap(),
                arm3.ik_geometric(&pose, branch).unwrap(),
            ] {
                for i in 0..3 {
                    prop_assert!(
                        wrap(solution[i] - q[i]).abs() < 1e-7,
                        "joint {i}: {solution:?} vs {q:?}"
                    );
                }
            }
            for solution in arm3.ik_both(&pose).unwrap() {
                let p = arm.forward(&solution).unwrap();
                prop_assert!((p.x - pose.x).abs() < 1e-9 && (p.y - pose.y).abs() < 1e-9);
                prop_assert!(wrap(p.theta - pose.theta).abs() < 1e-9);
            }
            Ok(())
        },
    );
}

#[test]
fn levenberg_marquardt_reaches_random_poses_of_random_arms() {
    let arm_and_q = (3usize..=6).prop_flat_map(|n| {
        (
            prop::collection::vec(0.2f64..1.5, n),
            prop::collection::vec(-PI..PI, n),
            prop::collection::vec(-0.3f64..0.3, n),
        )
    });
    check(128, arm_and_q, |(links, q, nudge)| {
        let arm = PlanarArm::new(links).unwrap();
        let pose = arm.forward(&q).unwrap();
        let seed: Vec<f64> = q.iter().zip(&nudge).map(|(a, b)| a + b).collect();
        let s = iterative::solve(
            &arm,
            &pose,
            &seed,
            IterativeMethod::LevenbergMarquardt,
            &IterativeSettings::default(),
        )
        .unwrap();
        let p = arm.forward(&s.q).unwrap();
        prop_assert!((p.x - pose.x).hypot(p.y - pose.y) < 1e-9);
        prop_assert!(wrap(p.theta - pose.theta).abs() < 1e-9);
        Ok(())
    });
}

/// A random arc of the course arm's workspace: centre radius, centre angle, radius, start
/// angle and sweep.
fn arc() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    (1.2f64..1.9, -PI..PI, 0.3f64..0.8, -PI..PI, 0.6f64..2.5)
}

fn arc_spec((rc, ac, r, a0, sweep): (f64, f64, f64, f64, f64)) -> PathGen {
    format!(
        "arc:{},{},{r},{a0},{},60",
        rc * ac.cos(),
        rc * ac.sin(),
        a0 + sweep
    )
    .parse()
    .unwrap()
}

#[test]
fn joint_rates_match_finite_differences_on_random_arcs() {
    check(48, (arc(), any::<bool>()), |(arc, down)| {
        let points = arc_spec(arc).points().unwrap();
        let curve = SmoothPath::fit(&points).unwrap();
        let span = curve.course_span();
        let branch = if down {
            Branch::ElbowDown
        } else {
            Branch::ElbowUp
        };
        let path = match JointPath::smooth(
            &PlanarArm::course_arm(),
            curve,
            span,
            80,
            Side::Right,
            branch,
        ) {
            Ok(path) => path,
            Err(_) => return Err(TestCaseError::reject("out of reach or singular")),
        };
        let h = 1e-5;
        for k in (3..76).step_by(9) {
            if !path.knots_in(k).is_empty() {
                continue;
            }
            let mid = 0.5 * (path.states()[k].lambda + path.states()[k + 1].lambda);
            let (lo, c, hi) = (
                path.state_at(mid - h).unwrap(),
                path.state_at(mid).unwrap(),
                path.state_at(mid + h).unwrap(),
            );
            for i in 0..3 {
                let fd = (hi.q[i] - lo.q[i]) / (2.0 * h);
                prop_assert!(
                    (fd - c.dq[i]).abs() < 1e-5 * (1.0 + c.dq[i].abs()),
                    "q′ {k} {i}"
                );
                let fd2 = (hi.dq[i] - lo.dq[i]) / (2.0 * h);
                prop_assert!(
                    (fd2 - c.d2q[i]).abs() < 1e-4 * (1.0 + c.d2q[i].abs()),
                    "q″ {k} {i}: {fd2} vs {}",
                    c.d2q[i]
                );
            }
        }
        Ok(())
    });
}

/// Every file that `study` writes with `kinds` passes the validator, on the joint path traced
/// again; a study whose path is out of reach or singular is rejected.
fn files_pass(study: &Study, kinds: &[StrategyKind]) -> Result<(), TestCaseError> {
    let Ok((path, _)) = study.joint_path() else {
        return Err(TestCaseError::reject("out of reach or singular"));
    };
    for run in study.run(kinds, 0.01).unwrap() {
        let report = validate(
            &run.trajectory,
            Some(&path),
            &study.limits,
            &ValidateSettings::default(),
        )
        .unwrap();
        prop_assert!(
            report.passed(),
            "{} (grid {:?}, amax {:?}): {:?}",
            run.profile.strategy,
            study.grid(),
            study.limits.amax,
            report.failures
        );
    }
    Ok(())
}

#[test]
fn executable_strategies_pass_the_validator_on_random_reachable_arcs() {
    let limits = (0.5f64..2.0, 0.5f64..5.0);
    check(8, (arc(), limits), |(arc, (vmax, amax))| {
        let mut study = Study::s_letter()
            .unwrap()
            .with_generated(&arc_spec(arc))
            .unwrap();
        study.samples = Some(300);
        study.limits = Limits::new(vec![vmax; 3], Some(0.0), Some(0.0))
            .unwrap()
            .with_amax(vec![amax; 3])
            .unwrap();
        files_pass(
            &study,
            &[
                StrategyKind::Reachability,
                StrategyKind::LpWhole,
                StrategyKind::SocpMinTime,
                StrategyKind::QpSmooth,
                StrategyKind::BarrierMinTime,
            ],
        )
    });
}

/// Either grid, with acceleration limits or velocity limits alone: every executable strategy's
/// file passes the validator on random reachable arcs. (The default grid follows the limits;
/// `--grid` may pose either problem on the other.)
#[test]
fn executable_strategies_pass_the_validator_on_either_grid() {
    let choices = (0.5f64..2.0, 0.5f64..5.0, any::<bool>(), any::<bool>());
    check(
        8,
        (arc(), choices),
        |(arc, (vmax, amax, accel, uniform))| {
            let mut study = Study::s_letter()
                .unwrap()
                .with_generated(&arc_spec(arc))
                .unwrap();
            study.samples = Some(200);
            study.grid = Some(if uniform { Grid::Uniform } else { Grid::Knots });
            study.limits = if accel {
                Limits::new(vec![vmax; 3], Some(0.0), Some(0.0))
                    .and_then(|l| l.with_amax(vec![amax; 3]))
                    .unwrap()
            } else {
                Limits::uniform(3, vmax).unwrap()
            };
            files_pass(
                &study,
                &[
                    StrategyKind::Reachability,
                    StrategyKind::LpWhole,
                    StrategyKind::SocpMinTime,
                    StrategyKind::BarrierMinTime,
                ],
            )
        },
    );
}

/// The native barrier and Clarabel's SOCP solve the same problem: on random reachable arcs with
/// random per-joint limits, grids and end speeds, their durations agree (where Clarabel ends
/// `Solved`), and neither is longer than reachability's greedy profile.
#[test]
fn the_barrier_and_the_socp_find_the_same_minimum_time_on_random_problems() {
    let limits = (
        prop::array::uniform3(0.5f64..2.0),
        prop::array::uniform3(0.5f64..5.0),
        30usize..300,
        prop::option::of(0.0f64..0.05),
    );
    check(12, (arc(), limits), |(arc, (vmax, amax, n, end))| {
        let mut study = Study::s_letter()
            .unwrap()
            .with_generated(&arc_spec(arc))
            .unwrap();
        study.samples = Some(n);
        study.limits = Limits::new(vmax.to_vec(), Some(0.0), end)
            .unwrap()
            .with_amax(amax.to_vec())
            .unwrap();
        let Ok((path, _)) = study.joint_path() else {
            return Err(TestCaseError::reject("out of reach or singular"));
        };
        let problem = pacer::solver::Problem::new(&path, &study.limits).unwrap();
        let solve = |kind: StrategyKind| kind.build().solve(&problem);
        let (socp, barrier) = match (
            solve(StrategyKind::SocpMinTime),
            solve(StrategyKind::BarrierMinTime),
        ) {
            (Ok(socp), Ok(barrier)) => (Some(socp), barrier),
            (Err(_), Ok(barrier)) => (None, barrier),
            (Ok(_), Err(e)) => return Err(TestCaseError::fail(format!("barrier failed: {e}"))),
            // Infeasible end speeds are reported by both, and the case is not one to compare.
            (Err(_), Err(_)) => return Err(TestCaseError::reject("no profile")),
        };
        if let Some(socp) = socp.filter(|p| p.status == pacer::solver::SolveStatus::Solved) {
            prop_assert!(
                (barrier.duration - socp.duration).abs() <= 1e-7 * socp.duration,
                "barrier {} socp {}",
                barrier.duration,
                socp.duration
            );
        }
        if let Ok(greedy) = solve(StrategyKind::Reachability) {
            prop_assert!(barrier.duration <= greedy.duration * (1.0 + 1e-9));
        }
        prop_assert!(barrier.check.worst() <= 1.0 + 1e-3, "{:?}", barrier.check);
        Ok(())
    });
}
