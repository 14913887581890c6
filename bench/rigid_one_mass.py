#!/usr/bin/python3
"""Closed forms of the rigid one-mass cam follower (stdlib only).

A rigid cam turning at the constant speed w lifts one follower mass m,
held on it by a massless return spring of rate K with viscous damping C and
preload F0 (the preload F_p of docs/model.md 4.3 plus a constant work load).
y is the follower's deviation from its static position on the base circle,
positive up; in contact y = s(theta), theta = w t, and the contact force is

    F(theta; w) = m w^2 s'' + C w s' + K s + F0        (s' = ds/dtheta, ...)

1. Separation speed: F >= 0 at every theta holds up to the lowest w that
   makes F zero somewhere, the positive root of m s'' w^2 + C s' w +
   (K s + F0) = 0 minimised over the angles with s'' < 0; with C = 0 it is
   the textbook w_sep = min over s'' < 0 of sqrt(-(F0 + K s)/(m s''))
   (R. L. Norton, "Cam Design and Manufacturing Handbook", ch. 10; compare
   data/analytic/rigid_jump.csv).
2. Lift-off angle at a speed above it: the first theta of the turn (from the
   base circle, F = F0 > 0) where F falls to zero.
3. The first free flight: from the lift-off (y = s, y' = w s') the free
   damped oscillator m y'' + C y' + K y + F0 = 0, in closed form
       y(tau) = -F0/K + exp(-zeta wn tau) (A cos wd tau + B sin wd tau),
   until the gap y - s(w t) closes again (a scan and bisection): its
   duration, its largest gap and the closing velocity w s' - y' there.

The cam program (rises, dwells, returns and the textbook motion laws) is
written here from the closed forms of the laws; nothing is taken from
coscad. `case_parameters` reads a one-mass kit case (tomllib dict or its
JSON twin) into m, K, C, F0 as docs/model.md 4.3 and 4.6 define them for the
massless spring (spring.surge = false, IRS = 0).

Usage: bench/rigid_one_mass.py CASE.toml|CASE.json [--set speed_rpm=V] [--reference]
prints the closed forms as JSON; --reference in the form of a one_mass tier
reference (tier, source, flights, separation_speed_rpm).
"""
import json
import math
import os
import sys
import tomllib

TWO_PI = 2.0 * math.pi
DEG = math.pi / 180.0


class CaseError(ValueError):
    """A case the rigid one-mass model cannot take, with the reason."""


class BadCase(CaseError):
    """A case that is wrong: a missing key, a value out of its range."""


# --------------------------------------------------------------------------
# Motion laws: f(u), f'(u), f''(u) on u in [0, 1]

def _piecewise_harmonic(pieces):
    """f'' = Ca (c0 + c1 sin(k tau) + c2 cos(k tau)) piece by piece (tau from
    the piece's start), integrated in closed form from f(0) = f'(0) = 0; Ca
    from f(1) = 1 (the modified trapezoidal and modified sine laws)."""
    starts = []
    f = df = 0.0
    for (u0, u1, c0, c1, c2, k) in pieces:
        starts.append((u0, f, df))
        t = u1 - u0
        df_end = df + c0 * t + c1 * (1.0 - math.cos(k * t)) / k + c2 * math.sin(k * t) / k
        f = f + df * t + c0 * t * t / 2 + c1 * (t / k - math.sin(k * t) / (k * k)) \
            + c2 * (1.0 - math.cos(k * t)) / (k * k)
        df = df_end
    ca = 1.0 / f

    def law(u):
        i = len(pieces) - 1
        while i > 0 and u < pieces[i][0]:
            i -= 1
        u0, _, c0, c1, c2, k = pieces[i]
        _, f0, df0 = starts[i]
        t = u - u0
        d2 = c0 + c1 * math.sin(k * t) + c2 * math.cos(k * t)
        d1 = df0 + c0 * t + c1 * (1.0 - math.cos(k * t)) / k + c2 * math.sin(k * t) / k
        v = f0 + df0 * t + c0 * t * t / 2 + c1 * (t / k - math.sin(k * t) / (k * k)) \
            + c2 * (1.0 - math.cos(k * t)) / (k * k)
        return ca * v, ca * d1, ca * d2
    return law


