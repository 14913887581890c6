#!/usr/bin/env python3
"""How much a machined cam's lift error spreads the follower's vibration:
a Monte Carlo of simulated lift errors (cycloidal motion, 1500 rpm, the
basic data), with a progress line while it runs, and the nominal cam's
trace as a pandas DataFrame (Simulation.trace_frame()). Draws the RMS
deviation of the follower acceleration over the realisations (histogram)
beside the nominal run's contact force against cam angle. Ctrl-C stops the
Monte Carlo at once (KeyboardInterrupt).

    PYTHONPATH=build/python python3 examples/python/lift_error_spread.py spread.png [SAMPLES]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import coscad

out = sys.argv[1] if len(sys.argv) > 1 else "lift_error_spread.png"
samples = int(sys.argv[2]) if len(sys.argv) > 2 else 200


def progress(done, total):
    print(f"\rrealisations {done}/{total}", end="\n" if done == total else "", file=sys.stderr, flush=True)


nominal = coscad.simulate()
try:
    frame = nominal.trace_frame()  # pandas: one column per trace column
    contact = frame[["cam_angle_deg", "contact_force_N"]]
    print(contact.describe().loc[["min", "max"]].to_string())
    angle, force = contact["cam_angle_deg"], contact["contact_force_N"]
except ImportError as error:  # pandas is optional: the trace is a dict of NumPy arrays either way
    print(error, file=sys.stderr)
    angle, force = nominal.trace["cam_angle_deg"], nominal.trace["contact_force_N"]

mc = coscad.montecarlo(sets={"lift_error.mode": "simulated"}, samples=samples, seed=1, progress=progress)
rms = mc.samples["rms_deviation_m_per_s2"]
stats = mc.criteria["rms_deviation_m_per_s2"]

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=100)
left.hist(rms, bins=max(5, samples // 10), color="tab:blue", alpha=0.8)
left.axvline(nominal.criteria["rms_deviation_m_per_s2"], color="k", ls="--", label="no lift error")
left.axvline(stats["p50"], color="tab:red", label="median")
left.set_xlabel("RMS deviation of follower acceleration (m/s$^2$)")
left.set_ylabel("realisations")
left.set_title(f"{samples} simulated lift errors")
left.legend()
right.plot(angle, force, lw=0.9)
right.set_xlabel("cam angle (deg)")
right.set_ylabel("contact force (N)")
right.set_title("nominal cam, cycloidal, 1500 rpm")
right.set_xlim(0, 360)
right.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(out, metadata={"Software": None})
print(f"rms deviation: nominal {nominal.criteria['rms_deviation_m_per_s2']:.6g}, "
      f"p2.5 {stats['p2.5']:.6g}, p50 {stats['p50']:.6g}, p97.5 {stats['p97.5']:.6g} m/s^2; written {out}")
