//! Command-line definitions and dispatch.

mod compare;
mod demo;
mod ik_check;
mod plot;
mod replay;
mod sweep;
mod trace;
mod validate;

use clap::{Args, Parser, Subcommand};
use pacer::geometry::{Grid, PathGen, Representation, Side, Span};
use pacer::kinematics::{Branch, PlanarArm};
use pacer::solver::validate::ValidateSettings;
use pacer::solver::{Limits, SmoothWeight, StrategyKind, DEFAULT_TIME_BUDGET};
use pacer::{PacerError, Study};
use std::path::PathBuf;

/// Time-optimal path parameterisation of planar robot arms.
#[derive(Parser, Debug)]
#[command(name = "pacer", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Trace one path with one strategy and write the trajectory file; exit code 1 when an
    /// executable strategy's file fails its validation (the file is written, with the report).
    Trace(trace::TraceArgs),
    /// The report's study on the S-letter path: both representations, both branches, every
    /// strategy; trajectories, summary.json and a table.
    Demo(demo::DemoArgs),
    /// The report's IK validation: random q → FK → IK by every method → back.
    IkCheck(ik_check::IkCheckArgs),
    /// Every strategy on the same grids, side by side (--samples N,N,…).
    Compare(compare::CompareArgs),
    /// Link scales × path offsets × both branches, in parallel: reachability, duration and the
    /// bound for each configuration.
    Sweep(sweep::SweepArgs),
    /// Draw a figure as SVG: the arm, the path, the profiles, joint trajectories (see --help).
    Plot(plot::PlotArgs),
    /// Re-check a trajectory file independently of the solver (pacer's, or any joint trajectory
    /// with --vmax); exit code 1 when it fails.
    Validate(validate::ValidateArgs),
    /// Solve a problem file that a Clarabel-backed strategy wrote (`trace
    /// --save-solver-problem`) again; exit code 1 when it does not end Solved.
    Replay(replay::ReplayArgs),
}

/// Path, arm and limit flags shared by the commands that trace a path.
#[derive(Args, Debug, Clone)]
pub struct SetupArgs {
    /// Path file, JSON {"x": [...], "y": [...]} or {"points": [[x, y], ...]} (default: the
    /// shipped S-letter path).
    #[arg(long, conflicts_with = "path_gen")]
    path: Option<PathBuf>,
    /// A generated path instead of a file: line:x0,y0,x1,y1[,n], arc:cx,cy,r,a0,a1[,n] (angles
    /// in radians) or sine:x0,y0,length,amplitude,wavelength[,n] (metres; n points, default 100).
    #[arg(long, value_name = "SPEC")]
    path_gen: Option<PathGen>,
    /// Link lengths, metres, comma-separated.
    #[arg(long, default_value = "1.5,1.5,0.5", allow_hyphen_values = true)]
    links: Numbers,
    /// Arm description file instead of --links: JSON {"links": [...], "joint_limits":
    /// [[lo, hi], ...], "seed": [...]} (limits and seed optional, radians; the seed starts the
    /// iterative IK of arms with more than 3 links).
    #[arg(long, value_name = "FILE", conflicts_with = "links")]
    arm: Option<PathBuf>,
    /// Side of the tool normal.
    #[arg(long, default_value = "right")]
    normal: Side,
    /// IK branch.
    #[arg(long, default_value = "elbow-up")]
    branch: Branch,
    /// Path representation.
    #[arg(long, default_value = "smooth")]
    representation: Representation,
    /// Samples of the smooth representation (default 1000); `compare` takes a list N,N,….
    #[arg(long)]
    samples: Option<Counts>,
    /// Where the samples of the smooth representation fall: uniform in λ, or uniform with the
    /// sample nearest each knot of the curve moved onto it, where q″ jumps (default: knots with
    /// --amax, uniform without).
    #[arg(long)]
    grid: Option<Grid>,
    /// Smooth the path points first: the curve passes within TOL metres of every point
    /// (smooth representation; the worst deviation goes in the file's header).
    #[arg(long, value_name = "TOL", allow_negative_numbers = true)]
    smoothing: Option<f64>,
    /// Range of λ, START:END in metres (default: from p_0 to the last course sample).
    #[arg(long, allow_hyphen_values = true)]
    span: Option<Span>,
    /// Joint velocity limit, rad/s: one value for every joint, or one per joint.
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    vmax: Numbers,
    /// Joint acceleration limit, rad/s²: one value for every joint, or one per joint
    /// (default: none).
    #[arg(long, allow_hyphen_values = true)]
    amax: Option<Numbers>,
    /// Path speed at the start, m/s (default: free; 0 when --amax is given).
    #[arg(long, allow_negative_numbers = true)]
    start_speed: Option<f64>,
    /// Path speed at the end, m/s (default: free; 0 when --amax is given).
    #[arg(long, allow_negative_numbers = true)]
    end_speed: Option<f64>,
    /// Weight W of `qp-smooth` on the changes of λ̈, s/(m/s²)² (default: from --smooth-budget)
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    smooth: Option<f64>,
    /// The share of the minimum time `qp-smooth` may give up, 0.01 for 1 %: it sets
    /// W = budget · T*/S* from the minimum-time profile's time T* and Σ(Δλ̈)² S*
    #[arg(
        long,
        value_name = "FRACTION",
        allow_negative_numbers = true,
        conflicts_with = "smooth",
        default_value_t = DEFAULT_TIME_BUDGET
    )]
    smooth_budget: f64,
}

