#!/usr/bin/python3
"""Solves the benchmark kit's one-mass cases with Siconos and writes a
submission folder for `coscad compare` (data/benchmark/README.md, "What a
tool submits"; tier one_mass).

The model is the rigid-cam one-mass follower of Siconos's CamFollower
example: one mass m = follower.roller_mass_kg + follower.mass_kg (+
spring.irs0_lumped_mass_fraction spring.mass_kg), a massless return spring
of rate K_rs with the damping C_rs of docs/model.md (4.14) and the preload
F_p of 4.3 (K_f and K_vs infinite: K_eq is the base-circle contact), plus a
constant follower.work_load_N; a rigid cam turning at w; a rigid unilateral
contact with Newton's impact law (restitution --restitution, default 1: the
Hertz contact of coscad has no damping of its own, docs/model.md 7.1). It
is written in the gap z = y - s(w t) >= 0, which makes the contact a
linear time-invariant relation:

    m z'' + C z' + K z = -F0 - K s - C w s' - m w^2 s'' + lambda,
    0 <= z  _|_  lambda >= 0,   z'+ = -e z'- at an impact

(siconos.kernel: LagrangianLinearTIDS with the time-varying right-hand side
as its computeFExt, LagrangianLinearTIR H = [1], NewtonImpactNSL, LCP,
Moreau-Jean time-stepping with theta = 1/2). The cam laws are the textbook
closed forms of bench/rigid_one_mass.py; nothing is taken from coscad.

Written per case NAME: NAME.json with `flights` (the first flight of the
reported cycle: lift_off.cam_angle_deg, duration_deg, separation_max_m,
recontact_velocity_m_per_s), `separation_speed_rpm` (bisection on the speed
with Siconos runs of one turn: the lowest speed at which the LCP's contact
force vanishes at some step; resolution --resolution) and `cost`. Event
times are read off the Siconos steps: lift-off where the step-mean contact
force, interpolated linearly, reaches zero; re-contact where the cubic
through the last two free steps' (z, z') reaches zero; the largest gap at
the vertex of a parabola through the largest step and its neighbours.

Cases outside the model (another model.kind, guide friction, lift error, a
lift table, a work-load table; with --rigid-eta-max, a contact more
compliant than that) are listed as not covered and not written.

Usage: bench/siconos_submission.py OUT_DIR [--cases-dir DIR] [--case NAME]...
       [--step-deg D] [--sep-step-deg D] [--resolution RPM] [--restitution E]
       [--no-separation-speed] [--rigid-eta-max ETA]
       [--perturb FACTOR]   (scales the flights' durations: a submission that
                             must fail, for the tests)
"""
import argparse
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import rigid_one_mass as rigid  # noqa: E402

import numpy as np  # noqa: E402
import siconos.kernel as sk  # noqa: E402

TWO_PI = 2.0 * math.pi
DEG = math.pi / 180.0
ACTIVATION_M = 1e-12
KIT_CASES = os.path.join(os.path.dirname(HERE), "data", "benchmark", "cases")


class GapDS(sk.LagrangianLinearTIDS):
    """The follower in the gap coordinate, its forcing from the cam."""

    def setup(self, p, w):
        self.p, self.w = p, w
        return self

    def computeFExt(self, t, *rest):
        p, w = self.p, self.w
        s, ds, dds = p["lift"](w * t)
        self.fExt()[0] = -p["F0"] - p["K"] * s - p["C"] * w * ds - p["m"] * w * w * dds


