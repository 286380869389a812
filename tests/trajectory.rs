//! Trajectory files checked against things that did not produce them: forward kinematics of
//! the written positions against the path points, finite differences of positions against
//! the written velocities, and the limits at every written time point.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use pacer::geometry::{PathPoints, Representation};
use pacer::kinematics::{Branch, JointRange, PlanarArm};
use pacer::solver::trajectory::TrajectoryFile;
use pacer::solver::validate::{validate, ValidateSettings};
use pacer::solver::{Limits, StrategyKind};
use pacer::study::S_LETTER_JSON;
use pacer::Study;

fn trajectory(
    representation: Representation,
    branch: Branch,
    kind: StrategyKind,
) -> TrajectoryFile {
    trajectory_every(representation, branch, kind, 0.01)
}

fn trajectory_every(
    representation: Representation,
    branch: Branch,
    kind: StrategyKind,
    dt: f64,
) -> TrajectoryFile {
    let mut study = Study::s_letter().unwrap();
    study.representation = representation;
    study.branch = branch;
    let mut runs = study.run(&[kind], dt).unwrap();
    let file = runs.remove(0).trajectory;
    // Round trip through the text format, as a planner would read it.
    TrajectoryFile::from_json_str(&file.to_json_string().unwrap()).unwrap()
}

/// The S-letter study (smooth, the default) with ±1 rad/s, ±1 rad/s², rest to rest.
fn rest_to_rest_study() -> Study {
    let mut study = Study::s_letter().unwrap();
    study.limits = Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))
        .and_then(|l| l.with_amax(vec![1.0; 3]))
        .unwrap();
    study
}

/// The `reachability` trajectory file of `study`, points every 0.01 s.
fn reachability_file(study: &Study) -> TrajectoryFile {
    study
        .run(&[StrategyKind::Reachability], 0.01)
        .unwrap()
        .remove(0)
        .trajectory
}

/// Largest |q̇_i| over the written time points (the limits are 1 rad/s).
fn worst_written_velocity(t: &TrajectoryFile) -> f64 {
    t.points
        .iter()
        .flat_map(|p| p.velocities.iter().map(|v| v.abs()))
        .fold(0.0, f64::max)
}

#[test]
fn discrete_samples_put_the_tool_on_the_course_points_normal_to_each_segment() {
    let arm = PlanarArm::course_arm();
    let points = PathPoints::from_json_str(S_LETTER_JSON).unwrap();
    let p = points.points();
    for branch in Branch::BOTH {
        let t = trajectory(Representation::Discrete, branch, StrategyKind::LpWhole);
        assert_eq!(t.samples.q.len(), p.len() - 1);
        for (k, q) in t.samples.q.iter().enumerate() {
            let pose = arm.forward(q).unwrap();
            assert!((pose.x - p[k][0]).abs() < 1e-12 && (pose.y - p[k][1]).abs() < 1e-12);
            let d = [p[k + 1][0] - p[k][0], p[k + 1][1] - p[k][1]];
            let len = d[0].hypot(d[1]);
            // Right-hand normal (t_y, −t_x).
            assert!((pose.theta.cos() - d[1] / len).abs() < 1e-12, "sample {k}");
            assert!((pose.theta.sin() + d[0] / len).abs() < 1e-12, "sample {k}");
            assert_eq!(q[1] < 0.0, branch == Branch::ElbowUp);
        }
    }
}