def motion_law(name, coefficients=()):
    """(f, f', f'') of u for a law of docs/model.md 5.1 (textbook forms)."""
    sin, cos, pi = math.sin, math.cos, math.pi
    if name == "cycloidal":
        return lambda u: (u - sin(TWO_PI * u) / TWO_PI, 1.0 - cos(TWO_PI * u), TWO_PI * sin(TWO_PI * u))
    if name == "simple_harmonic":
        return lambda u: (0.5 * (1.0 - cos(pi * u)), 0.5 * pi * sin(pi * u), 0.5 * pi * pi * cos(pi * u))
    if name == "parabolic":
        return lambda u: (2.0 * u * u, 4.0 * u, 4.0) if u < 0.5 else \
            (1.0 - 2.0 * (1.0 - u) ** 2, 4.0 * (1.0 - u), -4.0)
    k4 = 4.0 * pi
    if name == "modified_trapezoidal":
        return _piecewise_harmonic([(0.0, 0.125, 0.0, 1.0, 0.0, k4), (0.125, 0.375, 1.0, 0.0, 0.0, k4),
                                    (0.375, 0.625, 0.0, 0.0, 1.0, k4), (0.625, 0.875, -1.0, 0.0, 0.0, k4),
                                    (0.875, 1.0, 0.0, 0.0, -1.0, k4)])
    if name == "modified_sine":
        return _piecewise_harmonic([(0.0, 0.125, 0.0, 1.0, 0.0, k4), (0.125, 0.875, 0.0, 0.0, 1.0, k4 / 3.0),
                                    (0.875, 1.0, 0.0, 0.0, -1.0, k4)])
    poly = {"polynomial_345": (0, 0, 0, 10, -15, 6),
            "polynomial_4567": (0, 0, 0, 0, 35, -84, 70, -20),
            "user_polynomial": tuple(coefficients)}.get(name)
    if poly is None or not poly:
        raise BadCase("program motion %r: expected one of cycloidal simple_harmonic parabolic "
                        "modified_trapezoidal modified_sine polynomial_345 polynomial_4567 "
                        "user_polynomial (with coefficients)" % name)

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


class Program:
    """The cam program: lift(theta) -> (s, s', s'') per rad, periodic."""

    def __init__(self, program):
        if "segment" not in program:
            raise BadCase("program.segment: expected the case's segments, got none")
        self.segs = []
        start, level = 0.0, 0.0
        segments = program["segment"]
        if not isinstance(segments, list) or not segments:
            raise BadCase("program.segment: expected a list of segment tables, got %r" % (segments,))
        for i, seg in enumerate(segments):
            n = "program.segment.%d." % (i + 1)
            if not isinstance(seg, dict):
                raise BadCase("%s: expected a segment table, got %r" % (n[:-1], seg))
            kind = {"dwell": 0, "rise": 1, "return": -1}.get(seg.get("kind"))
            if kind is None:
                raise BadCase("%skind: expected dwell, rise or return, got %r" % (n, seg.get("kind")))
            for key in ("table_file", "work_load_N"):
                if key in seg:
                    raise CaseError("%s%s: not in the rigid one-mass model" % (n, key))
            h = seg.get("lift_m", program.get("lift_m"))
            if not isinstance(h, (int, float)) or isinstance(h, bool) or not 0.0 < h <= 1.0:
                raise BadCase("%slift_m (or program.lift_m): expected a number in (0, 1] m, got %r" % (n, h))
            h *= kind
            law = None
            if kind:
                law = motion_law(seg.get("motion", program.get("motion")),
                                 seg.get("polynomial_coefficients", program.get("polynomial_coefficients", ())))
            end = seg.get("end_deg")
            if not isinstance(end, (int, float)) or isinstance(end, bool) or not start / DEG < end <= 360.0:
                raise BadCase("%send_deg: expected a number in (%g, 360] deg (after the previous segment's "
                                "end), got %r" % (n, start / DEG, end))
            end *= DEG
            self.segs.append((kind, start, end, level, h, law))
            level += h
            start = end
        if abs(start - TWO_PI) > 1e-12 or abs(level) > 1e-9:
            raise BadCase("program.segment: expected a program covering 0-360 deg that closes, "
                            "got end %.6g deg, final level %.3g m" % (start / DEG, level))
        self.ends = [sg[2] for sg in self.segs]

    def __call__(self, theta):
        w = math.fmod(theta, TWO_PI)
        if w < 0.0:
            w += TWO_PI
        i = 0
        while i < len(self.segs) - 1 and w >= self.ends[i]:
            i += 1
        kind, a, b, level, h, law = self.segs[i]
        if kind == 0:
            return level, 0.0, 0.0
        beta = b - a
        u = min(1.0, max(0.0, (w - a) / beta))
        v, d1, d2 = law(u)
        return level + h * v, h * d1 / beta, h * d2 / (beta * beta)

    def moving_ranges(self):
        """(start, end) in rad of the rises and returns."""
        return [(a, b) for (kind, a, b, _, _, _) in self.segs if kind]


