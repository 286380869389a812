//! Redundant arms (more than 3 links) on the S-letter path: the minimum-norm flow holds the
//! pose, its q′ and q″ match finite differences of the traced q, it does not depend on the grid,
//! and seeds, branches, joint limits and reach behave as documented.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::{generated, s_letter};
use pacer_geometry::{Grid, Sampling, Side, SmoothPath, Span};
use pacer_kinematics::{ArmFile, Branch, JointPath, JointRange, KinematicsError, PlanarArm};

fn arm4() -> PlanarArm {
    PlanarArm::new(vec![1.2, 1.0, 0.8, 0.5]).unwrap()
}

fn trace(arm: &PlanarArm, samples: usize, branch: Branch, seed: Option<&[f64]>) -> JointPath {
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = curve.course_span();
    JointPath::smooth_on(arm, curve, knots(span, samples), Side::Right, branch, seed).unwrap()
}

/// `samples` over `span` on the grid of acceleration limits.
fn knots(span: Span, samples: usize) -> Sampling {
    Sampling {
        span,
        samples,
        grid: Grid::Knots,
    }
}

#[test]
fn every_sample_holds_the_tool_pose_and_realises_the_task_rate() {
    for arm in [
        arm4(),
        PlanarArm::new(vec![0.9, 0.8, 0.7, 0.6, 0.5]).unwrap(),
    ] {
        let path = trace(&arm, 400, Branch::ElbowUp, None);
        assert!(path.is_redundant());
        for st in path.states() {
            let pose = arm.forward(&st.q).unwrap();
            assert!((pose.x - st.point[0]).abs() < 1e-11, "{}", st.lambda);
            assert!((pose.y - st.point[1]).abs() < 1e-11);
            let (c, s) = (pose.theta.cos(), pose.theta.sin());
            assert!((c - st.normal[0]).abs() < 1e-11 && (s - st.normal[1]).abs() < 1e-11);
            // J q′ = x′, and q′ is the minimum-norm solution: orthogonal to J's null space,
            // i.e. q′ = Jᵀy for some y.
            let j = arm.jacobian(&st.q).unwrap();
            let dq = nalgebra::DVector::from_column_slice(&st.dq);
            let x1 = &j * &dq;
            for r in 0..3 {
                assert!((x1[r] - st.task_rate[r]).abs() < 1e-10);
            }
            let y = (&j * j.transpose()).lu().solve(&x1).unwrap();
            assert!((j.transpose() * y - dq).norm() < 1e-9);
        }
    }
}

#[test]
fn flow_derivatives_match_finite_differences_of_the_traced_q() {
    let arm = arm4();
    let path = trace(&arm, 300, Branch::ElbowDown, None);
    let h = 1e-5;
    let mut checked = 0;
    for k in (5..295).step_by(7) {
        let (a, b) = (path.states()[k].lambda, path.states()[k + 1].lambda);
        let mid = 0.5 * (a + b);
        // Stay on one curve piece: skip intervals that hold a knot.
        if !path.knots_in(k).is_empty() {
            continue;
        }
        let (lo, c, hi) = (
            path.state_at(mid - h).unwrap(),
            path.state_at(mid).unwrap(),
            path.state_at(mid + h).unwrap(),
        );
        for i in 0..4 {
            let dq_fd = (hi.q[i] - lo.q[i]) / (2.0 * h);
            let d2q_fd = (hi.dq[i] - lo.dq[i]) / (2.0 * h);
            let scale = 1.0 + c.dq[i].abs();
            assert!((dq_fd - c.dq[i]).abs() < 1e-6 * scale, "q′ {k} {i}");
            assert!(
                (d2q_fd - c.d2q[i]).abs() < 1e-5 * (1.0 + c.d2q[i].abs()),
                "q″ at interval {k}, joint {i}: {d2q_fd} vs {}",
                c.d2q[i]
            );
        }
        checked += 1;
    }
    assert!(checked > 10);
}

#[test]
fn the_flow_does_not_depend_on_the_grid() {
    let arm = arm4();
    let coarse = trace(&arm, 250, Branch::ElbowUp, None);
    let fine = trace(&arm, 1000, Branch::ElbowUp, None);
    for st in coarse.states() {
        let other = fine.state_at(st.lambda).unwrap();
        for i in 0..4 {
            // 2e-12 with the integration's error control (7e-10 in fixed steps).
            assert!((st.q[i] - other.q[i]).abs() < 1e-10, "{} {i}", st.lambda);
        }
    }
}

