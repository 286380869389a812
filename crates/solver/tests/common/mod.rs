//! What the tests of this crate share: the shipped S-letter path, the S path traced by the
//! course arm, and uniform limits. (Each test file uses a part of it.)

use pacer_geometry::{PathPoints, Side};
use pacer_kinematics::{Branch, JointPath};
use pacer_solver::Limits;

/// The unit tests' tracing of paths, shared.
#[path = "../../src/traced.rs"]
mod traced;

#[allow(unused_imports)]
pub(crate) use traced::traced_points;

/// The project's `data/<name>`, a path file.
fn data(name: &str) -> PathPoints {
    let file = format!("{}/../../data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(file).expect("shipped data");
    PathPoints::from_json_str(&text).expect("valid path")
}

/// The project's `data/s_letter_path.json`.
#[allow(dead_code)]
pub fn s_letter() -> PathPoints {
    traced::s_letter()
}

/// The project's `data/near_cusp_sine.json`, a test input with a near-cusp in its first piece.
#[allow(dead_code)]
pub fn near_cusp_sine() -> PathPoints {
    data("near_cusp_sine.json")
}

/// The project's `data/wiggle_between_knots.json`, a test input whose spline wiggles between
/// its knots.
#[allow(dead_code)]
pub fn wiggle_between_knots() -> PathPoints {
    data("wiggle_between_knots.json")
}

/// The project's `data/zero_crossing_line.json`, a test input along which every q′ changes
/// sign inside one interval.
#[allow(dead_code)]
pub fn zero_crossing_line() -> PathPoints {
    data("zero_crossing_line.json")
}

/// The S-letter curve traced by the course arm on `n` samples, tool on the right-hand normal.
#[allow(dead_code)]
pub fn s_path(branch: Branch, n: usize) -> JointPath {
    traced::s_path(branch, n)
}

/// ±1 rad/s on each of `joints` joints, ±`amax` rad/s² if given, and the boundary speeds.
#[allow(dead_code)]
pub fn limits(joints: usize, amax: Option<f64>, start: Option<f64>, end: Option<f64>) -> Limits {
    let limits = Limits::new(vec![1.0; joints], start, end).expect("limits");
    match amax {
        Some(a) => limits.with_amax(vec![a; joints]).expect("limits"),
        None => limits,
    }
}

/// The generated path `spec` (`pacer trace --path-gen` syntax) traced elbow-up on `n` samples
/// by an arm with `links`, tool on the right-hand normal, over the default span.
#[allow(dead_code)]
pub fn generated_path(spec: &str, links: &[f64], n: usize) -> JointPath {
    generated_path_on(spec, links, n, Side::Right)
}

/// [`generated_path`] with the tool on the normal of `side`.
#[allow(dead_code)]
pub fn generated_path_on(spec: &str, links: &[f64], n: usize, side: Side) -> JointPath {
    traced::traced(spec, links, n, side, Branch::ElbowUp)
}

/// Asserts that two profiles (λ̇ per sample) agree at every sample within `rel` of the first;
/// `what` names the case in the message.
#[allow(dead_code)]
pub fn assert_same_speeds(expected: &[f64], got: &[f64], rel: f64, what: &str) {
    assert_eq!(expected.len(), got.len(), "{what}");
    for (k, (a, b)) in expected.iter().zip(got).enumerate() {
        assert!(
            (a - b).abs() <= rel * a,
            "{what}, sample {k}: {a} against {b}"
        );
    }
}
