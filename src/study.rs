//! A whole run in a few lines: a path, an arm, limits and choices in; profiles and trajectory
//! files out. The CLI is a thin layer over this.

use crate::error::PacerError;
use crate::output::read_text;
use pacer_geometry::{Grid, PathGen, PathPoints, Representation, Sampling, Side, SmoothPath, Span};
use pacer_kinematics::{ArmFile, Branch, JointPath, PlanarArm};
use pacer_solver::joint_trajectory::{check, JointTrajectory};
use pacer_solver::trajectory::{self, PointTimes, RunInfo, TrajectoryFile};
use pacer_solver::validate::{validate, ValidateSettings};
use pacer_solver::{
    ClarabelSettings, Limits, LpWhole, Problem, Profile, QpSmooth, SmoothWeight, SocpMinTime,
    SolveError, Strategy, StrategyKind,
};
use std::path::Path;

/// The S-letter path of the course, shipped with pacer (`data/s_letter_path.json`).
pub const S_LETTER_JSON: &str = include_str!("../data/s_letter_path.json");

/// What [`Study::path_source`] says of the built-in S-letter path.
pub const S_LETTER_SOURCE: &str = "data/s_letter_path.json";

/// Samples of the smooth representation when none are asked for.
pub const DEFAULT_SMOOTH_SAMPLES: usize = 1000;

/// Time step of trajectory files when none is asked for, seconds.
pub const DEFAULT_DT: f64 = 0.01;

/// A path, an arm, limits and the choices of a run. [`Study::s_letter`] is the report's setup.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The path points.
    pub points: PathPoints,
    /// Where they came from.
    pub path_source: String,
    /// The arm (with its joint limits, if any).
    pub arm: PlanarArm,
    /// Seed of the iterative IK at the first sample of a redundant arm (more than 3 links);
    /// `None`: the default seed bent by [`Study::branch`]. Must be `None` for 3 links.
    pub seed: Option<Vec<f64>>,
    /// Side of the tool normal.
    pub side: Side,
    /// IK branch.
    pub branch: Branch,
    /// Path representation.
    pub representation: Representation,
    /// Samples of the smooth representation (`None`: [`DEFAULT_SMOOTH_SAMPLES`]); must be
    /// `None` for the discrete representation, which has one sample per segment.
    pub samples: Option<usize>,
    /// Where the samples of the smooth representation fall (`None`: by the limits, see
    /// [`Study::grid`]).
    pub grid: Option<Grid>,
    /// Range of λ (`None`: the default span, see [`Study::joint_path`]).
    pub span: Option<Span>,
    /// Smoothing tolerance of the smooth representation, metres ([`SmoothPath::fit_within`];
    /// `None`: the curve interpolates the points).
    pub smoothing: Option<f64>,
    /// Limits.
    pub limits: Limits,
    /// How `qp-smooth` weighs Σ(Δλ̈)² against time (`None`: a time budget of
    /// [`pacer_solver::DEFAULT_TIME_BUDGET`]).
    pub smooth_weight: Option<SmoothWeight>,
    /// Where the Clarabel-backed strategies write the problem they hand Clarabel
    /// ([`pacer_solver::replay`]; `None`: nowhere). Only for runs of one strategy, one of
    /// `lp-whole`, `socp-min-time` and `qp-smooth`: each solve writes the same file.
    pub solver_problem: Option<std::path::PathBuf>,
    /// Where the trajectory files' points fall in time.
    pub point_times: PointTimes,
    /// The settings of the validation every trajectory file gets (its tolerance).
    pub validation: ValidateSettings,
}

/// A strategy and what it gave: a profile, or why not.
pub type StrategyOutcome = (StrategyKind, Result<Profile, PacerError>);

