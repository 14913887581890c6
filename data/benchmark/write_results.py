#!/usr/bin/env python3
"""Writes a submission to the coscad benchmark kit (data/benchmark/README.md,
"What a tool submits"), standard library only: import it from any Python
program, or copy it. Names and units are checked as they are written, so a
folder it writes is one `coscad compare FOLDER` reads.

    import write_results as wr
    wr.write_kinematics("out", "kinematics_cycloidal", angles_deg,
                        {"lift_m": lifts, "acceleration_m_per_s2": accels},
                        cost={"cpu_time_s": 0.02})
    wr.write_dynamic("out", "basic_cycloidal", tier="full", cam_angle_deg=angles_deg,
                     traces={"follower_accel_m_per_s2": a, "contact_force_N": f, "cam_torque_N_m": t},
                     criteria={"rms_deviation_m_per_s2": 30.6, "jump": {"rise": False, "return": False}})
    wr.write_dynamic("out", "one_mass_jump", tier="one_mass",
                     flights=[{"lift_off": {"cam_angle_deg": 95.9}, "duration_deg": 0.71,
                               "separation_max_m": 6.8e-7, "recontact_velocity_m_per_s": 0.043}],
                     separation_speed_rpm=1480.0)

The JSON written follows data/benchmark/schema/results.TIER.schema.json.
Every number must be finite; angles strictly increasing; a name the kit
does not know is refused with the name and the names it knows.
"""
import json
import math
import os

TIERS = ("full", "one_mass", "two_mass", "kinematics")

# The kinematic tier's CSV columns and their units (any subset).
KINEMATIC_COLUMNS = {
    "lift_m": "m", "velocity_m_per_s": "m/s", "acceleration_m_per_s2": "m/s^2", "jerk_m_per_s3": "m/s^3",
    "pressure_angle_deg": "deg", "pitch_radius_of_curvature_m": "m", "surface_radius_of_curvature_m": "m",
    "pitch_x_m": "m", "pitch_y_m": "m", "surface_x_m": "m", "surface_y_m": "m",
}
# The dynamic tiers' trace columns.
TRACE_COLUMNS = {"follower_accel_m_per_s2": "m/s^2", "contact_force_N": "N", "cam_torque_N_m": "N m"}
CRITERIA = {
    "rms_deviation_m_per_s2": None,
    "contact_force_N": ("rise_max", "rise_min", "upper_dwell_max", "return_max", "return_min"),
    "cam_torque_N_m": ("rise_max", "return_min"),
    "jump": ("rise", "return"),
}
FLIGHT_NUMBERS = ("duration_deg", "separation_max_m", "recontact_velocity_m_per_s")
COST = ("cpu_time_s", "steps", "rhs_evaluations")
DERIVED = ("preload_N", "cam_mass_kg", "cam_inertia_kg_m2", "contact_stiffness_base_N_per_m")


class ResultsError(ValueError):
    """A value the kit would not read, with its name, what is expected and what was given."""


def _fail(name, expected, got):
    raise ResultsError("%s: expected %s, got %s" % (name, expected, got))