# --------------------------------------------------------------------------
# Case -> parameters

def _contact_stiffness_base(cam):
    """K_h on the base circle, docs/model.md 4.2 (4.8)-(4.11), unit load."""
    r1 = 0.5 * cam["roller_diameter_m"]
    r2 = 0.5 * cam["base_circle_diameter_m"]
    eta, length, cap = cam["contact_eta_m2_per_N"], cam["thickness_m"], cam["contact_radius_cap_m"]
    r = 1.0 / (1.0 / r1 + 1.0 / r2)
    b2 = 1.13 ** 2 * (1.0 / length) * 2.0 * eta * r
    r2c = r2 if 0.0 < r2 < cap else cap
    return 1.0 / (0.638 * (1.0 / length) * eta * (2.0 / 3.0 + math.log(4.0 * r1 * r2c / b2)))


def load_case(path):
    """A case file as a dict: NAME.toml, or its JSON twin NAME.json."""
    if path.endswith(".json"):
        with open(path) as f:
            return json.load(f)
    with open(path, "rb") as f:
        return tomllib.load(f)


# The ranges of `coscad keys` for the keys read here: (low, high, low open, unit).
RANGES = {
    "speed_rpm": (0.0, 1e5, True, "rpm"),
    "cam.roller_diameter_m": (0.0, 10.0, True, "m"),
    "cam.base_circle_diameter_m": (0.0, 10.0, True, "m"),
    "cam.contact_eta_m2_per_N": (0.0, 1e-6, True, "m^2/N"),
    "cam.thickness_m": (0.0, 1.0, True, "m"),
    "cam.contact_radius_cap_m": (0.0, 1e6, True, "m"),
    "cam.offset_m": (-10.0, 10.0, False, "m"),
    "follower.roller_mass_kg": (0.0, 1000.0, True, "kg"),
    "follower.mass_kg": (0.0, 1000.0, True, "kg"),
    "follower.friction_coefficient": (0.0, 2.0, False, "(dimensionless)"),
    "follower.work_load_N": (-1e6, 1e6, False, "N"),
    "spring.stiffness_N_per_m": (0.0, 1e10, True, "N/m"),
    "spring.mass_kg": (0.0, 1000.0, True, "kg"),
    "spring.initial_compression_m": (0.0, 10.0, False, "m"),
    "spring.damping_ratio": (0.0, 10.0, False, "(dimensionless)"),
    "spring.irs0_lumped_mass_fraction": (0.0, 1.0, False, "(dimensionless)"),
}


def _get(case, dotted, default=None):
    """A case value; a number is checked against RANGES."""
    node = case
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            if default is not None:
                return default
            raise BadCase("%s: required by the rigid one-mass model, missing from the case" % dotted)
        node = node[part]
    if dotted in RANGES:
        lo, hi, lo_open, unit = RANGES[dotted]
        ok = isinstance(node, (int, float)) and not isinstance(node, bool) and math.isfinite(node) \
            and (node > lo if lo_open else node >= lo) and node <= hi
        if not ok:
            raise BadCase("%s: expected a number in %s%g, %g] %s, got %r"
                            % (dotted, "(" if lo_open else "[", lo, hi, unit, node))
    return node


def _cycles(case):
    c = _get(case, "cycles")
    if not isinstance(c, int) or isinstance(c, bool) or not 1 <= c <= 1000:
        raise BadCase("cycles: expected an integer in [1, 1000], got %r" % (c,))
    return c


