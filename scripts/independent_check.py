"""An independent check of a pacer trajectory file, in plain Python (no packages): the path, the
arm's inverse kinematics, q' and the bounds are rebuilt from the path file and the header alone,
as DESIGN.md states them, without any of pacer's code. 3-link arms; the header's path source
must be a readable file (run from where the file was written, e.g. the repository root).

It prints, next to the file's own values, the largest differences of q, q' and the pointwise
bound min_i vmax_i/|q'_i| at the file's samples; of the positions, velocities and
accelerations of up to 300 of the written points (each point's time mapped to lambda through
the file's own lambda_dot, lambda'' constant per interval; q'' by differences of q'); and:
- with velocity limits alone, the duration of that bound (sum of 2 dl / (v_k + v_k+1)), which is
  the file's for `ratio` and `lp-per-sample`;
- on the course method with acceleration limits, the duration of TOPP-RA over the course rows
  (controllable sets backward, the greedy pass forward, each stage an exact two-variable LP by
  its vertices): it is pacer's `reachability` up to rounding in the LPs' near-degenerate
  vertices (within 2e-7 relative in the cases tried; 4e-9 on the S path at amax = 1, where the
  greedy pass comes near rest), and `socp-min-time` and `barrier-min-time` are never longer.

    cargo run --release -- trace --representation discrete --amax 1 --strategy reachability --out t.json
    python3 scripts/independent_check.py t.json
    cargo run --release -- trace --samples 300 --strategy ratio --out s.json
    python3 scripts/independent_check.py s.json

Course method (`--representation discrete`): one sample per segment start p_0 .. p_{M-2}, the
segment's tangent, the right- or left-hand normal as the tool axis, lambda the summed chords, q'
and q'' by forward differences (the last sample repeats the last). On an interval q' and q'' are
those of its first sample; the velocity limit holds at both of its ends and the acceleration
limit at both ends, with lambda'' constant on it.

Smooth curve (the default): not-a-knot cubic splines x(u), y(u) in the chord-length parameter u,
arc length by adaptive Simpson, u(lambda) by Newton's method, the tangent and the signed
curvature k from the splines, and q' = J^-1 (t_x, t_y, k) at each of the file's samples.

In both, the joint angles start in (-pi, pi] and are unwrapped to the nearest turn.
"""
import bisect
import json
import math
import os
import sys


def wrap(a):
    """a in (-pi, pi]."""
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    a = a + 2.0 * math.pi if a <= 0.0 else a
    return a - math.pi


def tool_pose(tangent, side):
    """The tool's normal (the last link's direction) and angle for a path tangent."""
    tx, ty = tangent
    n = (ty, -tx) if side == "right" else (-ty, tx)
    return n, math.atan2(n[1], n[0])


def ik(point, tangent, links, side, branch, previous):
    """q of a 3-link arm with its tip at `point` and the tool along the normal: DESIGN.md's
    closed form, q_1 and q_3 wrapped into (-pi, pi], then each unwrapped to the nearest turn of
    `previous` (when given). None where the wrist is out of reach."""
    l1, l2, l3 = links
    n, theta = tool_pose(tangent, side)
    wx, wy = point[0] - l3 * n[0], point[1] - l3 * n[1]
    c2 = (wx * wx + wy * wy - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if abs(c2) > 1.0:
        return None
    q2 = -math.acos(c2) if branch == "elbow-up" else math.acos(c2)
    q1 = math.atan2(wy, wx) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
    q = [wrap(q1), q2, wrap(theta - q1 - q2)]
    if previous is not None:
        q = [a + 2.0 * math.pi * round((p - a) / (2.0 * math.pi)) for a, p in zip(q, previous)]
    return q


def course(points, links, side, branch):
    """lambda, q, q', q'' at the course samples of a 3-link arm."""
    lam, tangents = [0.0], []
    for k in range(len(points) - 1):
        dx, dy = points[k + 1][0] - points[k][0], points[k + 1][1] - points[k][1]
        d = math.hypot(dx, dy)
        tangents.append((dx / d, dy / d))
        if k < len(points) - 2:
            lam.append(lam[-1] + d)
    qs = []
    for k, tangent in enumerate(tangents):
        q = ik(points[k], tangent, links, side, branch, qs[-1] if qs else None)
        if q is None:
            sys.exit(f"course sample {k} is out of reach")
        qs.append(q)

    def forward(values):
        out = [
            [(b - a) / (lam[k + 1] - lam[k]) for a, b in zip(values[k], values[k + 1])]
            for k in range(len(values) - 1)
        ]
        return out + [out[-1]]

    dq = forward(qs)
    return lam, qs, dq, forward(dq)


def solve(a, b):
    """x with a x = b, by Gaussian elimination with partial pivoting."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            if f:
                for j in range(c, n + 1):
                    m[r][j] -= f * m[c][j]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][j] * x[j] for j in range(r + 1, n))) / m[r][r]
    return x


def not_a_knot(u, y):
    """The not-a-knot cubic spline through (u_i, y_i): a function of u giving y, y', y''."""
    n = len(u)
    h = [u[i + 1] - u[i] for i in range(n - 1)]
    a = [[0.0] * n for _ in range(n)]
    b = [0.0] * n
    for i in range(1, n - 1):
        a[i][i - 1], a[i][i], a[i][i + 1] = h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i]
        b[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1])
    # The third derivative continuous across u_1 and u_{n-2}.
    a[0][0], a[0][1], a[0][2] = -1.0 / h[0], 1.0 / h[0] + 1.0 / h[1], -1.0 / h[1]
    a[n - 1][n - 3] = -1.0 / h[n - 3]
    a[n - 1][n - 2] = 1.0 / h[n - 3] + 1.0 / h[n - 2]
    a[n - 1][n - 1] = -1.0 / h[n - 2]
    m = solve(a, b)

    def at(t, i):
        hh, p, c = h[i], u[i + 1] - t, t - u[i]
        lo, hi = y[i] / hh - m[i] * hh / 6.0, y[i + 1] / hh - m[i + 1] * hh / 6.0
        value = (m[i] * p**3 + m[i + 1] * c**3) / (6.0 * hh) + lo * p + hi * c
        slope = (-m[i] * p * p + m[i + 1] * c * c) / (2.0 * hh) - lo + hi
        return value, slope, (m[i] * p + m[i + 1] * c) / hh

    return at


