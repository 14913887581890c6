#!/usr/bin/python3
"""Checks of `coscad plot` for tests/cli_plot.cmake (standard library only).

    plot_checks.py strip RUN.csv OUT.csv
        OUT.csv: RUN.csv without the columns below (a trace as an older
        coscad wrote it).
    plot_checks.py extend RUN.json RUN.csv OUT.csv
        OUT.csv: RUN.csv with those of the columns the SVAJ, contact-stress
        and spring-margin figures read that it lacks, computed here from the
        trace's own columns (for traces written before simulate wrote them):
          theoretical_lift_m            lift_m (the run has no lift error)
          theoretical_velocity_m_per_s  central differences of lift_m over the
                                        cam's angle cam_angle_actual_deg (the
                                        angle lift_m is read at), times the
                                        nominal speed
          theoretical_jerk_m_per_s3     the same of theoretical_accel_m_per_s2
          contact_stress_Pa             1e6 sqrt(contact_force_N / 1 N): a
                                        stand-in, for the figure to be drawn
          spring_force_N                derived.preload_N + k lift_m (the
                                        spring's static force, k =
                                        case.spring.stiffness_N_per_m)
          spring_required_force_N       -(follower + roller mass) times the
                                        theoretical acceleration: a stand-in
          spring_margin                 their ratio, empty where the required
                                        force is <= 0
    plot_checks.py svaj RUN.json OUT.csv DIR
        DIR/traces/drawn.json against closed forms of the cycloidal basic
        program (docs/model.md section 5.1): lift 0 .. h, velocity
        +-2 h w / beta, acceleration +-2 pi h w^2 / beta^2, jerk
        +-4 pi^2 h w^3 / beta^3 (h the total rise, beta the stroke's angle,
        w the nominal speed); the contact-force axis including 0; the least
        spring margin drawn equal to the least of OUT.csv's; segments as
        case.program.segment; breaks as lift_tables[i].breaks_deg.
    plot_checks.py titles DIR TEXT [SEGMENTS [TOLERANCE_DEG]]
        every title in DIR/traces/drawn.json contains TEXT; with SEGMENTS
        (e.g. "0,20,140,160,250,340,360") the figures shade those boundaries
        (within TOLERANCE_DEG, default 0); the contact-force axis includes 0.
    plot_checks.py lift_error DIR
        the lift-error figure was drawn and is not empty (a curve away from 0).

Prints what it checked; exits 1 with one line per problem.
"""

import csv
import json
import math
import os
import sys

# Central differences on the 0.5 deg output grid of the test err by about
# (2 pi dtheta / beta)^2 / 6 = 1.1e-4 of a cycloidal peak (dtheta = 0.5 deg,
# beta = 120 deg), and a grid point misses the peak's angle by at most the
# shaft twist (< 0.1 deg): 1e-3 of the peak covers both.
PEAK_RTOL = 1e-3
# The lift is drawn in mm from lift_m, whose upper dwell is h exactly.
LIFT_ATOL_MM = 1e-9


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


NEW_COLUMNS = ("theoretical_lift_m", "theoretical_velocity_m_per_s", "theoretical_jerk_m_per_s3",
               "contact_stress_Pa", "spring_force_N", "spring_required_force_N", "spring_margin")


