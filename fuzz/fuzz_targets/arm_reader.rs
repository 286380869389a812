//! Any bytes as an arm file: reading it and tracing a short line with the arm must return
//! errors, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{ArmFile, Branch, JointPath};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = ArmFile::from_json_str(text) else {
        return;
    };
    let arm = file.arm;
    let q = vec![0.3; arm.joints()];
    let _ = arm.forward(&q);
    let _ = arm.jacobian(&q);
    let reach = arm.reach();
    let points = PathPoints::new(
        (0..6)
            .map(|i| [0.5 * reach, 0.05 * reach * f64::from(i)])
            .collect(),
    );
    let Ok(points) = points else {
        return;
    };
    let Ok(curve) = SmoothPath::fit(&points) else {
        return;
    };
    let span = curve.course_span();
    let _ = JointPath::smooth_seeded(
        &arm,
        curve,
        span,
        16,
        Side::Right,
        Branch::ElbowUp,
        file.seed.as_deref(),
    );
});
