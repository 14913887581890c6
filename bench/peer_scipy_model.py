"""The coscad basic case as a plain Python + scipy model.

This is the peer a user would otherwise write: the 7-DOF cam-follower model
of reference/cam_follower_system.cc (torsional drive theta_c, camshaft
transverse y1, roller y2, follower y3, return-spring chain y4-y6), with the
same contact clamp (jump), Coulomb friction with the stick band, cam torque, contact stiffness
K_h from the profile curvature (reference/contact.cc, kinematics.cc), preload
(4.7), spring chain (return_spring.cc, stiffness-proportional damping split)
and the thesis's basic program (cycloidal D-R-D-R-D 0-30-150-210-330-360 deg,
lift 0.0254 m; reference/cam_program.cc, motion/cycloidal.cc), integrated by
scipy.integrate.solve_ivp(method="RK45") -- Dormand-Prince 5(4), the pair
coscad's rk45 uses -- and evaluated with the criteria of reference/criteria.cc
on the 0.1-degree output grid of the last cycle.

The right-hand side is written the way a competent user writes a 14-state
model: plain Python floats and the math module (numpy per call is slower for
14 states), constants bound once in a closure, the state unpacked with
tolist(). solve_ivp is used as documented (t_eval on the output grid, no
event functions: the discontinuities of the friction force are left to the
step-size controller, which is what solve_ivp users do).

Used by bench/peer_scipy, and runnable on its own as a worker:
    /usr/bin/python3 bench/peer_scipy_model.py --rtol 1e-8 --atol 1e-12 \
        --cycles 3 [--repeat N] --out result.json
which writes the third-cycle trace, the criteria and the in-process time.
"""

import json
import math
import sys

V_STICK = 1e-9    # m/s, CamFollowerSystem::kStickVelocity_m_per_s
TAU_STICK = 1e-3  # s, CamFollowerSystem::kStickRelaxation_s
import time

import numpy as np
from scipy.integrate import solve_ivp

TWO_PI = 2.0 * math.pi
DEG = math.pi / 180.0

# Thesis basic data (reference/parameters.h), SI units.
BASIC = dict(
    speed_rpm=1500.0,
    # cam
    base_circle_diameter_m=0.07620, roller_diameter_m=0.01905, thickness_m=0.00635,
    offset_m=0.0, density_kg_per_m3=7850.0, contact_eta_m2_per_N=4.40e-12,
    contact_radius_cap_m=1.0,
    # camshaft
    cs_mass_kg=4.668, cs_inertia_kg_m2=0.000454, K_vs=2.60e9, C_vs=752.9,
    K_sf=2.26e4, C_sf=0.01356, C_b=0.113,
    # follower
    M_r=0.02276, M_f=0.340, K_f=1.751e8, zeta_f=0.10, guide_a_m=0.111125,
    guide_b_m=0.0762, C_cb=0.08, F_w=0.0,
    # return spring
    K_rs=2.10e4, M_rs=0.068, zeta_rs=0.01, delta_rs=0.0127,
    # program: (kind, end_deg), kind 0 dwell, 1 rise, -1 return; cycloidal
    lift_m=0.02540,
    segments=((0, 30.0), (1, 150.0), (0, 210.0), (-1, 330.0), (0, 360.0)),
)


# --------------------------------------------------------------------------
# Cam program (cam_program.cc) with the cycloidal law (motion/cycloidal.cc)