/// Every strategy's result on one grid's shared problem ([`Study::profiles`]).
#[derive(Debug)]
pub struct GridProfiles {
    /// The grid's sample count.
    pub samples: usize,
    /// Wall time of posing the grid's problem (`Problem::new`: the caps and rows every
    /// strategy reads), seconds. The strategies share it, so it is in none of their
    /// `runtime_s`.
    pub setup_s: f64,
    /// Each strategy's profile, or why not.
    pub outcomes: Vec<StrategyOutcome>,
}

/// One strategy's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The profile.
    pub profile: Profile,
    /// The trajectory file.
    pub trajectory: TrajectoryFile,
    /// The slowest point of the bound.
    pub slowest: Slowest,
}

/// Where the pointwise bound is smallest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slowest {
    /// λ, metres.
    pub lambda: f64,
    /// The bound there, m/s.
    pub bound: f64,
    /// Joint (1-based) that sets it.
    pub joint: usize,
}

impl Study {
    /// The study that wrote a trajectory file, rebuilt from its header: the same path (the
    /// built-in S-letter path, a generated one, or the file named in `path_source`), arm,
    /// side, branch, representation, span and grid. A path file is looked for as named (from
    /// the working directory, for a relative name), then, with `beside` (the trajectory file's
    /// directory), under that name and by its file name alone there: a trajectory and its path
    /// file copied together. The study's `path_source` says which file it read. `None` when
    /// none of these can be read.
    ///
    /// # Errors
    /// Errors of the header's values (a bad arm, span or sample count) or of the path file.
    pub fn from_header(
        header: &pacer_solver::trajectory::Header,
        beside: Option<&Path>,
    ) -> Result<Option<Self>, PacerError> {
        let mut study = Self::s_letter()?;
        if let Ok(generator) = header.path_source.parse::<PathGen>() {
            study = study.with_generated(&generator)?;
        } else if header.path_source != S_LETTER_SOURCE {
            let named = Path::new(&header.path_source);
            let mut candidates = vec![named.to_path_buf()];
            if let Some(dir) = beside {
                if named.is_relative() {
                    candidates.push(dir.join(named));
                }
                candidates.extend(named.file_name().map(|name| dir.join(name)));
            }
            let Some(file) = candidates.iter().find(|c| c.is_file()) else {
                return Ok(None);
            };
            study = study.with_path_file(file)?;
        }
        study.arm = PlanarArm::new(header.arm.links.clone())?;
        if let Some(ranges) = &header.arm.joint_limits {
            study.arm = study.arm.with_joint_limits(ranges.clone())?;
        }
        study.seed.clone_from(&header.arm.seed);
        study.side = header.normal;
        study.branch = header.branch;
        study.representation = header.representation;
        study.limits = header.limits.clone();
        study.span = Some(header.span);
        study.smoothing = header.smoothing.map(|s| s.tolerance);
        study.samples = match header.representation {
            Representation::Smooth => Some(header.sample_count),
            Representation::Discrete => None,
        };
        Ok(Some(study))
    }

    /// The report's study: the S-letter path, links (1.5, 1.5, 0.5), right-hand normal,
    /// elbow-up, smooth representation, ±1 rad/s.
    ///
    /// # Errors
    /// Never in practice (the shipped data are valid); typed errors otherwise.
    pub fn s_letter() -> Result<Self, PacerError> {
        Ok(Self {
            points: PathPoints::from_json_str(S_LETTER_JSON)?,
            path_source: S_LETTER_SOURCE.to_string(),
            arm: PlanarArm::course_arm(),
            seed: None,
            side: Side::Right,
            branch: Branch::ElbowUp,
            representation: Representation::Smooth,
            samples: None,
            grid: None,
            span: None,
            smoothing: None,
            limits: Limits::uniform(3, 1.0)?,
            smooth_weight: None,
            solver_problem: None,
            point_times: PointTimes::Uniform,
            validation: ValidateSettings::default(),
        })
    }

