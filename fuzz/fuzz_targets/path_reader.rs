//! Any bytes as a path file: reading, fitting and tracing must return errors, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{Branch, JointPath, PlanarArm};
use pacer::solver::{Limits, Problem, StrategyKind};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(points) = PathPoints::from_json_str(text) else {
        return;
    };
    let arm = PlanarArm::course_arm();
    let _ = JointPath::discrete(&arm, &points, None, Side::Right, Branch::ElbowUp);
    let Ok(curve) = SmoothPath::fit(&points) else {
        return;
    };
    let span = curve.course_span();
    if let Ok(path) = JointPath::smooth(&arm, curve, span, 64, Side::Left, Branch::ElbowDown) {
        let limits = Limits::uniform(3, 1.0).expect("valid limits");
        if let Ok(problem) = Problem::new(&path, &limits) {
            let _ = StrategyKind::Reachability.build().solve(&problem);
        }
    }
});
