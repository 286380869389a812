//! Every strategy on the same grids, side by side: the table people benchmarking
//! velocity-profile strategies read.

use crate::error::PacerError;
use crate::study::{GridProfiles, Study};
use crate::table;
use pacer_geometry::Representation;
use pacer_solver::{SolveStatus, StrategyKind};
use serde::Serialize;

/// One strategy on one grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareRow {
    /// Strategy name.
    pub strategy: String,
    /// Grid samples.
    pub samples: usize,
    /// Total time, seconds (`None` when the strategy failed).
    pub duration: Option<f64>,
    /// Relative gap to the shortest duration on this grid.
    pub gap: Option<f64>,
    /// How the profile was obtained (`None` when the strategy failed).
    pub status: Option<SolveStatus>,
    /// Solver iterations, where a solver ran.
    pub iterations: Option<u64>,
    /// Wall time of the strategy on the grid's posed problem, seconds (`None` when it
    /// failed). Posing the problem is not in it: see `setup_s`.
    pub runtime_s: Option<f64>,
    /// Wall time of posing the grid's problem (the caps and rows every strategy reads),
    /// seconds: shared by every strategy on the grid, so the same in each of its rows.
    pub setup_s: f64,
    /// Worst limit ratio found by the re-check (velocity and acceleration).
    pub worst_ratio: Option<f64>,
    /// Whether the strategy is meant to hold the limits over whole intervals.
    pub executable: bool,
    /// Why it failed, when it did.
    pub error: Option<String>,
    /// What the strategy had to say about its profile (a greedy pass that may not be
    /// time-optimal, the time a smoothing gives up, reduced solver accuracy).
    pub notes: Vec<String>,
}

/// Runs every strategy on each grid of `samples` (ignored for the discrete representation,
/// which has one grid), `repeat` times each, with the median wall times
/// ([`Study::profiles`]).
///
/// # Errors
/// Set-up errors of a grid (reach, span, limits) and a `repeat` of 0; a failing strategy is
/// a row, not an error.
pub fn compare(
    study: &Study,
    samples: &[usize],
    repeat: usize,
) -> Result<Vec<CompareRow>, PacerError> {
    let grids: Vec<Option<usize>> = match study.representation {
        Representation::Discrete => vec![None],
        Representation::Smooth => samples.iter().map(|&n| Some(n)).collect(),
    };
    let mut rows = Vec::new();
    for grid in grids {
        let mut s = study.clone();
        s.samples = grid;
        let GridProfiles {
            samples,
            setup_s,
            outcomes: results,
        } = s.profiles(&StrategyKind::ALL, repeat)?;
        let best = results
            .iter()
            .filter(|(kind, _)| kind.build().executable())
            .filter_map(|(_, r)| r.as_ref().ok().map(|p| p.duration))
            .fold(f64::INFINITY, f64::min);
        for (kind, result) in results {
            let executable = kind.build().executable();
            rows.push(match result {
                Ok(p) => CompareRow {
                    strategy: kind.name().into(),
                    samples,
                    duration: Some(p.duration),
                    gap: best.is_finite().then(|| (p.duration - best) / best),
                    status: Some(p.status),
                    iterations: p.iterations,
                    runtime_s: Some(p.runtime_s),
                    setup_s,
                    worst_ratio: Some(p.check.worst()),
                    executable,
                    error: None,
                    notes: p.notes,
                },
                Err(e) => CompareRow {
                    strategy: kind.name().into(),
                    samples,
                    duration: None,
                    gap: None,
                    status: None,
                    iterations: None,
                    runtime_s: None,
                    setup_s,
                    worst_ratio: None,
                    executable,
                    error: Some(e.to_string()),
                    notes: Vec::new(),
                },
            });
        }
    }
    Ok(rows)
}