#[test]
fn written_velocities_are_the_derivatives_of_written_positions() {
    for representation in [Representation::Discrete, Representation::Smooth] {
        // Without acceleration limits λ̈ is large: a fine step keeps the differences accurate.
        let dt = 2e-4;
        let t = trajectory_every(representation, Branch::ElbowUp, StrategyKind::LpWhole, dt);
        let pts = &t.points;
        for w in pts.windows(3) {
            let h = w[2].time_from_start - w[0].time_from_start;
            if (w[1].time_from_start - w[0].time_from_start - dt).abs() > 1e-9 {
                continue; // the end point
            }
            // At a sample λ̈ jumps (without acceleration limits, by a lot), and the discrete
            // joint path's q̇ jumps too: compare inside intervals.
            let (t0, t2) = (w[0].time_from_start, w[2].time_from_start);
            let k = t.samples.time.partition_point(|&ts| ts <= t0);
            if t.samples.time.get(k).is_some_and(|&ts| ts < t2) {
                continue;
            }
            for i in 0..3 {
                let fd = (w[2].positions[i] - w[0].positions[i]) / h;
                let v = w[1].velocities[i];
                assert!(
                    (fd - v).abs() < 2e-3 * (1.0 + v.abs()),
                    "{representation:?} t = {}: {fd} vs {v}",
                    w[1].time_from_start
                );
            }
        }
        for w in pts.windows(2) {
            assert!(w[1].time_from_start > w[0].time_from_start);
        }
    }
}

#[test]
fn executable_profiles_hold_the_limits_at_every_written_point() {
    for representation in [Representation::Discrete, Representation::Smooth] {
        for branch in Branch::BOTH {
            let t = trajectory(representation, branch, StrategyKind::LpWhole);
            assert!(t.header.executable);
            let worst = worst_written_velocity(&t);
            assert!(
                worst <= 1.0 + 1e-3,
                "{representation:?} {branch:?}: {worst}"
            );
            assert!(t.header.velocity_check.between_samples <= 1.0 + 1e-3);
        }
    }
}

#[test]
fn pointwise_bound_files_say_so_and_carry_their_violation() {
    let t = trajectory(
        Representation::Discrete,
        Branch::ElbowUp,
        StrategyKind::Ratio,
    );
    assert!(!t.header.executable);
    let worst = worst_written_velocity(&t);
    assert!(
        worst > 1.1,
        "ratio's executed profile exceeds the limit: {worst}"
    );
    assert!(t.header.velocity_check.between_samples >= worst - 1e-9);
}

#[test]
fn the_smooth_default_span_stops_at_the_last_course_sample_and_says_so() {
    let t = trajectory(Representation::Smooth, Branch::ElbowUp, StrategyKind::Ratio);
    let discrete = trajectory(
        Representation::Discrete,
        Branch::ElbowUp,
        StrategyKind::Ratio,
    );
    assert!(
        t.header.notes.iter().any(|n| n.contains("p_99")),
        "{:?}",
        t.header.notes
    );
    let chord_end = discrete.header.span.end;
    // True arc length to p_99 exceeds the chord sum, by little.
    assert!(t.header.span.end > chord_end && t.header.span.end < chord_end * 1.001);
}

#[test]
fn a_file_whose_lambda_does_not_increase_is_refused_by_the_validator() {
    let mut file = trajectory(
        Representation::Smooth,
        Branch::ElbowUp,
        StrategyKind::Reachability,
    );
    let limits = file.header.limits.clone();
    file.samples.lambda.swap(5, 6);
    let err = validate(&file, None, &limits, &ValidateSettings::default()).unwrap_err();
    assert!(err.to_string().contains("strictly increasing"), "{err}");
    file.samples.lambda.swap(5, 6);
    file.samples.lambda[0] = f64::NAN;
    assert!(validate(&file, None, &limits, &ValidateSettings::default()).is_err());
}

#[test]
fn a_header_with_joint_ranges_for_another_joint_count_is_refused() {
    let mut file = trajectory(
        Representation::Smooth,
        Branch::ElbowUp,
        StrategyKind::Reachability,
    );
    let limits = file.header.limits.clone();
    let wide = JointRange {
        lower: -10.0,
        upper: 10.0,
    };
    file.header.arm.joint_limits = Some(vec![wide; 3]);
    let report = validate(&file, None, &limits, &ValidateSettings::default()).unwrap();
    assert_eq!(report.joint_limit_excess, Some(0.0));
    file.header.arm.joint_limits = Some(vec![wide; 2]);
    let err = validate(&file, None, &limits, &ValidateSettings::default()).unwrap_err();
    assert!(
        err.to_string().contains("2 joint ranges for 3 joints"),
        "{err}"
    );
}

