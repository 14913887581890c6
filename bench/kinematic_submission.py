#!/usr/bin/env python3
"""An independent submission to the benchmark kit's kinematic tier
(data/benchmark/README.md, "Kinematic tier"): every kinematics_* case
computed from the textbook definitions with sympy, sharing no code with
coscad. It reads the cases in the kit's neutral format (the JSON twins,
data/benchmark/cases/NAME.json) and writes a results folder with the kit's
stdlib writer (data/benchmark/write_results.py).

- The laws are derived, not transcribed: the polynomial laws and the user
  polynomial as given; cycloidal and simple harmonic from their closed
  forms; parabolic as two constant-acceleration halves; modified
  trapezoidal and modified sine from their acceleration shapes (sine
  quarter-waves of period 1/2 joined to constant stretches, or to one sine
  of period 3/2), integrated twice by sympy from rest with the amplitude
  solved for a unit rise (Rothbart, Cam Design Handbook, ch. 2; Norton,
  Cam Design and Manufacturing Handbook, ch. 3).
- A lift table fitted with SM = 0 is the periodic interpolating cubic
  spline through its rows (scipy's CubicSpline, periodic).
- The geometry from the parametric pitch curve: the roller centre
  P(theta) = ((y0 + s) sin theta + e cos theta, (y0 + s) cos theta - e sin theta)
  in the cam's frame (the cam turning counter-clockwise, the follower on
  x = e, y0 = sqrt((R_b + R_r)^2 - e^2)), its curvature
  (x' y'' - y' x'') / |P'|^3 differentiated by sympy (the pitch point runs
  clockwise, so a convex curve has negative signed curvature, and the
  kit's radius, positive convex, is -1 / that), the surface point R_r
  along the normal to the right of the pitch point's travel, its radius
  rho - R_r, and the pressure angle the angle between the follower line
  and the curve's normal, tan phi = (ds/dtheta - e) / (y0 + s).

Usage: bench/kinematic_submission.py OUT_DIR [--case NAME]... [--perturb FACTOR]
With --perturb, the acceleration column is multiplied by FACTOR (a
submission that must fail, naming the case and the quantity).
"""
import argparse
import csv
import json
import math
import os
import sys
import time

import sympy as sp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KIT = os.path.join(ROOT, "data", "benchmark")
sys.path.insert(0, KIT)
import write_results  # noqa: E402  (the kit's writer)

u = sp.symbols("u", real=True)


def piecewise_from_acceleration(pieces):
    """A unit rise on u in [0, 1] from its normalised acceleration, given as
    (start, end, shape) with the amplitude A a symbol: integrated twice from
    rest, continuous in velocity and lift, A solved for f(1) = 1. Returns
    the list of (start, end, f(u)) with A substituted."""
    A = sp.symbols("A")
    v0, s0 = sp.Integer(0), sp.Integer(0)
    out = []
    for a, b, shape in pieces:
        acc = A * shape
        vel = v0 + sp.integrate(acc, (u, a, u))
        lift = s0 + sp.integrate(vel, (u, a, u))
        out.append((a, b, lift))
        v0, s0 = vel.subs(u, b), lift.subs(u, b)
    amp = sp.solve(sp.Eq(s0, 1), A)[0]
    return [(a, b, sp.simplify(f.subs(A, amp))) for a, b, f in out], amp


