"""An independent check of a pacer trajectory file, in plain Python (no packages): the path, the
arm's inverse kinematics, q' and the bounds are rebuilt from the path file and the header alone,
as DESIGN.md states them, without any of pacer's code. 3-link arms; the header's path source
must be a readable file (run from where the file was written, e.g. the repository root).

It prints, next to the file's own values, the largest differences of q, q' and the pointwise
bound min_i vmax_i/|q'_i| at the file's samples (and of q'' on the smooth curve, at the samples
off its knots); of the positions, velocities and
accelerations of up to 300 of the written points (each point's time mapped to lambda through
the file's own lambda_dot, lambda'' constant per interval; q'' by differences of q'); and:
- with velocity limits alone, the duration of that bound (sum of 2 dl / (v_k + v_k+1)), which is
  the file's for `ratio` and `lp-per-sample`;
- on the course method with acceleration limits, the duration of TOPP-RA over the course rows
  (controllable sets backward, the greedy pass forward, each stage an exact two-variable LP,
  see `greedy`): it is pacer's `reachability` up to rounding in the LPs' near-degenerate
  vertices (within 2e-7 relative in the cases tried; 4e-9 on the S path at amax = 1, where the
  greedy pass comes near rest), and `socp-min-time` and `barrier-min-time` are never longer;
- on the smooth curve with acceleration limits, the worst ratio of the file's own profile
  (lambda_dot at the samples, lambda'' constant on each interval) to the velocity limit at
  every sample and to the acceleration limit at both ends of every interval, with q'' from the
  interval's side at a knot, and on both sides of each knot inside an interval. Every
  executable strategy's file meets these: they are some of the rows pacer poses;
- with `--optimum N` (smooth curve, acceleration limits), TOPP-RA's collocation scheme on N
  uniform samples of the file's span, on this script's joint path: the limits at the samples
  only, so the durations approach the continuous optimum from below as N grows, where
  pacer's approach it from above. On the S path at amax = 1: 14.640431, 14.648954, 14.651145
  and 14.651580 s at N = 10 000, 30 000, 100 000 and 300 000 (pacer's `reachability`:
  14.653018 and 14.652312 s at N = 100 000 and 300 000). N = 30 000 takes about 20 s.

    cargo run --release -- trace --representation discrete --amax 1 --strategy reachability --out t.json
    python3 scripts/independent_check.py t.json
    cargo run --release -- trace --samples 300 --strategy ratio --out s.json
    python3 scripts/independent_check.py s.json
    cargo run --release -- trace --amax 1 --samples 1000 --strategy reachability --out r.json
    python3 scripts/independent_check.py r.json --optimum 30000

Course method (`--representation discrete`): one sample per segment start p_0 .. p_{M-2}, the
segment's tangent, the right- or left-hand normal as the tool axis, lambda the summed chords, q'
and q'' by forward differences (the last sample repeats the last). On an interval q' and q'' are
those of its first sample; the velocity limit holds at both of its ends and the acceleration
limit at both ends, with lambda'' constant on it.

Smooth curve (the default): not-a-knot cubic splines x(u), y(u) in the chord-length parameter u,
arc length by adaptive Simpson, u(lambda) by Newton's method, the tangent, the signed
curvature k and dk/dlambda from the splines, and q' = J^-1 (t_x, t_y, k) and q'' from the
task's second derivative (see `smooth`) at each of the file's samples. A smoothed curve
(`--smoothing`) is not rebuilt.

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
    """The not-a-knot cubic spline through (u_i, y_i): a function of u giving y and
    its first three derivatives (the third constant on each piece)."""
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
        third = (m[i + 1] - m[i]) / hh
        return value, slope, (m[i] * p + m[i + 1] * c) / hh, third

    return at


# A sample this close to a knot (relative to the span's end, at least 1 m) is on it.
KNOT_TOLERANCE = 1e-9


def smooth_curve(points):
    """The curve through the points: a function of arc length giving the point, the unit
    tangent, the signed curvature and its derivative in arc length: at a knot (within
    KNOT_TOLERANCE), from the piece after it, or with `before` the piece before it. Its `knots`
    are the arc lengths of the points."""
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

    def at(lam, before=False):
        i = next((k for k in range(len(u) - 1) if lam < s[k + 1]), len(u) - 2)
        # On a knot up to rounding (on either side of it): the piece asked for.
        j = min(range(i, min(i + 2, len(s))), key=lambda j: abs(lam - s[j]))
        if abs(lam - s[j]) <= KNOT_TOLERANCE * max(1.0, s[-1]):
            i = min(max(j - 1 if before else j, 0), len(u) - 2)
        t = u[i] + (lam - s[i]) / (s[i + 1] - s[i]) * (u[i + 1] - u[i])
        for _ in range(50):
            g = s[i] + arc(u[i], t, i) - lam
            t -= g / speed(t, i)
            if abs(g) < 1e-14:
                break
        (px, dx, ddx, d3x), (py, dy, ddy, d3y) = x(t, i), y(t, i)
        v = math.hypot(dx, dy)
        cross = dx * ddy - dy * ddx
        dkappa_du = (dx * d3y - dy * d3x) / v**3 - 3.0 * cross * (dx * ddx + dy * ddy) / v**5
        return (px, py), (dx / v, dy / v), cross / v**3, dkappa_du / v

    at.knots = s
    return at


def smooth(curve, links, side, branch, lambdas, before=False):
    """q, q' and q'' at arc lengths `lambdas` on the smooth curve (`smooth_curve`), q'' at a
    knot from the piece after it or, with `before`, the piece before it.

    q' = J^-1 (t_x, t_y, k). q'' from the second derivative of the task: the tip's p'' = k n_L
    (n_L the left-hand normal) is J q'' - sum_j l_j phi_j'^2 (cos phi_j, sin phi_j), with
    phi_j = q_1 + ... + q_j, and the tool angle's theta'' = dk/dlambda = q_1'' + q_2'' + q_3''."""
    l1, l2, l3 = links
    qs, dqs, d2qs = [], [], []
    for k, lam in enumerate(lambdas):
        point, tangent, kappa, dkappa = curve(lam, before)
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
        dq = solve(jacobian, [tangent[0], tangent[1], kappa])
        rates = [dq[0], dq[0] + dq[1], dq[0] + dq[1] + dq[2]]
        rhs = [-kappa * tangent[1], kappa * tangent[0], dkappa]
        for length, angle, rate in zip(links, (f1, f2, f3), rates):
            rhs[0] += length * rate * rate * math.cos(angle)
            rhs[1] += length * rate * rate * math.sin(angle)
        qs.append(q)
        dqs.append(dq)
        d2qs.append(solve(jacobian, rhs))
    return qs, dqs, d2qs