def smooth_curve(points):
    """The curve through the points: a function of arc length giving the point, the unit
    tangent and the signed curvature."""
    u = [0.0]
    for i in range(1, len(points)):
        u.append(u[-1] + math.dist(points[i], points[i - 1]))
    x = not_a_knot(u, [p[0] for p in points])
    y = not_a_knot(u, [p[1] for p in points])

    def speed(t, i):
        return math.hypot(x(t, i)[1], y(t, i)[1])

    def arc(a, b, i):
        """The arc length from u = a to b inside knot interval i, by adaptive Simpson."""
        def simpson(a, b, fa, fm, fb, whole, depth):
            m = 0.5 * (a + b)
            flm, frm = speed(0.5 * (a + m), i), speed(0.5 * (m + b), i)
            left, right = (m - a) / 6.0 * (fa + 4.0 * flm + fm), (b - m) / 6.0 * (fm + 4.0 * frm + fb)
            if depth > 30 or abs(left + right - whole) < 1e-15 * (1.0 + abs(whole)):
                return left + right + (left + right - whole) / 15.0
            return simpson(a, m, fa, flm, fm, left, depth + 1) + simpson(m, b, fm, frm, fb, right, depth + 1)

        fa, fm, fb = speed(a, i), speed(0.5 * (a + b), i), speed(b, i)
        return simpson(a, b, fa, fm, fb, (b - a) / 6.0 * (fa + 4.0 * fm + fb), 0)

    s = [0.0]
    for i in range(len(u) - 1):
        s.append(s[-1] + arc(u[i], u[i + 1], i))

    def at(lam):
        i = next((k for k in range(len(u) - 1) if lam < s[k + 1]), len(u) - 2)
        t = u[i] + (lam - s[i]) / (s[i + 1] - s[i]) * (u[i + 1] - u[i])
        for _ in range(50):
            g = s[i] + arc(u[i], t, i) - lam
            t -= g / speed(t, i)
            if abs(g) < 1e-14:
                break
        (px, dx, ddx), (py, dy, ddy) = x(t, i), y(t, i)
        v = math.hypot(dx, dy)
        return (px, py), (dx / v, dy / v), (dx * ddy - dy * ddx) / v**3

    return at


def smooth(curve, links, side, branch, lambdas):
    """q and q' at arc lengths `lambdas` on the smooth curve (`smooth_curve`)."""
    l1, l2, l3 = links
    qs, dqs = [], []
    for k, lam in enumerate(lambdas):
        point, tangent, kappa = curve(lam)
        q = ik(point, tangent, links, side, branch, qs[-1] if qs else None)
        if q is None:
            sys.exit(f"sample {k} (lambda = {lam}) is out of reach")
        # J (rows x, y, theta) with the joints at the origin, p_1 and p_2.
        f1, f2 = q[0], q[0] + q[1]
        f3 = f2 + q[2]
        joints = [(0.0, 0.0), (l1 * math.cos(f1), l1 * math.sin(f1))]
        joints.append((joints[1][0] + l2 * math.cos(f2), joints[1][1] + l2 * math.sin(f2)))
        tip = (joints[2][0] + l3 * math.cos(f3), joints[2][1] + l3 * math.sin(f3))
        jacobian = [
            [-(tip[1] - o[1]) for o in joints],
            [tip[0] - o[0] for o in joints],
            [1.0, 1.0, 1.0],
        ]
        qs.append(q)
        dqs.append(solve(jacobian, [tangent[0], tangent[1], kappa]))
    return qs, dqs


