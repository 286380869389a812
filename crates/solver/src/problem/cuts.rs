//! The cuts of an interval: its ends and the curve's knots inside it.

use pacer_kinematics::{JointState, KnotState};

/// A cut of an interval at `fraction`: the joint state from before and from after it.
#[derive(Clone, Copy)]
pub(super) struct Cut<'p> {
    pub(super) fraction: f64,
    pub(super) before: &'p JointState,
    pub(super) after: &'p JointState,
}

/// The cuts of interval k, from s = 0 to s = 1 with the curve's `knots` in the interval in
/// between (a knot at s = 1 gives the before-state there).
pub(super) fn cut_points<'p>(
    states: &'p [JointState],
    k: usize,
    knots: &'p [KnotState],
    discrete: bool,
    cuts: &mut Vec<Cut<'p>>,
) {
    cuts.clear();
    let (start, end) = interval_ends(states, k, knots, discrete);
    cuts.push(Cut {
        fraction: 0.0,
        before: start,
        after: start,
    });
    for knot in knots.iter().filter(|knot| knot.fraction < KNOT_AT_END) {
        cuts.push(Cut {
            fraction: knot.fraction,
            before: &knot.before,
            after: &knot.after,
        });
    }
    cuts.push(Cut {
        fraction: 1.0,
        before: end,
        after: &states[k + 1],
    });
}

/// The joint states of interval k at its two ends, on its own side of each: those its
/// acceleration rows at s = 0 and s = 1 are built from. `knots` are the curve's knots in the
/// interval; one at s = 1 gives its before-state. The discrete representation's q′, q″ are
/// the interval's, at both of its ends.
pub(super) fn interval_ends<'p>(
    states: &'p [JointState],
    k: usize,
    knots: &'p [KnotState],
    discrete: bool,
) -> (&'p JointState, &'p JointState) {
    if discrete {
        return (&states[k], &states[k]);
    }
    let end = knots
        .iter()
        .rev()
        .find(|knot| knot.fraction >= KNOT_AT_END)
        .map_or(&states[k + 1], |knot| &knot.before);
    (&states[k], end)
}

/// A knot at this fraction of its interval or later is at the interval's end.
const KNOT_AT_END: f64 = 1.0 - 1e-12;
