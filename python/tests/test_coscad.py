"""The Python module against the command line: the same JSON names and the
same numbers to the bit (one build, one engine), NumPy traces keyed by the
CSV columns, the CLI's messages for bad input, and Fig. 6.2 drawn from
coscad.simulate. Run by ctest (test python_module) with PYTHONPATH at the
build tree's python/ and COSCAD naming the build's CLI."""

import csv
import io
import json
import os
import pathlib
import subprocess
import sys
import threading
import warnings

import numpy as np
import pytest

import coscad

CLI = os.environ["COSCAD"]
SOURCE = pathlib.Path(os.environ["COSCAD_SOURCE"])
WORK = pathlib.Path(os.environ.get("COSCAD_WORK", "pytest_work"))
WORK.mkdir(parents=True, exist_ok=True)


def cli(*args, expect=0):
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    assert p.returncode == expect, p.stderr
    return p


def cli_json(verb, *args):
    return json.loads(cli(verb, *args, "--json", "-").stdout)


def without_timing(j):
    j = json.loads(json.dumps(j))
    j["solver"].pop("wall_time_s", None)
    return j


def test_version_is_the_project_version():
    cmake = (SOURCE / "CMakeLists.txt").read_text()
    assert f"project(coscad VERSION {coscad.__version__} " in cmake


def test_simulate_equals_cli_to_the_bit():
    sets = {"program.motion": "modified_sine", "speed_rpm": 1900}
    r = coscad.simulate(sets=sets)
    csv_path = WORK / "ms1900.csv"
    want = cli_json("simulate", "--set", "program.motion=modified_sine", "--set", "speed_rpm=1900",
                    "--no-timing", "--csv", str(csv_path))
    assert without_timing(r.json) == want  # names, nesting and every number
    assert r.criteria == want["criteria"]
    assert r.criteria["contact_force_N"]["rise_max"] == want["criteria"]["contact_force_N"]["rise_max"]
    assert r.solver["method"] == "rk4" and r.case == want["case"] and r.events == want["events"]
    assert_trace_is_the_csv(r, csv_path)
    force = r.trace["contact_force_N"]
    assert isinstance(force, np.ndarray) and force.dtype == np.float64 and force.shape == (3600,)


def assert_trace_is_the_csv(r, csv_path):
    """Every column of r.trace equals the CLI's --csv column (names, order, values)."""
    rows = list(csv.reader(io.StringIO(csv_path.read_text())))
    header, body = rows[0], rows[1:]
    assert list(r.trace) == header
    for i, name in enumerate(header):
        column = r.trace[name]
        assert column.shape == (len(body),), name
        if name == "segment":
            assert column.dtype.kind == "U" and list(column) == [row[i] for row in body]
        else:
            # An empty cell (spring_margin where nothing is to be held) is NaN in the trace.
            want = np.array([float(row[i]) if row[i] else np.nan for row in body])
            assert column.dtype == np.float64 and np.array_equal(column, want, equal_nan=True), name


def test_trace_of_other_programs_and_the_kinematic_analysis():
    # A program with a lift table, a rise and a return without dwells (the
    # reported cycle starts in the return, as the shaft's twist puts the cam
    # just short of 360 deg: kinds met in another order than the basic
    # data's), and a run without states (kinematic).
    mixed = SOURCE / "data" / "cases" / "mixed_program.toml"
    no_dwell = WORK / "no_dwell.toml"
    no_dwell.write_text("".join(f'[[program.segment]]\nkind = "{kind}"\nend_deg = {end}\n' for kind, end in
                                    [("rise", 150.0), ("return", 360.0)]))
    cases = [(str(mixed), {}, [str(mixed)]),
             (str(no_dwell), {}, [str(no_dwell)]),
             (None, {"analysis": "kinematic"}, ["--set", "analysis=kinematic"])]
    for i, (case, sets, args) in enumerate(cases):
        csv_path = WORK / f"trace_{i}.csv"
        r = coscad.simulate(case, sets)
        want = cli_json("simulate", *args, "--no-timing", "--csv", str(csv_path))
        assert without_timing(r.json) == want
        assert_trace_is_the_csv(r, csv_path)
        if case == str(no_dwell):
            assert r.trace["segment"][0] == "return" and "rise" in r.trace["segment"]
    # The numeric columns are read-only views on one block the result owns,
    # each over its own part.
    first, second = r.trace["time_s"], r.trace["cam_angle_deg"]
    assert first.base is not None and first.base is second.base
    assert not np.shares_memory(first, second)
    with pytest.raises(ValueError, match="read-only"):
        first[:] = -1.0


def test_simulate_profile_names_the_pieces_of_the_call():
    r = coscad.simulate()
    p = coscad._coscad.last_simulate_profile()
    assert p["run_ms"] == pytest.approx(r.solver["wall_time_s"] * 1e3, rel=1e-12)
    assert 0 < p["run_ms"] <= p["simulate_ms"] < p["total_ms"]
    parts = ["case_ms", "stability_ms", "simulate_ms", "json_ms", "trace_ms", "arrays_ms", "document_ms"]
    assert all(p[k] >= 0 for k in parts)
    assert sum(p[k] for k in parts) == pytest.approx(p["total_ms"], rel=1e-12)


def test_case_as_file_and_as_dict():
    path = SOURCE / "data" / "cases" / "thesis_basic.toml"
    sets = {"solver.method": "rk45", "cycles": 1, "spring.stiffness_N_per_m": 2.5e4}
    from_file = coscad.simulate(str(path), sets)
    want = cli_json("simulate", str(path), "--set", "solver.method=rk45", "--set", "cycles=1",
                    "--set", "spring.stiffness_N_per_m=25000", "--no-timing")
    assert without_timing(from_file.json) == want
    # The resolved case fed back as a dict gives the same run.
    again = coscad.simulate(from_file.case)
    assert again.case == from_file.case and again.criteria == from_file.criteria


