//! The study commands: `demo`, `plot`, `ik-check`, `compare` and `sweep`.

use super::*;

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
            assert!(gap < 5e-3, "{r}");
            if r["strategy"] == "qp-smooth" {
                // It gives up time for smoothness, within its default budget of 0.05 %,
                assert!(gap > 0.0 && gap < 5e-4, "{r}");
                // and says how much, in a note the table refers to.
                let notes = r["notes"].as_array().unwrap();
                assert!(
                    notes
                        .iter()
                        .any(|n| n.as_str().unwrap().contains("gives up")),
                    "{r}"
                );
            }
            assert!(r["worst_ratio"].as_f64().unwrap() <= 1.0 + 1e-3, "{r}");
        }
    }
    // Each grid's set-up time: the same in every row of the grid (its strategies share it).
    for grid in rows.chunks(StrategyKind::ALL.len()) {
        let setup = grid[0]["setup_s"].as_f64().unwrap();
        assert!(setup > 0.0, "{}", grid[0]);
        assert!(grid.iter().all(|r| r["setup_s"].as_f64() == Some(setup)));
    }
    let o = pacer(&["compare", "--samples", "300"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for kind in StrategyKind::ALL {
        assert!(text.contains(kind.name()), "{text}");
    }
    assert!(
        text.lines().any(|l| l.starts_with(
            "set-up of each grid's problem (shared by its strategies, not in wall): N = 300 "
        )),
        "{text}"
    );
    let o = pacer(&["compare", "--amax", "1", "--samples", "300"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.lines()
            .any(|l| l.starts_with("qp-smooth") && l.contains("solved [")),
        "{text}"
    );
    assert!(
        text.lines().any(|l| l.starts_with('[')
            && l.contains("qp-smooth, N = 300: qp-smooth (W = ")
            && l.contains("from a time budget of 0.05 %")),
        "{text}"
    );
    // A weight of its own instead, or a budget of its own (not both).
    for (flag, value, said) in [
        ("--smooth", "0.01", "(W = 0.01 s/(m/s²)²)"),
        ("--smooth-budget", "0.01", "from a time budget of 1 %"),
    ] {
        let o = pacer(&["compare", "--amax", "1", "--samples", "300", flag, value]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(text.contains(said), "{text}");
    }
    let both = [
        "compare",
        "--amax",
        "1",
        "--smooth",
        "0.01",
        "--smooth-budget",
        "0.01",
    ];
    let o = pacer(&both);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}

/// `--repeat K` solves each strategy K times and reports the median wall times: the same
/// profiles as one run. K = 0 is refused.
#[test]
fn compare_repeats_each_solve_for_its_wall_time() {
    let run = |repeat: &str| -> Vec<Value> {
        let o = pacer(&[
            "compare",
            "--amax",
            "1",
            "--samples",
            "200",
            "--repeat",
            repeat,
            "--json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let rows: Value = serde_json::from_slice(&o.stdout).unwrap();
        rows.as_array().unwrap().clone()
    };
    let (once, thrice) = (run("1"), run("3"));
    assert_eq!(once.len(), thrice.len());
    for (a, b) in once.iter().zip(&thrice) {
        assert_eq!(a["strategy"], b["strategy"]);
        assert_eq!(a["duration"], b["duration"], "{a} {b}");
        assert_eq!(a["iterations"], b["iterations"], "{a} {b}");
        assert!(b["runtime_s"].as_f64().unwrap() >= 0.0, "{b}");
        assert!(b["setup_s"].as_f64().unwrap() > 0.0, "{b}");
    }
    let o = pacer(&["compare", "--repeat", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("--repeat"), "{}", stderr(&o));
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
