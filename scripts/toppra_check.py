#!/usr/bin/env python3
"""Cross-check a pacer trajectory file against TOPP-RA (the `toppra` package, PyPI).

    python3 -m venv /tmp/tp && /tmp/tp/bin/pip install toppra
    cargo run --release -- trace --amax 1 --samples 10000 --strategy barrier-min-time --out t.json
    /tmp/tp/bin/python scripts/toppra_check.py t.json

toppra is given pacer's own joint path at the file's samples (q, q' and q'' as the file
records them, looked up at toppra's grid points, which are the samples) and the file's limits
and boundary speeds, and solves on that grid with its two discretisation schemes:

* interpolation: each interval's constant path acceleration meets the acceleration limit at
  both of its grid points. toppra holds one q'' per grid point, so at a sample on a knot of
  the curve (where q'' jumps) both intervals see the side after the knot: the path
  acceleration cannot change there, and on the S path the durations level off about 1.2 %
  above the optimum, which pacer approaches;
* collocation: the limit at the interval's first grid point only (shorter: it lets the
  acceleration break the limit at the other end, and approaches the optimum from below).

It prints both durations, pacer's, and the relative gap. Not part of the test suite: it needs
Python and toppra, which a fresh machine does not have.
"""

import sys
import time

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint
from toppra.interpolator import AbstractGeometricPath

from pacer_file import read_with_accelerations


class SampledPath(AbstractGeometricPath):
    """The file's q, q', q'' at its samples; toppra only evaluates it at its grid points."""

    def __init__(self, lam, derivatives):
        self.lam = lam
        self.derivatives = derivatives

    def __call__(self, s, order=0):
        index = np.clip(np.searchsorted(self.lam, s), 0, len(self.lam) - 1)
        if not np.allclose(self.lam[index], s, rtol=0.0, atol=1e-12):
            raise ValueError("toppra asked for the path between the samples")
        return self.derivatives[order][index]

    @property
    def dof(self):
        return self.derivatives[0].shape[1]

    @property
    def path_interval(self):
        return np.array([self.lam[0], self.lam[-1]])

    @property
    def waypoints(self):
        return None


def check(file_name):
    header, limits, samples = read_with_accelerations(file_name)
    lam = samples["lambda"]
    path = SampledPath(lam, [samples[k] for k in ("q", "dq_dlambda", "d2q_dlambda2")])
    vmax, amax = np.array(limits["vmax"]), np.array(limits["amax"])
    start, end = limits.get("start_speed") or 0.0, limits.get("end_speed") or 0.0
    velocity = constraint.JointVelocityConstraint(np.vstack([-vmax, vmax]).T)
    print(f"{file_name}: N = {len(lam)}, pacer ({header['strategy']}) {header['duration']:.9f} s")
    for scheme in (
        constraint.DiscretizationType.Interpolation,
        constraint.DiscretizationType.Collocation,
    ):
        accel = constraint.JointAccelerationConstraint(
            np.vstack([-amax, amax]).T, discretization_scheme=scheme
        )
        solver = algo.TOPPRA(
            [velocity, accel], path, gridpoints=lam, parametrizer="ParametrizeConstAccel"
        )
        began = time.perf_counter()
        _, speed, _ = solver.compute_parameterization(start, end)
        wall = time.perf_counter() - began
        if speed is None or np.isnan(speed).any():
            print(f"  toppra {scheme.name.lower()}: failed")
            continue
        duration = np.sum(2.0 * np.diff(lam) / (speed[:-1] + speed[1:]))
        gap = header["duration"] / duration - 1.0
        print(
            f"  toppra {scheme.name.lower():13} {duration:.9f} s  "
            f"(pacer {gap * 100:+.4f} %; toppra took {wall * 1e3:.1f} ms)"
        )


if __name__ == "__main__":
    ta.setup_logging("WARNING")
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for name in sys.argv[1:]:
        check(name)