def law(name, coefficients=()):
    """The normalised displacement f(u), u and f in [0, 1], of a motion law,
    as (f, df/du, d2f/du2): the textbook closed forms."""
    sin, cos, pi = math.sin, math.cos, math.pi
    if name == "cycloidal":
        return lambda u: (u - sin(TWO_PI * u) / TWO_PI, 1.0 - cos(TWO_PI * u), TWO_PI * sin(TWO_PI * u))
    if name == "parabolic":  # constant acceleration, reversing at mid-segment
        return lambda u: (2.0 * u * u, 4.0 * u, 4.0) if u < 0.5 else \
            (1.0 - 2.0 * (1.0 - u) ** 2, 4.0 * (1.0 - u), -4.0)
    if name == "simple_harmonic":
        return lambda u: (0.5 * (1.0 - cos(pi * u)), 0.5 * pi * sin(pi * u), 0.5 * pi * pi * cos(pi * u))
    poly = {"polynomial_345": (0, 0, 0, 10, -15, 6),
            "polynomial_4567": (0, 0, 0, 0, 35, -84, 70, -20),
            "user_polynomial": tuple(coefficients)}.get(name)
    if poly is None:
        raise ValueError("motion law not implemented here: " + name)

    def f(u):
        v = d1 = d2 = 0.0
        for k, c in enumerate(poly):
            v += c * u ** k
            if k >= 1:
                d1 += k * c * u ** (k - 1)
            if k >= 2:
                d2 += k * (k - 1) * c * u ** (k - 2)
        return v, d1, d2
    return f


def make_program(p):
    """List of (kind, start_rad, end_rad, start_level, h signed, law) segments."""
    segs = []
    start = 0.0
    level = 0.0
    for seg in p["segments"]:
        kind, end_deg = seg[0], seg[1]
        # Optional: the segment's own lift (R-R-R programs) and motion law.
        h = kind * (seg[2] if len(seg) > 2 else p["lift_m"])
        f = law(seg[3] if len(seg) > 3 else p.get("motion", "cycloidal"), p.get("polynomial_coefficients", ()))
        segs.append((kind, start * DEG, end_deg * DEG, level, h, f))
        level += h
        start = end_deg
    return segs


def make_lift(segs):
    """lift(theta) -> (segment index, s, ds/dtheta, d2s/dtheta2)."""
    last = len(segs) - 1
    ends = [sg[2] for sg in segs]
    fmod = math.fmod
    sin, cos = math.sin, math.cos

    def lift(theta):
        w = fmod(theta, TWO_PI)
        if w < 0.0:
            w += TWO_PI
        if w >= TWO_PI:
            w -= TWO_PI
        i = 0
        while i < last and w >= ends[i]:
            i += 1
        kind, a, b, level, h, f = segs[i]
        if kind == 0:
            return i, level, 0.0, 0.0
        beta = b - a
        u = (w - a) / beta
        if u < 0.0:
            u = 0.0
        elif u > 1.0:
            u = 1.0
        v, d1, d2 = f(u)
        return i, level + h * v, h * d1 / beta, h * d2 / (beta * beta)

    return lift


# --------------------------------------------------------------------------
# Derived properties (cam_follower_system.cc constructor)

def contact_stiffness(r1, length, eta, cap, r2):
    """K_h per unit load, (4.8)-(4.11), contact.cc."""
    inverse_r = 1.0 / r1 + (0.0 if math.isinf(r2) else 1.0 / r2)
    r = 1.0 / inverse_r
    q = 1.0 / length
    b = 1.13 * math.sqrt(q * 2.0 * eta * abs(r))
    r2_log = r2 if 0.0 < r2 < cap else cap
    delta = 0.638 * q * eta * (2.0 / 3.0 + math.log(2.0 * r1 / b) + math.log(2.0 * r2_log / b))
    return 1.0 / delta


