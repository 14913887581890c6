#!/usr/bin/python3
"""Runs the independent Python model of bench/peer_scipy_model.py over the
benchmark kit and writes a submission folder for `coscad compare`
(data/benchmark/README.md, "What a tool submits").

The model is a separate implementation of the thesis's 7-DOF system (scipy's
solve_ivp, no code shared with coscad). It covers what it implements: the
cycloidal, parabolic, simple harmonic, 3-4-5, 4-5-6-7 and user polynomial
laws (textbook closed forms), any program of rises, dwells and returns, return-spring surge
on with the stiffness-proportional damping split, no lift error, the dynamic
analysis. A case outside that is listed as not covered and not written, so
compare shows it as "not submitted".

Usage: bench/peer_submission.py OUT_DIR [--case NAME]... [--rtol R] [--atol A]
       [--perturb FACTOR]   (scales the contact force trace and criteria: a
                             submission that must fail, for the tests)
"""
import argparse
import json
import os
import sys
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import peer_scipy_model as peer  # noqa: E402

KIT = os.path.join(os.path.dirname(HERE), "data", "benchmark")


def parameters(case):
    """The model's parameter dict for a kit case, or (None, reason)."""
    if case.get("model", {}).get("kind", "seven_dof") != "seven_dof":
        return None, "only the seven-degree-of-freedom model (the full tier)"
    prog = case["program"]
    spring, fol, cam, cs = case["spring"], case["follower"], case["cam"], case["camshaft"]
    if case["analysis"] != "dynamic":
        return None, "only the dynamic analysis"
    if case["lift_error"]["mode"] != "none":
        return None, "no lift error"
    motions = {seg.get("motion", prog["motion"]) for seg in prog["segment"] if seg["kind"] != "dwell"}
    known = {"cycloidal", "parabolic", "simple_harmonic", "polynomial_345", "polynomial_4567", "user_polynomial"}
    if not motions <= known:
        return None, "not the laws it implements (case has %s)" % ", ".join(sorted(motions - known))
    if not spring["surge"] or spring["damping_split"] != "stiffness_proportional" \
            or spring["irs0_lumped_mass_fraction"] != 0.0:
        return None, "only the surging spring chain with the stiffness-proportional split"
    kinds = {"dwell": 0, "rise": 1, "return": -1}
    segments = tuple((kinds[s["kind"]], s["end_deg"], s.get("lift_m", prog["lift_m"]), s.get("motion", prog["motion"]))
                     for s in prog["segment"])
    p = dict(
        speed_rpm=case["speed_rpm"],
        base_circle_diameter_m=cam["base_circle_diameter_m"], roller_diameter_m=cam["roller_diameter_m"],
        thickness_m=cam["thickness_m"], offset_m=cam["offset_m"], density_kg_per_m3=cam["density_kg_per_m3"],
        contact_eta_m2_per_N=cam["contact_eta_m2_per_N"], contact_radius_cap_m=cam["contact_radius_cap_m"],
        cs_mass_kg=cs["mass_kg"], cs_inertia_kg_m2=cs["inertia_kg_m2"], K_vs=cs["transverse_stiffness_N_per_m"],
        C_vs=cs["transverse_damping_N_s_per_m"], K_sf=cs["torsional_stiffness_N_m_per_rad"],
        C_sf=cs["torsional_damping_N_m_s_per_rad"], C_b=cs["bearing_damping_N_m_s_per_rad"],
        M_r=fol["roller_mass_kg"], M_f=fol["mass_kg"], K_f=fol["stiffness_N_per_m"], zeta_f=fol["damping_ratio"],
        guide_a_m=fol["guide_a_m"], guide_b_m=fol["guide_b_m"], C_cb=fol["friction_coefficient"],
        F_w=fol["work_load_N"],
        K_rs=spring["stiffness_N_per_m"], M_rs=spring["mass_kg"], zeta_rs=spring["damping_ratio"],
        delta_rs=spring["initial_compression_m"],
        lift_m=prog["lift_m"], motion=prog["motion"],
        polynomial_coefficients=prog.get("polynomial_coefficients", ()), segments=segments)
    return p, ""


def drop_none(tree):
    return {k: (drop_none(v) if isinstance(v, dict) else v) for k, v in tree.items() if v is not None}


def coscad_names(c):
    """The model's criteria under the kit's (coscad's) names."""
    return drop_none({
        "rms_deviation_m_per_s2": c["rms_deviation"],
        "speed_variation_pct": c["speed_variation_pct"],
        "contact_force_N": {"rise_max": c["contact_force_rise_max"], "rise_min": c["contact_force_rise_min"],
                            "upper_dwell_max": c["contact_force_upper_dwell_max"],
                            "return_max": c["contact_force_return_max"],
                            "return_min": c["contact_force_return_min"]},
        "cam_torque_N_m": {"rise_max": c["cam_torque_rise_max"], "return_min": c["cam_torque_return_min"]},
        "jump": {"rise": c["jump_rise"], "return": c["jump_return"]},
    })


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--case", action="append", default=[])
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--perturb", type=float, default=1.0)
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    names = a.case or sorted(f[:-5] for f in os.listdir(os.path.join(KIT, "cases")) if f.endswith(".toml"))
    for name in names:
        with open(os.path.join(KIT, "cases", name + ".toml"), "rb") as f:
            case = tomllib.load(f)
        p, why = parameters(case)
        if p is None:
            print("%-28s not covered: %s" % (name, why))
            continue
        model = peer.make_model(p)
        cpu = time.process_time()
        r = peer.simulate(model, a.rtol, a.atol, case["cycles"])
        cpu = time.process_time() - cpu
        if a.perturb != 1.0:
            r["contact_force_N"] = [x * a.perturb for x in r["contact_force_N"]]
            for k in list(r["criteria"]):
                if k.startswith("contact_force") and r["criteria"][k] is not None:
                    r["criteria"][k] *= a.perturb
        with open(os.path.join(a.out, name + ".csv"), "w") as g:
            g.write("# bench/peer_submission.py: scipy solve_ivp RK45 rtol %g atol %g\n" % (a.rtol, a.atol))
            g.write("cam_angle_deg,follower_accel_m_per_s2,contact_force_N,cam_torque_N_m\n")
            for k in range(len(r["t"])):
                g.write("%r,%r,%r,%r\n" % (round(0.1 * k, 10), r["follower_accel_m_per_s2"][k],
                                           r["contact_force_N"][k], r["cam_torque_N_m"][k]))
        doc = {"tool": "bench/peer_scipy_model.py (scipy solve_ivp RK45)",
               "criteria": coscad_names(r["criteria"]),
               "derived": r["derived"],
               "cost": {"cpu_time_s": cpu, "rhs_evaluations": r["nfev"]}}
        with open(os.path.join(a.out, name + ".json"), "w") as g:
            json.dump(doc, g, indent=1)
        print("%-28s written (%.2f s CPU, %d rhs evaluations)" % (name, cpu, r["nfev"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
