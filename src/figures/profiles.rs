//! The speed figure: the pointwise bound with the joint that sets it, and every strategy's
//! profile under it.

use crate::error::PacerError;
use crate::plot::{Figure, Series, Style};
use crate::study::Study;
use pacer_solver::{ControllableSet, Problem, Reachability, StrategyKind};

pub(super) fn profiles(study: &Study) -> Result<Figure, PacerError> {
    let (joint_path, _) = study.joint_path()?;
    let problem = Problem::new(&joint_path, &study.limits)?;
    let lambda = problem.lambda();
    let bound: Vec<[f64; 2]> = (0..problem.len())
        .map(|k| [lambda[k], problem.bound(k)])
        .collect();
    let mut figure = Figure::new(
        "Path speed: every strategy under the pointwise bound",
        "λ [m]",
        "λ̇ [m/s]",
    )
    .with(Series::new("bound min v̄/|q′|", bound, Style::Dashed));
    // Where each joint sets the bound, marked on it (about 120 marks in all).
    let every = (problem.len() / 120).max(1);
    for joint in 0..study.arm.joints() {
        let marks: Vec<[f64; 2]> = (0..problem.len())
            .filter(|&k| problem.active_joints()[k] == joint && k % every == 0)
            .map(|k| [lambda[k], problem.bound(k)])
            .collect();
        if !marks.is_empty() {
            figure = figure.with(Series::new(
                format!("joint {} active", joint + 1),
                marks,
                Style::Dots,
            ));
        }
    }
    // With acceleration limits or boundary speeds the controllable sets of the backward pass
    // lie under the bound: the top of each is the fastest speed from which the end can still
    // be reached, and every executable profile stays between bottom and top.
    let limits = &study.limits;
    if limits.amax.is_some() || limits.start_speed.is_some() || limits.end_speed.is_some() {
        if let Ok(sets) = Reachability.controllable_sets(&problem) {
            // λ̇ = √b, no higher than the bound (the top is 1e30 where no limit bounds it).
            let edge = |b: fn(&ControllableSet) -> f64| -> Vec<[f64; 2]> {
                sets.iter()
                    .enumerate()
                    .map(|(k, s)| [lambda[k], b(s).sqrt().min(problem.bound(k))])
                    .collect()
            };
            figure = figure.with(Series::new(
                "controllable set (top)",
                edge(|s| s.hi),
                Style::Dashed,
            ));
            if sets.iter().any(|s| s.lo > 0.0) {
                figure = figure.with(Series::new(
                    "controllable set (bottom)",
                    edge(|s| s.lo),
                    Style::Dashed,
                ));
            }
        }
    }
    // On the problem already posed above (not a second joint path per figure).
    for kind in StrategyKind::ALL {
        if let Ok(p) = study.strategy(kind)?.solve(&problem) {
            let pts = p
                .lambda
                .iter()
                .zip(&p.lambda_dot)
                .map(|(l, v)| [*l, *v])
                .collect();
            figure = figure.with(Series::new(kind.name(), pts, Style::Line));
        }
    }
    Ok(figure)
}