def derive(p):
    d = {}
    d["omega"] = p["speed_rpm"] * TWO_PI / 60.0
    rb = 0.5 * p["base_circle_diameter_m"]
    rr = 0.5 * p["roller_diameter_m"]
    e = p["offset_m"]
    r0 = rb + rr
    d.update(rb=rb, rr=rr, e=e, y0=math.sqrt(r0 * r0 - e * e))
    d["kh_base"] = contact_stiffness(rr, p["thickness_m"], p["contact_eta_m2_per_N"],
                                     p["contact_radius_cap_m"], rb)
    keq = 1.0 / (1.0 / p["K_f"] + 1.0 / d["kh_base"] + 1.0 / p["K_vs"])
    d["preload"] = keq * p["K_rs"] * p["delta_rs"] / (keq + p["K_rs"])
    # Cam mass and inertia (A.6, A.7 as corrected in docs/model.md section 4.4):
    # periodic trapezoid at 0.01 deg, as kinematics.cc cam_mass_properties.
    lift = make_lift(make_program(p))
    n = int(round(360.0 / 0.01))
    h = TWO_PI / n
    m = i2 = 0.0
    y0 = d["y0"]
    for k in range(n):
        _, s, ds, _ = lift(k * h)
        y = y0 + s
        pp = ds - e
        pdn = (y * y - e * pp) / math.hypot(y, pp)
        c2 = y * y + e * e + rr * rr - 2.0 * rr * pdn
        m += 0.5 * c2
        i2 += 0.25 * c2 * c2
    rho_l = p["density_kg_per_m3"] * p["thickness_m"]
    d["cam_mass"] = rho_l * m * h
    d["cam_inertia"] = rho_l * i2 * h
    d["M_c"] = d["cam_mass"] + p["cs_mass_kg"]
    d["I_c"] = d["cam_inertia"] + p["cs_inertia_kg_m2"]
    d["C_f"] = p["zeta_f"] * 2.0 * math.sqrt(p["K_f"] * p["M_f"])
    d["friction_factor"] = p["C_cb"] * (2.0 * p["guide_a_m"] + p["guide_b_m"]) / p["guide_b_m"]
    # Spring chain (A.3, 4.14), stiffness-proportional damping split.
    m0 = 0.5 * p["M_rs"]
    k0 = p["K_rs"]
    d["chain_m"] = (8.0 / 15.0 * m0, 4.0 / 9.0 * m0, 8.0 / 15.0 * m0)      # M1, M2, M3
    d["chain_k"] = (16.0 / 5.0 * k0, 16.0 / 3.0 * k0, 16.0 / 3.0 * k0, 16.0 / 5.0 * k0)  # K1..K4
    c_rs = p["zeta_rs"] * 2.0 * math.sqrt(2.0 * p["K_rs"] * p["M_rs"])
    d["chain_c"] = tuple(c_rs * k / k0 for k in d["chain_k"])               # C1..C4
    return d


# --------------------------------------------------------------------------
# The model

