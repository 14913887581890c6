#!/usr/bin/env python3
"""Fig. 6.2 of the thesis from coscad.simulate: flexibility effects on the
follower acceleration, cycloidal motion, 1500 rpm (the basic data). Draws
the follower's acceleration and the theoretical (rigid) one over the
reported cam cycle.

    PYTHONPATH=build/python python3 examples/python/fig_6_2.py fig_6_2.png
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import coscad

out = sys.argv[1] if len(sys.argv) > 1 else "fig_6_2.png"
r = coscad.simulate(sets={"program.motion": "cycloidal", "speed_rpm": 1500})
angle = r.trace["cam_angle_deg"]
fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
ax.plot(angle, r.trace["follower_accel_m_per_s2"], lw=0.9, label="follower (7-DOF model)")
ax.plot(angle, r.trace["theoretical_accel_m_per_s2"], lw=1.2, ls="--", label="theoretical (rigid)")
ax.set_xlabel("cam angle (deg)")
ax.set_ylabel("acceleration (m/s$^2$)")
ax.set_title("Fig. 6.2 - flexibility effects on follower acceleration, cycloidal, 1500 rpm")
ax.set_xlim(0, 360)
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(out, metadata={"Software": None})
print(f"rms deviation {r.criteria['rms_deviation_m_per_s2']:.6g} m/s^2; written {out}")