#[test]
fn seed_and_branch_choose_the_first_configuration() {
    let arm = arm4();
    let up = trace(&arm, 100, Branch::ElbowUp, None);
    let down = trace(&arm, 100, Branch::ElbowDown, None);
    let (qu, qd) = (up.states()[0].q, down.states()[0].q);
    assert!(qu[1] < 0.0 && qd[1] > 0.0, "{qu:?} {qd:?}");
    // A seed that is already a solution is the first configuration.
    let seeded = trace(&arm, 100, Branch::ElbowDown, Some(&qu));
    for i in 0..4 {
        assert!((seeded.states()[0].q[i] - qu[i]).abs() < 1e-9);
    }
    // Seeds of the wrong length, and seeds for a 3-link arm, are errors.
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = curve.course_span();
    let err = JointPath::smooth_on(
        &arm,
        curve.clone(),
        knots(span, 50),
        Side::Right,
        Branch::ElbowUp,
        Some(&[0.0, 0.0]),
    )
    .unwrap_err();
    assert_eq!(
        err,
        KinematicsError::WrongJointCount {
            expected: 4,
            got: 2
        }
    );
    let err = JointPath::smooth_on(
        &PlanarArm::course_arm(),
        curve,
        knots(span, 50),
        Side::Right,
        Branch::ElbowUp,
        Some(&[0.0; 3]),
    )
    .unwrap_err();
    assert_eq!(err, KinematicsError::SeedNotUsed { links: 3 });
}

