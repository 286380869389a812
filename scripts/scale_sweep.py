#!/usr/bin/env python3
"""The README's scale sweep ("Units that Clarabel sees").

`pacer compare` on the S path over v̄ ∈ {1e-6 … 1e4} rad/s, ā ∈ {none, 1e-3, 1, 100} rad/s²
and N ∈ {200, 1000}: 80 cases. A case is flagged where `socp-min-time` is more than 1e-6 off
`barrier-min-time`'s optimum or not `Solved`, where `lp-whole`, `socp-min-time` or
`qp-smooth` is shorter than that optimum by more than 1e-6, or where one of them breaks a limit
by more than 2e-4 in the re-check.

    cargo build --release && python3 scripts/scale_sweep.py [path/to/pacer]
"""

import json
import subprocess
import sys

CLARABEL = ("lp-whole", "socp-min-time", "qp-smooth")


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
            or r["worst_ratio"] > 1.0002
        )
        if bad:
            out.append(f"{name}: {rel:+.2e} {r['status']} worst {r['worst_ratio']:.4f}")
    return out


def main():
    pacer = sys.argv[1] if len(sys.argv) > 1 else "target/release/pacer"
    flagged = 0
    for n in (200, 1000):
        for v in ("1e-6", "1e-3", "0.1", "1", "3", "10", "30", "100", "1000", "1e4"):
            for a in (None, "1e-3", "1", "100"):
                args = [pacer, "compare", "--vmax", v, "--samples", str(n), "--json"]
                if a:
                    args += ["--amax", a]
                run = subprocess.run(args, capture_output=True, text=True)
                case = f"N={n} v={v} a={a or 'none'}"
                try:
                    found = flags(json.loads(run.stdout))
                except ValueError:
                    found = [f"no table: {run.stderr.strip()[:80]}"]
                flagged += bool(found)
                print(case, "; ".join(found) if found else "ok")
    print(f"{flagged} of 80 flagged")


if __name__ == "__main__":
    main()