def greedy(lam, cap, stage_rows, v0, v1):
    """TOPP-RA on a grid: the controllable sets backward, then the greedy pass forward, in
    (b_k, b_k+1) with b = lambda_dot^2. `cap[k]` bounds b_k; `stage_rows(k)` gives interval k's
    rows (y, x, a), meaning |y b_k+1 + x b_k| <= a. For a given b_k the rows bound b_k+1 by
    lines in b_k from below and above, so the b_k from which some b_k+1 remains form an
    interval, whose ends are the cap, 0 or a crossing of a lower and an upper line: each stage
    is an exact two-variable LP. Returns the duration, sum 2 dl / (sqrt b_k + sqrt b_k+1)."""
    n = len(lam)

    def lines(k, lo, hi):
        """The lower and upper lines (value at b_k = 0, slope) bounding b_k+1, and the largest
        b_k that rows without b_k+1 allow."""
        lower, upper, most = [(lo, 0.0)], [(hi, 0.0)], cap[k]
        for y, x, a in stage_rows(k):
            if y == 0.0:
                most = min(most, a / abs(x)) if x else most
                continue
            lower.append((-a / abs(y), -x / y))
            upper.append((a / abs(y), -x / y))
        return lower, upper, most

    def room(lower, upper, b):
        return min(c + m * b for c, m in upper) - max(c + m * b for c, m in lower)

    def extreme(k, largest):
        lower, upper, most = lines(k, lo[k + 1], hi[k + 1])
        slack = -1e-12 * (1.0 + hi[k + 1] + most)
        end = most if largest else 0.0
        if room(lower, upper, end) >= slack:
            return end
        found = None
        for c1, m1 in upper:
            for c2, m2 in lower:
                if m1 != m2:
                    b = (c2 - c1) / (m1 - m2)
                    if 0.0 <= b <= most and room(lower, upper, b) >= slack:
                        if found is None or (b > found if largest else b < found):
                            found = b
        return found

    hi, lo = [0.0] * n, [0.0] * n
    hi[n - 1] = lo[n - 1] = min(v1 * v1, cap[n - 1])
    for k in range(n - 2, -1, -1):
        top = extreme(k, True)
        if top is None:
            sys.exit(f"the end cannot be reached from sample {k}")
        hi[k], lo[k] = top, extreme(k, False)
    if not lo[0] * (1.0 - 1e-12) <= v0 * v0 <= hi[0] * (1.0 + 1e-12):
        sys.exit(f"the start speed is outside the first controllable set [{lo[0]}, {hi[0]}] in b")
    b = [min(max(v0 * v0, lo[0]), hi[0])]
    for k in range(n - 1):
        _, upper, _ = lines(k, lo[k + 1], hi[k + 1])
        b.append(max(min(c + m * b[-1] for c, m in upper), 0.0))
    return sum(
        2 * (lam[k + 1] - lam[k]) / (math.sqrt(b[k]) + math.sqrt(b[k + 1]))
        for k in range(n - 1)
    )