def law_pieces(motion, coefficients):
    """(start, end, f(u)) pieces of the normalised rise f, f(0) = 0, f(1) = 1."""
    pi = sp.pi
    h = sp.Rational(1, 2)
    e8 = sp.Rational(1, 8)
    if motion == "cycloidal":
        return [(0, 1, u - sp.sin(2 * pi * u) / (2 * pi))]
    if motion == "simple_harmonic":
        return [(0, 1, (1 - sp.cos(pi * u)) / 2)]
    if motion == "parabolic":
        return [(0, h, 2 * u ** 2), (h, 1, 1 - 2 * (1 - u) ** 2)]
    if motion == "polynomial_345":
        return [(0, 1, 10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5)]
    if motion == "polynomial_4567":
        return [(0, 1, 35 * u ** 4 - 84 * u ** 5 + 70 * u ** 6 - 20 * u ** 7)]
    if motion == "user_polynomial":
        return [(0, 1, sum(sp.nsimplify(c) * u ** k for k, c in enumerate(coefficients)))]
    if motion == "modified_trapezoidal":
        # Acceleration: a sine quarter-wave up over the first eighth, constant
        # to 3/8, a sine half-wave down to the negative level at 5/8, constant
        # to 7/8, a quarter-wave back to zero.
        pieces, _ = piecewise_from_acceleration([
            (0, e8, sp.sin(4 * pi * u)),
            (e8, 3 * e8, sp.Integer(1)),
            (3 * e8, 5 * e8, sp.cos(4 * pi * (u - 3 * e8))),
            (5 * e8, 7 * e8, sp.Integer(-1)),
            (7 * e8, 1, -sp.cos(4 * pi * (u - 7 * e8))),
        ])
        return pieces
    if motion == "modified_sine":
        # Acceleration: a sine quarter-wave of period 1/2 up over the first
        # eighth, then a sine of period 3/2 through zero at 1/2 to its
        # negative peak at 7/8, then the period-1/2 wave back to zero.
        pieces, _ = piecewise_from_acceleration([
            (0, e8, sp.sin(4 * pi * u)),
            (e8, 7 * e8, sp.sin(pi / 3 + sp.Rational(4, 3) * pi * u)),
            (7 * e8, 1, sp.sin(4 * pi * u)),
        ])
        return pieces
    raise SystemExit("kinematic_submission: no law %r" % motion)


def compile_law(motion, coefficients):
    """[(start, end, [f, f', f'', f'''])] as Python callables of u."""
    out = []
    for a, b, f in law_pieces(motion, coefficients):
        derivs = [f, sp.diff(f, u), sp.diff(f, u, 2), sp.diff(f, u, 3)]
        out.append((float(a), float(b), [sp.lambdify(u, d, "math") for d in derivs]))
    return out


def program_lift(case):
    """A function theta_deg -> (s, ds/dtheta, d2s/dtheta2, d3s/dtheta3), theta in rad units."""
    prog = case["program"]
    if prog["motion"] == "table":
        return table_lift(prog)
    segments = []
    start, level = 0.0, 0.0
    for seg in prog["segment"]:
        end = seg["end_deg"]
        kind = seg["kind"]
        lift = seg.get("lift_m", prog["lift_m"])
        if kind == "dwell":
            segments.append((start, end, "dwell", level, 0.0, None))
        else:
            law = compile_law(seg.get("motion", prog["motion"]),
                              seg.get("polynomial_coefficients", prog.get("polynomial_coefficients")))
            sign = 1.0 if kind == "rise" else -1.0
            segments.append((start, end, kind, level, sign * lift, law))
            level += sign * lift
        start = end

    def at(theta_deg):
        for a, b, kind, level, travel, law in segments:
            if a <= theta_deg < b:
                break
        if law is None:
            return level, 0.0, 0.0, 0.0
        beta = math.radians(b - a)
        x = (theta_deg - a) / (b - a)
        for pa, pb, fs in law:
            if pa <= x < pb or pb == 1.0 and x >= pb:
                break
        f, f1, f2, f3 = (g(x) for g in fs)
        return level + travel * f, travel * f1 / beta, travel * f2 / beta ** 2, travel * f3 / beta ** 3
    return at


def table_lift(prog):
    from scipy.interpolate import CubicSpline
    if prog.get("table_smoothing") != 0.0:
        raise SystemExit("kinematic_submission: a table is reproduced only with table_smoothing = 0 (interpolation)")
    path = os.path.join(KIT, "cases", prog["table_file"])
    rows = list(csv.DictReader(l for l in open(path) if not l.startswith("#")))
    x = [math.radians(float(r["cam_angle_deg"])) for r in rows]
    y = [float(r["lift_m"]) if "lift_m" in r else float(r["lift_mm"]) / 1000.0 for r in rows]
    if abs(x[-1] - 2 * math.pi) > 1e-12:  # the 360 deg point repeats the 0 deg one
        x.append(2 * math.pi)
        y.append(y[0])
    spline = CubicSpline(x, y, bc_type="periodic")
    derivs = [spline.derivative(k) if k else spline for k in range(4)]

    def at(theta_deg):
        t = math.radians(theta_deg)
        return tuple(float(d(t)) for d in derivs)
    return at