def strip(csv_path, out_path):
    with open(csv_path, encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if c not in NEW_COLUMNS]
    with open(out_path, "w", encoding="utf-8", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows([[r[i] for i in keep] for r in rows])
    print(f"plot_checks: {out_path}: {len(rows[0]) - len(keep)} columns removed")
    return 0


def extend(run_path, csv_path, out_path):
    run = load(run_path)
    omega = run["case"]["speed_rpm"] * 2.0 * math.pi / 60.0
    k = run["case"]["spring"]["stiffness_N_per_m"]
    preload = run["derived"]["preload_N"]
    mass = run["case"]["follower"]["mass_kg"] + run["case"]["follower"]["roller_mass_kg"]
    with open(csv_path, encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    col = {c: i for i, c in enumerate(header)}
    n = len(body)
    # the rows in order of the cam's angle, one cycle: neighbours wrap
    order = sorted(range(n), key=lambda i: float(body[i][col["cam_angle_actual_deg"]]))
    angle = [math.radians(float(body[i][col["cam_angle_actual_deg"]])) for i in order]

    def derivative(name):
        y = [float(body[i][col[name]]) for i in order]
        out = [0.0] * n
        for j in range(n):
            da = (angle[(j + 1) % n] - angle[j - 1]) % (2.0 * math.pi)
            out[order[j]] = (y[(j + 1) % n] - y[j - 1]) / da * omega
        return out

    velocity = derivative("lift_m")
    jerk = derivative("theoretical_accel_m_per_s2")
    added = [c for c in NEW_COLUMNS if c not in col]
    for i, r in enumerate(body):
        lift = float(r[col["lift_m"]])
        spring = preload + k * lift
        required = -mass * float(r[col["theoretical_accel_m_per_s2"]])
        value = {"theoretical_lift_m": r[col["lift_m"]], "theoretical_velocity_m_per_s": repr(velocity[i]),
                 "theoretical_jerk_m_per_s3": repr(jerk[i]),
                 "contact_stress_Pa": repr(1e6 * math.sqrt(max(float(r[col["contact_force_N"]]), 0.0))),
                 "spring_force_N": repr(spring), "spring_required_force_N": repr(required),
                 "spring_margin": repr(spring / required) if required > 0.0 else ""}
        r += [value[c] for c in added]
    with open(out_path, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header + added)
        w.writerows(body)
    print(f"plot_checks: {out_path}: {n} rows, {len(added)} columns added")
    return 0


def drawn(folder):
    return {r["name"]: r for r in load(os.path.join(folder, "traces", "drawn.json"))}


def near(got, want, rtol):
    return abs(got - want) <= rtol * abs(want)


def svaj(run_path, csv_path, folder):
    run = load(run_path)
    figures = drawn(folder)
    problems = []
    program = run["case"]["program"]
    h = program["lift_m"]
    ends = [0.0] + [s["end_deg"] for s in program["segment"]]
    rise = next(s for s in program["segment"] if s["kind"] == "rise")
    i = program["segment"].index(rise)
    beta = math.radians(ends[i + 1] - ends[i])
    w = run["case"]["speed_rpm"] * 2.0 * math.pi / 60.0
    want = {"lift": (0.0, 1000.0 * h),
            "velocity": (-2.0 * h * w / beta, 2.0 * h * w / beta),
            "acceleration": (-2.0 * math.pi * h * w ** 2 / beta ** 2, 2.0 * math.pi * h * w ** 2 / beta ** 2),
            "jerk": (-4.0 * math.pi ** 2 * h * w ** 3 / beta ** 3, 4.0 * math.pi ** 2 * h * w ** 3 / beta ** 3)}
    panels = figures["svaj"]["panels"]
    for p in panels:
        name = p["series"][0]["label"]
        lo, hi = p["series"][0]["range"]
        wlo, whi = want[name]
        if name == "lift":
            ok = abs(lo - wlo) <= LIFT_ATOL_MM and abs(hi - whi) <= LIFT_ATOL_MM
        else:
            ok = near(lo, wlo, PEAK_RTOL) and near(hi, whi, PEAK_RTOL)
        if not ok:
            problems.append(f"svaj {name}: drawn {lo:.9g} .. {hi:.9g}, closed form {wlo:.9g} .. {whi:.9g}")
        else:
            print(f"plot_checks: svaj {name} {lo:.6g} .. {hi:.6g} (closed form {wlo:.6g} .. {whi:.6g})")
    if [p["series"][0]["label"] for p in panels] != ["lift", "velocity", "acceleration", "jerk"]:
        problems.append(f"svaj: panels {[p['series'][0]['label'] for p in panels]}")
    if figures["svaj"]["size_px"] != [900, 900] or figures["spring_margin"]["size_px"] != [900, 700]:
        problems.append("svaj / spring_margin: not 900 x 900 / 900 x 700 px")
    lo, hi = figures["contact_force"]["panels"][0]["y_limits"]
    if not lo <= 0.0 < hi:
        problems.append(f"contact_force: axis {lo:g} .. {hi:g} N leaves out 0")
    lo, hi = figures["contact_stress"]["panels"][0]["y_limits"]
    if not lo <= 0.0 < hi:
        problems.append(f"contact_stress: axis {lo:g} .. {hi:g} MPa leaves out 0")
    with open(csv_path, encoding="utf-8", newline="") as f:
        margins = [float(r["spring_margin"]) for r in csv.DictReader(f) if r["spring_margin"]]
    got = figures["spring_margin"]["panels"][1]["series"][0]["range"]
    if got is None or got[0] != min(margins):
        problems.append(f"spring_margin: least margin drawn {got}, least in the trace {min(margins)!r}")
    segments = [[a, b] for a, b in zip(ends, ends[1:])]
    breaks = sorted(b for t in run.get("lift_tables", []) for b in t.get("breaks_deg", []))
    for name in ("svaj", "acceleration"):
        if [s[:2] for s in figures[name]["segments"]] != segments:
            problems.append(f"{name}: segments {figures[name]['segments']}, case.program.segment gives {segments}")
        if figures[name]["breaks"] != breaks:
            problems.append(f"{name}: breaks {figures[name]['breaks']}, the run's lift tables give {breaks}")
    return problems


def titles(folder, text, segments=None, tolerance_deg="0"):
    problems = []
    figures = drawn(folder)
    if "contact_force" in figures:
        lo, hi = figures["contact_force"]["panels"][0]["y_limits"]
        if not lo <= 0.0 < hi:
            problems.append(f"contact_force: axis {lo:g} .. {hi:g} N leaves out 0")
    for name, r in figures.items():
        if text not in r["title"]:
            problems.append(f"{name}: title {r['title']!r} lacks {text!r}")
        if segments:
            ends = [float(x) for x in segments.split(",")]
            got = [s[0] for s in r["segments"]] + [r["segments"][-1][1]]
            if len(got) != len(ends) or any(abs(g - e) > float(tolerance_deg) + 1e-9 for g, e in zip(got, ends)):
                problems.append(f"{name}: segment boundaries {got}, expected {ends}")
    return problems


def lift_error(folder):
    figures = drawn(folder)
    if "lift_error" not in figures:
        return ["lift_error: not drawn"]
    lo, hi = figures["lift_error"]["panels"][0]["series"][0]["range"]
    if not (lo < 0.0 < hi):
        return [f"lift_error: curve {lo:g} .. {hi:g} mm, expected one on both sides of 0"]
    return []


def main(argv):
    mode, args = argv[1], argv[2:]
    if mode == "extend":
        return extend(*args)
    if mode == "strip":
        return strip(*args)
    problems = {"svaj": svaj, "titles": titles, "lift_error": lift_error}[mode](*args)
    for p in problems:
        print(f"plot_checks: {mode}: {p}")
    if not problems:
        print(f"plot_checks: {mode}: passed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
