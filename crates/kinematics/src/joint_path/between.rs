//! The joint path between its samples and at the curve's knots: exact states at any λ, and
//! the knots' states from both sides.

use super::faults::{singular_between, Faults};
use super::unwrap::{unwrap_after, unwrap_along};
use super::{closed_form, redundant, Ik, JointPath, JointState, KnotState, Model};
use crate::error::KinematicsError;
use crate::joints::Joints;
use pacer_geometry::{GeometryError, PathSample, SmoothPath, Vec2, KNOT_AT_SAMPLE};

impl JointPath {
    /// The joint-space view at any λ in the span (see [`Self::state_in_interval`]).
    ///
    /// # Errors
    /// [`GeometryError::LambdaOutsidePath`] outside the span; reach/singularity errors where
    /// the curve leaves the arm's workspace between samples.
    pub fn state_at(&self, lambda: f64) -> Result<JointState, KinematicsError> {
        let slack = 1e-9 * self.span.end.abs().max(1.0);
        if !(lambda >= self.span.start - slack && lambda <= self.span.end + slack) {
            return Err(GeometryError::LambdaOutsidePath {
                lambda,
                length: self.span.end,
            }
            .into());
        }
        let k = self.interval_of(lambda);
        let (a, b) = (self.states[k].lambda, self.states[k + 1].lambda);
        self.state_in_interval(k, ((lambda - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// The joint-space view at fraction `s` ∈ [0, 1] of interval k = [λ_k, λ_{k+1}]. For the
    /// smooth representation this is the exact IK of the curve (unwrapped next to sample k;
    /// for a redundant arm, the flow integrated from sample k); for the discrete one q is
    /// linear over the interval and q′, q″ are the interval's forward differences, at both of
    /// its ends (so `s = 1` gives the left limit at λ_{k+1}). At a knot of the curve, q″ is the
    /// limit from the piece that follows it.
    ///
    /// # Errors
    /// [`KinematicsError::IntervalOutOfRange`] for `k ≥ N − 1` or `s` outside [0, 1];
    /// reach/singularity errors where the curve leaves the arm's workspace between samples.
    pub fn state_in_interval(&self, k: usize, s: f64) -> Result<JointState, KinematicsError> {
        self.state_in_interval_toward(k, s, s)
    }

    /// As [`Self::state_in_interval`], evaluated on the curve piece that holds fraction
    /// `toward` of the interval: at a knot, `toward < s` gives q″ from before the knot and
    /// `toward > s` from after it.
    ///
    /// # Errors
    /// As [`Self::state_in_interval`].
    pub fn state_in_interval_toward(
        &self,
        k: usize,
        s: f64,
        toward: f64,
    ) -> Result<JointState, KinematicsError> {
        let intervals = self.states.len() - 1;
        if k >= intervals || !(0.0..=1.0).contains(&s) {
            return Err(KinematicsError::IntervalOutOfRange {
                index: k,
                fraction: s,
                intervals,
            });
        }
        let (base, next) = (&self.states[k], &self.states[k + 1]);
        let h = next.lambda - base.lambda;
        // λ_k + 1·Δλ may round an ulp past λ_{k+1}, and so past a knot there.
        let lambda = if s == 1.0 {
            next.lambda
        } else {
            base.lambda + s * h
        };
        match &self.model {
            Model::Smooth(curve, _) => {
                if s == 0.0 && toward >= 0.0 {
                    return Ok(*base);
                }
                let g = curve.eval_toward(lambda, base.lambda + toward * h)?;
                self.smooth_state_near(curve, &g, k, base)
            }
            Model::Discrete => {
                let d = lambda - base.lambda;
                let mix = |a: Vec2, b: Vec2| [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
                Ok(JointState {
                    lambda,
                    q: Joints::from_fn(base.q.len(), |i| base.q[i] + d * base.dq[i]),
                    point: mix(base.point, next.point),
                    ..*base
                })
            }
        }
    }

    /// The state on the curve sample `g` of interval k, continued from the sample `base`.
    fn smooth_state_near(
        &self,
        curve: &SmoothPath,
        g: &PathSample,
        k: usize,
        base: &JointState,
    ) -> Result<JointState, KinematicsError> {
        let fail = |fault| Faults::single(k, g.lambda, fault).error(&self.arm);
        match self.ik {
            Ik::ClosedForm(arm3) => {
                let mut st = closed_form::state(&arm3, g, self.side, self.branch).map_err(fail)?;
                if self.followed.binary_search(&k).is_err() {
                    unwrap_after(&mut st, base);
                } else {
                    // A joint may turn by more than π inside this interval: follow it there.
                    let state = |lambda: f64| -> Result<JointState, KinematicsError> {
                        let g = curve.eval(lambda)?;
                        closed_form::state(&arm3, &g, self.side, self.branch)
                            .map_err(|fault| Faults::single(k, lambda, fault).error(&self.arm))
                    };
                    if !unwrap_along(base, &mut st, state)? {
                        return Err(singular_between(k + 1, base, &st));
                    }
                }
                Ok(st)
            }
            Ik::Redundant => {
                let q =
                    redundant::advance(&self.arm, curve, base.q, (base.lambda, g.lambda), k, None)?;
                redundant::state_on_pose(&self.arm, q, g, self.side).map_err(fail)
            }
        }
    }

    /// The curve's knots inside interval k (λ_k < λ ≤ λ_{k+1}), with the joint state on both
    /// sides: there q″ jumps and q′ has a kink (and, for a redundant arm, the points where the
    /// flow turns sharply, with the same state on both sides; see [`KnotState`]). Empty for the
    /// discrete representation (and for an interval index out of range).
    pub fn knots_in(&self, k: usize) -> &[KnotState] {
        let Model::Smooth(_, knots) = &self.model else {
            return &[];
        };
        let from = knots.partition_point(|kn| kn.interval < k);
        let to = knots.partition_point(|kn| kn.interval <= k);
        &knots[from..to]
    }

    /// Every knot inside the span (curve knots and, for a redundant arm, the flow's sharp
    /// turns; see [`KnotState`]), in order of λ (none for the discrete representation).
    pub fn knots(&self) -> &[KnotState] {
        match &self.model {
            Model::Smooth(_, knots) => knots,
            Model::Discrete => &[],
        }
    }

    /// Number of knots inside the span, as [`Self::knots`] (0 for the discrete representation).
    pub fn knots_in_count(&self) -> usize {
        self.knots().len()
    }

    /// Index k of the interval [λ_k, λ_{k+1}] holding `lambda` (the last interval for the end).
    pub fn interval_of(&self, lambda: f64) -> usize {
        let n = self.states.len();
        (self.states.partition_point(|s| s.lambda <= lambda).max(1) - 1).min(n - 2)
    }

    /// Both-sided joint states at the knots strictly inside the sampled span.
    pub(super) fn knot_states(
        &self,
        curve: &SmoothPath,
    ) -> Result<Vec<KnotState>, KinematicsError> {
        let states = &self.states;
        let arc = curve.knot_lambdas();
        let (first, last) = (states[0].lambda, states[states.len() - 1].lambda);
        // A knot this near a sample is at the sample (the grids put such a sample on it).
        let eps = KNOT_AT_SAMPLE * last.abs().max(1.0);
        let mut out = Vec::new();
        for j in 1..arc.len() - 1 {
            let lambda = arc[j];
            if lambda <= first + eps || lambda >= last - eps {
                continue;
            }
            let k = (states.partition_point(|s| s.lambda < lambda - eps).max(1) - 1)
                .min(states.len() - 2);
            let at = |toward: f64| -> Result<JointState, KinematicsError> {
                let g = curve.eval_toward(lambda, toward)?;
                self.smooth_state_near(curve, &g, k, &states[k])
            };
            let (base, next) = (states[k].lambda, states[k + 1].lambda);
            out.push(KnotState {
                interval: k,
                fraction: ((lambda - base) / (next - base)).clamp(0.0, 1.0),
                before: at(0.5 * (arc[j - 1] + lambda))?,
                after: at(0.5 * (lambda + arc[j + 1]))?,
            });
        }
        Ok(out)
    }

    /// Adds the redundant flow's `turns` (interval, λ, q) to `knots` as knots whose two sides
    /// are the same state: cuts at which the rows see the flow's sharp turns between samples.
    /// Turns within 1e-9 of an interval's length from a sample or a curve knot are left out.
    pub(super) fn add_turns(
        &self,
        curve: &SmoothPath,
        turns: &[(usize, f64, Joints)],
        knots: &mut Vec<KnotState>,
    ) -> Result<(), KinematicsError> {
        if turns.is_empty() {
            return Ok(());
        }
        let curve_knots = knots.len();
        for &(k, lambda, q) in turns {
            let (base, next) = (self.states[k].lambda, self.states[k + 1].lambda);
            let fraction = (lambda - base) / (next - base);
            let near = |f: f64| (f - fraction).abs() <= 1e-9;
            let at_knot = knots[..curve_knots]
                .iter()
                .any(|kn| kn.interval == k && near(kn.fraction));
            if near(0.0) || near(1.0) || at_knot {
                continue;
            }
            let g = curve.eval(lambda)?;
            let fail = |fault| Faults::single(k, lambda, fault).error(&self.arm);
            let state = redundant::state_on_pose(&self.arm, q, &g, self.side).map_err(fail)?;
            knots.push(KnotState {
                interval: k,
                fraction,
                before: state,
                after: state,
            });
        }
        knots.sort_by(|a, b| {
            a.interval
                .cmp(&b.interval)
                .then(a.fraction.total_cmp(&b.fraction))
        });
        Ok(())
    }
}
