//! The report's sensitivity study at scale: every combination of a link scale and a path offset,
//! on both IK branches, in parallel.

use crate::error::PacerError;
use crate::study::Study;
use crate::table;
use pacer_kinematics::Branch;
use pacer_solver::{Problem, StrategyKind};
use rayon::prelude::*;
use serde::Serialize;
use std::str::FromStr;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `K` values from `A` to `B` inclusive, written `A:B:K` (`K = 1` gives `A`).
#[derive(Debug, Clone, PartialEq)]
pub struct Steps(pub Vec<f64>);

impl FromStr for Steps {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(':').collect();
        let [a, b, k] = parts.as_slice() else {
            return Err(format!("'{s}': expected A:B:K"));
        };
        let number = |v: &str| -> Result<f64, String> {
            let x: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("'{v}' in '{s}' is not a number"))?;
            x.is_finite()
                .then_some(x)
                .ok_or(format!("'{v}' in '{s}' is not finite"))
        };
        let (a, b) = (number(a)?, number(b)?);
        let k: usize = k
            .trim()
            .parse()
            .ok()
            .filter(|&k| (1..=10_000).contains(&k))
            .ok_or(format!(
                "step count '{k}' in '{s}' must be a whole number in 1..=10000"
            ))?;
        Ok(Steps(linspace(a, b, k)))
    }
}

/// `K` path offsets from `(DX, DY)` to `(DX', DY')` inclusive, written `DX,DY:DX',DY':K`.
#[derive(Debug, Clone, PartialEq)]
pub struct Offsets(pub Vec<[f64; 2]>);

impl FromStr for Offsets {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(':').collect();
        let [from, to, k] = parts.as_slice() else {
            return Err(format!("'{s}': expected DX,DY:DX,DY:K"));
        };
        let pair = |v: &str| -> Result<[f64; 2], String> {
            let xy: Vec<f64> = v
                .split(',')
                .map(|c| c.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
                .collect::<Option<_>>()
                .ok_or(format!("'{v}' in '{s}' is not DX,DY"))?;
            match xy.as_slice() {
                [x, y] => Ok([*x, *y]),
                _ => Err(format!("'{v}' in '{s}' is not DX,DY")),
            }
        };
        let (from, to) = (pair(from)?, pair(to)?);
        let steps: Steps = format!("0:1:{k}").parse()?;
        Ok(Offsets(
            steps
                .0
                .iter()
                .map(|t| {
                    [
                        from[0] + t * (to[0] - from[0]),
                        from[1] + t * (to[1] - from[1]),
                    ]
                })
                .collect(),
        ))
    }
}

fn linspace(a: f64, b: f64, k: usize) -> Vec<f64> {
    match k {
        1 => vec![a],
        _ => (0..k)
            .map(|j| {
                let t = j as f64 / (k - 1) as f64;
                a * (1.0 - t) + b * t
            })
            .collect(),
    }
}

/// One configuration of a sweep on one branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    /// Factor on every link length.
    pub scale: f64,
    /// Path offset relative to the base, metres.
    pub offset: [f64; 2],
    /// IK branch.
    pub branch: Branch,
    /// Whether the whole span is reachable (and not singular) on this branch.
    pub reachable: bool,
    /// Duration with the sweep's strategy, seconds.
    pub duration: Option<f64>,
    /// Smallest pointwise bound on λ̇, m/s.
    pub min_bound: Option<f64>,
    /// Mean pointwise bound over the samples, m/s.
    pub mean_bound: Option<f64>,
    /// Largest pointwise bound, m/s.
    pub max_bound: Option<f64>,
    /// λ of the smallest bound, metres.
    pub slowest_lambda: Option<f64>,
    /// Why not, when it is not reachable or the strategy failed (names the samples and λ).
    pub error: Option<String>,
}