#[test]
fn a_chord_longer_than_its_arc_fails_beyond_the_rounding_slack() {
    // On a straight line the tip's chord between samples is Δλ up to rounding, so moving one
    // λ_k up by δ makes the next chord exceed its Δλ by δ. The validator allows 1e-9·Δλ plus
    // 1e-12 of the reach (3.5 m here).
    let line = "line:1.0,0.5,2.0,1.0".parse().unwrap();
    let study = Study::s_letter().unwrap().with_generated(&line).unwrap();
    let mut file = reachability_file(&study);
    let limits = file.header.limits.clone();
    let settings = ValidateSettings::default();
    let chord_failure = |file: &TrajectoryFile| {
        validate(file, None, &limits, &settings)
            .unwrap()
            .failures
            .iter()
            .any(|f| f.contains("farther than the arc length"))
    };
    assert!(!chord_failure(&file));
    let lambda = file.samples.lambda.clone();
    let step = lambda[11] - lambda[10];
    let slack = 1e-9 * step + 1e-12 * 3.5;
    file.samples.lambda[10] = lambda[10] + 0.5 * slack;
    assert!(!chord_failure(&file), "within the slack");
    file.samples.lambda[10] = lambda[10] + 2.0 * slack;
    assert!(chord_failure(&file), "past the slack");
    file.samples.lambda[10] = lambda[10] + 0.1 * step;
    assert!(chord_failure(&file), "a tenth of the spacing");
}

/// A written position a whole turn off, with its velocity as it was, is a jump that no joint
/// within its velocity limit makes between two points 0.01 s apart, and the validator says so
/// from the positions and times alone (a re-traced path that took the same wrong turn would
/// agree with it). The trajectory as written moves at most v̄·Δt between points.
#[test]
fn a_position_a_whole_turn_off_fails_as_a_step_the_velocity_limit_cannot_make() {
    let study = rest_to_rest_study();
    let (path, _) = study.joint_path().unwrap();
    let mut file = reachability_file(&study);
    let limits = file.header.limits.clone();
    let settings = ValidateSettings::default();
    let report = validate(&file, Some(&path), &limits, &settings).unwrap();
    assert!(report.passed(), "{:?}", report.failures);
    assert!(
        report.position_steps > 0.9 && report.position_steps <= 1.0 + 1e-9,
        "{}",
        report.position_steps
    );
    let k = file.points.len() / 2;
    file.points[k].positions[2] += std::f64::consts::TAU;
    let report = validate(&file, Some(&path), &limits, &settings).unwrap();
    assert!(report.position_steps > 100.0, "{}", report.position_steps);
    assert!(
        report
            .failures
            .iter()
            .any(|f| f.contains("as far as the velocity limit allows")),
        "{:?}",
        report.failures
    );
}

#[test]
fn a_limit_broken_only_at_the_points_is_reported_with_its_reason() {
    // Without the path, the points come from the file, the re-check between samples from the
    // samples' q′ and q″: where only the points break a limit, the path has a feature the grid
    // does not resolve, and the message says so. Here one written acceleration is doubled; a
    // smooth file's accelerations cannot be compared with a joint path from its samples alone.
    let mut study = rest_to_rest_study();
    study.representation = Representation::Smooth;
    let mut file = reachability_file(&study);
    let limits = file.header.limits.clone();
    let settings = ValidateSettings::default();
    let clean = validate(&file, None, &limits, &settings).unwrap();
    assert!(clean.passed(), "{:?}", clean.failures);
    assert_eq!(clean.acceleration_mismatch, None);
    let (j, i) = file
        .points
        .iter()
        .enumerate()
        .flat_map(|(j, p)| {
            p.accelerations
                .iter()
                .enumerate()
                .map(move |(i, a)| (j, i, a.abs()))
        })
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(j, i, _)| (j, i))
        .unwrap();
    file.points[j].accelerations[i] *= 2.0;
    let report = validate(&file, None, &limits, &settings).unwrap();
    assert_eq!(report.failures.len(), 1, "{:?}", report.failures);
    let failure = &report.failures[0];
    assert!(
        failure.starts_with("joint acceleration at the points")
            && failure.contains(&format!("on joint {}", i + 1))
            && failure.contains("use more samples"),
        "{failure}"
    );
    // With the path re-traced, the doubled value is a point that disagrees with it, and the
    // message does not blame the grid.
    let (path, _) = study.joint_path().unwrap();
    let report = validate(&file, Some(&path), &limits, &settings).unwrap();
    let doubled = file.points[j].accelerations[i].abs() / 2.0;
    let mismatch = report.acceleration_mismatch.unwrap();
    assert!((mismatch - doubled).abs() < 1e-9, "{mismatch} {doubled}");
    assert_eq!(report.failures.len(), 2, "{:?}", report.failures);
    assert!(report.failures[0].starts_with("accelerations differ from q′λ̈ + q″λ̇²"));
    assert!(
        report.failures[1].starts_with("joint acceleration at the points")
            && !report.failures[1].contains("use more samples"),
        "{:?}",
        report.failures
    );
}