def velocity_caps(vmax, dqs):
    """min_i vmax_i^2 / q'_i^2 over each of the rows of q' in `dqs`."""
    return min(v * v / (d * d) if d else math.inf for row in dqs for v, d in zip(vmax, row))


def acceleration_rows(h, amax, states):
    """The rows |y b_k+1 + x b_k| <= amax_i of an interval of length h, lambda'' constant on
    it, at each (fraction f of the interval, q', q'') in `states`: q' (b_k+1 - b_k)/(2h) +
    q'' (b_k + f (b_k+1 - b_k)) within the limit."""
    out = []
    for f, dq, d2q in states:
        for p, s, a in zip(dq, d2q, amax):
            out.append((p / (2.0 * h) + s * f, -p / (2.0 * h) + s * (1.0 - f), a))
    return out


def topp_ra(lam, dq, d2q, vmax, amax, v0, v1):
    """TOPP-RA's duration on the course rows (each interval's q' and q'' those of its first
    sample, the limits at both of its ends), rest or given speeds at the ends."""
    n = len(lam)
    cap = [velocity_caps(vmax, [dq[max(k - 1, 0)], dq[min(k, n - 2)]]) for k in range(n)]

    def rows(k):
        state = (dq[k], d2q[k])
        return acceleration_rows(lam[k + 1] - lam[k], amax, [(0.0, *state), (1.0, *state)])

    return greedy(lam, cap, rows, v0, v1)


def worst_ratio(lam, b, dq, d2q_after, d2q_before, inner, vmax, amax):
    """The largest ratio to its limit, over the velocity limit at every sample and the
    acceleration limit at both ends of every interval (lambda'' constant on it, q'' one-sided:
    `d2q_after` at its start, `d2q_before` at its end) and on both sides of each knot inside an
    interval (`inner[k]`: (fraction, q', q'' before, q'' after)), of the profile b = lambda_dot^2
    at the samples; and where it is largest ("velocity" or "acceleration", the interval)."""
    worst = (0.0, "velocity", 0)
    for k in range(len(lam)):
        worst = max(worst, (b[k] / velocity_caps(vmax, [dq[k]]), "velocity", k))
        if k + 1 == len(lam):
            break
        states = [(0.0, dq[k], d2q_after[k]), (1.0, dq[k + 1], d2q_before[k + 1])]
        for f, p, before, after in inner.get(k, []):
            states += [(f, p, before), (f, p, after)]
        for y, x, a in acceleration_rows(lam[k + 1] - lam[k], amax, states):
            worst = max(worst, (abs(y * b[k + 1] + x * b[k]) / a, "acceleration", k))
    return worst


def collocation(lam, dq, d2q, vmax, amax, v0, v1):
    """TOPP-RA's collocation scheme: the velocity limit at each sample, the acceleration limit
    at each interval's first sample only. It lets q'' break the limit between samples and
    approaches the continuous optimum from the other side as the grid is refined."""
    cap = [velocity_caps(vmax, [row]) for row in dq]

    def rows(k):
        return acceleration_rows(lam[k + 1] - lam[k], amax, [(0.0, dq[k], d2q[k])])

    return greedy(lam, cap, rows, v0, v1)


