#!/usr/bin/env python3
"""Random `pacer trace` runs, the way users and independent implementations will run it.

Each case draws a path (a generated line, arc or sine with 4 to 150 points, or the shipped S
path), an arm of 3 to 5 links, a side and a branch, the representation and, on the smooth
curve, N ∈ {30, 100, 300, 1000}, a grid and a smoothing tolerance now and then; scalar or
per-joint velocity limits, acceleration limits in most cases, boundary speeds, the points'
times (`--points`, `--dt`) and a strategy. A case fails where:
- pacer ends other than with a file (exit 0, or 1 for an executable strategy whose file
  fails its validation) or with one line on stderr and exit code 2 (a panic, say), or with an
  error about the file it has just built ("trajectory file: …");
- an executable strategy's file fails its validation (`trace`'s, or `pacer validate` again).

Paths out of reach and infeasible limits are outcomes, not failures. With the default seed
and 300 cases, 232 end in a file (229 and 240 with seeds 2 and 3), and none fails. Its first
form found two faults on 2026-12-21, both fixed: knots that fell on samples of the uniform grid
an ulp off (14 of 900 cases, velocity limits alone), and pieces that needed more than 16 exact
sub-pieces on coarse grids. The build before those fixes (10f2a05) fails 8 of the default 300
cases, all with the first.

    cargo build --release && python3 scripts/random_traces.py [CASES [SEED [path/to/pacer]]]
"""

import os
import random
import subprocess
import sys
import tempfile

EXECUTABLE = ["reachability", "socp-min-time", "lp-whole", "barrier-min-time", "qp-smooth"]
POINTWISE = ["ratio", "lp-per-sample"]

# How an error about the file `trace` has just built begins: never an outcome of the input.
OWN_FILE = "pacer: error: trajectory file:"


def one_line_error(code, err):
    """Whether pacer ended as it should on input it cannot serve: one line, exit code 2."""
    return code == 2 and err.startswith("pacer: ") and "\n" not in err


def arguments():
    """CASES, SEED and the pacer binary from the command line (300, 1, target/release/pacer)."""
    cases = int(sys.argv[1]) if len(sys.argv) > 1 else 300
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    pacer = sys.argv[3] if len(sys.argv) > 3 else "target/release/pacer"
    return cases, seed, pacer


def draw_path(rng):
    """`--path-gen` flags (none for the S path) and a flag saying which."""
    kind = rng.choice(["sine", "arc", "line", "s"])
    n = rng.randint(4, 150)
    u = rng.uniform
    if kind == "sine":
        spec = f"sine:{u(-0.5, 1):.3f},{u(0.3, 1.2):.3f},{u(0.3, 1.5):.3f},{u(0, 0.3):.3f},{u(0.3, 2):.3f},{n}"
    elif kind == "arc":
        spec = f"arc:{u(-0.5, 0.5):.3f},{u(-0.5, 0.5):.3f},{u(0.5, 1.8):.3f},{u(-3, 3):.3f},{u(-3, 3):.3f},{n}"
    elif kind == "line":
        spec = f"line:{u(-1.2, 1.2):.3f},{u(0.5, 1.5):.3f},{u(-1.2, 1.2):.3f},{u(0.5, 1.5):.3f},{n}"
    else:
        return [], True
    return ["--path-gen", spec], False


def draw_case(rng, out):
    path, s_path = draw_path(rng)
    joints = rng.choice([3, 3, 3, 4, 5])
    if s_path:
        links = {3: [1.5, 1.5, 0.5], 4: [1.2, 1.0, 0.8, 0.5], 5: [1.0, 0.8, 0.7, 0.6, 0.5]}[joints]
    else:
        links = [rng.uniform(0.8, 1.6), rng.uniform(0.8, 1.6)]
        links += [rng.uniform(0.2, 0.8) for _ in range(joints - 2)]
    args = ["trace", *path, "--links", ",".join(f"{x:.3f}" for x in links)]
    args += ["--normal", rng.choice(["left", "right"])]
    args += ["--branch", rng.choice(["elbow-up", "elbow-down"])]
    if rng.random() < 0.2:
        args += ["--representation", "discrete"]
    else:
        args += ["--samples", str(rng.choice([30, 100, 300, 1000]))]
        if rng.random() < 0.3:
            args += ["--grid", rng.choice(["uniform", "knots"])]
        if rng.random() < 0.2:
            args += ["--smoothing", str(rng.choice([1e-4, 1e-3, 1e-2]))]

    def limit(lo, hi):
        if rng.random() < 0.7:
            return ",".join(f"{rng.uniform(lo, hi):.3f}" for _ in range(joints))
        return f"{rng.uniform(lo, hi):.3f}"

    args += ["--vmax", limit(0.2, 5)]
    if rng.random() < 0.7:
        args += ["--amax", limit(0.1, 10)]
    for flag in ["--start-speed", "--end-speed"]:
        if rng.random() < 0.2:
            args += [flag, f"{rng.uniform(0, 0.2):.3f}"]
    if rng.random() < 0.3:
        args += ["--points", "samples"]
    if rng.random() < 0.3:
        args += ["--dt", str(rng.choice([0.001, 0.05, 0.2]))]
    strategy = rng.choice(EXECUTABLE + POINTWISE)
    return args + ["--strategy", strategy, "--out", out], strategy


def main():
    cases, seed, pacer = arguments()
    rng = random.Random(seed)
    files = failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "t.json")
        for case in range(cases):
            args, strategy = draw_case(rng, out)
            run = subprocess.run([pacer, *args], capture_output=True, text=True)
            err = run.stderr.strip()
            line = " ".join(args[:-2])
            if run.returncode in (0, 1) and os.path.exists(out):
                files += 1
                executable = strategy in EXECUTABLE
                passes = "validation passes" in err
                again = subprocess.run([pacer, "validate", out], capture_output=True, text=True)
                if executable and (run.returncode != 0 or not passes or again.returncode != 0):
                    failed += 1
                    print(f"case {case}: {line}\n  {err.splitlines()[-1] if err else ''}")
                elif not executable and run.returncode != 0:
                    failed += 1
                    print(f"case {case}: {line}\n  exit code {run.returncode}")
                os.remove(out)
            elif not one_line_error(run.returncode, err) or OWN_FILE in err:
                failed += 1
                print(f"case {case}: {line}\n  exit code {run.returncode}: {err[:300]}")
    print(f"{cases} cases, {files} files, {failed} failing")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