/// The rows as a terminal table. The gap is to the shortest executable profile on the grid;
/// the pointwise bounds (`ratio`, `lp-per-sample`) come out shorter because they do not hold
/// the limits between samples, which their worst ratio shows. The wall time is each
/// strategy's own; a line under the table gives the time each grid's problem took to pose,
/// which its strategies share. A strategy's error, and what it had to say about its profile,
/// are numbered notes under that, referred to from the status cell (`failed [n]`,
/// `exact [n]`), so that one long message does not widen every row.
pub fn render(rows: &[CompareRow]) -> String {
    let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("-".to_string(), f);
    let mut notes: Vec<String> = Vec::new();
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let status = match &r.error {
                Some(_) => "failed".to_string(),
                None => r.status.map_or("-".into(), |s| s.name().to_string()),
            };
            let refs: Vec<String> = r
                .error
                .iter()
                .chain(&r.notes)
                .map(|text| {
                    // The line names the strategy already.
                    let prefix = format!("{}: ", r.strategy);
                    let text = text.strip_prefix(&prefix).unwrap_or(text);
                    notes.push(format!(
                        "[{}] {}, N = {}: {text}",
                        notes.len() + 1,
                        r.strategy,
                        r.samples
                    ));
                    notes.len().to_string()
                })
                .collect();
            let status = if refs.is_empty() {
                status
            } else {
                format!("{status} [{}]", refs.join(","))
            };
            vec![
                r.strategy.clone(),
                r.samples.to_string(),
                opt(r.duration, &|d| format!("{d:.6}")),
                opt(r.gap, &|g| format!("{:+.4}", 100.0 * g)),
                status,
                r.iterations.map_or("-".into(), |i| i.to_string()),
                opt(r.runtime_s, &|t| format!("{:.3}", 1e3 * t)),
                opt(r.worst_ratio, &|w| format!("{w:.4}")),
            ]
        })
        .collect();
    let mut out = table::render(
        &[
            "strategy",
            "N",
            "duration [s]",
            "gap [%]",
            "status",
            "iterations",
            "wall [ms]",
            "worst ratio",
        ],
        &cells,
    );
    // Rows come grouped by grid, in order; a grid's rows share its set-up time, so two grids
    // of the same N (`--samples 1000,1000`) are told apart by it.
    let mut setups: Vec<(usize, f64)> = Vec::new();
    for r in rows {
        if setups.last() != Some(&(r.samples, r.setup_s)) {
            setups.push((r.samples, r.setup_s));
        }
    }
    if !setups.is_empty() {
        let each: Vec<String> = setups
            .iter()
            .map(|(n, t)| format!("N = {n} {:.3} ms", 1e3 * t))
            .collect();
        out.push_str(&format!(
            "set-up of each grid's problem (shared by its strategies, not in wall): {}\n",
            each.join(", ")
        ));
    }
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(strategy: &str, duration: Option<f64>, error: Option<&str>) -> CompareRow {
        CompareRow {
            strategy: strategy.into(),
            samples: 30,
            duration,
            gap: duration.map(|_| 0.0),
            status: duration.map(|_| SolveStatus::Solved),
            iterations: None,
            runtime_s: duration.map(|_| 1e-3),
            setup_s: 2e-4,
            worst_ratio: duration.map(|_| 1.0),
            executable: true,
            error: error.map(Into::into),
            notes: Vec::new(),
        }
    }

    #[test]
    fn a_failure_is_a_note_under_the_table_not_a_wide_cell() {
        let message = "the greedy pass stops at rest in interval 28, a long message";
        let text = render(&[
            row("socp-min-time", Some(13.2), None),
            row("reachability", None, Some(message)),
        ]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 6, "{text}");
        assert!(lines[3].contains("failed [1]"), "{text}");
        assert_eq!(lines[5], format!("[1] reachability, N = 30: {message}"));
        // The table is as wide as without the failure's message.
        assert!(lines[1].len() < message.len() + 40, "{text}");
    }

    #[test]
    fn a_strategy_s_notes_are_numbered_under_the_table_after_the_failures_before_them() {
        let mut greedy = row("reachability", Some(13.3), None);
        greedy.status = Some(SolveStatus::Exact);
        greedy.notes = vec![
            "reachability: at 9 interval(s), the first at lambda = 1.3 m, …".into(),
            "a second note".into(),
        ];
        let text = render(&[
            row("lp-whole", None, Some("infeasible")),
            greedy,
            row("socp-min-time", Some(13.2), None),
        ]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 9, "{text}");
        assert!(lines[2].contains("failed [1]"), "{text}");
        assert!(lines[3].contains("exact [2,3]"), "{text}");
        assert!(!lines[4].contains('['), "{text}");
        assert_eq!(lines[6], "[1] lp-whole, N = 30: infeasible");
        // The strategy's own name is not repeated after the line's.
        assert_eq!(
            lines[7],
            "[2] reachability, N = 30: at 9 interval(s), the first at lambda = 1.3 m, …"
        );
        assert_eq!(lines[8], "[3] reachability, N = 30: a second note");
    }

    #[test]
    fn each_grid_s_set_up_time_is_one_entry_of_the_line_under_the_table() {
        let mut fine = row("socp-min-time", Some(13.1), None);
        (fine.samples, fine.setup_s) = (300, 1.5e-3);
        let mut again = row("socp-min-time", Some(13.1), None);
        (again.samples, again.setup_s) = (300, 1.7e-3);
        let text = render(&[
            row("reachability", Some(13.3), None),
            row("socp-min-time", Some(13.2), None),
            fine,
            again,
        ]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 7, "{text}");
        assert_eq!(
            lines[6],
            "set-up of each grid's problem (shared by its strategies, not in wall): \
             N = 30 0.200 ms, N = 300 1.500 ms, N = 300 1.700 ms"
        );
    }
}
