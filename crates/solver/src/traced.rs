//! Paths traced by an arm, for the tests' problems (the integration tests include this file
//! in their common module).

use pacer_geometry::{PathGen, PathPoints, Side, SmoothPath};
use pacer_kinematics::{Branch, JointPath, PlanarArm};

/// The path `spec` (`pacer trace --path-gen` syntax) traced on `n` samples by an arm with
/// `links`, the tool on the normal of `side`, over the default span.
pub(crate) fn traced(spec: &str, links: &[f64], n: usize, side: Side, branch: Branch) -> JointPath {
    let points = spec
        .parse::<PathGen>()
        .expect("spec")
        .points()
        .expect("points");
    traced_points(&points, links, n, side, branch)
}

/// As [`traced`], through the smooth curve of `points`.
pub(crate) fn traced_points(
    points: &PathPoints,
    links: &[f64],
    n: usize,
    side: Side,
    branch: Branch,
) -> JointPath {
    let curve = SmoothPath::fit(points).expect("fit");
    let span = curve.course_span();
    let arm = PlanarArm::new(links.to_vec()).expect("arm");
    JointPath::smooth(&arm, curve, span, n, side, branch).expect("reachable")
}

/// The project's `data/s_letter_path.json`.
pub(crate) fn s_letter() -> PathPoints {
    PathPoints::from_json_str(include_str!("../../../data/s_letter_path.json"))
        .expect("S-letter data")
}

/// The S-letter curve traced by the course arm (1.5, 1.5, 0.5 m) on `n` samples, the tool on
/// the right-hand normal.
pub(crate) fn s_path(branch: Branch, n: usize) -> JointPath {
    traced_points(&s_letter(), &[1.5, 1.5, 0.5], n, Side::Right, branch)
}