#[test]
fn joint_limits_shift_by_whole_turns_and_name_the_joint_that_leaves_them() {
    let free = trace(&arm4(), 200, Branch::ElbowUp, None);
    let q0 = free.states()[0].q;
    // Ranges that hold the path only two turns up on joint 1.
    let wide = |i: usize| JointRange {
        lower: -10.0,
        upper: 10.0 + f64::from(u8::from(i == 0)),
    };
    let lifted: Vec<JointRange> = (0..4)
        .map(|i| match i {
            0 => JointRange {
                lower: q0[0] + 4.0 * std::f64::consts::PI - 1.5,
                upper: q0[0] + 4.0 * std::f64::consts::PI + 3.0,
            },
            _ => wide(i),
        })
        .collect();
    let arm = arm4().with_joint_limits(lifted).unwrap();
    let path = trace(&arm, 200, Branch::ElbowUp, None);
    for (a, b) in path.states().iter().zip(free.states()) {
        assert!((a.q[0] - b.q[0] - 4.0 * std::f64::consts::PI).abs() < 1e-9);
    }
    // A range on joint 2 that the path leaves part-way.
    let q2: Vec<f64> = free.states().iter().map(|s| s.q[1]).collect();
    let upper = 0.5 * (q2[0] + q2.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let tight: Vec<JointRange> = (0..4)
        .map(|i| match i {
            1 => JointRange {
                lower: -10.0,
                upper,
            },
            _ => wide(i),
        })
        .collect();
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = curve.course_span();
    let err = JointPath::smooth(
        &arm4().with_joint_limits(tight).unwrap(),
        curve,
        span,
        200,
        Side::Right,
        Branch::ElbowUp,
    )
    .unwrap_err();
    let first_out = q2.iter().position(|&v| v > upper).unwrap();
    match err {
        KinematicsError::JointLimit { joint, index, .. } => {
            assert_eq!((joint, index), (1, first_out));
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn out_of_reach_and_too_few_links_are_errors() {
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = curve.course_span();
    let short = PlanarArm::new(vec![0.5, 0.5, 0.5, 0.5]).unwrap();
    let err = JointPath::smooth(
        &short,
        curve.clone(),
        span,
        100,
        Side::Right,
        Branch::ElbowUp,
    )
    .unwrap_err();
    assert!(
        matches!(err, KinematicsError::UnreachablePath { .. }),
        "{err}"
    );
    let two = PlanarArm::new(vec![2.0, 2.0]).unwrap();
    let err = JointPath::smooth(&two, curve, span, 100, Side::Right, Branch::ElbowUp).unwrap_err();
    assert_eq!(err, KinematicsError::PathNeedsThreeLinks { got: 2 });
}

#[test]
fn the_discrete_representation_traces_a_redundant_arm_by_the_course_method() {
    let arm = ArmFile::from_json_str(r#"{"links": [1.2, 1.0, 0.8, 0.5]}"#)
        .unwrap()
        .arm;
    let path = JointPath::discrete(&arm, &s_letter(), None, Side::Right, Branch::ElbowUp).unwrap();
    assert_eq!(path.len(), 100);
    for w in path.states().windows(2) {
        let h = w[1].lambda - w[0].lambda;
        for i in 0..4 {
            assert!((w[0].q[i] + h * w[0].dq[i] - w[1].q[i]).abs() < 1e-12);
        }
        let pose = arm.forward(&w[1].q).unwrap();
        assert!((pose.x - w[1].point[0]).abs() < 1e-9);
    }
}

/// The 250 m line of the README scaled to 2.5 m: links 1.2, 1.0, 0.8, 0.5 on the line from
/// (1, −1) to (1, 1.5), on `n` samples.
fn line_near_a_singular_posture(n: usize) -> JointPath {
    let points = generated("line:1.0,-1.0,1.0,1.5");
    let curve = SmoothPath::fit(&points).unwrap();
    let span = curve.course_span();
    JointPath::smooth(&arm4(), curve, span, n, Side::Right, Branch::ElbowUp).unwrap()
}

/// Near λ = 2.3077 m the arm passes close to a straight elbow and the flow turns within a
/// fraction of a millimetre (q″ up to about 1e6 rad/m², against 3e3 elsewhere). In fixed RK4
/// steps of 0.1 % of the reach the state between samples was off by up to 0.1 rad there and
/// jumped from one λ to the next; with error control it is the same on a coarse grid as on a
/// fine one, and the coarse grid carries the turn as knots with one state on both sides.
#[test]
fn a_sharp_turn_of_the_flow_is_followed_and_cut_on_any_grid() {
    let coarse = line_near_a_singular_posture(300);
    let fine = line_near_a_singular_posture(20_000);
    let mut worst: f64 = 0.0;
    for j in 0..=400 {
        let lambda = 2.29 + 0.04 * j as f64 / 400.0;
        let (a, b) = (
            coarse.state_at(lambda).unwrap(),
            fine.state_at(lambda).unwrap(),
        );
        for i in 0..4 {
            worst = worst.max((a.q[i] - b.q[i]).abs());
            let scale = 1.0 + b.dq[i].abs();
            assert!(
                (a.dq[i] - b.dq[i]).abs() < 1e-6 * scale,
                "q′ at {lambda}, joint {i}"
            );
        }
    }
    assert!(worst < 1e-8, "q off by {worst:e}");
    // The turns are the knots that are not the curve's (those, on a line, also have one
    // state on both sides).
    let curve_knots = coarse.curve().unwrap().knot_lambdas();
    let turns: Vec<f64> = coarse
        .knots()
        .iter()
        .map(|kn| kn.before.lambda)
        .filter(|l| curve_knots.iter().all(|c| (c - l).abs() > 1e-12))
        .collect();
    for kn in coarse.knots() {
        assert_eq!(kn.before, kn.after);
    }
    assert!(turns.len() >= 10, "{turns:?}");
    assert!(
        turns.iter().all(|&l| (2.2..2.4).contains(&l)),
        "turns away from the singular posture: {turns:?}"
    );
    assert!(
        turns.iter().any(|&l| (l - 2.3077).abs() < 0.005),
        "{turns:?}"
    );
    // The knots stay in order of λ, each inside the interval it names.
    let lambdas: Vec<f64> = coarse
        .knots()
        .iter()
        .map(|kn| {
            let (k, s) = (kn.interval, kn.fraction);
            let (a, b) = (coarse.states()[k].lambda, coarse.states()[k + 1].lambda);
            assert!(s > 0.0 && s <= 1.0);
            a + s * (b - a)
        })
        .collect();
    assert!(lambdas.windows(2).all(|w| w[0] < w[1]));
}
