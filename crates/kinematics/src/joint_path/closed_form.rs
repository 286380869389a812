//! The joint state of a 3R arm on a smooth path, in closed form: q from the analytic IK,
//! q′ = J⁻¹x′ and q″ = J⁻¹(x″ − J̇q′).

use super::faults::Fault;
use super::JointState;
use crate::analytic::{Arm3R, Branch};
use pacer_geometry::{PathSample, Side};

/// Joint state of a smooth-path sample on `branch`.
#[inline]
pub(super) fn state(
    arm: &Arm3R,
    g: &PathSample,
    side: Side,
    branch: Branch,
) -> Result<JointState, Fault> {
    let normal = g.normal(side);
    let f = arm
        .frame(g.point, normal, branch)
        .map_err(Fault::from_error)?;
    let kappa = g.curvature;
    let x1 = [g.tangent[0], g.tangent[1], kappa];
    let dq = arm
        .solve_jacobian(&f, x1)
        .ok_or(Fault::Singular(f.wrist_radius))?;
    let l = arm.links();
    let rates = [dq[0], dq[0] + dq[1], kappa];
    // x″ = (κ n_L, κ′) with n_L = (−t_y, t_x); subtract J̇q′ = −Σ l_k φ′_k² e_k.
    let mut x2 = super::second_task_derivative(g);
    for k in 0..3 {
        x2[0] += l[k] * rates[k] * rates[k] * f.links[k][0];
        x2[1] += l[k] * rates[k] * rates[k] * f.links[k][1];
    }
    let d2q = arm
        .solve_jacobian(&f, x2)
        .ok_or(Fault::Singular(f.wrist_radius))?;
    Ok(JointState {
        lambda: g.lambda,
        q: f.q.into(),
        dq: dq.into(),
        d2q: d2q.into(),
        task_rate: x1,
        point: g.point,
        normal,
        wrist_radius: f.wrist_radius,
    })
}
