#!/usr/bin/env python3
"""The kit's neutral format (data/benchmark/README.md, "Neutral format"):
every case has a JSON twin equal to its TOML file (read with Python's own
TOML reader, types kept), every twin is valid against the published
schema/case.schema.json, a twin broken on purpose is not; the results
schemas are valid schemas and what data/benchmark/write_results.py writes
is valid against its tier's schema, while the writer refuses a name the kit
does not know or a non-finite number.
With --coscad PATH, also that the case schema is the one coscad's key
registry gives now (scripts/make-benchmark-cases), so a key added to coscad
without regenerating the schema fails here.
Usage: benchmark_schema_check.py [--coscad PATH] [KIT_DIR] (default: the source tree's)."""
import copy
import json
import math
import os
import sys
import tempfile
import tomllib

from jsonschema import Draft202012Validator

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
args = sys.argv[1:]
COSCAD = None
if args[:1] == ["--coscad"]:
    COSCAD, args = args[1], args[2:]
KIT = args[0] if args else os.path.join(ROOT, "data", "benchmark")
REGENERATE = "regenerate the twins and schemas with scripts/make-benchmark-cases --json-only"
sys.path.insert(0, KIT)
import write_results  # noqa: E402

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def schema(name):
    with open(os.path.join(KIT, "schema", name)) as f:
        s = json.load(f)
    Draft202012Validator.check_schema(s)
    return Draft202012Validator(s)


case_schema = schema("case.schema.json")
cases = sorted(f[:-5] for f in os.listdir(os.path.join(KIT, "cases")) if f.endswith(".toml"))
twins = sorted(f[:-5] for f in os.listdir(os.path.join(KIT, "cases")) if f.endswith(".json"))
check(cases == twins, "every case has one JSON twin and every twin a case: %s vs %s"
      % (sorted(set(cases) ^ set(twins)), ""))
check(len(cases) >= 26, "at least 26 cases (16 full, 10 kinematic), got %d" % len(cases))
for name in cases:
    with open(os.path.join(KIT, "cases", name + ".toml"), "rb") as f:
        toml_doc = tomllib.load(f)
    with open(os.path.join(KIT, "cases", name + ".json")) as f:
        twin = json.load(f)
    # json.dumps tells 3 from 3.0, so the types are compared too.
    check(json.dumps(twin, sort_keys=True) == json.dumps(toml_doc, sort_keys=True),
          "%s.json is not %s.toml" % (name, name))
    errors = [e.message for e in case_schema.iter_errors(twin)]
    check(not errors, "%s.json against case.schema.json: %s" % (name, errors[:3]))

# The schema can fail: out of range, a wrong type, an unknown key, a
# missing required key, a bad segment.
base = json.load(open(os.path.join(KIT, "cases", "basic_cycloidal.json")))
broken = {
    "speed_rpm out of range": lambda c: c.__setitem__("speed_rpm", -1500.0),
    "cycles not an integer": lambda c: c.__setitem__("cycles", "3"),
    "an unknown key": lambda c: c["follower"].__setitem__("mass_lb", 0.75),
    "no speed_rpm": lambda c: c.pop("speed_rpm"),
    "a segment of an unknown kind": lambda c: c["program"]["segment"][0].__setitem__("kind", "pause"),
    "an unknown motion": lambda c: c["program"].__setitem__("motion", "cubic"),
}
for what, edit in broken.items():
    c = copy.deepcopy(base)
    edit(c)
    check(any(True for _ in case_schema.iter_errors(c)), "case.schema.json accepts a case with %s" % what)

