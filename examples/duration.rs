//! An arm, a path and limits in a few lines: the minimum time with velocity and acceleration
//! limits, rest to rest, by two strategies.
//!
//! Run: `cargo run --release --example duration`.

use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{Branch, JointPath, PlanarArm};
use pacer::solver::{Limits, Problem, StrategyKind};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A gentle arc in front of the arm, tool held along the right-hand normal.
    let points: Vec<[f64; 2]> = (0..20)
        .map(|k| {
            let a = -0.6 + 1.2 * k as f64 / 19.0;
            [2.2 * a.cos(), 2.2 * a.sin()]
        })
        .collect();
    let curve = SmoothPath::fit(&PathPoints::new(points)?)?;
    let span = curve.course_span();
    let arm = PlanarArm::new(vec![1.5, 1.5, 0.5])?;
    let path = JointPath::smooth(&arm, curve, span, 1000, Side::Right, Branch::ElbowUp)?;

    // ±1 rad/s and ±2 rad/s² on every joint, from rest to rest.
    let limits = Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))?.with_amax(vec![2.0; 3])?;
    let problem = Problem::new(&path, &limits)?;
    for kind in [StrategyKind::Reachability, StrategyKind::SocpMinTime] {
        let profile = kind.build().solve(&problem)?;
        println!(
            "{:>14}: {:.4} s (worst limit ratio {:.4}, {:.2} ms)",
            profile.strategy,
            profile.duration,
            profile.check.worst(),
            profile.runtime_s * 1e3
        );
    }
    Ok(())
}