def case_parameters(case):
    """m, K, C, F0, w and the program of a one-mass case (CaseError if the
    case is outside what the rigid one-mass model expresses)."""
    kind = case.get("model", {}).get("kind", "seven_dof")
    if kind != "one_mass":
        raise CaseError("model.kind: expected one_mass, got %r" % kind)
    if case.get("analysis", "dynamic") != "dynamic":
        raise CaseError("analysis: expected dynamic, got %r" % case["analysis"])
    if case.get("lift_error", {}).get("mode", "none") != "none":
        raise CaseError("lift_error.mode: expected none, got %r" % case["lift_error"]["mode"])
    mu = _get(case, "follower.friction_coefficient")
    if mu != 0.0:
        raise CaseError("follower.friction_coefficient: expected 0 (no guide friction in the "
                        "rigid one-mass model), got %r" % mu)
    if "work_load_file" in case.get("follower", {}):
        raise CaseError("follower.work_load_file: not in the rigid one-mass model")
    if case.get("program", {}).get("motion") == "table":
        raise CaseError("program.motion: a lift table is not in the rigid one-mass model")
    k_rs = _get(case, "spring.stiffness_N_per_m")
    m_rs = _get(case, "spring.mass_kg")
    delta = _get(case, "spring.initial_compression_m")
    zeta_rs = _get(case, "spring.damping_ratio")
    lumped = _get(case, "spring.irs0_lumped_mass_fraction", default=0.0)
    cam = {k: _get(case, "cam." + k) for k in ("roller_diameter_m", "base_circle_diameter_m",
                                               "contact_eta_m2_per_N", "thickness_m",
                                               "contact_radius_cap_m", "offset_m")}
    k_h = _contact_stiffness_base(cam)
    # 4.3 with K_f, K_vs -> infinity: K_eq is the base-circle contact alone.
    f_p = k_h * k_rs * delta / (k_h + k_rs)
    p = dict(
        m=_get(case, "follower.roller_mass_kg") + _get(case, "follower.mass_kg") + lumped * m_rs,
        K=k_rs,
        C=zeta_rs * 2.0 * math.sqrt(2.0 * k_rs * m_rs),          # (4.14)
        F_p=f_p,
        F0=f_p + _get(case, "follower.work_load_N"),
        w=_get(case, "speed_rpm") * TWO_PI / 60.0,
        cycles=_cycles(case),
        k_h_base=k_h,
        offset_m=cam["offset_m"],
        r0_m=0.5 * (cam["roller_diameter_m"] + cam["base_circle_diameter_m"]),
    )
    if p["F0"] <= 0.0:
        raise CaseError("follower.work_load_N: expected a load that keeps the net preload positive, "
                        "got %r N against F_p = %.6g N" % (_get(case, "follower.work_load_N"), f_p))
    p["lift"] = Program(_get(case, "program"))
    return p


# --------------------------------------------------------------------------
# Closed forms

def contact_force(p, theta, w):
    s, ds, dds = p["lift"](theta)
    return p["m"] * w * w * dds + p["C"] * w * ds + p["K"] * s + p["F0"]


def _zero_speed(p, theta):
    """The lowest w > 0 with F(theta; w) = 0, or inf."""
    s, ds, dds = p["lift"](theta)
    a, b, c = p["m"] * dds, p["C"] * ds, p["K"] * s + p["F0"]
    if a >= 0.0:
        return math.inf
    return (-b - math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)


def _golden_min(f, a, b, tol=1e-13):
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    while b - a > tol:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    x = 0.5 * (a + b)
    return x, f(x)


def separation_speed(p, scan_deg=0.01):
    """(w_sep in rad/s, theta in rad where F first reaches zero)."""
    best = (math.inf, None)
    for a, b in p["lift"].moving_ranges():
        n = max(2, int(math.ceil((b - a) / (scan_deg * DEG))))
        h = (b - a) / n
        vals = [_zero_speed(p, a + k * h) for k in range(n + 1)]
        for k in range(n + 1):
            if vals[k] < best[0] and math.isfinite(vals[k]):
                lo, hi = a + max(0, k - 1) * h, a + min(n, k + 1) * h
                theta, w = _golden_min(lambda t: _zero_speed(p, t), lo, hi)
                if w > vals[k]:
                    theta, w = a + k * h, vals[k]
                best = (w, theta)
    return best