#[test]
fn a_file_on_another_grid_is_re_traced_on_its_own_samples() {
    // A file written on a uniform grid (as pacer did before its samples moved onto the
    // curve's knots, or as another writer may): the validator re-traces the path at the
    // file's own λ, so the file passes; re-traced on today's default grid, its samples would
    // not match the path.
    let study = rest_to_rest_study();
    let curve = pacer::geometry::SmoothPath::fit(&study.points).unwrap();
    let lambdas: Vec<f64> = curve
        .sample_uniform(curve.course_span(), 300)
        .unwrap()
        .iter()
        .map(|g| g.lambda)
        .collect();
    let path = study.joint_path_at(&lambdas).unwrap();
    let problem = pacer::solver::Problem::new(&path, &study.limits).unwrap();
    let profile = StrategyKind::BarrierMinTime
        .build()
        .solve(&problem)
        .unwrap();
    let info = pacer::solver::trajectory::RunInfo {
        path_source: study.path_source.clone(),
        dt: 0.01,
        point_times: pacer::solver::trajectory::PointTimes::Uniform,
        executable: true,
        notes: Vec::new(),
    };
    let file = pacer::solver::trajectory::build(&problem, &profile, &info).unwrap();
    let file = TrajectoryFile::from_json_str(&file.to_json_string().unwrap()).unwrap();
    let settings = ValidateSettings::default();
    let from_header = Study::from_header(&file.header, None).unwrap().unwrap();
    let own = from_header.joint_path_at(&file.samples.lambda).unwrap();
    let report = validate(&file, Some(&own), &study.limits, &settings).unwrap();
    assert!(report.passed(), "{:?}", report.failures);
    assert!(report.pose_mismatch.unwrap() < 1e-12);
    // Samples that stop short of the header's span fail, though each matches the path.
    let mut short = file.clone();
    short.header.span.end += 0.01;
    let report = validate(&short, Some(&own), &study.limits, &settings).unwrap();
    assert_eq!(report.failures.len(), 1, "{:?}", report.failures);
    assert!(report.failures[0].starts_with("the samples run over lambda"));
    let (default_grid, _) = from_header.joint_path().unwrap();
    let report = validate(&file, Some(&default_grid), &study.limits, &settings).unwrap();
    assert!(!report.passed());
    assert!(report.failures[0].starts_with("samples differ from the path's inverse kinematics"));
}

#[test]
fn a_trajectory_at_rest_writes_its_zeros_without_a_sign() {
    // Rest to rest, the first and last points have q̇ = q′·0: where q′ < 0 that product is
    // -0.0, which a planner would read as 0 but which a text diff shows. The file writes 0.
    let study = rest_to_rest_study();
    let file = reachability_file(&study);
    for p in [&file.points[0], file.points.last().unwrap()] {
        assert!(
            p.velocities
                .iter()
                .all(|v| v.to_bits() == 0.0_f64.to_bits()),
            "{:?}",
            p.velocities
        );
    }
    let text = file.to_json_string().unwrap();
    assert!(
        !text.contains("-0.0,") && !text.contains("-0.0]"),
        "a signed zero"
    );
}

