//! Bad input: one line on stderr, exit code 2, no panic and no output file, for every case of
//! the README's table.

use super::*;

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
            "a bare list of points",
            write("bare.json", "[[2, 0], [2.1, 0.1], [2.2, 0.2], [2.3, 0.3]]"),
            "invalid type: sequence, expected {\"x\"",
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
            "a bare list for an arm file",
            "arm-bare.json",
            "[[1.5, 1.5, 0.5]]",
            "expected an arm object",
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
            "negative time budget",
            vec![
                "--amax",
                "1",
                "--strategy",
                "qp-smooth",
                "--smooth-budget",
                "-0.01",
            ],
            "qp-smooth: time budget -0.01 must be finite and non-negative",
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
