#!/usr/bin/python3
"""Scores a one_mass tier submission against this fixture's references
(reference/NAME.json, the rigid closed forms of bench/rigid_one_mass.py),
the way the tier contract scores the kit's one_mass tier: `flights` flight
by flight in order (the first at least) and `separation_speed_rpm`; what
the submission omits is listed as not submitted.

It stands in for `coscad compare` until the kit's one_mass cases and their
per-tier scoring are in data/benchmark; tests/cli_siconos_submission.cmake
switches to them with KIT=benchmark.

Tolerances (both sides rigid, so they measure Siconos's time stepping and
the event read-out, measured within 2e-6 deg and 1e-6 relative at a
0.005 deg step, 1.3e-5 on the separation speed at 0.1 rpm resolution):
lift-off angle 0.001 deg, flight duration, largest gap and re-contact
velocity 1e-4 relative, separation speed 1e-4 relative.

Usage: score.py SUBMISSION_DIR [--reference-dir DIR]; exit 1 when a check fails.
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOL = {  # quantity: (kind, tolerance)
    "lift_off.cam_angle_deg": ("abs", 1e-3),
    "duration_deg": ("rel", 1e-4),
    "separation_max_m": ("rel", 1e-4),
    "recontact_velocity_m_per_s": ("rel", 1e-4),
    "separation_speed_rpm": ("rel", 1e-4),
}


def value(d, dotted):
    for part in dotted.split("."):
        d = d[part]
    return d


def check(rows, name, quantity, sub, ref, key):
    kind, tol = TOL[key]
    dev = sub - ref if kind == "abs" else (sub - ref) / ref
    ok = abs(dev) <= tol
    rows.append(ok)
    print("%-4s %-56s %14.8g %14.8g %10.2e %8.0e %s" % ("pass" if ok else "fail", "%s.%s" % (name, quantity),
                                                         sub, ref, dev, tol, kind))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("submission")
    ap.add_argument("--reference-dir", default=os.path.join(HERE, "reference"))
    a = ap.parse_args(argv)
    rows = []
    print("%-4s %-56s %14s %14s %10s %8s" % ("", "check", "submitted", "reference", "deviation", "tol"))
    for f in sorted(os.listdir(a.reference_dir)):
        if not f.endswith(".json"):
            continue
        name = f[:-5]
        with open(os.path.join(a.reference_dir, f)) as g:
            ref = json.load(g)
        path = os.path.join(a.submission, f)
        if not os.path.exists(path):
            print("     %-56s not submitted" % name)
            continue
        try:
            with open(path) as g:
                sub = json.load(g)
        except (OSError, ValueError) as e:
            print("fail %-56s unreadable: %s" % (name, e))
            rows.append(False)
            continue
        if "separation_speed_rpm" in sub:
            check(rows, name, "separation_speed_rpm", sub["separation_speed_rpm"], ref["separation_speed_rpm"],
                  "separation_speed_rpm")
        else:
            print("     %-56s not submitted" % (name + ".separation_speed_rpm"))
        flights = sub.get("flights")
        if flights is None:
            print("     %-56s not submitted" % (name + ".flights"))
            continue
        if len(flights) < len(ref["flights"][:1]) or (flights and not ref["flights"]):
            print("fail %-56s %d submitted, %d in the reference" % (name + ".flights", len(flights),
                                                                    len(ref["flights"])))
            rows.append(False)
            continue
        for i, (fs, fr) in enumerate(zip(flights, ref["flights"])):
            for key in ("lift_off.cam_angle_deg", "duration_deg", "separation_max_m", "recontact_velocity_m_per_s"):
                try:
                    v = value(fs, key)
                except (KeyError, TypeError):
                    print("     %-56s not submitted" % ("%s.flights.%d.%s" % (name, i + 1, key)))
                    continue
                check(rows, name, "flights.%d.%s" % (i + 1, key), v, value(fr, key), key)
    print("%d passed, %d failed" % (sum(rows), len(rows) - sum(rows)))
    return 0 if all(rows) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
