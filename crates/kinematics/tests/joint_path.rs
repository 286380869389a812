//! Joint paths on the shipped S-letter path: reachability as the design notes state it, and the
//! analytic q′, q″ against finite differences of q.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::{generated, s_letter};
use pacer_geometry::{Grid, Sampling, Side, SmoothPath, Span, KNOT_AT_SAMPLE};
use pacer_kinematics::{Branch, JointPath, KinematicsError, PlanarArm};

#[test]
fn course_samples_are_reachable_with_the_right_hand_normal() {
    let arm = PlanarArm::course_arm();
    for branch in Branch::BOTH {
        let jp = JointPath::discrete(&arm, &s_letter(), None, Side::Right, branch).unwrap();
        assert_eq!(jp.len(), 100);
        let worst = jp
            .states()
            .iter()
            .map(|s| s.wrist_radius)
            .fold(0.0, f64::max);
        assert!(
            (worst - 2.9787).abs() < 1e-3,
            "largest wrist radius {worst}"
        );
    }
}

#[test]
fn left_hand_normal_is_out_of_reach_on_samples_25_to_38() {
    let err = JointPath::discrete(
        &PlanarArm::course_arm(),
        &s_letter(),
        None,
        Side::Left,
        Branch::ElbowUp,
    )
    .unwrap_err();
    match err {
        KinematicsError::UnreachablePath {
            first_index,
            last_index,
            count,
            worst_wrist_radius,
            ..
        } => {
            assert_eq!((first_index, last_index, count), (25, 38, 14));
            assert!(
                (worst_wrist_radius - 3.404).abs() < 1e-3,
                "{worst_wrist_radius}"
            );
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn smooth_course_span_is_reachable_but_the_whole_curve_is_not() {
    let arm = PlanarArm::course_arm();
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let span = curve.course_span();
    JointPath::smooth(
        &arm,
        curve.clone(),
        span,
        2000,
        Side::Right,
        Branch::ElbowUp,
    )
    .unwrap();
    let whole = Span::new(0.0, curve.length()).unwrap();
    let err =
        JointPath::smooth(&arm, curve, whole, 2000, Side::Right, Branch::ElbowUp).unwrap_err();
    match err {
        KinematicsError::UnreachablePath {
            lambda_start,
            last_index,
            worst_wrist_radius,
            ..
        } => {
            assert!(
                lambda_start > span.end,
                "leaves reach at {lambda_start}, after {}",
                span.end
            );
            assert_eq!(last_index, 1999);
            assert!(worst_wrist_radius > 3.0);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn analytic_derivatives_match_finite_differences_of_q() {
    let arm = PlanarArm::course_arm();
    let curve = SmoothPath::fit(&s_letter()).unwrap();
    let knots = curve.knot_lambdas().to_vec();
    for branch in Branch::BOTH {
        let jp = JointPath::smooth(
            &arm,
            curve.clone(),
            curve.course_span(),
            300,
            Side::Right,
            branch,
        )
        .unwrap();
        let h = 1e-6;
        let (mut checked, mut on_knots) = (0, 0);
        for s in &jp.states()[1..jp.len() - 1] {
            // q″ jumps at knots (dκ/dλ of a cubic is discontinuous there). A sample on a knot
            // holds the limit from after it: a one-sided difference.
            if knots.contains(&s.lambda) {
                let b = jp.state_at(s.lambda + h).unwrap();
                for i in 0..3 {
                    let d2q = (b.dq[i] - s.dq[i]) / h;
                    assert!(
                        (d2q - s.d2q[i]).abs() < 1e-3 * (1.0 + s.d2q[i].abs()),
                        "q″ after the knot at {}: {d2q} vs {}",
                        s.lambda,
                        s.d2q[i]
                    );
                }
                on_knots += 1;
                continue;
            }
            if knots.iter().any(|k| (k - s.lambda).abs() < 2.0 * h) {
                continue;
            }
            let (a, b) = (
                jp.state_at(s.lambda - h).unwrap(),
                jp.state_at(s.lambda + h).unwrap(),
            );
            for i in 0..3 {
                let dq = (b.q[i] - a.q[i]) / (2.0 * h);
                assert!(
                    (dq - s.dq[i]).abs() < 1e-6 * (1.0 + s.dq[i].abs()),
                    "q′ at {}",
                    s.lambda
                );
                let d2q = (b.dq[i] - a.dq[i]) / (2.0 * h);
                assert!(
                    (d2q - s.d2q[i]).abs() < 1e-4 * (1.0 + s.d2q[i].abs()),
                    "q″ at {}: {d2q} vs {}",
                    s.lambda,
                    s.d2q[i]
                );
            }
            checked += 1;
        }
        // At 300 samples every knot inside the span is a sample.
        let end = jp.states()[jp.len() - 1].lambda;
        let inside = knots.iter().filter(|&&k| k > 0.0 && k < end).count();
        assert_eq!(on_knots, inside, "{branch:?}");
        assert_eq!(checked + on_knots, jp.len() - 2);
    }
}

#[test]
fn joint_paths_are_unwrapped_and_follow_the_path() {
    let arm = PlanarArm::course_arm();
    let jp = JointPath::discrete(&arm, &s_letter(), None, Side::Right, Branch::ElbowDown).unwrap();
    for w in jp.states().windows(2) {
        for i in 0..3 {
            assert!(
                (w[1].q[i] - w[0].q[i]).abs() < 1.0,
                "jump in q{i} at {}",
                w[1].lambda
            );
        }
    }
    for s in jp.states() {
        let p = arm.forward(&s.q).unwrap();
        assert!((p.x - s.point[0]).abs() < 1e-12 && (p.y - s.point[1]).abs() < 1e-12);
        assert!((p.theta.cos() - s.normal[0]).abs() < 1e-12);
        assert!(s.q[1] > 0.0, "elbow-down has q2 > 0");
    }
}

/// At a sample on a knot, the state evaluated toward interval k's own side is the knot's
/// before-state (q″ jumps there), even where λ_k + 1·Δλ rounds past λ_{k+1}. A smoothed path
/// with a knot at each of its many points, on grids coarser than the knots, puts samples on
/// knots throughout.
#[test]
fn a_sample_on_a_knot_is_seen_from_its_own_interval() {
    let points = generated("sine:1.157,-0.173,1.266,0.100,0.602");
    let (curve, _) = SmoothPath::fit_within(&points, 9e-4).unwrap();
    let span = curve.course_span();
    let (mut ends_on_knots, mut rounded_past) = (0, 0);
    for n in [40, 50, 60, 80] {
        let path = JointPath::smooth(
            &PlanarArm::course_arm(),
            curve.clone(),
            span,
            n,
            Side::Right,
            Branch::ElbowUp,
        )
        .unwrap();
        let states = path.states();
        for k in 0..n - 1 {
            let Some(knot) = path.knots_in(k).iter().find(|kn| kn.fraction == 1.0) else {
                continue;
            };
            ends_on_knots += 1;
            let (a, b) = (states[k].lambda, states[k + 1].lambda);
            rounded_past += usize::from(a + (b - a) > b);
            let seen = path.state_in_interval_toward(k, 1.0, 1.0 - 1e-9).unwrap();
            for i in 0..3 {
                let (want, other) = (knot.before.d2q[i], knot.after.d2q[i]);
                assert!(
                    (seen.d2q[i] - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "N = {n}, interval {k}, joint {i}: q″ {} against {want} before the knot \
                     ({other} after)",
                    seen.d2q[i]
                );
            }
        }
    }
    assert!(
        ends_on_knots > 20,
        "{ends_on_knots} intervals end on a knot"
    );
    assert!(rounded_past > 0, "no λ_k + Δλ rounded past λ_k+1");
}

/// On the uniform grid, a sample that falls on a knot up to rounding is put on it: its λ is
/// the knot's, it holds q″ from the piece that follows (the knot's after-state), and the knot
/// ends the interval before it, inside it (λ_k < λ ≤ λ_{k+1}). Generated lines and arcs whose
/// point counts fit the sample counts have such samples; plain uniform λ_k = start + k·Δλ
/// left some of them an ulp before their knot, where the knot lay past its interval (and
/// `trace` failed its own file's check of the knots).
#[test]
fn a_uniform_sample_that_falls_on_a_knot_is_on_it() {
    let arm = PlanarArm::new(vec![0.916, 1.05, 0.476]).unwrap();
    let cases = [
        ("line:-0.060,0.548,0.653,1.323,110", Side::Left, 100),
        ("line:0.391,1.477,0.576,0.894,110", Side::Right, 100),
        ("arc:-0.07,0.188,0.634,-2.536,-2.668,59", Side::Right, 1000),
        ("arc:0,0,1.2,0.3,1.5,101", Side::Left, 100),
    ];
    let (mut on_knots, mut rounded_off) = (0, 0);
    for (spec, side, n) in cases {
        let curve = SmoothPath::fit(&generated(spec)).unwrap();
        let span = curve.course_span();
        let plain = curve.sample_uniform(span, n).unwrap();
        let sampling = Sampling {
            span,
            samples: n,
            grid: Grid::Uniform,
        };
        let path =
            JointPath::smooth_on(&arm, curve, sampling, side, Branch::ElbowUp, None).unwrap();
        let states = path.states();
        let near = KNOT_AT_SAMPLE * span.end.max(1.0);
        for knot in path.knots() {
            let k = knot.interval;
            let lambda = knot.after.lambda;
            assert!(
                states[k].lambda < lambda && lambda <= states[k + 1].lambda,
                "{spec}: knot at {lambda} outside interval {k}"
            );
            let end = &states[k + 1];
            if (end.lambda - lambda).abs() > near {
                continue;
            }
            on_knots += 1;
            rounded_off += usize::from(plain[k + 1].lambda != lambda);
            assert_eq!(end.lambda, lambda, "{spec}: sample {}", k + 1);
            assert_eq!(knot.fraction, 1.0, "{spec}: sample {}", k + 1);
            for i in 0..3 {
                let (got, want) = (end.d2q[i], knot.after.d2q[i]);
                assert!(
                    (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "{spec}: sample {}, joint {i}: q″ {got} against {want} after the knot",
                    k + 1
                );
            }
        }
    }
    assert!(on_knots >= 20, "{on_knots} samples on knots");
    assert!(
        rounded_off > 0,
        "no uniform sample was rounded off its knot"
    );
}

/// A tool that turns by more than π between samples at the rates they show (two turns of a
/// small circle on 4 or 5 samples): q keeps the turns a fine trace has, at the samples and
/// inside the intervals, where unwrapping to the nearest turn of the previous sample would
/// take the wrong way round.
#[test]
fn joints_that_turn_by_more_than_pi_between_samples_keep_their_turns() {
    let curve = SmoothPath::fit(&generated("arc:1.5,0,0.2,0,12.566")).unwrap();
    let span = curve.course_span();
    let arm = PlanarArm::course_arm();
    let trace =
        |n: usize| JointPath::smooth(&arm, curve.clone(), span, n, Side::Right, Branch::ElbowUp);
    let fine = trace(2000).unwrap();
    for n in [4, 5] {
        let coarse = trace(n).unwrap();
        let states = coarse.states();
        let turned = states
            .windows(2)
            .map(|w| (w[1].q[2] - w[0].q[2]).abs())
            .fold(0.0, f64::max);
        assert!(turned > std::f64::consts::PI, "N = {n}: {turned} rad");
        for k in 0..n - 1 {
            for s in [0.0, 0.3, 0.7, 1.0] {
                let st = coarse.state_in_interval(k, s).unwrap();
                let want = fine.state_at(st.lambda).unwrap();
                for i in 0..3 {
                    assert!(
                        (st.q[i] - want.q[i]).abs() < 1e-9,
                        "N = {n}, interval {k} at {s}: q{i} {} against {}",
                        st.q[i],
                        want.q[i]
                    );
                }
            }
        }
    }
}

/// On a grid too coarse for a wavy path, q moves between samples by more than their rates show,
/// which the samples alone cannot tell from a singularity. The trace follows such an interval
/// at exact states in between, and keeps q as a fine trace has it (whole turns included).
/// A path through a real singularity (the wrist through the base) is still an error.
#[test]
fn coarse_grids_follow_the_motion_between_samples_and_singularities_stay_errors() {
    let points = generated("sine:0.969,0.441,0.829,0.106,0.336");
    let curve = SmoothPath::fit(&points).unwrap();
    let span = curve.course_span();
    let arm = PlanarArm::course_arm();
    let trace =
        |n: usize| JointPath::smooth(&arm, curve.clone(), span, n, Side::Right, Branch::ElbowUp);
    let fine = trace(4000).unwrap();
    assert!(fine.fast_intervals().is_empty());
    for n in [12, 13] {
        let coarse = trace(n).unwrap();
        assert!(!coarse.fast_intervals().is_empty(), "N = {n}");
        for st in coarse.states() {
            let want = fine.state_at(st.lambda).unwrap();
            for i in 0..3 {
                assert!(
                    (st.q[i] - want.q[i]).abs() < 1e-9,
                    "N = {n}, λ = {}: q{i} {} against {}",
                    st.lambda,
                    st.q[i],
                    want.q[i]
                );
            }
        }
    }
    let through_base = generated("line:0.5,-1,0.5,1");
    let line = SmoothPath::fit(&through_base).unwrap();
    let span = line.course_span();
    for n in [10, 11, 100] {
        let err = JointPath::smooth(&arm, line.clone(), span, n, Side::Right, Branch::ElbowUp)
            .unwrap_err();
        assert!(
            matches!(err, KinematicsError::SingularPath { .. }),
            "N = {n}: {err}"
        );
    }
}
