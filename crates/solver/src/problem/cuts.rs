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
    let at = |fraction, st| Cut {
        fraction,
        before: st,
        after: st,
    };
    cuts.push(at(0.0, &states[k]));
    let mut end = at(1.0, &states[k + 1]);
    for knot in knots {
        if knot.fraction >= 1.0 - 1e-12 {
            end.before = &knot.before;
        } else {
            cuts.push(Cut {
                fraction: knot.fraction,
                before: &knot.before,
                after: &knot.after,
            });
        }
    }
    // The discrete representation's q′, q″ are the interval's, at both of its ends.
    if discrete {
        end.before = &states[k];
    }
    cuts.push(end);
}