def geometry():
    """Callables of (theta, s, s', s'', s''', y0, e) for the pitch point, its
    derivatives and the curvature, differentiated by sympy."""
    th, y0, e = sp.symbols("theta y0 e", real=True)
    S = sp.Function("S")(th)
    x = (y0 + S) * sp.sin(th) + e * sp.cos(th)
    y = (y0 + S) * sp.cos(th) - e * sp.sin(th)
    x1, y1 = sp.diff(x, th), sp.diff(y, th)
    x2, y2 = sp.diff(x1, th), sp.diff(y1, th)
    s0, s1, s2 = sp.symbols("s0 s1 s2", real=True)
    sub = {sp.Derivative(S, (th, 2)): s2, sp.Derivative(S, th): s1, S: s0}
    exprs = [sp.simplify(expr.subs(sub)) for expr in (x, y, x1, y1, x2, y2)]
    return sp.lambdify((th, s0, s1, s2, y0, e), exprs, "math")


def solve_case(case, pitch):
    lift = program_lift(case)
    cam = case["cam"]
    rb, rr, e = cam["base_circle_diameter_m"] / 2.0, cam["roller_diameter_m"] / 2.0, cam["offset_m"]
    y0 = math.sqrt((rb + rr) ** 2 - e ** 2)
    w = 2.0 * math.pi * case["speed_rpm"] / 60.0
    step = case["solver"]["output_step_deg"]
    n = int(round(360.0 / step))
    angles = [round(k * step, 9) for k in range(n)]
    cols = {c: [] for c in write_results.KINEMATIC_COLUMNS}
    for a in angles:
        s, s1, s2, s3 = lift(a)
        th = math.radians(a)
        x, y, x1, y1, x2, y2 = pitch(th, s, s1, s2, y0, e)
        speed = math.hypot(x1, y1)
        kappa = (x1 * y2 - y1 * x2) / speed ** 3
        rho = -1.0 / kappa if kappa != 0.0 else math.inf
        tx, ty = x1 / speed, y1 / speed
        cols["lift_m"].append(s)
        cols["velocity_m_per_s"].append(s1 * w)
        cols["acceleration_m_per_s2"].append(s2 * w ** 2)
        cols["jerk_m_per_s3"].append(s3 * w ** 3)
        cols["pressure_angle_deg"].append(math.degrees(math.atan2(s1 - e, y0 + s)))
        cols["pitch_radius_of_curvature_m"].append(rho)
        cols["surface_radius_of_curvature_m"].append(rho - rr)
        cols["pitch_x_m"].append(x)
        cols["pitch_y_m"].append(y)
        cols["surface_x_m"].append(x + rr * ty)
        cols["surface_y_m"].append(y - rr * tx)
    return angles, cols


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out")
    p.add_argument("--case", action="append", default=[])
    p.add_argument("--perturb", type=float, default=None)
    a = p.parse_args()
    names = a.case or sorted(f[:-5] for f in os.listdir(os.path.join(KIT, "cases"))
                             if f.startswith("kinematics_") and f.endswith(".json"))
    pitch = geometry()
    for name in names:
        start = time.process_time()
        with open(os.path.join(KIT, "cases", name + ".json")) as f:
            case = json.load(f)
        if case.get("analysis") != "kinematic":
            raise SystemExit("kinematic_submission: %s is not a kinematic case (analysis %r)"
                             % (name, case.get("analysis")))
        angles, cols = solve_case(case, pitch)
        if a.perturb is not None:
            cols["acceleration_m_per_s2"] = [x * a.perturb for x in cols["acceleration_m_per_s2"]]
        write_results.write_kinematics(a.out, name, angles, cols,
                                       cost={"cpu_time_s": time.process_time() - start},
                                       tool="bench/kinematic_submission.py (sympy %s)" % sp.__version__)
        print("wrote %s" % os.path.join(a.out, name + ".csv"))


if __name__ == "__main__":
    main()