def run(p, w, turns, step_deg, restitution, stop_at_lift_off=False):
    """Siconos over `turns` cam turns at w from rest on the base circle.
    Returns the steps (t, z, z', step-mean contact force) as numpy arrays."""
    h = step_deg * DEG / w
    n = int(round(turns * 360.0 / step_deg))
    ds = GapDS([0.0], [0.0], [[p["m"]]], [[p["K"]]], [[p["C"]]]).setup(p, w)
    ds.setFExtPtr(np.array([-p["F0"]]))
    nsds = sk.NonSmoothDynamicalSystem(0.0, n * h)
    nsds.insertDynamicalSystem(ds)
    inter = sk.Interaction(sk.NewtonImpactNSL(restitution), sk.LagrangianLinearTIR(np.array([[1.0]])))
    nsds.link(inter, ds)
    osi = sk.MoreauJeanOSI(0.5)
    # A gap below ACTIVATION_M (rounding of a closed contact, about 1e-25 m)
    # puts the contact into the LCP; the LCP then decides whether it opens.
    osi.setConstraintActivationThreshold(ACTIVATION_M)
    sim = sk.TimeStepping(nsds, sk.TimeDiscretisation(0.0, h), osi, sk.LCP())
    t = np.zeros(n + 1)
    z = np.zeros(n + 1)
    v = np.zeros(n + 1)
    lam = np.full(n + 1, math.nan)     # lam[k]: mean contact force over (t[k-1], t[k]]
    k = 0
    while sim.hasNextEvent() and k < n:
        sim.computeOneStep()
        k += 1
        t[k] = sim.nextTime()
        z[k] = ds.q()[0]
        v[k] = ds.velocity()[0]
        lam[k] = inter.lambda_(1)[0] / h
        if lam[k] > 0.0:
            # Moreau-Jean holds the contact at the velocity level: the
            # penetration of a landing (about h times the closing velocity)
            # would stay on as an offset of the following flights; a closed
            # contact is put back on z = 0 (a position projection).
            ds.q()[0] = 0.0
            z[k] = 0.0
        sim.nextStep()
        if stop_at_lift_off and lam[k] <= 0.0:
            return dict(t=t[:k + 1], z=z[:k + 1], v=v[:k + 1], lam=lam[:k + 1], h=h, steps=k, lifted=True)
    return dict(t=t[:k + 1], z=z[:k + 1], v=v[:k + 1], lam=lam[:k + 1], h=h, steps=k,
                lifted=bool(np.any(lam[1:] <= 0.0)))


def flights_of(r, p, w, first_step, end_step=None):
    """The flights from the steps, those lifting off at steps in
    [first_step, end_step)."""
    t, z, v, lam, h = r["t"], r["z"], r["v"], r["lam"], r["h"]
    n = len(t) - 1
    end_step = n + 1 if end_step is None else end_step
    out = []
    k = max(2, first_step)
    while k <= n and k < end_step:
        if not (lam[k] <= 0.0 < lam[k - 1]):
            k += 1
            continue
        # lift-off: the step-mean forces sit at the step midpoints; the line
        # through the last two positive ones reaches zero at t_lo.
        a, b = lam[k - 2], lam[k - 1]
        ta, tb = t[k - 2] - 0.5 * h, t[k - 1] - 0.5 * h
        t_lo = tb + b * (tb - ta) / (a - b) if a > b else tb
        # the free steps: lam == 0 until the impact step (lam > 0 again).
        j = k
        while j <= n and lam[j] <= 0.0:
            j += 1
        if j > n:
            out.append(dict(lift_off=dict(cam_angle_deg=math.fmod(w * t_lo, TWO_PI) / DEG), landed=False))
            break
        # re-contact: the cubic Hermite through (z, z') of two free steps,
        # the last open one and the next (when it is free, z <= 0 there: an
        # interpolation) or the one before (an extrapolation).
        i1 = j - 1
        while i1 > k and z[i1] <= 0.0:
            i1 -= 1
        i0, i1 = (i1, i1 + 1) if i1 + 1 < j else (i1 - 1, i1)
        t0, t1 = t[i0], t[i1]
        z0, z1, v0, v1 = z[i0], z[i1], v[i0], v[i1] * 1.0

        def herm(s):
            x = (s - t0) / h
            h00, h10, h01, h11 = 2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x, -2 * x**3 + 3 * x**2, x**3 - x**2
            return h00 * z0 + h10 * h * v0 + h01 * z1 + h11 * h * v1

        def dherm(s):
            x = (s - t0) / h
            return ((6 * x**2 - 6 * x) * z0 + (3 * x**2 - 4 * x + 1) * h * v0
                    + (-6 * x**2 + 6 * x) * z1 + (3 * x**2 - 2 * x) * h * v1) / h
        lo, hi = (t0, t1) if z1 <= 0.0 else (t1, t1 + h)
        if herm(lo) <= 0.0:
            t_rc = lo
        else:
            for _ in range(100):
                mid = 0.5 * (lo + hi)
                if herm(mid) > 0.0:
                    lo = mid
                else:
                    hi = mid
            t_rc = 0.5 * (lo + hi)
        # largest gap: the parabola through the largest step and neighbours
        seg = z[k:j]
        m = k + int(np.argmax(seg))
        zmax = z[m]
        if k < m < j - 1:
            zm, zc, zp = z[m - 1], z[m], z[m + 1]
            den = zm - 2 * zc + zp
            if den < 0.0:
                zmax = zc - 0.125 * (zp - zm) ** 2 / den
        out.append(dict(
            lift_off=dict(cam_angle_deg=math.fmod(w * t_lo, TWO_PI) / DEG),
            recontact=dict(cam_angle_deg=math.fmod(w * t_rc, TWO_PI) / DEG),
            duration_deg=w * (t_rc - t_lo) / DEG,
            separation_max_m=float(zmax),
            recontact_velocity_m_per_s=float(-dherm(t_rc)),
            landed=True))
        k = j + 1
    return out


