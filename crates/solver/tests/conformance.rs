//! One conformance suite for the `Strategy` trait, run against every strategy pacer ships and
//! against fakes that break the contract on purpose (so that the suite is seen to catch them).
//!
//! The contract, on a feasible problem: `solve` succeeds; there is one finite, non-negative
//! λ̇ per sample, at most the pointwise bound there (but for `lp-per-sample` on a redundant
//! arm, see below); given boundary speeds are met; and an
//! executable strategy's profile lies in `reachability`'s controllable sets, holds every limit
//! between the samples (its own re-check and the trajectory file's validator agree) and is not
//! shorter than the time optimum of the rows (`socp-min-time`'s duration, less solver
//! tolerance).
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::{generated_path, limits, s_path};
use pacer_kinematics::{Branch, JointPath};
use pacer_solver::trajectory::{self, RunInfo};
use pacer_solver::validate::{validate, ValidateSettings};
use pacer_solver::{Limits, Problem, RawProfile, Reachability, SolveError, Strategy, StrategyKind};

/// Relative slack on a limit, as the validator's default.
const LIMIT_TOL: f64 = 1e-3;

/// Relative slack below the time optimum (Clarabel's tolerances).
const OPTIMUM_TOL: f64 = 1e-6;

/// What `strategy` breaks of the contract on `problem`, one line each; `optimum` is the
/// minimum time of the rows.
fn breaches(strategy: &dyn Strategy, problem: &Problem<'_>, optimum: f64) -> Vec<String> {
    let name = strategy.name();
    let profile = match strategy.solve(problem) {
        Ok(p) => p,
        Err(e) => return vec![format!("{name}: solve failed on a feasible problem: {e}")],
    };
    let mut out = Vec::new();
    let n = problem.len();
    if profile.lambda_dot.len() != n {
        out.push(format!(
            "{name}: {} speeds for {n} samples",
            profile.lambda_dot.len()
        ));
        return out;
    }
    // The pointwise bound is the joint path's. On a redundant arm a strategy that is not
    // executable may choose other joint velocities (`lp-per-sample`), and go faster.
    let bounded = strategy.executable() || !problem.path().is_redundant();
    for (k, &v) in profile.lambda_dot.iter().enumerate() {
        if !(v.is_finite() && v >= 0.0) {
            out.push(format!("{name}: speed {v} at sample {k}"));
        } else if bounded && v > problem.bound(k) * (1.0 + 1e-6) {
            out.push(format!(
                "{name}: speed {v} above the bound {} at sample {k}",
                problem.bound(k)
            ));
        }
    }
    let limits = problem.limits();
    for (which, given, k) in [
        ("start", limits.start_speed, 0),
        ("end", limits.end_speed, n - 1),
    ] {
        if let Some(s) = given {
            let got = profile.lambda_dot[k];
            if (got - s).abs() > 1e-9 * s.max(1.0) {
                out.push(format!("{name}: {which} speed {got}, given {s}"));
            }
        }
    }
    if !strategy.executable() {
        return out;
    }
    // Every profile that holds the rows lies in the controllable sets of the backward pass.
    match Reachability.controllable_sets(problem) {
        Ok(sets) => {
            for (k, (set, &v)) in sets.iter().zip(&profile.lambda_dot).enumerate() {
                let b = v * v;
                let slack = 1e-6 * set.hi.max(1e-6);
                if b < set.lo - slack || b > set.hi + slack {
                    out.push(format!(
                        "{name}: b = {b} at sample {k} outside its controllable set [{}, {}]",
                        set.lo, set.hi
                    ));
                    break;
                }
            }
        }
        Err(e) => out.push(format!("no controllable sets on a feasible problem: {e}")),
    }
    let worst = profile.check.worst();
    if worst.is_nan() || worst > 1.0 + LIMIT_TOL {
        out.push(format!(
            "{name}: re-check finds a limit at {worst} of itself"
        ));
    }
    let info = RunInfo {
        path_source: "conformance".into(),
        dt: profile.duration / 500.0,
        point_times: trajectory::PointTimes::Uniform,
        executable: true,
        notes: Vec::new(),
    };
    match trajectory::build(problem, &profile, &info).and_then(|file| {
        validate(
            &file,
            Some(problem.path()),
            limits,
            &ValidateSettings::default(),
        )
    }) {
        Ok(report) => out.extend(
            report
                .failures
                .iter()
                .map(|f| format!("{name}: the validator says: {f}")),
        ),
        Err(e) => out.push(format!("{name}: no trajectory file: {e}")),
    }
    if profile.duration.is_nan() || profile.duration < optimum * (1.0 - OPTIMUM_TOL) {
        out.push(format!(
            "{name}: duration {} below the optimum {optimum}",
            profile.duration
        ));
    }
    out
}