def knot_sides(curve, links, side, branch, lam, d2q_after):
    """q'' from before each knot at the samples on one (the samples' own q'' elsewhere), and
    the knots inside intervals: interval -> [(fraction, q', q'' before, q'' after)]."""
    d2q_before = [row[:] for row in d2q_after]
    tolerance = KNOT_TOLERANCE * max(1.0, lam[-1])
    inner = {}
    for s in curve.knots[1:-1]:
        if not lam[0] < s < lam[-1]:
            continue
        k = min(max(bisect.bisect_right(lam, s) - 1, 0), len(lam) - 2)
        if abs(s - lam[k]) <= tolerance or abs(s - lam[k + 1]) <= tolerance:
            on = k if abs(s - lam[k]) <= tolerance else k + 1
            d2q_before[on] = smooth(curve, links, side, branch, [lam[on]], before=True)[2][0]
            continue
        _, dq, after = smooth(curve, links, side, branch, [s])
        _, _, before = smooth(curve, links, side, branch, [s], before=True)
        f = (s - lam[k]) / (lam[k + 1] - lam[k])
        inner.setdefault(k, []).append((f, dq[0], before[0], after[0]))
    return d2q_before, inner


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
        q_s, dq_s, _ = smooth(curve, links, side, branch, [where[i] for i in order])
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
    args = sys.argv[1:]
    fine = None
    if len(args) == 3 and args[1] == "--optimum":
        fine = int(args[2])
        args = args[:1]
    if len(args) != 1:
        sys.exit("usage: independent_check.py TRAJECTORY.json [--optimum N]")
    with open(args[0]) as f:
        data = json.load(f)
    header, samples = data["header"], data["samples"]
    links = header["arm"]["links"]
    if len(links) != 3:
        sys.exit("the check covers 3-link arms")
    if header.get("smoothing"):
        sys.exit("the check rebuilds the curve through the points, not a smoothed one (--smoothing)")
    source = header["path_source"]
    if not os.path.exists(source):
        sys.exit(f"path source {source} is not a readable file (run from where it was written)")
    with open(source) as f:
        path = json.load(f)
    points = path["points"] if "points" in path else list(zip(path["x"], path["y"]))
    side, branch = header["normal"], header["branch"]
    course_method = header["representation"] == "discrete"
    if fine is not None and (course_method or header["limits"].get("amax") is None):
        sys.exit("--optimum needs a smooth file with acceleration limits")
    curve = None
    if course_method:
        lam, q, dq, d2q = course(points, links, side, branch)
    else:
        lam = samples["lambda"]
        curve = smooth_curve(points)
        q, dq, d2q = smooth(curve, links, side, branch, lam)
        # Samples off the curve's knots, where q'' has one value.
        on_knot = KNOT_TOLERANCE * max(1.0, lam[-1])
        off = [k for k, v in enumerate(lam) if min(abs(v - s) for s in curve.knots) > on_knot]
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
    if not course_method:
        file_d2q = samples["d2q_dlambda2"]
        gap = max((worst(d2q[k], file_d2q[k]) for k in off), default=0.0)
        print(f"  largest difference of q''    {gap:.2e} rad/m^2 ({len(off)} samples off the knots)")
    count, (dp, dv, da) = timed_points(
        data, links, side, branch, curve, (lam, q, dq, d2q) if course_method else None
    )
    print(f"  {count} of the written points: largest difference of positions {dp:.2e} rad, "
          f"velocities {dv:.2e} rad/s, accelerations {da:.2e} rad/s^2")
    duration = f"(file: {header['duration']:.9f} s, {header['strategy']})"
    if limits.get("amax") is None:
        ratio = sum(2 * (lam[k + 1] - lam[k]) / (bound[k] + bound[k + 1]) for k in range(len(lam) - 1))
        print(f"  ratio-bound duration {ratio:.9f} s {duration}")
    else:
        v0 = limits.get("start_speed") or 0.0
        v1 = limits.get("end_speed") or 0.0
        amax = limits["amax"]
        if course_method:
            t = topp_ra(lam, dq, d2q, vmax, amax, v0, v1)
            print(f"  TOPP-RA duration {t:.9f} s {duration}")
        else:
            d2q_before, inner = knot_sides(curve, links, side, branch, lam, d2q)
            speeds = [v * v for v in samples["lambda_dot"]]
            ratio, kind, k = worst_ratio(lam, speeds, dq, d2q, d2q_before, inner, vmax, amax)
            print(f"  the file's profile against the limits at every sample and at both ends of "
                  f"every interval: worst ratio {ratio:.9f} ({kind}, sample or interval {k}; "
                  f"{sum(map(len, inner.values()))} knots inside intervals)")
            if fine is not None:
                span = (header["span"]["start"], header["span"]["end"])
                grid = [span[0] + (span[1] - span[0]) * k / (fine - 1) for k in range(fine)]
                _, dq_f, d2q_f = smooth(curve, links, side, branch, grid)
                t = collocation(grid, dq_f, d2q_f, vmax, amax, v0, v1)
                print(f"  TOPP-RA's collocation on {fine} uniform samples {t:.9f} s")

if __name__ == "__main__":
    main()