def _number(name, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        _fail(name, "a finite number", repr(v))
    return float(v) if isinstance(v, float) else v


def _known(name, given, known):
    for k in given:
        if k not in known:
            _fail(name, "one of " + ", ".join(sorted(known)), repr(k))


def _write_csv(path, comment, angles, columns):
    n = len(angles)
    if n < 2:
        _fail("cam_angle_deg", "at least 2 angles", n)
    for i, a in enumerate(angles):
        _number("cam_angle_deg[%d]" % i, a)
        if i and not a > angles[i - 1]:
            _fail("cam_angle_deg[%d]" % i, "increasing angles (after %r)" % angles[i - 1], repr(a))
    for c, values in columns.items():
        if len(values) != n:
            _fail(c, "%d values (one per angle)" % n, len(values))
        for i, v in enumerate(values):
            _number("%s[%d]" % (c, i), v)
    names = list(columns)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        for line in comment.splitlines():
            f.write("# %s\n" % line)
        f.write(",".join(["cam_angle_deg"] + names) + "\n")
        for i in range(n):
            f.write(",".join(repr(float(x)) for x in [angles[i]] + [columns[c][i] for c in names]) + "\n")
    os.replace(tmp, path)


def _write_json(path, doc):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=2, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def _cost(cost):
    if cost is None:
        return None
    _known("cost", cost, COST)
    return {k: _number("cost." + k, v) for k, v in cost.items()}


def write_kinematics(folder, case, cam_angle_deg, columns, cost=None, tool=""):
    """FOLDER/CASE.csv with cam_angle_deg and the given kinematic columns
    (a dict name -> list, any subset of KINEMATIC_COLUMNS); FOLDER/CASE.json
    with `tier` and `cost` (and `tool`) when cost or tool is given."""
    _known("columns", columns, KINEMATIC_COLUMNS)
    if not columns:
        _fail("columns", "at least one of " + ", ".join(KINEMATIC_COLUMNS), "none")
    os.makedirs(folder, exist_ok=True)
    units = ", ".join("%s %s" % (c, KINEMATIC_COLUMNS[c]) for c in columns)
    _write_csv(os.path.join(folder, case + ".csv"), "%s, kinematic tier%s. Units: cam_angle_deg deg, %s."
               % (case, " (" + tool + ")" if tool else "", units), list(cam_angle_deg), dict(columns))
    if cost is not None or tool:
        doc = {"tier": "kinematics"}
        if tool:
            doc["tool"] = tool
        if cost is not None:
            doc["cost"] = _cost(cost)
        _write_json(os.path.join(folder, case + ".json"), doc)


def _criteria(name, tree):
    _known(name, tree, CRITERIA)
    out = {}
    for k, v in tree.items():
        fields = CRITERIA[k]
        if fields is None:
            out[k] = _number(name + "." + k, v)
            continue
        if not isinstance(v, dict):
            _fail(name + "." + k, "an object with " + ", ".join(fields), repr(v))
        _known(name + "." + k, v, fields)
        if k == "jump":
            for f, b in v.items():
                if not isinstance(b, bool):
                    _fail("%s.jump.%s" % (name, f), "true or false", repr(b))
            out[k] = dict(v)
        else:
            out[k] = {f: _number("%s.%s.%s" % (name, k, f), x) for f, x in v.items()}
    return out


def write_dynamic(folder, case, tier="full", cam_angle_deg=None, traces=None, criteria=None, extrema=None,
                  flights=None, separation_speed_rpm=None, residual_vibration=None, derived=None, cost=None,
                  tool=""):
    """A dynamic tier's submission: FOLDER/CASE.csv when traces are given
    (all three columns of TRACE_COLUMNS, on cam_angle_deg), and FOLDER/CASE.json
    with whatever else is given. The reduced tiers (one_mass, two_mass) may
    give any subset; the full tier wants the traces and the criteria."""
    if tier not in TIERS or tier == "kinematics":
        _fail("tier", "full, one_mass or two_mass", repr(tier))
    os.makedirs(folder, exist_ok=True)
    if traces is not None:
        _known("traces", traces, TRACE_COLUMNS)
        for c in TRACE_COLUMNS:
            if c not in traces:
                _fail("traces", "the columns " + ", ".join(TRACE_COLUMNS), "no " + c)
        if cam_angle_deg is None:
            _fail("cam_angle_deg", "the drive angles of the traces", "none")
        _write_csv(os.path.join(folder, case + ".csv"), "%s, %s tier%s. Units: deg, m/s^2, N, N m."
                   % (case, tier, " (" + tool + ")" if tool else ""), list(cam_angle_deg),
                   {c: traces[c] for c in TRACE_COLUMNS})
    doc = {"tier": tier}
    if tool:
        doc["tool"] = tool
    if criteria is not None:
        doc["criteria"] = _criteria("criteria", criteria)
    if extrema is not None:
        doc["extrema"] = _criteria("extrema", extrema)
    if flights is not None:
        if tier == "full":
            _fail("flights", "the one_mass or two_mass tier", "tier full")
        out = []
        for i, fl in enumerate(flights):
            name = "flights[%d]" % i
            _known(name, fl, ("lift_off",) + FLIGHT_NUMBERS)
            f = {k: _number(name + "." + k, fl[k]) for k in FLIGHT_NUMBERS if k in fl}
            if "lift_off" in fl:
                _known(name + ".lift_off", fl["lift_off"], ("cam_angle_deg",))
                f["lift_off"] = {"cam_angle_deg": _number(name + ".lift_off.cam_angle_deg",
                                                          fl["lift_off"]["cam_angle_deg"])}
            out.append(f)
        doc["flights"] = out
    if separation_speed_rpm is not None:
        doc["separation_speed_rpm"] = _number("separation_speed_rpm", separation_speed_rpm)
    if residual_vibration is not None:
        _known("residual_vibration", residual_vibration, ("amplitude_m", "frequency_Hz"))
        doc["residual_vibration"] = {k: _number("residual_vibration." + k, v)
                                     for k, v in residual_vibration.items()}
    if derived is not None:
        _known("derived", derived, DERIVED)
        doc["derived"] = {k: _number("derived." + k, v) for k, v in derived.items()}
    if cost is not None:
        doc["cost"] = _cost(cost)
    _write_json(os.path.join(folder, case + ".json"), doc)