def test_theory_equals_cli():
    sets = {"program.motion": "polynomial_345", "follower.mass_kg": 0.4, "solver.method": "cvode"}
    assert coscad.theory(sets=sets) == cli_json("theory", "--set", "program.motion=polynomial_345",
                                                "--set", "follower.mass_kg=0.4", "--set", "solver.method=cvode")


def test_small_montecarlo_equals_cli():
    sets = {"lift_error.mode": "simulated", "solver.method": "rk45", "cycles": 1}
    mc = coscad.montecarlo(sets=sets, samples=4, seed=3, threads=2)
    want = cli_json("montecarlo", "--set", "lift_error.mode=simulated", "--set", "solver.method=rk45",
                    "--set", "cycles=1", "--samples", "4", "--seed", "3", "--threads", "2")
    assert mc.json == want
    rms = mc.samples["rms_deviation_m_per_s2"]
    assert isinstance(rms, np.ndarray) and rms.shape == (4,)
    assert rms.mean() == pytest.approx(want["criteria"]["rms_deviation_m_per_s2"]["mean"], rel=1e-15)


def test_sweep_and_jump_speed_equal_cli():
    sets = {"solver.method": "rk45", "cycles": 1}
    got = coscad.sweep("speed_rpm", [1500, 1700.5], sets=sets)
    assert got == cli_json("sweep", "speed_rpm=1500,1700.5", "--set", "solver.method=rk45", "--set", "cycles=1")
    js = coscad.jump_speed(sets=sets, resolution_rpm=50)
    assert js == cli_json("jump-speed", "--set", "solver.method=rk45", "--set", "cycles=1", "--resolution", "50")


def test_validate_and_keys():
    v = coscad.validate("analytic")
    want = cli_json("validate", "--suite", "analytic", "--no-timing")
    assert v == want and v["failed"] == 0 and v["passed"] == len(v["checks"]) - v["explained"]
    keys = {k["name"]: k for k in coscad.keys()}
    assert keys["follower.mass_kg"]["default"] == coscad.simulate(sets={"analysis": "kinematic"}).case[
        "follower"]["mass_kg"]
    assert "kg" in keys["follower.mass_kg"]["expected"]
    for row in cli("keys").stdout.splitlines()[2:]:
        assert row.split("`")[1] in keys


def test_input_errors_carry_the_cli_message():
    cases = [
        ({"sets": {"follower.mass_kg": -1}}, ("simulate", "--set", "follower.mass_kg=-1")),
        ({"sets": {"speed_rpm": "abc"}}, ("simulate", "--set", "speed_rpm=abc")),
        ({"sets": {"gravity": 9.81}}, ("simulate", "--set", "gravity=9.81")),
        ({"case": "missing.toml"}, ("simulate", "missing.toml")),
    ]
    for kwargs, args in cases:
        message = cli(*args, expect=2).stderr.strip().removeprefix("coscad: error: ")
        with pytest.raises(coscad.InputError) as e:
            coscad.simulate(**kwargs)
        assert str(e.value) == message
        assert isinstance(e.value, ValueError)
    with pytest.raises(coscad.InputError, match="case: follower.mass_kg: expected a number in"):
        coscad.simulate({"follower": {"mass_kg": -1}})
    with pytest.raises(coscad.InputError, match=r"case: \[nosuch\]|case: nosuch"):
        coscad.simulate({"nosuch": {"a": 1}})
    with pytest.raises(coscad.InputError):
        coscad.simulate(sets={"speed_rpm": object()})
    with pytest.raises(coscad.InputError):
        coscad.simulate(case=42)
    with pytest.raises(coscad.InputError):
        coscad.montecarlo(samples=3)  # no random lift error
    with pytest.raises(coscad.InputError):
        coscad.montecarlo(sets={"lift_error.mode": "simulated"}, samples=0)
    with pytest.raises(coscad.InputError):
        coscad.validate("nosuch")
    with pytest.raises(coscad.InputError):
        coscad.jump_speed(resolution_rpm=0)


def test_solver_failure_raises_solver_error():
    sets = {"solver.step_deg": 0.5, "solver.output_step_deg": 0.5}
    message = cli("simulate", "--set", "solver.step_deg=0.5", "--set", "solver.output_step_deg=0.5",
                  expect=4).stderr.strip().splitlines()[-1].removeprefix("coscad: error: ")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(coscad.SolverError) as e:
            coscad.simulate(sets=sets)
    assert str(e.value) == message
    assert "not finite at t = " in message and "nominal cam angle" in message and "last good state" in message
    assert any("stability limit" in str(w.message) for w in caught)  # the CLI's warning, as a Python warning


def test_threads_run_cases_in_parallel_and_agree():
    sets = {"solver.method": "rk45", "cycles": 1}
    alone = coscad.simulate(sets=sets).criteria
    out = [None, None]

    def run(i):
        out[i] = coscad.simulate(sets=sets).criteria

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == [alone, alone]


def test_fig_6_2_example_draws_the_figure():
    png = WORK / "fig_6_2.png"
    png.unlink(missing_ok=True)
    subprocess.run([sys.executable, str(SOURCE / "examples" / "python" / "fig_6_2.py"), str(png)], check=True,
                   env={**os.environ, "MPLBACKEND": "Agg"})
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    import matplotlib.image
    image = matplotlib.image.imread(str(png))
    assert image.shape[0] >= 300 and image.shape[1] >= 400
    # Two curves and axes on a white page: many colours, not a blank canvas.
    colours = np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 20
