#!/usr/bin/python3
"""coscad's full model driven toward the one-mass limit against a Siconos
submission of this fixture's cases (or of any one_mass cases).

The one-mass model is the limit of the full model (docs/model.md) with the
follower link, camshaft and shaft rigid and the spring without surge. The
case's [model] table is dropped and LIMIT set on the command line: five
keys. The camshaft is made heavy (mass 1e4 kg, inertia 1e3 kg m^2) rather
than stiff, which keeps its modes slow and the run explicit-friendly; the
transverse stiffness 1e13 N/m keeps its deflection below 1e-10 m; the
follower link 1e13 N/m is 10 times the stiffest contact here. Guide
friction is 0 in the cases already.

coscad's contact is Hertz-compliant; Siconos's is rigid. Only the cases
whose contact is near-rigid (cam.contact_eta_m2_per_N <= RIGID_ETA) are
checked against TOL; the others are printed with their difference (the
compliant contact rings at sqrt(K_h/m) after every jerk step, and the
lift-off moves with it). coscad's flights with a largest gap below
CHATTER_M (the contact's ringing opening it for a few hundredths of a
degree before the lift-off, at the ringing's amplitude) are not flights of
the rigid model and are skipped.

Usage: full_limit.py COSCAD SUBMISSION_DIR [--cases-dir DIR] [--jump-speed]
       (--jump-speed also runs `coscad jump-speed` toward the limit, about a
       minute per case); exit 1 when a checked quantity is out of tolerance.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
LIMIT = ["spring.surge=false", "camshaft.mass_kg=10000", "camshaft.inertia_kg_m2=1000",
         "camshaft.transverse_stiffness_N_per_m=1e13", "follower.stiffness_N_per_m=1e13"]
RIGID_ETA = 4.4e-15   # m^2/N: K_h about 1e11 N/m on the base circle, 300 times the one-mass rate
CHATTER_M = 1e-8
# Rigid Siconos against Hertz coscad at eta <= 4.4e-15 m^2/N. Measured
# against the rigid closed form (cycloidal at 2300 rpm, modified sine at
# 2600 rpm): at eta 4.4e-15 lift-off 0.071 and 0.011 deg earlier, duration
# +0.43 % and +0.037 %, largest gap +0.012 % and +0.016 %, re-contact
# velocity +0.008 % and +0.010 %, separation speed -0.18 % (modified sine);
# at 4.4e-16 every flight quantity within 3.5e-5. The tolerances cover the
# compliance left at that eta (lift-off and duration as the kit's one_mass
# tolerances, the gap, re-contact velocity and separation speed at about
# twice to five times the differences), not numerical error: Siconos is
# within 2e-6 of the closed forms.
TOL = {"lift_off.cam_angle_deg": ("abs", 0.1), "duration_deg": ("rel", 1e-2),
       "separation_max_m": ("rel", 1e-3), "recontact_velocity_m_per_s": ("rel", 1e-3),
       "separation_speed_rpm": ("rel", 5e-3)}


def strip_model(text):
    out, skip = [], False
    for line in text.splitlines():
        if line.strip().startswith("["):
            skip = line.strip() == "[model]"
        if not skip:
            out.append(line)
    return "\n".join(out) + "\n"


def coscad_json(coscad, args):
    r = subprocess.run([coscad] + args + ["--json", "-"], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("coscad %s failed (%d): %s" % (" ".join(args), r.returncode, r.stderr.strip()))
    return json.loads(r.stdout)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("coscad")
    ap.add_argument("submission")
    ap.add_argument("--cases-dir", default=os.path.join(HERE, "cases"))
    ap.add_argument("--jump-speed", action="store_true")
    a = ap.parse_args(argv)
    sets = [x for k in LIMIT for x in ("--set", k)]
    rows = []
    print("%-7s %-58s %14s %14s %10s" % ("", "quantity", "siconos", "coscad limit", "deviation"))
    with tempfile.TemporaryDirectory() as tmp:
        for f in sorted(os.listdir(a.cases_dir)):
            if not (f.startswith("one_mass_") and f.endswith(".toml")):
                continue
            name = f[:-5]
            sub_path = os.path.join(a.submission, name + ".json")
            if not os.path.exists(sub_path):
                print("        %-58s not submitted" % name)
                continue
            with open(sub_path) as g:
                sub = json.load(g)
            with open(os.path.join(a.cases_dir, f)) as g:
                text = g.read()
            rigid = tomllib.loads(text)["cam"]["contact_eta_m2_per_N"] <= RIGID_ETA
            case = os.path.join(tmp, f)
            with open(case, "w") as g:
                g.write(strip_model(text))
            sim = coscad_json(a.coscad, ["simulate", case, "--no-timing"] + sets)
            flights = [fl for fl in sim["flights"] if fl.get("landed") and fl["separation_max_m"] >= CHATTER_M]
            pairs = []
            if sub.get("flights") and flights:
                for key in ("lift_off.cam_angle_deg", "duration_deg", "separation_max_m",
                            "recontact_velocity_m_per_s"):
                    s, c = sub["flights"][0], flights[0]
                    for part in key.split("."):
                        s, c = s[part], c[part]
                    pairs.append(("flights.1." + key, key, s, c))
            elif bool(sub.get("flights")) != bool(flights):
                print("fail    %-58s siconos %d, coscad %d" % (name + ".flights", len(sub.get("flights", [])),
                                                                 len(flights)))
                rows.append(False)
            if a.jump_speed and "separation_speed_rpm" in sub:
                js = coscad_json(a.coscad, ["jump-speed", case, "--resolution", "0.25", "--set", "cycles=1"] + sets)
                pairs.append(("separation_speed_rpm", "separation_speed_rpm", sub["separation_speed_rpm"],
                              js["onset_rpm"]))
            for label, key, s, c in pairs:
                kind, tol = TOL[key]
                dev = s - c if kind == "abs" else (s - c) / c
                if rigid:
                    ok = abs(dev) <= tol
                    rows.append(ok)
                    verdict = "pass" if ok else "fail"
                else:
                    verdict = "info"
                print("%-7s %-58s %14.8g %14.8g %10.2e %s%s" % (verdict, name + "." + label, s, c, dev, kind,
                                                              "" if rigid else " (compliant contact)"))
    print("%d passed, %d failed" % (sum(rows), len(rows) - sum(rows)))
    return 0 if all(rows) and rows else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