# The writer's output is valid against its tier's schema.
results = {t: schema("results.%s.schema.json" % t) for t in ("full", "one_mass", "two_mass", "kinematics")}
with tempfile.TemporaryDirectory() as tmp:
    angles = [0.1 * k for k in range(3600)]
    write_results.write_kinematics(tmp, "k", angles, {"lift_m": [0.0] * 3600}, cost={"cpu_time_s": 0.1}, tool="t")
    write_results.write_dynamic(tmp, "f", "full", angles, {c: [0.0] * 3600 for c in write_results.TRACE_COLUMNS},
                                criteria={"rms_deviation_m_per_s2": 1.0, "jump": {"rise": False, "return": False},
                                          "contact_force_N": {"rise_max": 800.0}}, cost={"steps": 10})
    write_results.write_dynamic(tmp, "o", "one_mass", flights=[{"lift_off": {"cam_angle_deg": 95.9},
                                                               "duration_deg": 0.7}],
                                separation_speed_rpm=1480.0, residual_vibration={"amplitude_m": 1e-6})
    for name, tier in (("k", "kinematics"), ("f", "full"), ("o", "one_mass")):
        doc = json.load(open(os.path.join(tmp, name + ".json")))
        errors = [e.message for e in results[tier].iter_errors(doc)]
        check(not errors, "write_results' %s-tier JSON against its schema: %s" % (tier, errors))
        check(any(True for _ in results[tier].iter_errors(dict(doc, tier="nonsense"))),
              "results.%s.schema.json accepts a wrong tier" % tier)
    header = [l for l in open(os.path.join(tmp, "k.csv")) if not l.startswith("#")][0].strip()
    check(header == "cam_angle_deg,lift_m", "the kinematic CSV header: %r" % header)
    for what, call in {
        "an unknown column": lambda: write_results.write_kinematics(tmp, "x", angles, {"lift_mm": [0.0] * 3600}),
        "a NaN": lambda: write_results.write_kinematics(tmp, "x", angles, {"lift_m": [math.nan] * 3600}),
        "angles not increasing": lambda: write_results.write_kinematics(tmp, "x", [0.0, 0.0], {"lift_m": [0, 0]}),
        "a flight in the full tier": lambda: write_results.write_dynamic(tmp, "x", "full", flights=[]),
    }.items():
        try:
            call()
            failures.append("write_results accepted %s" % what)
        except write_results.ResultsError:
            pass

if COSCAD:
    # Each twin is the case `coscad simulate --json` echoes from its TOML
    # file (run as kinematic, which is instant; the echo of every other key
    # is the same), file names as the case file gives them.
    import subprocess
    for name in cases:
        toml_path = os.path.join(KIT, "cases", name + ".toml")
        with open(os.path.join(KIT, "cases", name + ".json")) as f:
            twin = json.load(f)
        run = subprocess.run([COSCAD, "simulate", toml_path, "--set", "analysis=kinematic", "--no-timing",
                              "--json", "-"], capture_output=True, text=True)
        if run.returncode != 0:
            check(False, "coscad simulate %s: %s" % (name, run.stderr.strip()))
            continue
        echo = json.loads(run.stdout)["case"]
        echo["analysis"] = twin["analysis"]
        # The echo writes where the segments come from; a case file written
        # before it did (the 16 full-tier cases) leaves out "given", the
        # meaning of its absence.
        if echo["program"].get("segments_source") == "given" and "segments_source" not in twin["program"]:
            del echo["program"]["segments_source"]
        for table, key in (("lift_error", "file"), ("program", "table_file")):
            if key in echo.get(table, {}):
                echo[table][key] = os.path.relpath(echo[table][key], os.path.join(KIT, "cases"))
        check(json.dumps(echo, sort_keys=True) == json.dumps(twin, sort_keys=True),
              "%s.json is not the case coscad simulate --json echoes from %s.toml" % (name, name))
    import runpy
    maker = runpy.run_path(os.path.join(ROOT, "scripts", "make-benchmark-cases"), run_name="schema_check")
    with open(os.path.join(KIT, "schema", "case.schema.json")) as f:
        check(f.read() == maker["case_schema_text"](COSCAD),
              "schema/case.schema.json is not what coscad's key registry gives now")

for f in failures:
    print("FAIL:", f)
if failures:
    print("(if the cases or coscad's keys changed: %s)" % REGENERATE)
print("%d cases checked against the schema, %d failures" % (len(cases), len(failures)))
sys.exit(1 if failures else 0)
