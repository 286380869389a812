#!/usr/bin/env python3
"""Random `pacer compare --json` runs: do the strategies agree where the maths says they must?

Each case draws a path as `random_traces.py` does (a generated line, arc or sine, or the
shipped S path), an arm of 3 or 4 links, a side and a branch, the course samples or two grids
of the smooth curve, per-joint velocity limits, acceleration limits in most cases and now and
then a start speed. On each grid of a case that `compare` solves, it fails where:
- `socp-min-time` (when `Solved` or `AlmostSolved`) is more than 1e-6 off `barrier-min-time`:
  both are the optimum of the same rows, and their tolerances are far tighter;
- an executable strategy is shorter than that optimum by more than 1e-6, or `ratio` (the
  pointwise bound, which the rows only tighten) longer than it;
- on a 3-link arm, `lp-per-sample` is more than 1e-6 off `ratio` (the Jacobian LP posed right
  is the ratio bound);
- an executable strategy's re-check finds a limit broken by more than 1e-3.
`compare` ending with one line and exit code 2 (a path out of reach, infeasible limits) is an
outcome, not a failure; any other ending is one.

With the default seed and 300 cases, 236 run and none fails (seed 3, 600 cases: 484 and none). Its first form (1 200 cases)
found `socp-min-time` 1.3e-5 above the optimum while Clarabel reported `Solved`, on a sine
whose start passes near a singularity: `python3 scripts/random_compare.py 600 3` fails that
case (478) on the build before 2026-12-21's units of b per sample (b0da4a5) and passes since
(df3ede6).

    cargo build --release && python3 scripts/random_compare.py [CASES [SEED [path/to/pacer]]]
"""

import json
import os
import random
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from random_traces import arguments, draw_path, one_line_error  # noqa: E402

EXECUTABLE = ["reachability", "socp-min-time", "lp-whole", "barrier-min-time", "qp-smooth"]
AGREE = 1e-6
WORST_RATIO = 1.001


def draw_case(rng):
    path, s_path = draw_path(rng)
    joints = rng.choice([3, 3, 3, 4])
    if s_path:
        links = {3: [1.5, 1.5, 0.5], 4: [1.2, 1.0, 0.8, 0.5]}[joints]
    else:
        links = [rng.uniform(0.8, 1.6), rng.uniform(0.8, 1.6)]
        links += [rng.uniform(0.2, 0.8) for _ in range(joints - 2)]
    args = ["compare", *path, "--links", ",".join(f"{x:.3f}" for x in links)]
    args += ["--normal", rng.choice(["left", "right"])]
    args += ["--branch", rng.choice(["elbow-up", "elbow-down"]), "--json"]
    if rng.random() < 0.2:
        args += ["--representation", "discrete"]
    else:
        args += ["--samples", ",".join(str(n) for n in rng.sample([50, 100, 300, 1000], 2))]
    args += ["--vmax", ",".join(f"{rng.uniform(0.2, 5):.3f}" for _ in range(joints))]
    if rng.random() < 0.75:
        args += ["--amax", ",".join(f"{rng.uniform(0.1, 10):.3f}" for _ in range(joints))]
        if rng.random() < 0.3:
            args += ["--start-speed", f"{rng.uniform(0, 0.3):.3f}"]
    return args, joints


def problems(rows, joints):
    """What is wrong with one grid's rows of `compare --json`, as lines."""
    by = {r["strategy"]: r for r in rows}

    def duration(name):
        r = by.get(name)
        return r["duration"] if r and r["error"] is None else None

    out = []
    ratio, lp = duration("ratio"), duration("lp-per-sample")
    if joints == 3 and ratio is not None and lp is not None and abs(lp - ratio) > AGREE * ratio:
        out.append(f"lp-per-sample {lp} against ratio {ratio}")
    socp, barrier = duration("socp-min-time"), duration("barrier-min-time")
    if socp is not None and barrier is not None and abs(socp - barrier) > AGREE * barrier:
        status = by["socp-min-time"]["status"]
        out.append(f"socp-min-time {socp} ({status}) against barrier-min-time {barrier}")
    best = min((d for d in (socp, barrier) if d is not None), default=None)
    if best is not None:
        for name in EXECUTABLE:
            d = duration(name)
            if d is not None and d < best * (1 - AGREE):
                out.append(f"{name} {d} below the optimum {best}")
        if ratio is not None and ratio > best * (1 + AGREE):
            out.append(f"ratio {ratio} above the optimum {best}")
    for name in EXECUTABLE:
        r = by.get(name)
        if r and r["error"] is None and r["worst_ratio"] is not None:
            if r["worst_ratio"] > WORST_RATIO:
                out.append(f"{name} breaks a limit: worst ratio {r['worst_ratio']}")
    return out


def main():
    cases, seed, pacer = arguments()
    rng = random.Random(seed)
    ran = failed = 0
    for case in range(cases):
        args, joints = draw_case(rng)
        run = subprocess.run([pacer, *args], capture_output=True, text=True)
        err = run.stderr.strip()
        line = " ".join(args)
        if run.returncode != 0:
            if not one_line_error(run.returncode, err):
                failed += 1
                print(f"case {case}: {line}\n  exit code {run.returncode}: {err[:300]}")
            continue
        ran += 1
        grids = {}
        for row in json.loads(run.stdout):
            grids.setdefault(row["samples"], []).append(row)
        found = [(n, p) for n, rows in grids.items() for p in problems(rows, joints)]
        if found:
            failed += 1
            print(f"case {case}: {line}")
            for n, p in found:
                print(f"  N = {n}: {p}")
    print(f"{cases} cases, {ran} ran, {failed} failing")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