/// Points on the samples: every sample time is a point, the steps between two samples are
/// even and at most `dt`, the file still passes pacer's validator, and a controller's cubics
/// through the points (positions and velocities) hold ā, where the same cubics through the
/// uniform points do not (they span the jumps of q̈ at the samples).
#[test]
fn points_on_the_samples_keep_a_cubic_controller_within_the_limits() {
    use pacer::solver::joint_trajectory::{check, JointTrajectory};
    use pacer::solver::trajectory::PointTimes;

    let mut study = rest_to_rest_study();
    study.samples = Some(300);
    let dt = 0.005;
    let cubic_worst = |file: &TrajectoryFile| {
        let plain = JointTrajectory::from_json_str(&file.to_json_string().unwrap())
            .unwrap()
            .without_accelerations();
        let report = check(&plain, &study.limits, &ValidateSettings::default()).unwrap();
        report.acceleration_between_points.unwrap().ratio
    };
    let uniform = reachability_file(&study);
    study.point_times = PointTimes::Samples;
    let run = study
        .run(&[StrategyKind::Reachability], dt)
        .unwrap()
        .remove(0);
    let file = TrajectoryFile::from_json_str(&run.trajectory.to_json_string().unwrap()).unwrap();
    assert_eq!(file.header.point_times, PointTimes::Samples);
    assert!(file.header.validation.as_ref().unwrap().passed());
    let times: Vec<f64> = file.points.iter().map(|p| p.time_from_start).collect();
    let samples = &file.samples.time;
    let mut at = 0;
    for w in samples.windows(2) {
        assert_eq!(times[at], w[0]);
        let steps = times[at..].iter().take_while(|&&t| t < w[1]).count();
        let step = (w[1] - w[0]) / steps as f64;
        assert!(step <= dt * (1.0 + 1e-12), "step {step}");
        for j in 1..steps {
            let gap = times[at + j] - times[at + j - 1];
            assert!((gap - step).abs() < 1e-12, "{gap} {step}");
        }
        at += steps;
    }
    assert_eq!(
        (times[at], at + 1),
        (samples[samples.len() - 1], times.len())
    );
    let (on_samples, on_uniform) = (cubic_worst(&file), cubic_worst(&uniform));
    assert!(on_samples <= 1.0 + 1e-3, "{on_samples}");
    assert!(on_uniform > 1.1, "{on_uniform}");
}

/// The rest-to-rest study on the S path at N = 15, too coarse a grid to put a sample on every
/// knot of the curve (more than ten lie inside intervals), with points on the samples and the
/// knot crossings.
fn coarse_study_with_points_on_the_knots() -> Study {
    use pacer::solver::trajectory::PointTimes;

    let mut study = rest_to_rest_study();
    study.samples = Some(15);
    study.point_times = PointTimes::Samples;
    let (path, _) = study.joint_path().unwrap();
    let inside = (0..14)
        .flat_map(|k| path.knots_in(k))
        .filter(|knot| knot.fraction < 1.0 - 1e-9)
        .count();
    assert!(inside > 10, "{inside} knots inside intervals");
    study
}

