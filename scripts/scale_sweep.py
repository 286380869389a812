#!/usr/bin/env python3
"""The README's scale sweep ("Units that Clarabel sees").

`pacer compare` on the S path over v̄ ∈ {1e-6 … 1e4} rad/s, ā ∈ {none, 1e-3, 1, 100} rad/s²
and N ∈ {200, 1000}: 80 cases. A case is flagged where `socp-min-time` is more than 1e-6 off
`barrier-min-time`'s optimum or not `Solved`, where `lp-whole`, `socp-min-time` or
`qp-smooth` is shorter than that optimum by more than 1e-6, or where one of them breaks a limit
in the re-check by more than the rows allow between their points (`ACCEL_EXCESS` + `MODEL_ERROR`
= 6e-4).

    cargo build --release && python3 scripts/scale_sweep.py [path/to/pacer]
"""

import json
import subprocess
import sys

CLARABEL = ("lp-whole", "socp-min-time", "qp-smooth")

# pacer_solver::ACCEL_EXCESS + pacer_solver::MODEL_ERROR.
ALLOWED_RATIO = 1.0 + 5e-4 + 1e-4


def flags(rows):
    best = next(
        (r["duration"] for r in rows if r["strategy"] == "barrier-min-time" and r["duration"]),
        None,
    )
    out = []
    for r in rows:
        name = r["strategy"]
        if name not in CLARABEL:
            continue
        if r["duration"] is None:
            out.append(f"{name}: failed ({(r.get('error') or '')[:60]})")
            continue
        rel = r["duration"] / best - 1.0 if best else 0.0
        bad = (
            (name == "socp-min-time" and (abs(rel) > 1e-6 or r["status"] != "solved"))
            or rel < -1e-6
            or r["worst_ratio"] > ALLOWED_RATIO
        )
        if bad:
            out.append(f"{name}: {rel:+.2e} {r['status']} worst {r['worst_ratio']:.4f}")
    return out


def largest(rows, seen):
    """Keeps in `seen` the largest worst ratio of the Clarabel strategies and the largest
    |gap| of `socp-min-time` to the barrier's optimum, over the cases so far."""
    best = next(
        (r["duration"] for r in rows if r["strategy"] == "barrier-min-time" and r["duration"]),
        None,
    )
    for r in rows:
        if r["strategy"] not in CLARABEL or r["duration"] is None:
            continue
        seen["ratio"] = max(seen["ratio"], r["worst_ratio"])
        if r["strategy"] == "socp-min-time" and best:
            seen["gap"] = max(seen["gap"], abs(r["duration"] / best - 1.0))


def main():
    pacer = sys.argv[1] if len(sys.argv) > 1 else "target/release/pacer"
    flagged = 0
    seen = {"ratio": 0.0, "gap": 0.0}
    for n in (200, 1000):
        for v in ("1e-6", "1e-3", "0.1", "1", "3", "10", "30", "100", "1000", "1e4"):
            for a in (None, "1e-3", "1", "100"):
                args = [pacer, "compare", "--vmax", v, "--samples", str(n), "--json"]
                if a:
                    args += ["--amax", a]
                run = subprocess.run(args, capture_output=True, text=True)
                case = f"N={n} v={v} a={a or 'none'}"
                try:
                    rows = json.loads(run.stdout)
                    found = flags(rows)
                    largest(rows, seen)
                except ValueError:
                    found = [f"no table: {run.stderr.strip()[:80]}"]
                flagged += bool(found)
                print(case, "; ".join(found) if found else "ok")
    print(f"{flagged} of 80 flagged")
    print(f"largest worst ratio {seen['ratio']:.6f}; largest socp-min-time gap {seen['gap']:.2e}")


if __name__ == "__main__":
    main()