    /// Replaces the arm (and the seed) by those of an arm description file
    /// ([`ArmFile`]). The limits are not touched: give one per joint of the new arm.
    ///
    /// # Errors
    /// [`PacerError::Io`], or the arm file's errors.
    pub fn with_arm_file(mut self, file: &Path) -> Result<Self, PacerError> {
        let arm = ArmFile::from_json_str(&read_text(file)?).map_err(|e| PacerError::Io {
            path: file.display().to_string(),
            message: e.to_string(),
        })?;
        self.arm = arm.arm;
        self.seed = arm.seed;
        Ok(self)
    }

    /// Replaces the path by a generated one; its spec becomes the path source.
    ///
    /// # Errors
    /// The generator's errors.
    pub fn with_generated(mut self, generator: &PathGen) -> Result<Self, PacerError> {
        self.points = generator.points()?;
        self.path_source = generator.to_string();
        Ok(self)
    }

    /// Replaces the path by the one in a JSON file.
    ///
    /// # Errors
    /// [`PacerError::Io`], or the path file's errors.
    pub fn with_path_file(mut self, file: &Path) -> Result<Self, PacerError> {
        self.points = PathPoints::from_json_str(&read_text(file)?).map_err(|e| PacerError::Io {
            path: file.display().to_string(),
            message: e.to_string(),
        })?;
        self.path_source = file.display().to_string();
        Ok(self)
    }

    /// The joint path, and notes on the choices made. For the smooth representation the
    /// default span ends at the last course sample p_{M−2} ([`SmoothPath::course_span`]): the
    /// discrete representation has no sample at p_{M−1}, and on the S-letter path the curve
    /// leaves the arm's reach shortly before p_100.
    ///
    /// # Errors
    /// Geometry and kinematics errors (out of reach, singular, bad span).
    pub fn joint_path(&self) -> Result<(JointPath, Vec<String>), PacerError> {
        self.trace(None)
    }

    /// The grid of the smooth representation: [`Study::grid`](field@Study::grid) where it is
    /// set, else [`Grid::Knots`] with acceleration limits (λ̈ may change at the knots, where q″
    /// jumps, so the durations converge to the continuous optimum) and [`Grid::Uniform`] with
    /// velocity limits alone (DESIGN.md's N uniform values of λ; q′ is continuous at the knots,
    /// so nothing asks for samples there).
    pub fn grid(&self) -> Grid {
        self.grid.unwrap_or(match self.limits.amax {
            Some(_) => Grid::Knots,
            None => Grid::Uniform,
        })
    }

    /// As [`Study::joint_path`], for the smooth representation on the grid given by `lambdas`
    /// (a trajectory file's samples) instead of the one [`Study::samples`] makes: `pacer
    /// validate` re-traces a file on its own grid, whatever grid its writer chose. The
    /// discrete representation's grid is its course samples either way.
    ///
    /// # Errors
    /// As [`Study::joint_path`]; values of λ that do not strictly increase or leave the curve.
    pub fn joint_path_at(&self, lambdas: &[f64]) -> Result<JointPath, PacerError> {
        self.trace(Some(lambdas)).map(|(path, _)| path)
    }