def lp2(rows, objective):
    """max objective . (x, y) s.t. a x + b y <= c for (a, b, c) in rows (a bounded polygon)."""
    best = None
    for i in range(len(rows)):
        for j in range(i + 1, len(rows)):
            a1, b1, c1 = rows[i]
            a2, b2, c2 = rows[j]
            det = a1 * b2 - a2 * b1
            if abs(det) < 1e-300:
                continue
            x, y = (c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det
            slack = 1e-9
            if all(a * x + b * y <= c + slack * (1 + abs(c) + abs(a * x) + abs(b * y)) for a, b, c in rows):
                value = objective[0] * x + objective[1] * y
                if best is None or value > best[0]:
                    best = (value, x, y)
    return best


def topp_ra(lam, dq, d2q, vmax, amax, v0, v1):
    """TOPP-RA's duration on the course rows, rest or given speeds at the ends."""
    n = len(lam)
    w = [min(v * v / (d * d) if d else math.inf for v, d in zip(vmax, row)) for row in dq]
    cap = [min(w[k], w[k - 1]) if k > 0 else w[0] for k in range(n)]
    cap[n - 1] = w[n - 2]

    def rows(k):
        h, out = lam[k + 1] - lam[k], []
        for i in range(len(vmax)):
            p, s2 = dq[k][i], d2q[k][i]
            for s in (0.0, 1.0):
                ax, ay = -p / (2 * h) + s2 * (1 - s), p / (2 * h) + s2 * s
                out += [(ax, ay, amax[i]), (-ax, -ay, amax[i])]
        return out

    hi, lo = [0.0] * n, [0.0] * n
    hi[n - 1] = lo[n - 1] = v1 * v1
    for k in range(n - 2, -1, -1):
        stage = rows(k) + [(1, 0, cap[k]), (-1, 0, 0), (0, 1, hi[k + 1]), (0, -1, -lo[k + 1])]
        top, bottom = lp2(stage, (1, 0)), lp2(stage, (-1, 0))
        if top is None:
            sys.exit(f"the end cannot be reached from sample {k}")
        hi[k], lo[k] = top[1], bottom[1]
    b = [v0 * v0]
    for k in range(n - 1):
        x = b[-1]
        stage = rows(k) + [(0, 1, hi[k + 1]), (0, -1, -lo[k + 1]), (1, 0, x), (-1, 0, -x)]
        b.append(lp2(stage, (0, 1))[2])
    return sum(
        2 * (lam[k + 1] - lam[k]) / (math.sqrt(max(b[k], 0)) + math.sqrt(max(b[k + 1], 0)))
        for k in range(n - 1)
    )


def timed_points(data, links, side, branch, curve=None, course_rows=None, most=300):
    """The largest differences of the written points' positions, velocities and accelerations
    from the file's own samples (lambda, lambda_dot) and this script's joint path: each point's
    time is mapped to lambda with lambda'' constant on its interval, and q, q' there come from
    the IK above (on the course method, q linear over the interval with its forward
    differences), q'' from a one-sided Richardson difference of q' on the smooth curve. At a
    knot, where q'' jumps, a point on it takes the side after it (the segment it opens), and
    a point just before one the side before. Up to `most` points, evenly spread. The joint
    path is `curve` (`smooth_curve`) for a smooth file, `course_rows` (lambda, q, q', q'') for
    the course method."""
    samples, written = data["samples"], data["points"]
    lam, speed, time = samples["lambda"], samples["lambda_dot"], samples["time"]
    knots = sorted(lam + [kn["lambda"] for kn in samples.get("knots", [])])
    chosen = written[:: max(1, len(written) // most)] + [written[-1]]
    step = 1e-6
    states = []
    for p in chosen:
        t = p["time_from_start"]
        k = min(max(bisect.bisect_right(time, t) - 1, 0), len(lam) - 2)
        h = lam[k + 1] - lam[k]
        a = (speed[k + 1] ** 2 - speed[k] ** 2) / (2.0 * h)
        tau = t - time[k]
        at = min(max(lam[k] + speed[k] * tau + 0.5 * a * tau * tau, lam[k]), lam[k + 1])
        # Forward unless a knot (or the span's end) lies within the difference's reach.
        j = bisect.bisect_right(knots, at + 1e-12 * max(1.0, abs(at)))
        ahead = knots[j] if j < len(knots) else math.inf
        direction = 1.0 if ahead > at + 2.0 * step and at + 2.0 * step <= lam[-1] else -1.0
        states.append((k, at, max(speed[k] + a * tau, 0.0), a, direction))
    if course_rows is not None:
        lam_c, q_c, dq_c, d2q_c = course_rows
        model = []
        for k, at, _, _, _ in states:
            d = at - lam_c[k]
            model.append(([q + d * v for q, v in zip(q_c[k], dq_c[k])], dq_c[k], d2q_c[k]))
    else:
        where = []
        for _, at, _, _, direction in states:
            where += [at, at + direction * step, at + 2.0 * direction * step]
        order = sorted(range(len(where)), key=lambda i: where[i])
        q_s, dq_s = smooth(curve, links, side, branch, [where[i] for i in order])
        q_at, dq_at = [None] * len(where), [None] * len(where)
        for rank, i in enumerate(order):
            q_at[i], dq_at[i] = q_s[rank], dq_s[rank]
        model = []
        for j, (_, _, _, _, direction) in enumerate(states):
            d0, d1, d2 = dq_at[3 * j], dq_at[3 * j + 1], dq_at[3 * j + 2]
            d2q = [
                direction * (2.0 * (b - a) / step - (c - a) / (2.0 * step))
                for a, b, c in zip(d0, d1, d2)
            ]
            model.append((q_at[3 * j], d0, d2q))
    worst = [0.0, 0.0, 0.0]
    for p, (_, _, v, a, _), (q, dq, d2q) in zip(chosen, states, model):
        for i in range(len(q)):
            worst[0] = max(worst[0], abs(p["positions"][i] - q[i]))
            worst[1] = max(worst[1], abs(p["velocities"][i] - dq[i] * v))
            worst[2] = max(worst[2], abs(p["accelerations"][i] - (dq[i] * a + d2q[i] * v * v)))
    return len(chosen), worst


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: independent_check.py TRAJECTORY.json")
    with open(sys.argv[1]) as f:
        data = json.load(f)
    header, samples = data["header"], data["samples"]
    links = header["arm"]["links"]
    if len(links) != 3:
        sys.exit("the check covers 3-link arms")
    source = header["path_source"]
    if not os.path.exists(source):
        sys.exit(f"path source {source} is not a readable file (run from where it was written)")
    with open(source) as f:
        path = json.load(f)
    points = path["points"] if "points" in path else list(zip(path["x"], path["y"]))
    side, branch = header["normal"], header["branch"]
    course_method = header["representation"] == "discrete"
    curve = None
    if course_method:
        lam, q, dq, d2q = course(points, links, side, branch)
    else:
        lam = samples["lambda"]
        curve = smooth_curve(points)
        q, dq = smooth(curve, links, side, branch, lam)
    limits = header["limits"]
    vmax = limits["vmax"]
    bound = [min(v / abs(d) if d else math.inf for v, d in zip(vmax, row)) for row in dq]

    def worst(a, b):
        return max(abs(x - y) for x, y in zip(a, b))

    def rows(a, b):
        return max(worst(x, y) for x, y in zip(a, b))

    print(f"{sys.argv[1]}: {header['strategy']}, {header['representation']}, {len(lam)} samples (file: {len(samples['lambda'])})")
    print(f"  largest difference of lambda {worst(lam, samples['lambda']):.2e} m")
    print(f"  largest difference of q      {rows(q, samples['q']):.2e} rad")
    print(f"  largest difference of q'     {rows(dq, samples['dq_dlambda']):.2e} rad/m")
    print(f"  largest difference of the bound {worst(bound, samples['bound']):.2e} m/s")
    count, (dp, dv, da) = timed_points(
        data, links, side, branch, curve, (lam, q, dq, d2q) if course_method else None
    )
    print(f"  {count} of the written points: largest difference of positions {dp:.2e} rad, "
          f"velocities {dv:.2e} rad/s, accelerations {da:.2e} rad/s^2")
    duration = f"(file: {header['duration']:.9f} s, {header['strategy']})"
    if limits.get("amax") is None:
        ratio = sum(2 * (lam[k + 1] - lam[k]) / (bound[k] + bound[k + 1]) for k in range(len(lam) - 1))
        print(f"  ratio-bound duration {ratio:.9f} s {duration}")
    elif course_method:
        v0 = limits.get("start_speed") or 0.0
        v1 = limits.get("end_speed") or 0.0
        t = topp_ra(lam, dq, d2q, vmax, limits["amax"], v0, v1)
        print(f"  TOPP-RA duration {t:.9f} s {duration}")


if __name__ == "__main__":
    main()
