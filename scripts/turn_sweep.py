#!/usr/bin/env python3
"""The README's sweeps over the redundant flow's sharp turn ("Other arms", and "Units that
Clarabel sees").

The 250 m line traced by a 4-link arm 350 m long (`--path-gen line:100,-100,100,150 --links
120,100,80,50`), v̄ ∈ {1e-3, 0.1, 1, 10, 100} rad/s and ā ∈ {none, 1e-3, 1, 100} rad/s²
(20 limit sets; rest to rest where ā is given, as `pacer` does by default):

* `compare` at N = 300: `socp-min-time`'s gap to `barrier-min-time` and its status, per set;
* `trace` (which validates its file) with each of the five executable strategies at
  N ∈ {100, 300, 1000}: 300 files, each of which must pass. The time step grows with the
  duration (slow limits give durations of thousands of seconds).

    cargo build --release && python3 scripts/turn_sweep.py [path/to/pacer]
"""

import json
import subprocess
import sys
import tempfile

LINE = ["--path-gen", "line:100,-100,100,150", "--links", "120,100,80,50"]
VMAX = ["0.001", "0.1", "1", "10", "100"]
AMAX = [None, "0.001", "1", "100"]
EXECUTABLE = ["lp-whole", "reachability", "socp-min-time", "qp-smooth", "barrier-min-time"]


def limits(v, a):
    return ["--vmax", v] + ([] if a is None else ["--amax", a])


def dt(v, a):
    step = max(0.01, 0.01 / float(v))
    return max(1.0, step) if a == "0.001" else step


def main():
    pacer = sys.argv[1] if len(sys.argv) > 1 else "target/release/pacer"
    print("socp-min-time against barrier-min-time, N = 300:")
    above = 0
    for v in VMAX:
        for a in AMAX:
            out = subprocess.run(
                [pacer, "compare", *LINE, *limits(v, a), "--samples", "300", "--json"],
                capture_output=True, text=True, check=True,
            ).stdout
            rows = {r["strategy"]: r for r in json.loads(out)}
            socp, best = rows["socp-min-time"], rows["barrier-min-time"]
            rel = socp["duration"] / best["duration"] - 1.0
            above += rel > 1e-5
            print(f"  v̄ = {v:>5}, ā = {a or 'none':>5}: {rel:+.2e} {socp['status']}")
    print(f"  {above} of {len(VMAX) * len(AMAX)} more than 1e-5 above the optimum")
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for n in ["100", "300", "1000"]:
            for v in VMAX:
                for a in AMAX:
                    for strategy in EXECUTABLE:
                        run = subprocess.run(
                            [pacer, "trace", *LINE, *limits(v, a), "--samples", n,
                             "--strategy", strategy, "--dt", str(dt(v, a)),
                             "--out", f"{tmp}/t.json"],
                            capture_output=True, text=True,
                        )
                        if run.returncode != 0 or "validation passes" not in run.stderr:
                            failed += 1
                            tail = run.stderr.strip().splitlines()[-1:]
                            print(f"  N = {n}, v̄ = {v}, ā = {a}, {strategy}: {tail}")
    print(f"trace: {failed} of 300 files fail")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