    /// The joint path on the study's grid, or on `lambdas` (smooth representation).
    fn trace(&self, lambdas: Option<&[f64]>) -> Result<(JointPath, Vec<String>), PacerError> {
        let mut notes = Vec::new();
        let path = match self.representation {
            Representation::Discrete => {
                if self.samples.is_some() {
                    return Err(PacerError::Usage(
                        "--samples applies to the smooth representation; the discrete one has \
                         one sample per segment"
                            .into(),
                    ));
                }
                if self.grid.is_some() {
                    return Err(PacerError::Usage(
                        "--grid applies to the smooth representation; the discrete one has \
                         one sample per segment"
                            .into(),
                    ));
                }
                if self.smoothing.is_some() {
                    return Err(PacerError::Usage(
                        "--smoothing applies to the smooth representation; the discrete one \
                         uses the points as they are"
                            .into(),
                    ));
                }
                JointPath::discrete_seeded(
                    &self.arm,
                    &self.points,
                    self.span,
                    self.side,
                    self.branch,
                    self.seed.as_deref(),
                )?
            }
            Representation::Smooth => {
                let curve = match self.smoothing {
                    None => SmoothPath::fit(&self.points)?,
                    Some(tolerance) => {
                        let (curve, s) = SmoothPath::fit_within(&self.points, tolerance)?;
                        notes.push(format!(
                            "points smoothed within {tolerance} m: worst deviation {:.3e} m \
                             (roughness weight {:.3e} m³)",
                            s.worst_deviation, s.weight
                        ));
                        curve
                    }
                };
                let span = match self.span {
                    Some(span) => span,
                    None => {
                        let span = curve.course_span();
                        notes.push(format!(
                            "default span 0:{:.6} ends at the last course sample p_{} (the \
                             curve runs on to {:.6} through the last point)",
                            span.end,
                            self.points.len() - 2,
                            curve.length()
                        ));
                        span
                    }
                };
                match lambdas {
                    Some(lambdas) => JointPath::smooth_at(
                        &self.arm,
                        curve,
                        lambdas,
                        self.side,
                        self.branch,
                        self.seed.as_deref(),
                    )?,
                    None => JointPath::smooth_on(
                        &self.arm,
                        curve,
                        Sampling {
                            span,
                            samples: self.samples.unwrap_or(DEFAULT_SMOOTH_SAMPLES),
                            grid: self.grid(),
                        },
                        self.side,
                        self.branch,
                        self.seed.as_deref(),
                    )?,
                }
            }
        };
        if let Some(&first) = path.fast_intervals().first() {
            notes.push(format!(
                "the joints move between samples far faster than the samples show on {} \
                 interval(s), the first at lambda = {:.6} m: traced through at exact states, \
                 but the limits there are modelled conservatively; more --samples gives a \
                 faster profile",
                path.fast_intervals().len(),
                path.states()[first].lambda
            ));
        }
        Ok((path, notes))
    }

    /// The strategy of `kind` with this study's settings (the `qp-smooth` weight, the file
    /// for the solver's problem).
    ///
    /// # Errors
    /// A bad smoothness weight or time budget; [`SolveError::NoSolverProblem`] where a file
    /// for the solver's problem is asked of a strategy that hands Clarabel no single problem.
    pub fn strategy(&self, kind: StrategyKind) -> Result<Box<dyn Strategy>, PacerError> {
        let settings = |defaults: ClarabelSettings| ClarabelSettings {
            save_problem: self.solver_problem.clone(),
            ..defaults
        };
        Ok(match kind {
            StrategyKind::LpWhole => Box::new(LpWhole {
                settings: settings(ClarabelSettings::default()),
            }),
            StrategyKind::SocpMinTime => Box::new(SocpMinTime {
                settings: settings(ClarabelSettings::default()),
            }),
            StrategyKind::QpSmooth => {
                let mut qp = match self.smooth_weight {
                    Some(SmoothWeight::Fixed(weight)) => QpSmooth::new(weight)?,
                    Some(SmoothWeight::TimeBudget(budget)) => QpSmooth::within(budget)?,
                    None => QpSmooth::default(),
                };
                qp.settings = settings(qp.settings);
                Box::new(qp)
            }
            other if self.solver_problem.is_some() => {
                return Err(SolveError::NoSolverProblem {
                    strategy: other.name(),
                }
                .into())
            }
            other => other.build(),
        })
    }