/// The problems the suite runs on: (what, joint path, limits).
fn cases() -> Vec<(&'static str, JointPath, Limits)> {
    let arc = "arc:1.0,0.5,1.0,0,3.0";
    vec![
        (
            "S path, velocity only, free ends",
            s_path(Branch::ElbowUp, 200),
            limits(3, None, None, None),
        ),
        (
            "S path elbow-down, amax 1, rest to rest",
            s_path(Branch::ElbowDown, 200),
            limits(3, Some(1.0), Some(0.0), Some(0.0)),
        ),
        (
            "arc, amax 2, moving ends",
            generated_path(arc, &[1.5, 1.5, 0.5], 150),
            limits(3, Some(2.0), Some(0.1), Some(0.05)),
        ),
        (
            "4-link arm on an arc, amax 1, rest to rest",
            generated_path(arc, &[1.2, 1.0, 0.8, 0.5], 150),
            limits(4, Some(1.0), Some(0.0), Some(0.0)),
        ),
    ]
}

fn optimum(problem: &Problem<'_>) -> f64 {
    StrategyKind::SocpMinTime
        .build()
        .solve(problem)
        .unwrap()
        .duration
}

#[test]
fn every_shipped_strategy_keeps_the_contract() {
    for (what, path, limits) in cases() {
        let problem = Problem::new(&path, &limits).unwrap();
        let optimum = optimum(&problem);
        for kind in StrategyKind::ALL {
            let strategy = kind.build();
            assert_eq!(strategy.name().parse::<StrategyKind>(), Ok(kind));
            let found = breaches(strategy.as_ref(), &problem, optimum);
            assert!(found.is_empty(), "{what}: {found:#?}");
        }
    }
}

/// Executable by its word, built from `socp-min-time`'s profile: faster by `factor`, with the
/// start speed replaced, short of its last sample, or failing outright.
struct Fake {
    name: &'static str,
    factor: f64,
    start: Option<f64>,
    short: bool,
    fail: bool,
}

impl Strategy for Fake {
    fn name(&self) -> &'static str {
        self.name
    }

    fn executable(&self) -> bool {
        true
    }

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        if self.fail {
            return Err(SolveError::Native {
                strategy: self.name,
                message: "gave up".into(),
            });
        }
        let mut raw = StrategyKind::SocpMinTime.build().speeds(problem)?;
        for v in &mut raw.lambda_dot {
            *v *= self.factor;
        }
        if let Some(s) = self.start {
            raw.lambda_dot[0] = s;
        }
        if self.short {
            raw.lambda_dot.pop();
        }
        Ok(raw)
    }
}

#[test]
fn fakes_that_break_the_contract_are_caught() {
    let (_, path, limits) = cases().swap_remove(1);
    let problem = Problem::new(&path, &limits).unwrap();
    let optimum = optimum(&problem);
    let fake = |name, factor, start| Fake {
        name,
        factor,
        start,
        short: false,
        fail: false,
    };
    let short = Fake {
        short: true,
        ..fake("short", 1.0, None)
    };
    let gives_up = Fake {
        fail: true,
        ..fake("gives-up", 1.0, None)
    };
    // Each fake, and a piece of what the suite must say about it.
    for (strategy, says) in [
        (fake("too-fast", 1.02, None), "below the optimum"),
        (fake("too-fast", 1.02, None), "re-check finds a limit"),
        (fake("too-fast", 1.02, None), "the validator says"),
        (fake("too-fast", 1.02, None), "outside its controllable set"),
        (
            fake("moving-start", 1.0, Some(0.05)),
            "start speed 0.05, given 0",
        ),
        (fake("nan", f64::NAN, None), "the speed NaN m/s at sample 0"),
        (short, "short returned 199 speeds for 200 samples"),
        (gives_up, "gives-up: gave up"),
    ] {
        let found = breaches(&strategy, &problem, optimum);
        assert!(
            found.iter().any(|b| b.contains(says)),
            "{}: {found:#?}",
            strategy.name
        );
    }
    // And the unbroken fake keeps it.
    let honest = fake("honest", 1.0, None);
    let found = breaches(&honest, &problem, optimum);
    assert!(found.is_empty(), "{found:#?}");
}
