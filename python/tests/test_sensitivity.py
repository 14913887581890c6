"""coscad.sensitivity against `coscad sensitivity --json`: the same JSON to
the bit (one engine), and the CLI's message for a bad key. Run by ctest
(test python_module) with COSCAD naming the build's CLI."""

import json
import os
import subprocess

import pytest

import coscad

CLI = os.environ["COSCAD"]


def test_sensitivity_equals_cli():
    args = ["--keys", "follower.mass_kg,spring.stiffness_N_per_m", "--criteria", "contact_force_N.rise_max",
            "--set", "cycles=1", "--json", "-"]
    p = subprocess.run([CLI, "sensitivity", *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    got = coscad.sensitivity(keys=["follower.mass_kg", "spring.stiffness_N_per_m"],
                             criteria="contact_force_N.rise_max", sets={"cycles": 1})
    assert got == json.loads(p.stdout)
    rows = got["criteria"]["contact_force_N.rise_max"]["keys"]
    # sorted by influence: the spring rate moves the peak force more than the follower mass
    assert [r["key"] for r in rows] == ["spring.stiffness_N_per_m", "follower.mass_kg"]
    # the error estimate: tiny for the spring rate; for the follower mass the
    # peak moves to the next grid sample, and the error says by how much
    assert rows[0]["error"] < 1e-6 * abs(rows[0]["derivative"]) and not rows[0]["argmax_moved"]
    assert rows[1]["argmax_moved"] and rows[1]["error"] < 0.02 * abs(rows[1]["derivative"])


def test_sensitivity_bad_key():
    with pytest.raises(coscad.InputError) as e:
        coscad.sensitivity(keys="follower.mas_kg")
    assert str(e.value) == "--keys: expected a case key of `coscad keys` (a number), got 'follower.mas_kg'"
    with pytest.raises(coscad.InputError):
        coscad.sensitivity(keys=[3])