    /// Runs each strategy of `kinds` on one shared problem and samples every `dt` seconds.
    ///
    /// # Errors
    /// As [`Self::joint_path`], and solver errors.
    pub fn run(&self, kinds: &[StrategyKind], dt: f64) -> Result<Vec<Run>, PacerError> {
        let (path, notes) = self.joint_path()?;
        let problem = Problem::new(&path, &self.limits)?;
        let slowest = (0..problem.len())
            .map(|k| Slowest {
                lambda: problem.lambda()[k],
                bound: problem.bound(k),
                joint: problem.active_joints()[k] + 1,
            })
            .min_by(|a, b| a.bound.total_cmp(&b.bound))
            .ok_or_else(|| PacerError::Usage("empty joint path".into()))?;
        kinds
            .iter()
            .map(|kind| {
                let strategy = self.strategy(*kind)?;
                let profile = strategy.solve(&problem)?;
                let info = RunInfo {
                    path_source: self.path_source.clone(),
                    dt,
                    point_times: self.point_times,
                    executable: strategy.executable(),
                    notes: notes.clone(),
                };
                let mut trajectory = trajectory::build(&problem, &profile, &info)?;
                // Every file carries the validator's verdict on itself.
                let report = validate(&trajectory, Some(&path), &self.limits, &self.validation)?;
                trajectory.header.validation = Some(report);
                if strategy.executable() {
                    trajectory.header.notes.extend(controller_note(
                        &trajectory,
                        &self.limits,
                        &self.validation,
                    )?);
                }
                Ok(Run {
                    profile,
                    trajectory,
                    slowest,
                })
            })
            .collect()
    }

    /// Every strategy of `kinds` on one shared problem, each result kept apart (a strategy
    /// that fails does not stop the others): the grid's sample count, the time its problem
    /// took to pose, and the profiles only, no trajectory files.
    ///
    /// With `repeat` > 1 the problem is posed and each strategy solved that many times, and
    /// the wall times are the medians (the lower middle one for an even count): a single run
    /// pays for first use (memory the solver touches for the first time) and catches whatever
    /// else the machine is doing. The results are the same every time; the last is kept, and
    /// a strategy that fails is not run again.
    ///
    /// # Errors
    /// [`PacerError::Usage`] for a `repeat` of 0; as [`Self::joint_path`] and
    /// [`Problem::new`] for the shared set-up.
    pub fn profiles(
        &self,
        kinds: &[StrategyKind],
        repeat: usize,
    ) -> Result<GridProfiles, PacerError> {
        if repeat == 0 {
            return Err(PacerError::Usage(
                "the number of repeats must be at least 1".into(),
            ));
        }
        let (path, _) = self.joint_path()?;
        let pose = || -> Result<(Problem<'_>, f64), PacerError> {
            let start = std::time::Instant::now();
            let problem = Problem::new(&path, &self.limits)?;
            Ok((problem, start.elapsed().as_secs_f64()))
        };
        let (mut problem, first) = pose()?;
        let mut setups = vec![first];
        for _ in 1..repeat {
            let (again, time) = pose()?;
            problem = again;
            setups.push(time);
        }
        let outcomes = kinds
            .iter()
            .map(|&kind| {
                let solve = || {
                    self.strategy(kind)
                        .and_then(|s| s.solve(&problem).map_err(PacerError::from))
                };
                let mut profile = solve();
                let mut times = Vec::with_capacity(repeat);
                while let Ok(p) = &profile {
                    times.push(p.runtime_s);
                    if times.len() == repeat {
                        break;
                    }
                    profile = solve();
                }
                if let Ok(p) = &mut profile {
                    p.runtime_s = median(&mut times);
                }
                (kind, profile)
            })
            .collect();
        Ok(GridProfiles {
            samples: problem.len(),
            setup_s: median(&mut setups),
            outcomes,
        })
    }
}

/// The median of `times` (the lower of the two middle values for an even count; 0 for
/// none), sorting them in place.
fn median(times: &mut [f64]) -> f64 {
    times.sort_by(f64::total_cmp);
    match times.len() {
        0 => 0.0,
        n => times[(n - 1) / 2],
    }
}