def _bisect(f, a, b, tol=1e-15):
    fa = f(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        if b - a <= tol * max(1.0, abs(m)):
            break
        fm = f(m)
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


def lift_off_angle(p, w, scan_deg=0.01):
    """The first theta in [0, 2 pi) where F(theta; w) falls to zero, or None."""
    n = int(round(360.0 / scan_deg))
    h = TWO_PI / n
    prev = contact_force(p, 0.0, w)
    for k in range(1, n + 1):
        f = contact_force(p, k * h, w)
        if f <= 0.0 < prev:
            return _bisect(lambda t: contact_force(p, t, w), (k - 1) * h, k * h)
        prev = f
    return None


def free_flight(p, w, theta0, scan_deg=0.002, max_deg=720.0):
    """The flight from a lift-off at theta0: dict of duration_deg,
    separation_max_m (and its angle), recontact angle and closing velocity."""
    m, K, C, F0 = p["m"], p["K"], p["C"], p["F0"]
    wn = math.sqrt(K / m)
    zeta = C / (2.0 * math.sqrt(K * m))
    if zeta >= 1.0:
        raise CaseError("spring.damping_ratio: the free flight's closed form is the underdamped "
                        "oscillator, expected C/(2 sqrt(K m)) < 1, got %.4g" % zeta)
    wd = wn * math.sqrt(1.0 - zeta * zeta)
    s0, ds0, _ = p["lift"](theta0)
    y_eq = -F0 / K
    A = s0 - y_eq
    B = (w * ds0 + zeta * wn * A) / wd

    def y(tau):
        e = math.exp(-zeta * wn * tau)
        return y_eq + e * (A * math.cos(wd * tau) + B * math.sin(wd * tau))

    def dy(tau):
        e = math.exp(-zeta * wn * tau)
        c, s = math.cos(wd * tau), math.sin(wd * tau)
        return e * (-zeta * wn * (A * c + B * s) + wd * (-A * s + B * c))

    def gap(tau):
        return y(tau) - p["lift"](theta0 + w * tau)[0]

    dt = scan_deg * DEG / w
    k, prev = 1, gap(dt)
    if prev <= 0.0:
        raise CaseError("no flight at %.6g rpm from %.6g deg: the gap does not open" % (w * 60 / TWO_PI, theta0 / DEG))
    best = (prev, dt)
    while True:
        k += 1
        if k * dt * w > max_deg * DEG:
            raise CaseError("the flight from %.6g deg does not land within %g deg" % (theta0 / DEG, max_deg))
        g = gap(k * dt)
        if g > best[0]:
            best = (g, k * dt)
        if g <= 0.0:
            break
        prev = g
    tau_rc = _bisect(gap, (k - 1) * dt, k * dt)
    lo, hi = max(dt, best[1] - dt), min(tau_rc, best[1] + dt)
    tau_max, neg = _golden_min(lambda t: -gap(t), lo, hi, tol=1e-15)
    theta_rc = theta0 + w * tau_rc
    return dict(
        lift_off=dict(cam_angle_deg=math.fmod(theta0, TWO_PI) / DEG),
        duration_deg=w * tau_rc / DEG,
        duration_s=tau_rc,
        separation_max_m=-neg,
        separation_max_cam_angle_deg=math.fmod(theta0 + w * tau_max, TWO_PI) / DEG,
        recontact=dict(cam_angle_deg=math.fmod(theta_rc, TWO_PI) / DEG),
        recontact_velocity_m_per_s=w * p["lift"](theta_rc)[1] - dy(tau_rc),
    )


def closed_forms(p):
    """The closed forms of a case: separation speed and, above it, the
    first flight."""
    w_sep, theta_sep = separation_speed(p)
    out = dict(separation_speed_rpm=w_sep * 60.0 / TWO_PI,
               separation_cam_angle_deg=theta_sep / DEG if theta_sep is not None else None,
               flights=[])
    theta0 = lift_off_angle(p, p["w"])
    if theta0 is not None:
        out["flights"].append(free_flight(p, p["w"], theta0))
    return out


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__.split("\n\n")[-1].strip(), file=sys.stderr)
        return 2
    try:
        case = load_case(argv[0])
    except (OSError, ValueError) as e:
        print("rigid_one_mass.py: %s: expected a readable TOML or JSON case: %s" % (argv[0], e), file=sys.stderr)
        return 2
    rest = argv[1:]
    reference = "--reference" in rest
    rest = [r for r in rest if r != "--reference"]
    while rest:
        if rest[0] != "--set" or len(rest) < 2 or not rest[1].startswith("speed_rpm="):
            print("rigid_one_mass.py: expected --set speed_rpm=V, got %s" % " ".join(rest), file=sys.stderr)
            return 2
        case["speed_rpm"] = float(rest[1].split("=", 1)[1])
        rest = rest[2:]
    try:
        p = case_parameters(case)
    except CaseError as e:
        print("%s: %s" % (os.path.basename(argv[0]), e), file=sys.stderr)
        return 2
    out = closed_forms(p)
    if reference:
        out = dict(tier="one_mass",
                   source="bench/rigid_one_mass.py %s --reference: closed forms of the rigid one-mass "
                          "follower (rigid contact)" % os.path.basename(argv[0]),
                   derived=dict(preload_N=p["F_p"], mass_kg=p["m"], spring_damping_N_s_per_m=p["C"]),
                   separation_speed_rpm=out["separation_speed_rpm"],
                   separation_cam_angle_deg=out["separation_cam_angle_deg"],
                   flights=[{k: f[k] for k in ("lift_off", "duration_deg", "separation_max_m",
                                               "recontact_velocity_m_per_s")} for f in out["flights"]])
    json.dump(out, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