/// Runs `strategy` on every (scale, offset) of the sweep and both branches, in parallel;
/// `progress(done, total)` is called as configurations finish (from any thread).
///
/// # Errors
/// None for a configuration that cannot be traced (that is a row); errors of the link
/// lengths the scales make.
pub fn sweep(
    study: &Study,
    scales: &[f64],
    offsets: &[[f64; 2]],
    strategy: StrategyKind,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SweepRow>, PacerError> {
    let mut configs = Vec::new();
    for &scale in scales {
        let arm = study.arm.scaled(scale)?;
        for &offset in offsets {
            for branch in Branch::BOTH {
                configs.push((scale, offset, branch, arm.clone()));
            }
        }
    }
    let total = configs.len();
    let done = AtomicUsize::new(0);
    let rows = configs
        .into_par_iter()
        .map(|(scale, offset, branch, arm)| {
            let mut s = study.clone();
            s.arm = arm;
            s.branch = branch;
            let row = match study.points.translated(offset[0], offset[1]) {
                Ok(points) => {
                    s.points = points;
                    evaluate(&s, strategy, scale, offset)
                }
                Err(e) => SweepRow::failed(scale, offset, branch, e.to_string()),
            };
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            row
        })
        .collect();
    Ok(rows)
}

impl SweepRow {
    /// A configuration that could not be traced, and why.
    fn failed(scale: f64, offset: [f64; 2], branch: Branch, error: String) -> Self {
        Self {
            scale,
            offset,
            branch,
            reachable: false,
            duration: None,
            min_bound: None,
            mean_bound: None,
            max_bound: None,
            slowest_lambda: None,
            error: Some(error),
        }
    }
}

/// One configuration: the bound's statistics and the strategy's duration, or why not.
fn evaluate(study: &Study, strategy: StrategyKind, scale: f64, offset: [f64; 2]) -> SweepRow {
    let path = match study.joint_path() {
        Ok((path, _)) => path,
        Err(e) => return SweepRow::failed(scale, offset, study.branch, e.to_string()),
    };
    let mut row = SweepRow::failed(scale, offset, study.branch, String::new());
    row.error = None;
    row.reachable = true;
    let problem = match Problem::new(&path, &study.limits) {
        Ok(p) => p,
        Err(e) => {
            row.error = Some(e.to_string());
            return row;
        }
    };
    let n = problem.len();
    let (k_min, min) = (0..n)
        .map(|k| (k, problem.bound(k)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, f64::NAN));
    row.min_bound = Some(min);
    row.slowest_lambda = Some(problem.lambda()[k_min]);
    row.mean_bound = Some((0..n).map(|k| problem.bound(k)).sum::<f64>() / n as f64);
    row.max_bound = Some((0..n).map(|k| problem.bound(k)).fold(0.0, f64::max));
    match study
        .strategy(strategy)
        .and_then(|s| s.solve(&problem).map_err(PacerError::from))
    {
        Ok(p) => row.duration = Some(p.duration),
        Err(e) => row.error = Some(e.to_string()),
    }
    row
}

/// The rows as a terminal table.
pub fn render(rows: &[SweepRow]) -> String {
    let opt =
        |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |x| format!("{x:.digits$}"));
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                format!("{:.4}", r.scale),
                format!("{:.4}", r.offset[0]),
                format!("{:.4}", r.offset[1]),
                r.branch.name().to_string(),
                if r.reachable { "yes" } else { "no" }.to_string(),
                opt(r.duration, 4),
                opt(r.min_bound, 5),
                opt(r.mean_bound, 5),
                opt(r.max_bound, 5),
                opt(r.slowest_lambda, 4),
                r.error.clone().unwrap_or_default(),
            ]
        })
        .collect();
    table::render(
        &[
            "scale",
            "dx [m]",
            "dy [m]",
            "branch",
            "reachable",
            "duration [s]",
            "min bound [m/s]",
            "mean bound [m/s]",
            "max bound [m/s]",
            "slowest at [m]",
            "why not",
        ],
        &cells,
    )
}

/// The rows as CSV, one header line.
pub fn csv(rows: &[SweepRow]) -> String {
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    let mut out = String::from(
        "scale,dx,dy,branch,reachable,duration,min_bound,mean_bound,max_bound,slowest_lambda,error\n",
    );
    for r in rows {
        let error = r.error.as_deref().unwrap_or("").replace('"', "\"\"");
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},\"{error}\"\n",
            r.scale,
            r.offset[0],
            r.offset[1],
            r.branch.name(),
            r.reachable,
            opt(r.duration),
            opt(r.min_bound),
            opt(r.mean_bound),
            opt(r.max_bound),
            opt(r.slowest_lambda),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_and_refuse_bad_input() {
        assert_eq!("1:2:3".parse::<Steps>().unwrap().0, vec![1.0, 1.5, 2.0]);
        assert_eq!("0.8:5:1".parse::<Steps>().unwrap().0, vec![0.8]);
        let o: Offsets = "0,0:0.4,-0.2:3".parse().unwrap();
        assert_eq!(o.0, vec![[0.0, 0.0], [0.2, -0.1], [0.4, -0.2]]);
        for bad in ["1:2", "1:x:3", "1:2:0", "1:2:1.5", "1:inf:2"] {
            assert!(bad.parse::<Steps>().is_err(), "{bad}");
        }
        for bad in ["0,0:1:2", "0,0,0:1,1:2", "0,0:1,1:0"] {
            assert!(bad.parse::<Offsets>().is_err(), "{bad}");
        }
    }
}