/// Where a controller that interpolates the file's points would break a limit between them
/// (by more than the validator's tolerance): the worst ratio with quintics through positions,
/// velocities and accelerations, and with cubics through positions and velocities.
fn controller_note(
    file: &TrajectoryFile,
    limits: &Limits,
    settings: &ValidateSettings,
) -> Result<Option<String>, PacerError> {
    let plain = JointTrajectory::from(file);
    // Whether the interpolation holds the limits, and its worst ratio between the points.
    let worst = |t: &JointTrajectory| -> Result<(bool, f64), PacerError> {
        let r = check(t, limits, settings)?;
        let ratio = r
            .acceleration_between_points
            .map_or(0.0, |a| a.ratio)
            .max(r.velocity_between_points.ratio);
        Ok((r.passed(), ratio))
    };
    let (quintic_holds, quintic) = worst(&plain)?;
    let (cubic_holds, cubic) = worst(&plain.without_accelerations())?;
    Ok(match (quintic_holds, cubic_holds) {
        (true, true) => None,
        (false, true) => Some(format!(
            "a controller that interpolates these points with quintics (positions, velocities, \
             accelerations) breaks a limit between them, worst ratio {quintic:.4}; cubics \
             through positions and velocities hold them ({cubic:.4})"
        )),
        _ => Some(format!(
            "a controller that interpolates these points breaks a limit between them: worst \
             ratio {quintic:.4} with quintics (positions, velocities, accelerations), \
             {cubic:.4} with cubics (positions, velocities); the samples' constant-λ̈ \
             intervals hold them, and {} (README, \"Plain joint trajectories\")",
            cubic_advice(file, cubic, settings.tol)
        )),
    })
}

/// How to make cubics through a file's points hold the limits, given their worst ratio
/// `cubic` and the validator's relative tolerance: put the points on the samples' times, or,
/// where they are there already, shorten the step. Between the samples the cubics' error in
/// q̈ falls as dt², so the step suggested is the one that would leave half the tolerance.
fn cubic_advice(file: &TrajectoryFile, cubic: f64, tol: f64) -> String {
    match file.header.point_times {
        PointTimes::Uniform => "--points samples keeps cubics within them".into(),
        PointTimes::Samples => {
            let excess = cubic - 1.0;
            let dt = file.header.dt * (0.5 * tol / excess).sqrt();
            if dt.is_finite() && dt > 0.0 {
                format!(
                    "the cubics' error falls as dt²: --dt {} or less should keep them within \
                     the validator's tolerance",
                    significant(dt)
                )
            } else {
                "a shorter --dt keeps cubics closer to them".into()
            }
        }
    }
}

/// `x` rounded down to two significant digits, as a plain decimal.
fn significant(x: f64) -> String {
    let digits = (1 - x.log10().floor() as i32).max(0);
    let scale = 10f64.powi(digits);
    let down = (x * scale).floor() / scale;
    format!("{down:.*}", digits as usize)
}

#[cfg(test)]
mod tests {
    use super::{median, Study};
    use crate::PacerError;
    use pacer_solver::StrategyKind;

    #[test]
    fn the_median_is_the_middle_time_or_the_lower_middle_one() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 2.0);
        assert_eq!(median(&mut [5.0]), 5.0);
        assert_eq!(median(&mut []), 0.0);
    }

    #[test]
    fn profiles_refuse_zero_repeats() {
        let mut study = Study::s_letter().unwrap();
        study.samples = Some(50);
        let err = study.profiles(&[StrategyKind::Ratio], 0).unwrap_err();
        assert!(matches!(err, PacerError::Usage(_)), "{err}");
        let grid = study.profiles(&[StrategyKind::Ratio], 2).unwrap();
        assert_eq!(grid.samples, 50);
        assert!(grid.setup_s > 0.0);
        assert!(grid.outcomes[0].1.is_ok());
    }
}
