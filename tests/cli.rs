//! The `pacer` binary end to end: outputs on the shipped data, and bad input getting one line
//! on stderr, exit code 2 and no output file.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use pacer::solver::StrategyKind;
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn pacer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pacer"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file written")).expect("JSON")
}

/// `pacer validate FILE --json` on a file that must pass: its report, whose samples must match
/// the path re-traced from the header.
fn validate_passing(file: &Path) -> Value {
    let o = pacer(&["validate", file.to_str().unwrap(), "--json"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}: {text}", file.display());
    let report: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(report["pose_mismatch"].as_f64().unwrap() < 1e-9, "{report}");
    report
}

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

#[test]
fn bad_input_gets_one_line_exit_2_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let bad_json = dir.path().join("bad.json");
    std::fs::write(&bad_json, "{\"x\": [1, 2,\n").unwrap();
    let nan = dir.path().join("nan.json");
    std::fs::write(&nan, r#"{"points": [[0, 0], [1, 0], [2, 0], [3, "x"]]}"#).unwrap();
    let out = dir.path().join("out.json");
    let out_s = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--path", "/does/not/exist.json"], "No such file"),
        (vec!["--path", bad_json.to_str().unwrap()], "line 2"),
        (vec!["--path", nan.to_str().unwrap()], "invalid"),
        (vec!["--branch", "sideways"], "branch"),
        (vec!["--normal", "left"], "out of reach"),
        (vec!["--vmax", "0"], "zero velocity limit"),
        (vec!["--vmax", "1,2"], "2 limits given"),
        (
            vec!["--vmax", "1,2", "--amax", "1"],
            "2 limits given for an arm with 3 joints",
        ),
        (
            vec!["--amax", "1,2"],
            "2 acceleration limits given with 3 velocity limits",
        ),
        (vec!["--links", "1.5,-1,0.5"], "link 2 has length -1"),
        (vec!["--span", "2:1"], "empty"),
        (vec!["--span", "0:100"], "outside"),
        (vec!["--samples", "1"], "samples"),
        (
            vec!["--representation", "discrete", "--samples", "10"],
            "--samples",
        ),
        (vec!["--start-speed", "9"], "infeasible"),
        (vec!["--dt", "0"], "time step"),
        (vec!["--vmax", "1e-50"], "a 1.046e51 s trajectory"),
        (
            vec!["--vmax", "1e6"],
            "path speed of 1.535e6 m/s at sample 0",
        ),
        (vec!["--vmax", "1e200"], "above the 1e5 m/s"),
        (vec!["--strategy", "fastest"], "strategy"),
    ];
    for (args, expect) in cases {
        let mut all = vec!["trace", "--out", out_s];
        all.extend(&args);
        let o = pacer(&all);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} left an output file");
    }
    let o = pacer(&["trace", "--out", "/does/not/exist/t.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1);
}

#[test]
fn demo_writes_every_trajectory_and_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let o = pacer(&["demo", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("lp-per-sample") && table.contains("duration"));
    let summary = read_json(&dir.path().join("summary.json"));
    for rep in ["discrete", "smooth"] {
        for branch in ["elbow-up", "elbow-down"] {
            for strategy in ["ratio", "lp-per-sample", "lp-whole"] {
                let e = &summary[rep][branch][strategy];
                for key in ["duration", "min_bound", "min_bound_lambda", "runtime_s"] {
                    assert!(e[key].is_number(), "{rep}/{branch}/{strategy}/{key}");
                }
                let file = dir.path().join(format!("{rep}-{branch}-{strategy}.json"));
                assert_eq!(read_json(&file)["header"]["strategy"], strategy);
            }
            let d = |s: &str| summary[rep][branch][s]["duration"].as_f64().unwrap();
            assert!((d("ratio") - d("lp-per-sample")).abs() < 1e-5 * d("ratio"));
            assert!(d("lp-whole") >= d("ratio"));
        }
    }
    for figure in [
        "zero-configuration",
        "ik-solutions",
        "path",
        "poses",
        "tip",
        "profiles",
        "joint-angles",
        "joint-velocities",
        "joint-accelerations",
        "sweep-duration-scale",
        "sweep-bound-scale",
        "sweep-duration-offset",
        "sweep-bound-offset",
    ] {
        let svg = std::fs::read_to_string(dir.path().join(format!("{figure}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("polyline"),
            "{figure}"
        );
    }
}

#[test]
fn plot_draws_each_figure_with_labels_and_legend() {
    let dir = tempfile::tempdir().unwrap();
    for (kind, texts) in [
        ("path", vec!["x [m]", "y [m]", "normals", "points"]),
        (
            "profiles",
            vec![
                "λ [m]",
                "λ̇ [m/s]",
                "bound",
                "reachability",
                "joint 3 active",
                "controllable set (top)",
            ],
        ),
        ("joint-velocities", vec!["t [s]", "q̇ [rad/s]", "q̇1", "±v̄"]),
        (
            "zero-configuration",
            vec!["x [m]", "y [m]", "links and joints", "reach 3.50 m"],
        ),
        (
            "ik-solutions",
            vec!["x [m]", "random q", "elbow-up", "elbow-down", "seed 7"],
        ),
        (
            "poses",
            vec!["x [m]", "y [m]", "path", "elbow-up", "elbow-down"],
        ),
        (
            "tip",
            vec!["λ [m]", "tip position [m]", "x = FK(q)", "path y"],
        ),
        ("joint-angles", vec!["t [s]", "q [rad]", "q3"]),
        (
            "joint-accelerations",
            vec!["t [s]", "q̈ [rad/s²]", "q̈2", "±ā = 2 rad/s²"],
        ),
    ] {
        let out = dir.path().join(format!("{kind}.svg"));
        let o = pacer(&[
            "plot",
            kind,
            "--amax",
            "2",
            "--samples",
            "300",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{kind}: {}", stderr(&o));
        let svg = std::fs::read_to_string(&out).unwrap();
        for t in texts {
            assert!(svg.contains(t), "{kind}: {t}");
        }
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{kind}");
    }
    let o = pacer(&["plot", "histogram"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn ik_check_prints_every_method() {
    let o = pacer(&["ik-check", "--samples", "200", "--seed", "5", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: Value = serde_json::from_slice(&o.stdout).unwrap();
    let methods = r["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 4);
    for m in methods {
        assert!(m["worst_position_error"].as_f64().unwrap() < 1e-9, "{m}");
    }
    let o = pacer(&["ik-check", "--samples", "50"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for name in [
        "algebraic",
        "geometric",
        "gradient-descent",
        "levenberg-marquardt",
    ] {
        assert!(text.contains(name));
    }
}

#[test]
fn compare_runs_every_strategy_on_every_grid() {
    let o = pacer(&["compare", "--amax", "5", "--samples", "1000,1500", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 2 * StrategyKind::ALL.len());
    for r in rows {
        assert!(r["error"].is_null(), "{r}");
        if r["executable"].as_bool().unwrap() {
            let gap = r["gap"].as_f64().unwrap();
            if r["strategy"] == "qp-smooth" {
                assert!(gap > 0.0, "{r}"); // it gives up time for smoothness
                                           // and says how much, in a note the table refers to.
                let notes = r["notes"].as_array().unwrap();
                assert!(
                    notes
                        .iter()
                        .any(|n| n.as_str().unwrap().contains("gives up")),
                    "{r}"
                );
            } else {
                assert!(gap < 5e-3, "{r}");
            }
            assert!(r["worst_ratio"].as_f64().unwrap() <= 1.0 + 1e-3, "{r}");
        }
    }
    let o = pacer(&["compare", "--samples", "300"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for kind in StrategyKind::ALL {
        assert!(text.contains(kind.name()), "{text}");
    }
    let o = pacer(&["compare", "--amax", "1", "--samples", "300"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.lines()
            .any(|l| l.starts_with("qp-smooth") && l.contains("solved [")),
        "{text}"
    );
    assert!(
        text.lines()
            .any(|l| l.starts_with('[') && l.contains("qp-smooth, N = 300: qp-smooth (W = 0.01")),
        "{text}"
    );
}

/// A strategy that fails is a row with its error, on the grid it failed on: the discrete
/// representation's one grid (the S path's 100 samples), not N = 0.
#[test]
fn compare_reports_a_failed_strategy_on_its_grid() {
    let o = pacer(&[
        "compare",
        "--representation",
        "discrete",
        "--amax",
        "1",
        "--end-speed",
        "1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), StrategyKind::ALL.len());
    for r in rows {
        assert_eq!(r["samples"].as_u64(), Some(100), "{r}");
        assert!(r["duration"].is_null(), "{r}");
        let error = r["error"].as_str().unwrap();
        assert!(error.contains("end speed 1 m/s exceeds the bound"), "{r}");
    }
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

/// Without `--strategy`, `trace` takes `socp-min-time`, with `--amax` or without. On this
/// coarse grid (a line traced by a 4-link arm, N = 20) `lp-whole`'s max Σ b_k leaves one sample
/// nearly at rest: a 483 226 s profile, too long for the 0.01 s time step, where the time
/// optimum is 16.9 s. With velocity limits alone, on a tight sine at N = 25 (a random sweep's
/// case), it was the default and gave 307 578 s where the optimum is 27.3 s.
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
    assert!(duration > 27.0 && duration < 27.6, "{duration}");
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

#[test]
fn validate_passes_executable_files_and_catches_broken_ones() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.json");
    let o = pacer(&[
        "trace",
        "--amax",
        "2",
        "--strategy",
        "reachability",
        "--samples",
        "400",
        "--out",
        good.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = pacer(&["validate", good.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    // Tighter limits than the file was made for: it must fail, with exit code 1.
    let o = pacer(&["validate", good.to_str().unwrap(), "--vmax", "0.9"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("fails: joint velocity"));
    // A tampered velocity is inconsistent with the samples.
    let mut t: Value = read_json(&good);
    t["points"][100]["velocities"][0] = Value::from(0.95);
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, serde_json::to_string(&t).unwrap()).unwrap();
    let o = pacer(&["validate", bad.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let r: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(r["velocity_mismatch"].as_f64().unwrap() > 1e-3);
    // The pointwise bound, executed, breaks the limits between samples.
    let ratio = dir.path().join("ratio.json");
    pacer(&[
        "trace",
        "--strategy",
        "ratio",
        "--representation",
        "discrete",
        "--out",
        ratio.to_str().unwrap(),
    ]);
    assert_eq!(
        pacer(&["validate", ratio.to_str().unwrap()]).status.code(),
        Some(1)
    );
    let o = pacer(&[
        "validate",
        dir.path().join("missing.json").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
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
fn sweep_covers_every_configuration_and_both_branches() {
    let o = pacer(&[
        "sweep",
        "--scale-links",
        "0.8:1.2:3",
        // A negative offset as its own word, not taken for a flag.
        "--offset",
        "-0.2,0:0.1,0:4",
        "--samples",
        "300",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The progress line: rewritten in place on a terminal; to a pipe, as here, only the count.
    assert_eq!(stderr(&o), "sweep: 24 configurations\n");
    let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 3 * 4 * 2);
    let find = |scale: f64, dx: f64, branch: &str| {
        rows.iter()
            .find(|r| {
                (r["scale"].as_f64().unwrap() - scale).abs() < 1e-9
                    && (r["offset"][0].as_f64().unwrap() - dx).abs() < 1e-9
                    && r["branch"] == branch
            })
            .unwrap()
    };
    // 0.8× links cannot reach the S; the reason names the samples.
    let short = find(0.8, 0.0, "elbow-up");
    assert_eq!(short["reachable"], false);
    assert!(short["error"].as_str().unwrap().contains("out of reach"));
    // Moved 0.1 m away from the base the path leaves the reach near its end.
    assert_eq!(find(1.0, 0.1, "elbow-down")["reachable"], false);
    // Longer links: faster on average (mean bound up, duration down).
    let (base, long) = (find(1.0, 0.0, "elbow-up"), find(1.2, 0.0, "elbow-up"));
    assert!(long["mean_bound"].as_f64() > base["mean_bound"].as_f64());
    assert!(long["duration"].as_f64() < base["duration"].as_f64());
    // Nearer the base the slowest point is faster than at the edge of reach.
    let near = find(1.0, -0.2, "elbow-up");
    assert!(near["min_bound"].as_f64() > base["min_bound"].as_f64());
    let plots = tempfile::tempdir().unwrap();
    let o = pacer(&[
        "sweep",
        "--scale-links",
        "0.8:1.2:3",
        "--csv",
        "--plots",
        plots.path().to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(text.lines().count(), 1 + 3 * 2);
    for (name, texts) in [
        ("sweep-duration", vec!["link scale [×]", "duration [s]"]),
        ("sweep-bound", vec!["λ̇ bound [m/s]", "elbow-down"]),
    ] {
        let svg = std::fs::read_to_string(plots.path().join(format!("{name}.svg"))).unwrap();
        for t in texts.iter().chain(&["elbow-up", "no profile at 0.800"]) {
            assert!(svg.contains(t), "{name}: {t}");
        }
    }
    for bad in [
        vec!["sweep", "--scale-links", "1:2"],
        vec!["sweep", "--offset", "0,0:1:2"],
    ] {
        let o = pacer(&bad);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
}

/// The README's table of bad inputs: each gets exit code 2, one line on stderr that says what
/// is wrong, no panic, and no output file.
#[test]
fn every_bad_input_in_the_readme_table_gets_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let s_letter = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/s_letter_path.json"
    ))
    .unwrap();
    let files = [
        (
            "malformed",
            write("malformed.json", r#"{"x": [1, 2,, 3], "y": [1, 2, 3]}"#),
            "invalid path JSON",
        ),
        (
            "truncated",
            write("truncated.json", &s_letter[..200]),
            "EOF while parsing",
        ),
        (
            "wrong types",
            write(
                "types.json",
                r#"{"x": ["a", "b", "c", "d"], "y": [1, 2, 3, 4]}"#,
            ),
            "invalid type",
        ),
        (
            "empty arrays",
            write("empty.json", r#"{"x": [], "y": []}"#),
            "0 points",
        ),
        (
            "infinity",
            write(
                "inf.json",
                r#"{"x": [2, 2.1, 1e999, 2.3], "y": [0, 0.1, 0.2, 0.3]}"#,
            ),
            "out of range",
        ),
        (
            "huge",
            write(
                "huge.json",
                r#"{"x": [1e300, 2e300, 3e300, 4e300], "y": [0, 1, 2, 3]}"#,
            ),
            "beyond",
        ),
        (
            "mismatched",
            write("mismatch.json", r#"{"x": [1, 2, 3, 4], "y": [1, 2, 3]}"#),
            "4 x values but 3 y values",
        ),
        (
            "duplicate",
            write(
                "dup.json",
                r#"{"x": [2, 2.1, 2.1, 2.2, 2.3], "y": [0, 0.1, 0.1, 0.2, 0.3]}"#,
            ),
            "coincides",
        ),
        (
            "near duplicate",
            write(
                "near.json",
                r#"{"x": [2, 2.1, 2.1000000000000001, 2.2, 2.3], "y": [0, 0.1, 0.1, 0.2, 0.3]}"#,
            ),
            "coincides",
        ),
        (
            "doubles back",
            write(
                "back.json",
                r#"{"x": [2.0, 2.1, 2.2, 2.3, 2.2, 2.1], "y": [0, 0, 0, 0, 0, 0]}"#,
            ),
            "doubles back",
        ),
        (
            "cusp",
            write(
                "cusp.json",
                r#"{"x": [2.0, 2.1, 2.2, 2.1, 2.0], "y": [0, 0, 0, 0.005, 0.01]}"#,
            ),
            "doubles back",
        ),
        (
            "out of reach",
            write(
                "far.json",
                r#"{"x": [4, 4.1, 4.2, 4.3], "y": [0, 0.1, 0.2, 0.3]}"#,
            ),
            "out of reach",
        ),
        (
            "too few points",
            write("few.json", r#"{"x": [2, 2.1], "y": [0, 0.1]}"#),
            "at least 4",
        ),
        (
            "missing file",
            dir.path().join("none.json").to_str().unwrap().to_string(),
            "none.json",
        ),
    ];
    let out = dir.path().join("out.json");
    let out = out.to_str().unwrap();
    let mut cases: Vec<(String, Vec<String>, &str)> = files
        .iter()
        .map(|(name, file, says)| {
            (
                name.to_string(),
                vec!["trace".into(), "--path".into(), file.clone()],
                *says,
            )
        })
        .collect();
    for (name, file, text, says) in [
        (
            "malformed arm",
            "arm-bad.json",
            r#"{"links": [1, 1,"#,
            "invalid arm JSON",
        ),
        (
            "unknown arm field",
            "arm-field.json",
            r#"{"links": [1.5, 1.5, 0.5], "limits": []}"#,
            "unknown field",
        ),
        (
            "too many links",
            "arm-many.json",
            r#"{"links": [0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4]}"#,
            "at most 8 links",
        ),
        (
            "bad joint range",
            "arm-range.json",
            r#"{"links": [1.5, 1.5, 0.5], "joint_limits": [[-3, 3], [1, -1], [-3, 3]]}"#,
            "lower below upper",
        ),
        (
            "seed for a 3-link arm",
            "arm-seed.json",
            r#"{"links": [1.5, 1.5, 0.5], "seed": [0, 0, 0]}"#,
            "redundant arms",
        ),
        (
            "path leaves a joint range",
            "arm-tight.json",
            r#"{"links": [1.5, 1.5, 0.5], "joint_limits": [[-3.2, 3.2], [-3.2, -1.5], [-9, 9]]}"#,
            "leaves its range",
        ),
        (
            "two links for a path",
            "arm-two.json",
            r#"{"links": [2, 2]}"#,
            "at least 3 links",
        ),
    ] {
        cases.push((
            name.to_string(),
            vec![
                "trace".into(),
                "--arm".into(),
                write(file, text),
                "--vmax".into(),
                "1".into(),
            ],
            says,
        ));
    }
    for (name, args, says) in [
        (
            "zero limit",
            vec!["--vmax", "0"],
            "infeasible at sample 0 (lambda = 0.000000 m): joint 1 has a zero velocity limit",
        ),
        (
            "zero acceleration limit from a moving start",
            vec!["--amax", "1,0,1", "--start-speed", "0.1"],
            "acceleration limit of joint 2 is 0 and the path does not start at rest",
        ),
        (
            "negative limit",
            vec!["--vmax=-1"],
            "must be finite and not negative",
        ),
        // Negative values also as separate words, not taken for flags.
        (
            "negative limit, own word",
            vec!["--vmax", "-1"],
            "velocity limit of joint 1 is -1",
        ),
        (
            "negative acceleration limit in a list",
            vec!["--amax", "-2,1,1"],
            "acceleration limit of joint 1 is -2",
        ),
        (
            "negative time step",
            vec!["--amax", "1", "--dt", "-1"],
            "time step -1 s",
        ),
        (
            "negative start speed",
            vec!["--amax", "1", "--start-speed", "-0.1"],
            "start speed -0.1",
        ),
        (
            "negative smoothing tolerance",
            vec!["--smoothing", "-1"],
            "smoothing tolerance -1 m",
        ),
        (
            "negative smoothness weight",
            vec!["--amax", "1", "--strategy", "qp-smooth", "--smooth", "-1"],
            "qp-smooth: smoothness weight -1 must be finite and non-negative",
        ),
        (
            "infinite limit",
            vec!["--vmax", "inf"],
            "must be finite and not negative",
        ),
        (
            "zero acceleration limit",
            vec!["--amax", "0"],
            "joint 1 has a zero acceleration limit, and the path moves it here",
        ),
        ("wrong limit count", vec!["--vmax", "1,1"], "2 limits"),
        ("too few samples", vec!["--samples", "1"], "at least 2"),
        (
            "span outside the path",
            vec!["--span", "0:99"],
            "outside the path",
        ),
        ("empty span", vec!["--span", "3:2"], "empty"),
        (
            "singular path",
            vec!["--path-gen", "line:0.5,-1,0.5,1"],
            "singularity",
        ),
        (
            "unreachable start speed",
            vec!["--start-speed", "5"],
            "exceeds the bound",
        ),
        (
            "unwritable output",
            vec!["--out", "/nonexistent/dir/x.json"],
            "No such file",
        ),
        (
            "solver problem of a native strategy",
            vec!["--strategy", "reachability", "--save-solver-problem", out],
            "reachability hands Clarabel no single problem to save",
        ),
        (
            "unwritable solver problem",
            vec![
                "--amax",
                "1",
                "--samples",
                "100",
                "--save-solver-problem",
                "/nonexistent/dir/p.json",
            ],
            "solver problem file /nonexistent/dir/p.json",
        ),
    ] {
        let mut a = vec!["trace".to_string()];
        a.extend(args.iter().map(|s| s.to_string()));
        cases.push((name.to_string(), a, says));
    }
    for (name, mut args, says) in cases {
        if !args.iter().any(|a| a == "--out") {
            args.extend(["--out".to_string(), out.to_string()]);
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = pacer(&refs);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(says), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!Path::new(out).exists(), "{name}: wrote a file");
    }
}

/// A file whose points are on the samples already, and whose cubics still break ā (a large ā,
/// so a fast profile, at --dt 0.01): the header says which --dt should hold them, not to put
/// the points on the samples, and at that --dt the cubics pass.
#[test]
fn the_controller_note_of_points_on_the_samples_names_a_step_that_holds_the_cubics() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let out_s = out.to_str().unwrap();
    let trace = |dt: &str| {
        let o = pacer(&[
            "trace",
            "--vmax",
            "0.74",
            "--amax",
            "9.6",
            "--samples",
            "1000",
            "--strategy",
            "barrier-min-time",
            "--points",
            "samples",
            "--dt",
            dt,
            "--out",
            out_s,
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        read_json(&out)["header"]["notes"].to_string()
    };
    let cubics = |expected: i32| {
        let o = pacer(&[
            "validate",
            out_s,
            "--as-joint-trajectory",
            "--interpolation",
            "cubic",
        ]);
        assert_eq!(o.status.code(), Some(expected), "{}", stderr(&o));
    };
    let header = trace("0.01");
    cubics(1);
    assert!(!header.contains("--points samples keeps"), "{header}");
    let (_, rest) = header
        .split_once("falls as dt²: --dt ")
        .unwrap_or_else(|| panic!("{header}"));
    let dt = rest.split_whitespace().next().unwrap();
    assert!(dt.parse::<f64>().unwrap() < 0.01, "{dt}");
    let header = trace(dt);
    cubics(0);
    assert!(
        header.contains("cubics through positions and velocities hold them"),
        "{header}"
    );
}

/// pacer's points read as a plain joint trajectory: the same ratios at the points as pacer's
/// own validator finds, and between them the quintic a controller would run, which cannot
/// follow the jumps of q̈ of a time-optimal profile (see the README).
#[test]
fn validate_checks_plain_joint_trajectories_as_a_controller_runs_them() {
    let dir = tempfile::tempdir().unwrap();
    let (out, plain) = (dir.path().join("t.json"), dir.path().join("plain.json"));
    let (out_s, plain_s) = (out.to_str().unwrap(), plain.to_str().unwrap());
    let o = pacer(&["trace", "--amax", "1", "--samples", "300", "--out", out_s]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let own = validate_passing(&out);
    let o = pacer(&["validate", out_s, "--as-joint-trajectory", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let points: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(points["interpolation"], "quintic");
    for field in ["velocity_at_points", "acceleration_at_points"] {
        assert_eq!(points[field]["ratio"], own[field]["ratio"], "{field}");
    }
    let between = points["acceleration_between_points"]["ratio"]
        .as_f64()
        .unwrap();
    assert!(between > 1.1, "{points}");
    // The file's header says so.
    let notes = |file: &Value| file["header"]["notes"].to_string();
    let header = notes(&read_json(&out));
    assert!(
        header.contains(&format!("worst ratio {between:.4} with quintics"))
            && header.contains("--points samples keeps cubics within them"),
        "{header}"
    );
    // The same points without pacer's header: the limits must be given.
    let file = read_json(&out);
    let bare = serde_json::json!({"joint_names": file["joint_names"], "points": file["points"]});
    std::fs::write(&plain, bare.to_string()).unwrap();
    let o = pacer(&["validate", plain_s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("give --vmax"), "{}", stderr(&o));
    let o = pacer(&["validate", plain_s, "--vmax", "1", "--amax", "1", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let bare: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(bare, points);
    // Looser limits pass.
    let o = pacer(&["validate", plain_s, "--vmax", "1.01", "--amax", "2"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    // A cubic controller fails the uniform points too, and holds the points on the samples.
    let cubic = ["--as-joint-trajectory", "--interpolation", "cubic"];
    let o = pacer(&[&["validate", out_s][..], &cubic].concat());
    assert_eq!(o.status.code(), Some(1));
    let o = pacer(&[
        "trace",
        "--amax",
        "1",
        "--samples",
        "300",
        "--points",
        "samples",
        "--dt",
        "0.005",
        "--out",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(read_json(&out)["header"]["point_times"], "samples");
    let header = notes(&read_json(&out));
    assert!(
        header.contains("cubics through positions and velocities hold them"),
        "{header}"
    );
    validate_passing(&out);
    let o = pacer(&[&["validate", out_s][..], &cubic].concat());
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(text.contains("cubic interpolation (passes)"), "{text}");
    // No accelerations, no quintic.
    let file = read_json(&out);
    let points: Vec<Value> = file["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| serde_json::json!({"time_from_start": p["time_from_start"], "positions": p["positions"], "velocities": p["velocities"]}))
        .collect();
    let bare = serde_json::json!({"joint_names": file["joint_names"], "points": points});
    std::fs::write(&plain, bare.to_string()).unwrap();
    let o = pacer(&["validate", plain_s, "--vmax", "1", "--amax", "1"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let o = pacer(&[
        "validate",
        plain_s,
        "--vmax",
        "1",
        "--interpolation",
        "quintic",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("carry no accelerations"),
        "{}",
        stderr(&o)
    );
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

/// A trajectory and its path file copied together to another directory: `validate` finds
/// the path next to the trajectory when the name in the header no longer leads to it, and
/// says which file it re-traced.
#[test]
fn validate_finds_the_path_file_beside_a_moved_trajectory() {
    let (written, moved) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let path = written.path().join("arc.json");
    let points: Vec<[f64; 2]> = (0..40)
        .map(|j| {
            let a = 0.3 + 0.025 * f64::from(j);
            [2.2 * a.cos(), 2.2 * a.sin()]
        })
        .collect();
    std::fs::write(&path, serde_json::json!({ "points": points }).to_string()).unwrap();
    let file = written.path().join("t.json");
    let o = pacer(&[
        "trace",
        "--path",
        path.to_str().unwrap(),
        "--amax",
        "2",
        "--samples",
        "200",
        "--strategy",
        "reachability",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in ["arc.json", "t.json"] {
        std::fs::rename(written.path().join(name), moved.path().join(name)).unwrap();
    }
    let there = moved.path().join("t.json");
    validate_passing(&there);
    let o = pacer(&["validate", there.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    let beside = moved.path().join("arc.json");
    assert!(
        text.contains(&format!("re-traced from {}", beside.display())),
        "{text}"
    );
    // Without the path file, the samples alone (and the knots they list) still pass it.
    std::fs::remove_file(&beside).unwrap();
    let o = pacer(&["validate", there.to_str().unwrap(), "--json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let report: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(report["pose_mismatch"].is_null(), "{report}");
}
