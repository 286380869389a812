//! `pacer trace`: the trajectory file, standard output, the default strategy, acceleration
//! limits, smoothing, generated paths, redundant arms, and the solver problem saved and replayed.

use super::*;

#[test]
fn trace_writes_a_trajectory_file_and_a_summary_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("t.json");
    let o = pacer(&[
        "trace",
        "--strategy",
        "lp-whole",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("duration") && err.contains("slowest point") && err.contains("joint"));
    let t = read_json(&file);
    assert_eq!(t["format"], "pacer-trajectory/1");
    assert_eq!(t["header"]["strategy"], "lp-whole");
    assert_eq!(t["header"]["branch"], "elbow-up");
    assert_eq!(t["header"]["normal"], "right");
    assert_eq!(t["header"]["representation"], "smooth");
    assert_eq!(t["joint_names"].as_array().unwrap().len(), 3);
    let verdict = &t["header"]["validation"]["failures"];
    assert!(verdict.as_array().unwrap().is_empty(), "{verdict}");
    let duration = t["header"]["duration"].as_f64().unwrap();
    let points = t["points"].as_array().unwrap();
    let last = points.last().unwrap()["time_from_start"].as_f64().unwrap();
    assert!((last - duration).abs() < 1e-12);
    assert!((points[1]["time_from_start"].as_f64().unwrap() - 0.01).abs() < 1e-12);
    for key in [
        "lambda",
        "q",
        "dq_dlambda",
        "d2q_dlambda2",
        "bound",
        "lambda_dot",
        "lambda_ddot",
        "time",
    ] {
        assert_eq!(t["samples"][key].as_array().unwrap().len(), 1000, "{key}");
    }
}