def separation_speed(p, step_deg, resolution_rpm, restitution):
    """Bisection on the speed: the lowest rpm at which a one-turn Siconos run
    loses contact. Returns (rpm, number of runs, steps)."""
    rpm_of = 60.0 / TWO_PI
    runs = steps = 0

    def lifts(rpm):
        nonlocal runs, steps
        r = run(p, rpm / rpm_of, 1, step_deg, restitution, stop_at_lift_off=True)
        runs += 1
        steps += r["steps"]
        return r["lifted"]
    hi = p["w"] * rpm_of
    while not lifts(hi):
        hi *= 2.0
        if hi > 1e6:
            raise rigid.CaseError("no separation below 1e6 rpm")
    lo = hi / 2.0
    while lifts(lo):
        hi, lo = lo, lo / 2.0
    while hi - lo > resolution_rpm:
        mid = 0.5 * (lo + hi)
        if lifts(mid):
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi), runs, steps


def solve_case(case, a):
    """The submission document of one case (raises rigid.CaseError)."""
    p = rigid.case_parameters(case)
    eta = case["cam"]["contact_eta_m2_per_N"]
    if a.rigid_eta_max is not None and eta > a.rigid_eta_max:
        raise rigid.CaseError("a compliant contact (cam.contact_eta_m2_per_N %g > %g m^2/N): the Hertz contact "
                              "rings after each jerk step and moves the lift-off (2 deg at 4.4e-12) beyond what a "
                              "rigid contact can be scored to" % (eta, a.rigid_eta_max))
    cpu = time.process_time()
    turns = p["cycles"]
    # half a turn more: a flight that lifts off late in the reported cycle
    # lands in the next one (docs/model.md 11.4, "next_cycle").
    r = run(p, p["w"], turns + 0.5, a.step_deg, a.restitution)
    per_turn = int(round(360.0 / a.step_deg))
    first = (turns - 1) * per_turn
    flights = flights_of(r, p, p["w"], first + 1, first + per_turn + 1)
    steps = r["steps"]
    doc = {"tool": "Siconos %s (siconos.kernel, Moreau-Jean theta 1/2, LCP, Newton impact e = %g), "
                   "bench/siconos_submission.py, step %g deg" % (sk.version() if hasattr(sk, "version") else "4.4",
                                                                a.restitution, a.step_deg),
           "tier": "one_mass",
           "flights": [{k: f[k] for k in ("lift_off", "duration_deg", "separation_max_m",
                                          "recontact_velocity_m_per_s")} for f in flights[:1] if f["landed"]]}
    if a.separation_speed:
        rpm, runs, s2 = separation_speed(p, a.sep_step_deg, a.resolution, a.restitution)
        doc["separation_speed_rpm"] = rpm
        steps += s2
        doc["sampling"] = {"separation_speed_resolution_rpm": a.resolution, "separation_speed_runs": runs,
                           "step_deg": a.step_deg, "separation_speed_step_deg": a.sep_step_deg}
    doc["cost"] = {"cpu_time_s": time.process_time() - cpu, "steps": steps}
    if a.perturb != 1.0:
        for f in doc["flights"]:
            f["duration_deg"] *= a.perturb
    return doc


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--cases-dir", default=KIT_CASES)
    ap.add_argument("--case", action="append", default=[])
    ap.add_argument("--step-deg", type=float, default=0.002)
    ap.add_argument("--sep-step-deg", type=float, default=0.01)
    ap.add_argument("--resolution", type=float, default=0.05, help="rpm")
    ap.add_argument("--restitution", type=float, default=0.0)
    ap.add_argument("--no-separation-speed", dest="separation_speed", action="store_false")
    ap.add_argument("--rigid-eta-max", type=float, default=None,
                    help="cover only cases with cam.contact_eta_m2_per_N at most this (near-rigid contact)")
    ap.add_argument("--perturb", type=float, default=1.0)
    a = ap.parse_args(argv)
    for name, val, lo, hi in (("--step-deg", a.step_deg, 1e-5, 1.0), ("--sep-step-deg", a.sep_step_deg, 1e-5, 1.0),
                              ("--resolution", a.resolution, 1e-4, 100.0), ("--restitution", a.restitution, 0.0, 1.0)):
        if not lo <= val <= hi:
            print("siconos_submission.py: %s: expected a number in [%g, %g], got %r" % (name, lo, hi, val),
                  file=sys.stderr)
            return 2
    if not os.path.isdir(a.cases_dir):
        print("siconos_submission.py: --cases-dir: expected a folder of cases, got %r" % a.cases_dir, file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    names = a.case or sorted(f[:-5] for f in os.listdir(a.cases_dir)
                             if f.startswith("one_mass_") and f.endswith(".toml"))
    for name in names:
        path = os.path.join(a.cases_dir, name + ".json")
        if not os.path.exists(path):
            path = os.path.join(a.cases_dir, name + ".toml")
        if not os.path.exists(path):
            print("siconos_submission.py: --case %s: expected %s.toml or .json in %s" % (name, name, a.cases_dir),
                  file=sys.stderr)
            return 2
        try:
            case = rigid.load_case(path)
        except (OSError, ValueError) as e:   # tomllib.TOMLDecodeError and json errors are ValueErrors
            print("siconos_submission.py: %s: expected a readable TOML or JSON case: %s" % (path, e), file=sys.stderr)
            return 2
        try:
            doc = solve_case(case, a)
        except rigid.BadCase as e:
            print("siconos_submission.py: %s: %s" % (path, e), file=sys.stderr)
            return 2
        except rigid.CaseError as e:
            print("%-32s not covered: %s" % (name, e))
            continue
        with open(os.path.join(a.out, name + ".json"), "w") as g:
            json.dump(doc, g, indent=1)
            g.write("\n")
        f = doc["flights"][0] if doc["flights"] else None
        print("%-32s written (%.2f s CPU, %d steps)%s%s" % (
            name, doc["cost"]["cpu_time_s"], doc["cost"]["steps"],
            ", separation %.3f rpm" % doc["separation_speed_rpm"] if "separation_speed_rpm" in doc else "",
            ", flight at %.4f deg for %.4f deg" % (f["lift_off"]["cam_angle_deg"], f["duration_deg"]) if f else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