def make_model(p=BASIC):
    """Returns (rhs, sample, initial_state, derived, program segments)."""
    d = derive(p)
    segs = make_program(p)
    lift = make_lift(segs)
    w = d["omega"]
    y0, e, rr = d["y0"], d["e"], d["rr"]
    length, eta, cap = p["thickness_m"], p["contact_eta_m2_per_N"], p["contact_radius_cap_m"]
    fp = d["preload"]
    I_c, M_c = d["I_c"], d["M_c"]
    K_sf, C_sf, C_b = p["K_sf"], p["C_sf"], p["C_b"]
    K_vs, C_vs = p["K_vs"], p["C_vs"]
    M_r, M_f, K_f, C_f = p["M_r"], p["M_f"], p["K_f"], d["C_f"]
    F_w = p["F_w"]
    ff = d["friction_factor"]
    M1, M2, M3 = d["chain_m"]
    K1, K2, K3, K4 = d["chain_k"]
    C1, C2, C3, C4 = d["chain_c"]
    inv_r1 = 1.0 / rr
    q = 1.0 / length
    kb = 1.13 * math.sqrt(q * 2.0 * eta)     # b = kb sqrt(|R|)
    kd = 0.638 * q * eta
    log2r1 = math.log(2.0 * rr)
    log2cap = math.log(2.0 * cap)
    sqrt, log, inf = math.sqrt, math.log, math.inf

    def contact(theta, y1, y2):
        """(segment, ds, tan_phi, cos2_phi, unclamped F_v) at cam angle theta."""
        seg, s, ds, d2s = lift(theta)
        y = y0 + s
        pp = ds - e
        tan_phi = pp / y
        cos2 = 1.0 / (1.0 + tan_phi * tan_phi)
        # Profile curvature radius R2 = rho_pitch - R_r (kinematics.cc).
        den = y * y + pp * (2.0 * ds - e) - y * d2s
        r2 = (y * y + pp * pp) ** 1.5 / den - rr if den != 0.0 else inf
        # Contact stiffness K_h (contact.cc), logs of (4.9) with the cap.
        r = 1.0 / (inv_r1 + (0.0 if r2 == inf else 1.0 / r2))
        logb = log(kb * sqrt(abs(r)))
        log2r2 = log(2.0 * r2) if 0.0 < r2 < cap else log2cap
        kh = 1.0 / (kd * (2.0 / 3.0 + log2r1 + log2r2 - 2.0 * logb))
        return seg, ds, tan_phi, cos2, kh * cos2 * (s + y1 - y2) + fp

    def rhs(t, x):
        th, y1, y2, y3, y4, y5, y6, wc, v1, v2, v3, v4, v5, v6 = x.tolist()
        _, ds, tan_phi, _, g0 = contact(th, y1, y2)
        fv = g0 if g0 > 0.0 else 0.0
        link = C_f * (v2 - v3) + K_f * (y2 - y3)
        f4 = C4 * (v3 - v4) + K4 * (y3 - y4)
        f3 = C3 * (v4 - v5) + K3 * (y4 - y5)
        f2 = C2 * (v5 - v6) + K2 * (y5 - y6)
        f1 = C1 * v6 + K1 * y6
        # Coulomb friction with coscad's stick band (docs/model.md 7.2, R36):
        # sliding, F_max against the velocity; within |v3| <= V_STICK the
        # force that holds the follower, bounded by F_max.
        fmax = ff * fv * abs(tan_phi)
        if v3 > V_STICK:
            fr = fmax
        elif v3 < -V_STICK:
            fr = -fmax
        else:
            hold = link - f4 - F_w + M_f * v3 * (1.0 / TAU_STICK)
            fr = fmax if hold > fmax else (-fmax if hold < -fmax else hold)
        return [wc, v1, v2, v3, v4, v5, v6,
                (K_sf * (w * t - th) + C_sf * (w - wc) - C_b * wc - fv * ds) / I_c,
                (-C_vs * v1 - K_vs * y1 - fv + fp) / M_c,
                (-link + fv - fp) / M_r,
                (link - f4 - F_w - fr) / M_f,
                (f4 - f3) / M3,
                (f3 - f2) / M2,
                (f2 - f1) / M1]

    ideal = lift

    def sample(t, x):
        """The SystemSample fields the criteria use (cam_follower_system.cc)."""
        th, y1, y2 = x[0], x[1], x[2]
        seg, ds, tan_phi, cos2, g0 = contact(th, y1, y2)
        fv = g0 if g0 > 0.0 else 0.0
        y3_acc = rhs(t, np.asarray(x))[10]
        a_th = ideal(th)[3] * w * w
        return dict(segment=seg, cam_speed=x[7], a_th=a_th, y3_acc=y3_acc, fv=fv,
                    fc=fv / sqrt(cos2), torque=fv * ds)

    x0 = [0.0] * 14
    x0[0] = -C_b * w / K_sf
    x0[7] = w
    return rhs, sample, x0, d, segs


# --------------------------------------------------------------------------
# Criteria (reference/criteria.cc)

def upper_dwell_segments(segs):
    top = max(sg[3] for sg in segs)
    return {i for i, sg in enumerate(segs)
            if sg[0] == 0 and top > 0.0 and abs(sg[3] - top) <= 1e-9 * top}


