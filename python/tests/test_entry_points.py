"""Every entry point checks and runs a case the same way (engine/setup.h:
one resolution step): the benchmark kit's cases and seeded random
mutations of case keys, through the command line and through the Python
module, give identical results (the same JSON to the bit) or identical
errors (the same class of failure and the same message). Run by ctest
(test python_module) with COSCAD naming the build's CLI."""

import json
import math
import os
import pathlib
import random
import subprocess

import coscad

CLI = os.environ["COSCAD"]
SOURCE = pathlib.Path(os.environ["COSCAD_SOURCE"])
KIT = SOURCE / "data" / "benchmark" / "cases"


def without_timing(j):
    j = json.loads(json.dumps(j))
    j["solver"].pop("wall_time_s", None)
    return j


def through_cli(case, sets):
    args = [CLI, "simulate"] + ([str(case)] if case else [])
    for key, value in sets.items():
        args += ["--set", f"{key}={coscad._text(key, value)}"]
    p = subprocess.run(args + ["--json", "-", "--no-timing"], capture_output=True, text=True)
    last = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
    if p.returncode == 0:
        return ("result", json.loads(p.stdout))
    kinds = {2: "input", 4: "solver"}
    assert p.returncode in kinds, f"exit {p.returncode}: {p.stderr}"  # never an internal error or a crash
    return (kinds[p.returncode], last.removeprefix("coscad: error: "))


def through_python(case, sets):
    try:
        return ("result", without_timing(coscad.simulate(str(case) if case else None, sets).json))
    except coscad.InputError as e:
        return ("input", str(e))
    except coscad.SolverError as e:
        return ("solver", str(e))


def test_every_kit_case_is_the_same_through_the_cli_and_python():
    cases = sorted(KIT.glob("*.toml"))
    assert len(cases) >= 16
    for case in cases:
        cli = through_cli(case, {})
        assert cli[0] == "result", (case.name, cli)
        assert through_python(case, {}) == cli, case.name


def mutation(rng, keys):
    """One case key set to a value a user might give: in range, at or past
    an end of it, of the wrong sign, not a number, or of the wrong type."""
    key = rng.choice(keys)
    name, default = key["name"], key["default"]
    if isinstance(default, bool):
        return name, rng.choice([True, False, "maybe"])
    if isinstance(default, str):
        choices = key["expected"].removeprefix("one of ").split() if key["expected"].startswith("one of") else []
        return name, rng.choice(choices + ["nosuch"]) if choices else "nosuch.csv"
    if isinstance(default, (int, float)):
        base = float(default) if default else 1.0
        return name, rng.choice([base * rng.uniform(0.5, 1.5), -base, 0.0, base * 1e12, math.nan, "fast"])
    return name, rng.uniform(-1, 1)


def test_random_key_mutations_give_the_same_result_or_error():
    rng = random.Random(21)  # fixed: the same 20 mutations every run
    keys = [k for k in coscad.keys() if k["default"] is not None and not k["name"].startswith("program.segment")]
    outcomes = set()
    for _ in range(20):
        sets = {"cycles": 1, "solver.method": "rk45"}
        name, value = mutation(rng, keys)
        sets[name] = value
        cli = through_cli(None, sets)
        assert through_python(None, sets) == cli, (name, value, cli[0])
        outcomes.add(cli[0])
    assert "input" in outcomes and "result" in outcomes  # the draw covers both


def test_a_table_case_with_no_segments_raises_input_error():
    table = str(SOURCE / "data" / "cases" / "valve_cam_0p5deg.csv")
    case = {"program": {"motion": "table", "table_file": table, "segment": []}}
    try:
        coscad.simulate(case)
    except coscad.InputError as e:
        assert str(e) == "program.segment: expected at least one segment covering 0-360 deg, got none"
    else:
        raise AssertionError("no InputError")
    toml = pathlib.Path(os.environ.get("COSCAD_WORK", ".")) / "empty_segments.toml"
    toml.parent.mkdir(parents=True, exist_ok=True)
    toml.write_text(f'[program]\nmotion = "table"\ntable_file = "{table}"\nsegment = []\n')
    assert through_cli(toml, {}) == ("input", "program.segment: expected at least one segment covering 0-360 deg, got none")


def test_rtol_below_what_the_solver_accepts_is_an_input_error():
    for method in ("rk45", "dop853"):
        kind, message = through_cli(None, {"solver.method": method, "solver.rtol": 1e-17})
        assert kind == "input"
        assert message.startswith(f"solver.rtol: expected a number in [2.220446049250313e-14, 0.1) for solver.method = {method}")
        assert through_python(None, {"solver.method": method, "solver.rtol": 1e-17}) == (kind, message)
