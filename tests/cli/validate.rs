//! `pacer validate`: pacer's files, broken ones, plain joint trajectories as a controller runs
//! them, and a trajectory file moved away from its path file.

use super::*;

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