impl SetupArgs {
    /// The strategy `trace` and `plot` use when none is given: `socp-min-time`, the time
    /// optimum of the rows on every grid, with or without acceleration limits. (`lp-whole`,
    /// the default for velocity limits alone until 2026-12-18, is within 0.005 % of it on the
    /// S path at N = 1000, but its max Σ b_k can leave a sample close to rest on a coarse grid:
    /// 76 837 s against 26.3 s on a tight sine at N = 25.)
    fn default_strategy(&self) -> StrategyKind {
        StrategyKind::SocpMinTime
    }

    /// The study, with exactly one sample count (or none).
    fn study(&self) -> Result<Study, PacerError> {
        let mut study = self.study_any_samples()?;
        study.samples = match self.sample_list().as_deref() {
            None => None,
            Some([n]) => Some(*n),
            Some(_) => {
                return Err(PacerError::Usage(
                    "--samples takes one count here (a list is for `pacer compare`)".into(),
                ))
            }
        };
        Ok(study)
    }

    /// The sample counts given, if any.
    fn sample_list(&self) -> Option<Vec<usize>> {
        self.samples.as_ref().map(|c| c.0.clone())
    }

    /// The study, sample count left unset.
    fn study_any_samples(&self) -> Result<Study, PacerError> {
        let mut study = Study::s_letter()?;
        if let Some(path) = &self.path {
            study = study.with_path_file(path)?;
        }
        if let Some(generator) = &self.path_gen {
            study = study.with_generated(generator)?;
        }
        study = match &self.arm {
            Some(file) => study.with_arm_file(file)?,
            None => {
                study.arm = PlanarArm::new(self.links.0.clone())?;
                study
            }
        };
        let joints = study.arm.joints();
        // Acceleration limits make rest-to-rest the natural default.
        let rest = self.amax.as_ref().map(|_| 0.0);
        let limits = Limits::new(
            self.vmax.per_joint(joints),
            self.start_speed.or(rest),
            self.end_speed.or(rest),
        )?;
        // The velocity limits' count first: `--amax 1` is one per joint, and then a short
        // `--vmax` list would read as the acceleration limits' fault.
        limits.for_joints(joints)?;
        study.limits = match &self.amax {
            Some(amax) => limits.with_amax(amax.per_joint(joints))?,
            None => limits,
        };
        study.side = self.normal;
        study.branch = self.branch;
        study.representation = self.representation;
        study.span = self.span;
        study.grid = self.grid;
        study.smoothing = self.smoothing;
        study.smooth_weight = Some(match self.smooth {
            Some(w) => SmoothWeight::Fixed(w),
            None => SmoothWeight::TimeBudget(self.smooth_budget),
        });
        Ok(study)
    }
}

/// A comma-separated list, `a,b,c`, of values of one type.
#[derive(Debug, Clone, PartialEq)]
pub struct List<T>(pub Vec<T>);

impl<T: std::str::FromStr> std::str::FromStr for List<T> {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        s.split(',')
            .map(|v| {
                v.trim()
                    .parse::<T>()
                    .map_err(|_| format!("'{v}' is not a valid value"))
            })
            .collect::<Result<Vec<T>, String>>()
            .map(List)
    }
}

/// Numbers, `1.5,1.5,0.5`.
pub type Numbers = List<f64>;

impl Numbers {
    /// One value per joint: a single value repeated `joints` times, or the list as given
    /// (whose length the limits check).
    pub fn per_joint(&self, joints: usize) -> Vec<f64> {
        match self.0.as_slice() {
            [v] => vec![*v; joints],
            list => list.to_vec(),
        }
    }
}

/// Sample counts, `1000,3000`.
pub type Counts = List<usize>;

/// The validator's settings from `--tol` (of `validate`, and of the validation `trace` runs).
fn validation_settings(tol: f64) -> Result<ValidateSettings, PacerError> {
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(PacerError::Usage(format!(
            "--tol {tol} must be finite and not negative"
        )));
    }
    Ok(ValidateSettings {
        tol,
        ..ValidateSettings::default()
    })
}

/// Prints `value` as pretty JSON on standard output (`--json` of compare, sweep, validate,
/// replay).
fn print_json(value: &impl serde::Serialize) -> Result<(), PacerError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| PacerError::Io {
        path: "standard output".into(),
        message: e.to_string(),
    })?;
    emit(&format!("{text}\n"))
}

/// Writes `text` to standard output. A reader that has gone (`pacer compare | head -3`) has
/// taken what it wanted: that is not an error, and the command goes on (its exit code still
/// says whether a check passed). Any other failure to write is [`PacerError::Io`].
fn emit(text: &str) -> Result<(), PacerError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(PacerError::Io {
            path: "standard output".into(),
            message: e.to_string(),
        }),
        _ => Ok(()),
    }
}

/// Runs a parsed command line; `Ok(false)` when it ran but its check failed (`validate`), or
/// a replayed problem did not end `Solved` (`replay`).
pub fn run(cli: Cli) -> Result<bool, PacerError> {
    match cli.command {
        Command::Trace(args) => trace::run(&args),
        Command::Demo(args) => demo::run(&args).map(|()| true),
        Command::IkCheck(args) => ik_check::run(&args).map(|()| true),
        Command::Compare(args) => compare::run(&args).map(|()| true),
        Command::Sweep(args) => sweep::run(&args).map(|()| true),
        Command::Plot(args) => plot::run(&args).map(|()| true),
        Command::Validate(args) => validate::run(&args),
        Command::Replay(args) => replay::run(&args),
    }
}
