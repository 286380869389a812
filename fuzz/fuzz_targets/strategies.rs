//! Any bytes as a problem: an arc or a sine of a few points, a 3-link arm, a side and a
//! branch, a grid, per-joint velocity and acceleration limits over six decades and a start
//! speed. Tracing, posing and solving must return errors or profiles, never panic; every
//! profile of `reachability` and `barrier-min-time` must hold its limits (its own re-check
//! within 1e-3, the validator's default tolerance), and `barrier-min-time`, the optimum of the
//! rows, must not be longer than `reachability`'s greedy profile of the same rows.
//!
//! With `PACER_FUZZ_PRINT` set, each case is printed as a path file's JSON and `pacer trace`
//! flags, to replay a crash through the CLI (`seeds/strategies/near_cusp` is the first).
#![no_main]

use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{Branch, JointPath, PlanarArm};
use pacer::solver::{Limits, Problem, StrategyKind};

/// A number in [lo, hi], from 16 bits.
fn within(u: &mut Unstructured<'_>, lo: f64, hi: f64) -> Result<f64> {
    Ok(lo + (hi - lo) * f64::from(u.arbitrary::<u16>()?) / f64::from(u16::MAX))
}

/// 10^e for e in [lo, hi].
fn decades(u: &mut Unstructured<'_>, lo: f64, hi: f64) -> Result<f64> {
    Ok(10f64.powf(within(u, lo, hi)?))
}

fn points(u: &mut Unstructured<'_>) -> Result<Vec<[f64; 2]>> {
    let m = u.int_in_range(4..=40)?;
    let arc = u.arbitrary::<bool>()?;
    let (x0, y0) = (within(u, -1.0, 2.5)?, within(u, -2.0, 2.0)?);
    let (size, shape, phase) = (
        within(u, 0.05, 2.5)?,
        within(u, 0.1, 4.0)?,
        within(u, -3.2, 3.2)?,
    );
    Ok((0..m)
        .map(|i| {
            let f = i as f64 / (m - 1) as f64;
            let [x, y] = if arc {
                let a = phase + shape * f;
                [x0 + size * a.cos(), y0 + size * a.sin()]
            } else {
                [
                    x0 + size * f,
                    y0 + 0.3 * size * (6.3 * f / shape.max(0.2)).sin(),
                ]
            };
            // The shipped data's rounding.
            [(x * 1e4).round() / 1e4, (y * 1e4).round() / 1e4]
        })
        .collect())
}

fn case(u: &mut Unstructured<'_>) -> Result<()> {
    let points = points(u)?;
    let links = vec![
        within(u, 0.3, 2.0)?,
        within(u, 0.3, 2.0)?,
        within(u, 0.05, 0.8)?,
    ];
    let side = if u.arbitrary::<bool>()? {
        Side::Left
    } else {
        Side::Right
    };
    let branch = if u.arbitrary::<bool>()? {
        Branch::ElbowUp
    } else {
        Branch::ElbowDown
    };
    let samples = u.int_in_range(8..=300)?;
    let vmax = (0..3)
        .map(|_| decades(u, -2.0, 3.0))
        .collect::<Result<Vec<_>>>()?;
    let amax = (0..3)
        .map(|_| decades(u, -3.0, 3.0))
        .collect::<Result<Vec<_>>>()?;
    let start = if u.arbitrary::<bool>()? {
        0.0
    } else {
        within(u, 0.0, 0.2)?
    };

    if std::env::var_os("PACER_FUZZ_PRINT").is_some() {
        eprintln!("{{\"points\": {points:?}}}\n--links {links:?} --normal {side:?} --branch {branch:?} --samples {samples} --vmax {vmax:?} --amax {amax:?} --start-speed {start}");
    }
    let (Ok(points), Ok(arm)) = (PathPoints::new(points), PlanarArm::new(links)) else {
        return Ok(());
    };
    let Ok(curve) = SmoothPath::fit(&points) else {
        return Ok(());
    };
    let span = curve.course_span();
    let Ok(path) = JointPath::smooth(&arm, curve, span, samples, side, branch) else {
        return Ok(());
    };
    let Ok(limits) = Limits::new(vmax, Some(start), Some(0.0)).and_then(|l| l.with_amax(amax))
    else {
        return Ok(());
    };
    let Ok(problem) = Problem::new(&path, &limits) else {
        return Ok(());
    };
    let mut durations = Vec::new();
    for kind in [StrategyKind::Reachability, StrategyKind::BarrierMinTime] {
        if let Ok(profile) = kind.build().solve(&problem) {
            let worst = profile.check.worst();
            assert!(
                worst <= 1.0 + 1e-3,
                "{}: a limit broken, ratio {worst}",
                kind.name()
            );
            durations.push(profile.duration);
        }
    }
    if let [greedy, optimum] = durations[..] {
        assert!(
            optimum <= greedy * (1.0 + 1e-6),
            "barrier-min-time {optimum} s is longer than reachability {greedy} s"
        );
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = case(&mut Unstructured::new(data));
});
