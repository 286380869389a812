use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{Branch, JointPath, PlanarArm};
use pacer::solver::{Limits, Problem};
use pacer::study::S_LETTER_JSON;
use std::hint::black_box;
fn main() {
    let points = PathPoints::from_json_str(S_LETTER_JSON).unwrap();
    let curve = SmoothPath::fit(&points).unwrap();
    let span = curve.course_span();
    let arm = PlanarArm::course_arm();
    let limits = Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))
        .and_then(|l| l.with_amax(vec![1.0; 3]))
        .unwrap();
    let path = JointPath::smooth(
        &arm,
        curve.clone(),
        span,
        1000,
        Side::Right,
        Branch::ElbowUp,
    )
    .unwrap();
    for _ in 0..40000 {
        black_box(Problem::new(&path, &limits).unwrap());
    }
}
