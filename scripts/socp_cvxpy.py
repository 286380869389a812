#!/usr/bin/env python3
"""The minimum-time SOCP through a modelling layer: cvxpy over Clarabel, on a pacer file's grid.

    python3 -m venv /tmp/tp && /tmp/tp/bin/pip install cvxpy clarabel
    cargo run --release -- trace --amax 1 --samples 1000 --out t.json
    /tmp/tp/bin/python scripts/socp_cvxpy.py t.json

The issue behind `socp-min-time` quotes "a modelling layer over the same solver" at about
134 ms (N = 1000) and 2.6 s (N = 10 000). This script is such a layer, run on the machine at
hand, so that `socp-min-time`'s bench figures can be set beside it from one machine and day.

It poses Verscheure et al.'s problem the way a user of cvxpy would, from the file's samples
(lambda, q', q'') and limits: b = lambda-dot squared and the path acceleration a per interval,
b_(k+1) - b_k = 2 h_k a_k, the velocity limit at every sample, the acceleration limit at both
grid points of every interval (toppra's "interpolation" scheme), the file's boundary speeds,
c_k <= sqrt(b_k) and t_k (c_k + c_(k+1)) >= 2 h_k as second-order cones, and minimises the
sum of t_k. Those are not pacer's rows: at a sample on a knot of the curve it holds one q''
(the file's), so its optimum is near toppra's interpolation scheme's, not pacer's. The size
and the kind of problem are the same, which is what the timing compares.

It prints, per file, cvxpy's status, the duration, Clarabel's iterations and its own solve
time, and the whole call (model, compile, solve; best of three). Not part of the test suite:
it needs Python and cvxpy.
"""

import sys
import time

import cvxpy as cp
import numpy as np

from pacer_file import read_with_accelerations


def model(lam, dq, d2q, limits):
    """The problem on the grid `lam` with q' = `dq` and q'' = `d2q` per sample (rows)."""
    n = len(lam)
    h = np.diff(lam)
    vmax, amax = np.array(limits["vmax"]), np.array(limits["amax"])
    b, c = cp.Variable(n), cp.Variable(n)
    a, t = cp.Variable(n - 1), cp.Variable(n - 1)
    with np.errstate(divide="ignore"):
        cap = np.min(vmax**2 / dq**2, axis=1)
    free = np.isfinite(cap)
    constraints = [b[1:] - b[:-1] == 2 * cp.multiply(h, a), b >= 0, b[free] <= cap[free]]
    for key, index in (("start_speed", 0), ("end_speed", n - 1)):
        speed = limits.get(key)
        if speed is not None:
            constraints.append(b[index] == speed * speed)
    for i in range(dq.shape[1]):
        for side, end in ((slice(0, n - 1), b[:-1]), (slice(1, n), b[1:])):
            accel = cp.multiply(dq[side, i], a) + cp.multiply(d2q[side, i], end)
            constraints += [accel <= amax[i], accel >= -amax[i]]
    constraints.append(cp.SOC(b + 1, cp.vstack([2 * c, b - 1]), axis=0))
    pair = c[:-1] + c[1:]
    constraints.append(cp.SOC(pair + t, cp.vstack([2 * np.sqrt(2 * h), pair - t]), axis=0))
    return cp.Problem(cp.Minimize(cp.sum(t)), constraints)


def run(file_name):
    header, limits, samples = read_with_accelerations(file_name)
    lam, dq, d2q = samples["lambda"], samples["dq_dlambda"], samples["d2q_dlambda2"]
    best = None
    for _ in range(3):
        began = time.perf_counter()
        problem = model(lam, dq, d2q, limits)
        problem.solve(solver=cp.CLARABEL)
        wall = time.perf_counter() - began
        best = wall if best is None else min(best, wall)
    stats = problem.solver_stats
    print(
        f"{file_name}: N = {len(lam)}, cvxpy + Clarabel: {problem.status}, "
        f"duration {problem.value:.6f} s (pacer {header['strategy']}: {header['duration']:.6f} s), "
        f"{stats.num_iters} iterations, Clarabel {stats.solve_time * 1e3:.1f} ms, "
        f"whole call {best * 1e3:.1f} ms"
    )


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for name in sys.argv[1:]:
        run(name)