/// On a grid too coarse to put a sample on every knot of the curve (the S path at N = 15), q″
/// and so q̈ jump inside intervals too, where the path crosses a knot. With a point only on the
/// samples, the cubic segment across such a crossing broke ā by half (1.50 at dt = 0.0014, 1.59
/// at 0.05: a fraction of the jump at any step). With a point on each crossing too, the cubics'
/// error falls with the step, as on fine grids.
#[test]
fn points_on_the_samples_and_the_knots_between_them_keep_cubics_on_coarse_grids() {
    use pacer::solver::joint_trajectory::{check, JointTrajectory};

    let study = coarse_study_with_points_on_the_knots();
    let cubic_worst = |dt: f64| {
        let run = study
            .run(&[StrategyKind::Reachability], dt)
            .unwrap()
            .remove(0);
        assert!(run.trajectory.header.validation.as_ref().unwrap().passed());
        let plain = JointTrajectory::from_json_str(&run.trajectory.to_json_string().unwrap())
            .unwrap()
            .without_accelerations();
        let report = check(&plain, &study.limits, &ValidateSettings::default()).unwrap();
        report.acceleration_between_points.unwrap().ratio
    };
    let (coarse, fine) = (cubic_worst(0.02), cubic_worst(0.002));
    assert!(fine <= 1.0 + 1e-3, "{fine}");
    assert!(
        fine - 1.0 < 0.2 * (coarse - 1.0).max(1e-4),
        "{coarse} → {fine}"
    );
}

/// Where the profile crosses a knot inside an interval, q″ (and so q̈) jumps, and the point
/// written there opens the segment that follows. It carries the accelerations of the piece of
/// the curve after the knot, as the samples do, so that the forward difference of the written
/// velocities over each segment gives back the acceleration at its first point. Its values had
/// come from mapping its time back to λ, which by rounding took either side: on the S path at
/// N = 15 the difference was off by up to 1.87 rad/s² at ā = 1 (0.003 now).
#[test]
fn a_point_on_a_knot_carries_the_accelerations_of_the_segment_it_opens() {
    let study = coarse_study_with_points_on_the_knots();
    let dt = 0.002;
    let run = study
        .run(&[StrategyKind::Reachability], dt)
        .unwrap()
        .remove(0);
    let file = run.trajectory;
    let report = file.header.validation.as_ref().unwrap();
    assert!(report.passed(), "{:?}", report.failures);
    assert!(report.acceleration_mismatch.unwrap() < 1e-12);
    let mut worst: f64 = 0.0;
    for w in file.points.windows(2) {
        let h = w[1].time_from_start - w[0].time_from_start;
        for i in 0..3 {
            let forward = (w[1].velocities[i] - w[0].velocities[i]) / h;
            worst = worst.max((forward - w[0].accelerations[i]).abs());
        }
    }
    // The difference's own error is h/2 · |q⃛| (q⃛ of order 1 rad/s³ here); the jumps at the
    // knots are of order ā.
    assert!(worst < 0.01, "{worst}");
}

/// A smooth file lists its curve's knots (`samples.knots`, with q″ from both sides), so that
/// a validator without the path file models the joint path piece by piece between the samples
/// and the knots. Without them the Hermite model of q′ took q″ from after each knot as its
/// slope before the knot too, and the S path's own `reachability` file failed from its samples
/// alone: q̇ off by 1.2e-2 rad/s, ā broken 2.8 times between samples.
#[test]
fn a_smooth_file_passes_from_its_samples_alone() {
    let study = rest_to_rest_study();
    let file = reachability_file(&study);
    let limits = file.header.limits.clone();
    let settings = ValidateSettings::default();
    assert!(
        file.samples.knots.len() > 90,
        "{}",
        file.samples.knots.len()
    );
    let alone = validate(&file, None, &limits, &settings).unwrap();
    assert!(alone.passed(), "{:?}", alone.failures);
    assert!(
        alone.velocity_mismatch < 1e-4,
        "{}",
        alone.velocity_mismatch
    );
    let between = alone.acceleration_between_samples.unwrap().ratio;
    assert!(between < 1.0 + 1e-4, "{between}");
    // A file written before the knots were listed still reads (with none).
    let mut json: serde_json::Value =
        serde_json::from_str(&file.to_json_string().unwrap()).unwrap();
    json["samples"].as_object_mut().unwrap().remove("knots");
    let older = TrajectoryFile::from_json_str(&json.to_string()).unwrap();
    assert!(older.samples.knots.is_empty());
    // A knot outside the interval it names is refused.
    let mut bad = file.clone();
    bad.samples.knots[3].interval += 2;
    let err = validate(&bad, None, &limits, &settings).unwrap_err();
    assert!(err.to_string().contains("samples knot 3"), "{err}");
}