#[test]
fn trace_to_stdout_with_discrete_course_samples() {
    let o = pacer(&[
        "trace",
        "--representation",
        "discrete",
        "--strategy",
        "ratio",
        "--branch",
        "elbow-down",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(t["samples"]["lambda"].as_array().unwrap().len(), 100);
    assert_eq!(t["header"]["executable"], false);
    assert!(!t["header"]["validation"]["failures"]
        .as_array()
        .unwrap()
        .is_empty());
    assert!(
        t["header"]["velocity_check"]["between_samples"]
            .as_f64()
            .unwrap()
            > 1.1
    );
}

#[test]
fn a_reader_that_goes_away_ends_the_output_quietly() {
    // `pacer trace | head -c 100`, `pacer validate FILE | head -1`: the reader closes the pipe
    // before pacer writes. Rust ignores SIGPIPE, so each write fails with a broken pipe; that
    // must neither panic nor count as an error, and `validate` still says by its exit code
    // whether the file passed.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("ratio.json");
    let o = pacer(&[
        "trace",
        "--strategy",
        "ratio",
        "--samples",
        "100",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let closed = |args: &[&str]| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_pacer"))
            .args(args)
            .env("RUST_BACKTRACE", "0")
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        child.wait_with_output().unwrap()
    };
    for (args, code) in [
        (vec!["trace", "--samples", "300"], 0),
        (vec!["compare", "--samples", "50"], 0),
        (vec!["validate", file.to_str().unwrap()], 1),
        (vec!["ik-check", "--samples", "50"], 0),
        (vec!["sweep", "--help"], 0),
    ] {
        let o = closed(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!err.contains("error"), "{args:?}: {err}");
    }
}

/// Without `--strategy`, `trace` takes `socp-min-time`, with `--amax` or without. On this
/// coarse grid (a line traced by a 4-link arm, N = 20) `lp-whole`'s max Σ b_k leaves one sample
/// nearly at rest: a 483 226 s profile, too long for the 0.01 s time step, where the time
/// optimum is 16.9 s. With velocity limits alone, on a tight sine at N = 25 (a random sweep's
/// case; on its uniform grid), it was the default and gave 76 837 s where the optimum is 26.3 s.
#[test]
fn trace_defaults_to_the_time_optimum_with_or_without_acceleration_limits() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("v.json");
    let o = pacer(&[
        "trace",
        "--path-gen",
        "sine:0.958,-0.341,1.465,0.220,0.524",
        "--samples",
        "25",
        "--vmax",
        "1.153",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = read_json(&file);
    assert_eq!(t["header"]["strategy"], "socp-min-time");
    let duration = t["header"]["duration"].as_f64().unwrap();
    assert!(duration > 26.0 && duration < 26.6, "{duration}");
    let file = dir.path().join("t.json");
    let args = [
        "trace",
        "--path-gen",
        "line:1.0,-1.0,1.0,1.5",
        "--links",
        "1.2,1.0,0.8,0.5",
        "--amax",
        "1",
        "--samples",
        "20",
    ];
    let o = pacer(&[&args[..], &["--out", file.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = read_json(&file);
    assert_eq!(t["header"]["strategy"], "socp-min-time");
    let duration = t["header"]["duration"].as_f64().unwrap();
    assert!(duration > 16.0 && duration < 17.5, "{duration}");
    let verdict = &t["header"]["validation"]["failures"];
    assert!(verdict.as_array().unwrap().is_empty(), "{verdict}");
}

/// A 4-link arm's minimum-norm flow turns sharply near λ = 230.77 m of this 250 m line (the
/// arm passes close to a straight elbow; q″ reaches about 130 rad/m² within a few centimetres,
/// against 0.3 elsewhere), much narrower than an interval. Integrated in fixed steps the turn
/// was invisible to the rows: every profile held them, but the written points broke ā by 45 %
/// at N = 300 and still failed at N = 4000. The integration's error control now hands the turn
/// to the rows as cuts, and every file passes on grids as coarse as N = 100.
#[test]
fn a_sharp_turn_of_a_redundant_flow_between_the_samples_is_held() {
    let dir = tempfile::tempdir().unwrap();
    for (samples, strategy) in [("100", "barrier-min-time"), ("300", "reachability")] {
        let file = dir.path().join(format!("t{samples}.json"));
        let o = pacer(&[
            "trace",
            "--path-gen",
            "line:100,-100,100,150",
            "--links",
            "120,100,80,50",
            "--amax",
            "1",
            "--samples",
            samples,
            "--strategy",
            strategy,
            "--out",
            file.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains("validation passes"), "{}", stderr(&o));
        let v = pacer(&["validate", file.to_str().unwrap()]);
        assert!(v.status.success(), "{}", stderr(&v));
    }
}

#[test]
fn trace_with_acceleration_limits_is_rest_to_rest_and_holds_them() {
    let o = pacer(&[
        "trace",
        "--amax",
        "2",
        "--strategy",
        "reachability",
        "--samples",
        "500",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t: Value = serde_json::from_slice(&o.stdout).unwrap();
    let v = t["samples"]["lambda_dot"].as_array().unwrap();
    assert_eq!(v[0].as_f64(), Some(0.0));
    assert_eq!(v[v.len() - 1].as_f64(), Some(0.0));
    assert_eq!(t["header"]["limits"]["amax"][0].as_f64(), Some(2.0));
    assert!(
        t["header"]["velocity_check"]["acceleration"]["ratio"]
            .as_f64()
            .unwrap()
            <= 1.0 + 1e-3
    );
    assert!(stderr(&o).contains("qddot"));
    let o = pacer(&["trace", "--samples", "100,200"]);
    assert_eq!(o.status.code(), Some(2));
    let o = pacer(&["trace", "--amax", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("acceleration limit"));
}

/// A case a random sweep found: a smoothed sine path (a knot at each of its points) on a grid
/// coarser than the knots, so that samples sit on knots. The validator evaluated the end of
/// an interval past the knot there, where λ_k + Δλ rounds an ulp beyond λ_{k+1}, and so with
/// the q″ of the next piece: every executable strategy's file "broke" ā by 21 %. Seen from its
/// own side, each holds ā.
#[test]
fn profiles_on_samples_at_knots_pass_the_validator() {
    let o = pacer(&[
        "compare",
        "--path-gen",
        "sine:1.157,-0.173,1.266,0.100,0.602",
        "--smoothing",
        "0.0009",
        "--vmax",
        "11.94,9.743,0.5006",
        "--amax",
        "3.152,0.07924,0.006562",
        "--samples",
        "50",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    for r in rows.as_array().unwrap() {
        assert!(r["error"].is_null(), "{r}");
        if r["executable"].as_bool().unwrap() {
            assert!(r["worst_ratio"].as_f64().unwrap() <= 1.0 + 1e-3, "{r}");
        }
    }
}

#[test]
fn smoothing_keeps_the_points_within_the_tolerance_and_is_rebuilt_by_validate() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("smooth.json");
    let o = pacer(&[
        "trace",
        "--smoothing",
        "1e-4",
        "--amax",
        "1",
        "--strategy",
        "reachability",
        "--samples",
        "1000",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let header = &read_json(&file)["header"];
    let worst = header["smoothing"]["worst_deviation"].as_f64().unwrap();
    assert!(worst > 0.0 && worst <= 1e-4, "{worst}");
    assert_eq!(header["smoothing"]["tolerance"].as_f64(), Some(1e-4));
    assert!(header["validation"]["failures"]
        .as_array()
        .unwrap()
        .is_empty());
    // The validator re-traces the smoothed curve from the header: the poses match.
    validate_passing(&file);
    for bad in [
        vec!["trace", "--smoothing", "0"],
        vec!["trace", "--smoothing", "nan"],
        vec![
            "trace",
            "--smoothing",
            "1e-4",
            "--representation",
            "discrete",
        ],
    ] {
        let o = pacer(&bad);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
        assert_eq!(
            stderr(&o).trim().lines().count(),
            1,
            "{bad:?}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn generated_paths_trace_validate_and_refuse_bad_specs() {
    let dir = tempfile::tempdir().unwrap();
    for spec in [
        "line:2,-1,2,1",
        "arc:0,0,2.2,-0.6,0.6,40",
        "sine:1.2,0,1.2,0.1,0.4",
    ] {
        let file = dir.path().join("g.json");
        let o = pacer(&[
            "trace",
            "--path-gen",
            spec,
            "--amax",
            "2",
            "--strategy",
            "reachability",
            "--out",
            file.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{spec}: {}", stderr(&o));
        let header = &read_json(&file)["header"];
        assert_eq!(
            header["path_source"]
                .as_str()
                .unwrap()
                .parse::<pacer::geometry::PathGen>(),
            spec.parse()
        );
        // validate regenerates the path from the spec and re-traces it.
        validate_passing(&file);
    }
    for bad in ["line:0,0", "circle:0,0,1", "line:1,1,1,1", "line:9,0,10,0"] {
        let o = pacer(&["trace", "--path-gen", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert_eq!(
            stderr(&o).trim().lines().count(),
            1,
            "{bad}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn a_redundant_arm_from_a_file_traces_and_validates() {
    let dir = tempfile::tempdir().unwrap();
    let arm = dir.path().join("arm4.json");
    std::fs::write(
        &arm,
        r#"{"links": [1.2, 1.0, 0.8, 0.5], "joint_limits": [[-7, 7], [-3, 3], [-7, 7], [-7, 7]]}"#,
    )
    .unwrap();
    let file = dir.path().join("t.json");
    let o = pacer(&[
        "trace",
        "--arm",
        arm.to_str().unwrap(),
        "--amax",
        "2",
        "--strategy",
        "reachability",
        "--samples",
        "600",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("validation passes"), "{}", stderr(&o));
    let t = read_json(&file);
    assert_eq!(t["joint_names"].as_array().unwrap().len(), 4);
    assert_eq!(t["header"]["arm"]["seed"].as_array().unwrap().len(), 4);
    assert_eq!(t["header"]["arm"]["joint_limits"][1]["upper"], 3.0);
    assert_eq!(t["points"][0]["positions"].as_array().unwrap().len(), 4);
    // validate re-traces the redundant path from the header's seed: the same samples.
    let report = validate_passing(&file);
    assert_eq!(report["joint_limit_excess"].as_f64(), Some(0.0));
    // The joint-angle figure draws each joint's range.
    let svg = dir.path().join("angles.svg");
    let o = pacer(&[
        "plot",
        "joint-angles",
        "--arm",
        arm.to_str().unwrap(),
        "--samples",
        "300",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("q2 range [-3, 3]") && text.contains("q4"),
        "{text}"
    );
    // --links and --arm together are refused.
    let o = pacer(&["trace", "--arm", arm.to_str().unwrap(), "--links", "1,1,1"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn trace_saves_the_solver_problem_and_replay_solves_it_again() {
    let dir = tempfile::tempdir().unwrap();
    let (out, problem) = (dir.path().join("t.json"), dir.path().join("p.json"));
    let (out_s, problem_s) = (out.to_str().unwrap(), problem.to_str().unwrap());
    let o = pacer(&[
        "trace",
        "--amax",
        "1",
        "--samples",
        "200",
        "--strategy",
        "socp-min-time",
        "--out",
        out_s,
        "--save-solver-problem",
        problem_s,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("Clarabel's problem in {problem_s}")),
        "{}",
        stderr(&o)
    );
    let file = read_json(&out);
    let o = pacer(&["replay", problem_s, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let report: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(report["status"], "Solved");
    assert_eq!(report["iterations"], file["header"]["iterations"]);
    let (objective, duration) = (
        report["objective"].as_f64().unwrap(),
        file["header"]["duration"].as_f64().unwrap(),
    );
    assert!(
        (objective - duration).abs() < 1e-6 * duration,
        "{objective} {duration}"
    );
    assert_eq!(report["iterative_refinement"], false);
    // Refined: the same optimum, and the report says so.
    let o = pacer(&["replay", problem_s, "--refine", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let refined: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        (&refined["status"], &refined["iterative_refinement"]),
        (&Value::from("Solved"), &Value::from(true))
    );
    let again = refined["objective"].as_f64().unwrap();
    assert!(
        (again - objective).abs() < 1e-8 * objective,
        "{again} {objective}"
    );
    // Not solved within the iterations given: the report, and exit code 1.
    let o = pacer(&["replay", problem_s, "--max-iter", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("MaxIterations after 2 iterations"));
    // Not a problem file: one line, exit code 2.
    for (file, says) in [
        (out_s, "not a Clarabel problem"),
        ("/nonexistent/p.json", "No such file"),
    ] {
        let o = pacer(&["replay", file]);
        let err = stderr(&o);
        assert_eq!(
            (o.status.code(), err.trim().lines().count()),
            (Some(2), 1),
            "{err}"
        );
        assert!(err.contains(says), "{err}");
    }
}

/// The smooth representation's grid: velocity limits alone are posed at N uniform values of λ
/// (every knot of the curve then falls inside an interval), acceleration limits on the grid
/// with a sample on each knot; `--grid` chooses either, and is refused for the course method.
#[test]
fn the_grid_is_uniform_with_velocity_limits_alone_and_on_the_knots_with_accelerations() {
    let dir = tempfile::tempdir().unwrap();
    let traced = |extra: &[&str]| {
        let file = dir.path().join("g.json");
        let args = ["trace", "--samples", "300", "--strategy", "ratio"];
        let o = pacer(&[&args[..], extra, &["--out", file.to_str().unwrap()]].concat());
        assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
        let t = read_json(&file);
        let lambda: Vec<f64> = t["samples"]["lambda"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let knots: Vec<(usize, f64)> = t["samples"]["knots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| {
                let interval = k["interval"].as_u64().unwrap() as usize;
                (interval, k["lambda"].as_f64().unwrap())
            })
            .collect();
        (lambda, knots)
    };
    let uniform = |lambda: &[f64]| {
        let (n, first, last) = (lambda.len(), lambda[0], lambda[lambda.len() - 1]);
        lambda.iter().enumerate().all(|(k, &l)| {
            let at = first + (last - first) * k as f64 / (n - 1) as f64;
            (l - at).abs() <= 1e-12 * last
        })
    };
    let on_samples =
        |lambda: &[f64], knots: &[(usize, f64)]| knots.iter().all(|&(k, l)| l == lambda[k + 1]);
    for (extra, expect_uniform) in [
        (&[][..], true),
        (&["--amax", "1"][..], false),
        (&["--grid", "knots"][..], false),
        (&["--amax", "1", "--grid", "uniform"][..], true),
    ] {
        let (lambda, knots) = traced(extra);
        // The S path's curve has 98 knots inside the default span.
        assert!(knots.len() > 90, "{extra:?}: {}", knots.len());
        assert_eq!(uniform(&lambda), expect_uniform, "{extra:?}");
        assert_eq!(on_samples(&lambda, &knots), !expect_uniform, "{extra:?}");
        if expect_uniform {
            assert!(knots
                .iter()
                .all(|&(k, l)| lambda[k] < l && l < lambda[k + 1]));
        }
    }
    let o = pacer(&["trace", "--representation", "discrete", "--grid", "uniform"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--grid applies to the smooth representation"));
    let o = pacer(&["trace", "--grid", "chebyshev"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected uniform or knots"),
        "{}",
        stderr(&o)
    );
}

/// A generated line whose point count fits the sample count (108 segments in the span, 99
/// intervals) has knots on samples of the uniform grid. Those samples are put on their knots
/// exactly, so the file's knots lie in their intervals: `trace` used to fail its own check of
/// them ("samples knot 11 … must lie in its interval"), with a knot an ulp past its sample.
#[test]
fn knots_that_fall_on_uniform_samples_are_on_them_in_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("line.json");
    let o = pacer(&[
        "trace",
        "--path-gen",
        "line:-0.060,0.548,0.653,1.323,110",
        "--links",
        "0.916,1.050,0.476",
        "--normal",
        "left",
        "--samples",
        "100",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    validate_passing(&file);
    let samples = &read_json(&file)["samples"];
    let lambda = |k: usize| samples["lambda"][k].as_f64().unwrap();
    let knots = samples["knots"].as_array().unwrap();
    let on_samples = knots
        .iter()
        .filter(|kn| {
            let k = kn["interval"].as_u64().unwrap() as usize;
            kn["lambda"].as_f64().unwrap() == lambda(k + 1)
        })
        .count();
    // Every eleventh sample is on a knot (every twelfth): samples 11, 22, …, 88.
    assert_eq!(on_samples, 8, "{on_samples} knots on samples");
}

/// `trace` exits 1 when an executable strategy's file fails the validation it runs (here at a
/// tolerance of 1e-9, which the S path at N = 200 breaks by 1e-4 between its rows): the file is
/// written, with the report in its header, and the summary line says so. The same file passes
/// `validate` at the default tolerance, and fails it at that one. A pointwise strategy's file
/// fails by design and exits 0.
#[test]
fn trace_exits_1_when_an_executable_file_fails_its_validation() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("strict.json");
    let run = |strategy: &str, tol: &str| {
        pacer(&[
            "trace",
            "--amax",
            "1",
            "--samples",
            "200",
            "--strategy",
            strategy,
            "--tol",
            tol,
            "--out",
            file.to_str().unwrap(),
        ])
    };
    let o = run("reachability", "1e-9");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("validation FAILS"), "{}", stderr(&o));
    let header = &read_json(&file)["header"];
    let failures = header["validation"]["failures"].as_array().unwrap();
    assert!(
        failures
            .iter()
            .any(|f| f.as_str().unwrap().contains("joint acceleration")),
        "{failures:?}"
    );
    let path = file.to_str().unwrap();
    assert_eq!(pacer(&["validate", path]).status.code(), Some(0));
    let strict = pacer(&["validate", path, "--tol", "1e-9"]);
    assert_eq!(strict.status.code(), Some(1));
    let o = run("reachability", "1e-3");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run("ratio", "1e-3");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("validation FAILS"), "{}", stderr(&o));
    let o = run("reachability", "-1");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--tol -1"), "{}", stderr(&o));
}

/// Where the joints swing inside an interval faster than its samples show, the model check
/// cuts it at exact joint states until the cubic model of q′ holds, and the file passes its
/// validation:
/// - a sine of ten waves on 20 samples, where joint 1 swings inside the first interval: until
///   2026-12-21 the first cut was the last, and `socp-min-time`'s file broke ā at its points
///   (94.04 s; 114.46 s now);
/// - a spline with a near-cusp 5 cm into a path on 112 samples (found by `fuzz/`'s
///   `strategies` target), where the tool normal swings round within a millimetre and q′
///   reaches 500 rad/m: `barrier-min-time` broke ā by 3.4 times and v̄ by 1.9 between the
///   samples, and its points v̄ by 55 times (14 391 s; 35 911 s now, 262 exact states in the
///   first interval).
#[test]
fn a_swing_inside_an_interval_is_cut_until_its_model_holds() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("swing.json");
    let out = file.to_str().unwrap();
    let o = pacer(&[
        "trace",
        "--path-gen",
        "sine:0.375,0.358,1.339,0.170,0.320,31",
        "--links",
        "1.437,1.474,0.458",
        "--branch",
        "elbow-down",
        "--samples",
        "20",
        "--vmax",
        "2.459,4.686,2.851",
        "--amax",
        "9.108,4.824,4.326",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("validation passes"), "{}", stderr(&o));

    let path = dir.path().join("cusp.json");
    let points: Vec<[f64; 2]> = NEAR_CUSP.chunks(2).map(|p| [p[0], p[1]]).collect();
    std::fs::write(&path, serde_json::json!({ "points": points }).to_string()).unwrap();
    let o = pacer(&[
        "trace",
        "--path",
        path.to_str().unwrap(),
        "--links",
        "1.7066666666666666,1.7066666666666666,0.6705882352941177",
        "--normal",
        "left",
        "--samples",
        "112",
        "--vmax",
        "0.01",
        "--amax",
        "0.001",
        "--strategy",
        "barrier-min-time",
        "--dt",
        "1",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("validation passes"), "{}", stderr(&o));
    let duration = read_json(&file)["header"]["duration"].as_f64().unwrap();
    assert!(duration > 3.0e4, "{duration}");
}

/// The near-cusp path of [`a_swing_inside_an_interval_is_cut_until_its_model_holds`]: a steep
/// sine, x then y of each point, rounded to 4 decimals as the shipped data are.
#[rustfmt::skip]
const NEAR_CUSP: [f64; 78] = [
    -0.9983, 0.5469, -0.9509, 0.9452, -0.9036, 1.0852, -0.8562, 0.8759, -0.8088, 0.4533,
    -0.7614, 0.0913, -0.714, 0.0249, -0.6666, 0.2971, -0.6192, 0.7314, -0.5718, 1.0459,
    -0.5244, 1.0368, -0.477, 0.7099, -0.4296, 0.2772, -0.3822, 0.0195, -0.3348, 0.104,
    -0.2874, 0.4757, -0.24, 0.8937, -0.1926, 1.0867, -0.1452, 0.9295, -0.0978, 0.5242,
    -0.0504, 0.1336, -0.003, 0.0111, 0.0444, 0.2362, 0.0917, 0.6628, 0.1391, 1.0143,
    0.1865, 1.0626, 0.2339, 0.7763, 0.2813, 0.3413, 0.3287, 0.0396, 0.3761, 0.0671,
    0.4235, 0.4058, 0.4709, 0.836, 0.5183, 1.0788, 0.5657, 0.9765, 0.6131, 0.5955,
    0.6605, 0.1831, 0.7079, 0.0066, 0.7553, 0.1807, 0.8027, 0.5923,
];