def criteria(samples, segs, omega):
    """samples: dicts with segment, cam_speed, a_th, y3_acc, fv, fc, torque."""
    upper = upper_dwell_segments(segs)
    out = {}
    sum_sq = 0.0
    speed_dev = 0.0
    kinds = {1: "rise", -1: "return"}
    acc = {k: [] for k in kinds.values()}
    ath = {k: [] for k in kinds.values()}
    fpos = {k: [] for k in kinds.values()}
    fneg = {k: [] for k in kinds.values()}
    tq = {k: [] for k in kinds.values()}
    jump = {}
    dwell = []
    for s in samples:
        dev = s["y3_acc"] - s["a_th"]
        sum_sq += dev * dev
        speed_dev = max(speed_dev, abs(s["cam_speed"] - omega))
        kind = segs[s["segment"]][0]
        if kind == 0:
            if s["segment"] in upper:
                dwell.append(s["fc"])
            continue
        k = kinds[kind]
        acc[k].append(s["y3_acc"])
        ath[k].append(s["a_th"])
        tq[k].append(s["torque"])
        if s["a_th"] > 0.0:
            fpos[k].append(s["fc"])
        if s["a_th"] < 0.0:
            fneg[k].append(s["fc"])
        jump[k] = jump.get(k, False) or s["fv"] <= 0.0
    out["rms_deviation"] = math.sqrt(sum_sq / len(samples))
    out["speed_variation_pct"] = 100.0 * speed_dev / omega
    def extreme(f, values):
        # None where the program has no such samples (no upper dwell).
        return f(values) if values else None
    for k in kinds.values():
        out["peak_deviation_" + k] = (max(abs(max(acc[k]) - max(ath[k])), abs(min(acc[k]) - min(ath[k])))
                                      if acc[k] else None)
    out["contact_force_rise_max"] = extreme(max, fpos["rise"])
    out["contact_force_rise_min"] = extreme(min, fneg["rise"])
    out["contact_force_upper_dwell_max"] = extreme(max, dwell)
    out["contact_force_return_max"] = extreme(max, fpos["return"])
    out["contact_force_return_min"] = extreme(min, fneg["return"])
    out["cam_torque_rise_max"] = extreme(max, tq["rise"])
    out["cam_torque_return_min"] = extreme(min, tq["return"])
    out["jump_rise"] = jump.get("rise")
    out["jump_return"] = jump.get("return")
    return out


# --------------------------------------------------------------------------
# One simulation, as coscad's engine/run.cc simulate_case does it

def output_grid(omega, cycles, output_step_deg=0.1):
    dt_out = output_step_deg * DEG / omega
    per_cycle = int(round(360.0 / output_step_deg))
    total = per_cycle * cycles
    first = total - per_cycle
    grid = [(first + k) * dt_out for k in range(per_cycle)]
    return grid, total * dt_out


def simulate(model, rtol, atol, cycles=3):
    """Integrates `cycles` cycles and evaluates the last one; returns a dict
    with the in-process time (integration + sampling + criteria)."""
    rhs, sample, x0, d, segs = model
    omega = d["omega"]
    grid, t_end = output_grid(omega, cycles)
    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_end), x0, method="RK45", rtol=rtol, atol=atol,
                    t_eval=grid)
    if sol.status != 0:
        raise RuntimeError("solve_ivp failed: " + sol.message)
    ys = sol.y.T.tolist()
    samples = [sample(t, y) for t, y in zip(sol.t.tolist(), ys)]
    crit = criteria(samples, segs, omega)
    elapsed = time.perf_counter() - start
    return dict(
        wall_time_s=elapsed, nfev=int(sol.nfev), t=sol.t.tolist(),
        contact_force_N=[s["fc"] for s in samples],
        cam_torque_N_m=[s["torque"] for s in samples],
        follower_accel_m_per_s2=[s["y3_acc"] for s in samples],
        criteria=crit,
        derived=dict(cam_mass_kg=d["cam_mass"], cam_inertia_kg_m2=d["cam_inertia"],
                     preload_N=d["preload"], contact_stiffness_base_N_per_m=d["kh_base"]))


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--cycles", type=int, default=3)
    ap.add_argument("--out", default="-", help="result JSON file, - for stdout")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run the simulation N times in this process; wall_time_repeats_s lists "
                         "each run's time (the first run's results are written)")
    a = ap.parse_args(argv)
    if a.repeat < 1:
        ap.error(f"--repeat: expected an integer >= 1, got {a.repeat}")
    model = make_model()
    r = simulate(model, a.rtol, a.atol, a.cycles)
    times = [r["wall_time_s"]]
    for _ in range(a.repeat - 1):
        again = simulate(model, a.rtol, a.atol, a.cycles)
        if again["criteria"] != r["criteria"]:
            raise RuntimeError("a repeated run gave different criteria")
        times.append(again["wall_time_s"])
    r["wall_time_repeats_s"] = times
    text = json.dumps(r)
    if a.out == "-":
        sys.stdout.write(text + "\n")
    else:
        with open(a.out, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
