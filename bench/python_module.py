#!/usr/bin/env python3
"""The Python module's cost and its GIL release (measured, never asserted).

1. Call overhead on the basic case (RK4, three cycles). Rounds alternate the
   two sides, N runs each, so a change of machine load falls on both:
   - CLI: `coscad simulate --repeat N` reports solver.wall_time_repeats_s,
     simulate_case's own timed region (excitation, cam check, model,
     integration, criteria, flights): no process start, and none of the
     work the CLI also does for every simulate outside that region (case
     resolution, the RK4 stability check, reading tables and validating
     the case, building the JSON document), nor its output.
   - Python: the whole `coscad.simulate()` call (time.perf_counter around
     it: arguments, all of the above, the trace, the conversion to dicts
     and NumPy arrays, the result object), with the module's own breakdown
     of the call (_coscad.last_simulate_profile()).
   Two overheads are printed:
   - strict: the whole call against the CLI's timed region alone (all the
     Python call does beyond that region counts, even the work the CLI
     also does untimed);
   - like for like (python_overhead_percent): both sides do the CLI's work
     for one simulate; the CLI side is its timed region plus the work it
     does outside it (resolution, stability check, tables and validation,
     JSON document), that work timed in the module, where the same
     functions run on the same case; the Python side is still the whole
     call. What remains is what Python adds: the trace columns, the
     conversion to Python objects, the call itself.
   Both from the medians over all rounds. And within each call: Python's
   own part against the CLI's work in that same call, which no change of
   load between runs can split (on a busy machine the two sides' medians
   drift by several percent from one run of this script to the next; on a
   quiet one the three should agree).
2. GIL release: K basic RK45 runs on one thread, then K/2 on each of two
   threads, then K/2 in each of two processes (forked, started before the
   clock, released together): the thread speed-up, the cores the threads
   used at once (process CPU time / wall time; a held GIL keeps it at 1),
   and the processes' speed-up as the machine's own available parallelism
   at that moment. Then, per heavy call, a pure-Python thread counting
   while it runs (it stands still while the GIL is held).

Usage: PYTHONPATH=build/python python3 bench/python_module.py [build/bin/coscad] [N] [ROUNDS]
"""
import json
import multiprocessing
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import coscad
from coscad import _coscad

cli = sys.argv[1] if len(sys.argv) > 1 else "build/bin/coscad"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 11
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 9
median = statistics.median
load = os.getloadavg()[0]
print(f"machine: {os.cpu_count()} cores, load average {load:.2f} at the start")

# 1. Overhead --------------------------------------------------------------
shared_keys = ["case_ms", "stability_ms", "untimed_ms", "json_ms"]  # the CLI's work outside its timing
python_keys = ["trace_ms", "arrays_ms", "document_ms", "wrapper_ms"]  # what only the Python call does


def cli_round():
    doc = json.loads(subprocess.run([cli, "simulate", "--repeat", str(n), "--json", "-"], check=True,
                                    capture_output=True, text=True).stdout)
    return [t * 1e3 for t in doc["solver"]["wall_time_repeats_s"]]


def python_round():
    calls = []
    for _ in range(n):
        start = time.perf_counter()
        coscad.simulate()
        call_ms = (time.perf_counter() - start) * 1e3
        p = _coscad.last_simulate_profile()
        p["call_ms"] = call_ms
        p["untimed_ms"] = p["simulate_ms"] - p["run_ms"]  # simulate_case outside its timed region
        p["wrapper_ms"] = call_ms - p["total_ms"]  # Python side: arguments, result object, the call
        p["shared_ms"] = sum(p[key] for key in shared_keys)
        p["python_ms"] = sum(p[key] for key in python_keys)
        calls.append(p)
    return calls


coscad.simulate()  # first touch of memory, as the CLI's first repeat
cli_ms, calls = [], []
for k in range(rounds):
    if k % 2 == 0:
        cli_ms += cli_round()
        calls += python_round()
    else:
        calls += python_round()
        cli_ms += cli_round()


def m(key):
    return median(p[key] for p in calls)


c, call, shared = median(cli_ms), m("call_ms"), m("shared_ms")
strict, fair = call / c - 1, call / (c + shared) - 1
within = median(p["python_ms"] / (p["run_ms"] + p["shared_ms"]) for p in calls)
print(f"\n1. basic case (RK4, 3 cycles), {rounds} alternating rounds of {n} runs (medians, ms)")
print(f"   CLI in-process simulate (simulate_case's timed region)     {c:8.3f}")
print(f"   coscad.simulate(), the whole call                          {call:8.3f}")
print(f"     of it, the same timed region (its solver.wall_time_s)    {m('run_ms'):8.3f}")
rows = [("case resolution (Python inputs read, case built)", "case_ms", "CLI too"),
        ("RK4 stability check", "stability_ms", "CLI too"),
        ("simulate_case outside its timed region (tables, checks)", "untimed_ms", "CLI too"),
        ("simulate_case's timed region", "run_ms", "CLI timed"),
        ("JSON document (simulation_to_json)", "json_ms", "CLI too"),
        ("trace columns (one block, column-major)", "trace_ms", "Python"),
        ("trace to NumPy (views on the block) and str column", "arrays_ms", "Python"),
        ("JSON document to dicts, warning", "document_ms", "Python"),
        ("Python side: arguments, call, result object", "wrapper_ms", "Python"),
        ("the CLI's work outside its timed region, in all", "shared_ms", "CLI too"),
        ("only the Python call's work, in all", "python_ms", "Python")]
print("   breakdown of the call:")
for label, key, who in rows:
    print(f"     {label:56s} {m(key):8.3f}  ({who})")
print(f"   the module's timed region / the CLI's: {m('run_ms') / c:.3f} (the same engine code)")
print(f"   overhead, strict (whole call / CLI timed region):                        {100 * strict:+.1f} %")
print(f"   overhead, like for like (whole call / CLI timed region + {shared:.3f} ms):    {100 * fair:+.1f} %")
print(f"   overhead, like for like within each call (Python's part / the CLI's):    {100 * within:+.1f} %")

# 2. GIL -------------------------------------------------------------------
sets = {"solver.method": "rk45"}
runs_k = 8


def runs(count):
    for _ in range(count):
        coscad.simulate(sets=sets)


def one_thread():
    wall, cpu = time.perf_counter(), time.process_time()
    runs(runs_k)
    return time.perf_counter() - wall, time.process_time() - cpu


def two_threads():
    threads = [threading.Thread(target=runs, args=(runs_k // 2,)) for _ in range(2)]
    wall, cpu = time.perf_counter(), time.process_time()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - wall, time.process_time() - cpu


def worker(go, count):
    go.wait()
    runs(count)


def two_processes():
    context = multiprocessing.get_context("fork")
    go = context.Event()
    processes = [context.Process(target=worker, args=(go, runs_k // 2)) for _ in range(2)]
    for p in processes:
        p.start()
    time.sleep(0.1)  # both forked and waiting
    wall = time.perf_counter()
    go.set()
    for p in processes:
        p.join()
    return time.perf_counter() - wall


runs(1)
one, two, procs = [], [], []
for k in range(rounds):
    one.append(one_thread())
    two.append(two_threads())
    procs.append(two_processes())
speedup = median(a[0] / b[0] for a, b in zip(one, two))
used = median(b[1] / b[0] for b in two)
proc_speedup = median(a[0] / p for a, p in zip(one, procs))
print(f"\n2. {runs_k} basic RK45 runs, {rounds} rounds (medians)")
print(f"   one thread {median(a[0] for a in one):.3f} s (CPU {median(a[1] for a in one):.3f} s), "
      f"two threads {median(b[0] for b in two):.3f} s (CPU {median(b[1] for b in two):.3f} s), "
      f"two processes {median(procs):.3f} s")
print(f"   cores the two threads used at once (CPU / wall): {used:.2f}")
print(f"   speed-up: two threads {speedup:.2f}x, two processes {proc_speedup:.2f}x "
      f"(the machine's free parallelism now)")

stop = False
count = [0]


def spin():
    while not stop:
        count[0] += 1


# validate over a data folder of two quick analytic specs (the whole
# analytic suite takes seconds).
small = pathlib.Path(tempfile.mkdtemp(prefix="coscad_bench_"))
data = pathlib.Path(coscad.data_dir())
for name in ["appendix_a12", "spring_modes"]:
    for sub, ext in [("validation", "toml"), ("analytic", "csv")]:
        (small / sub).mkdir(exist_ok=True)
        shutil.copy(data / sub / f"{name}.{ext}", small / sub)
spinner = threading.Thread(target=spin)
spinner.start()
time.sleep(0.05)
before, start = count[0], time.perf_counter()
time.sleep(0.1)
free_rate = (count[0] - before) / (time.perf_counter() - start)
heavy = [("simulate (RK45)", lambda: coscad.simulate(sets=sets)),
         ("theory", lambda: coscad.theory()),
         ("montecarlo (4 samples)", lambda: coscad.montecarlo(
             sets={"lift_error.mode": "simulated", "solver.method": "rk45", "cycles": 1}, samples=4, threads=1)),
         ("sweep (2 speeds)", lambda: coscad.sweep("speed_rpm", [1500, 1700], sets={"solver.method": "rk45",
                                                                                     "cycles": 1})),
         ("jump_speed", lambda: coscad.jump_speed(sets={"solver.method": "rk45", "cycles": 1},
                                                  resolution_rpm=50)),
         ("validate (2 specs)", lambda: coscad.validate("analytic", data=small))]
print(f"   a pure-Python thread counting alone: {free_rate / 1e6:.2f} M/s; during each call "
      f"(0 if the GIL were held):")
for name, call in heavy:
    # Repeated for 0.2 s at least: on a busy machine a short call may end
    # before the spinner is given a core.
    before, start, calls_made = count[0], time.perf_counter(), 0
    while calls_made == 0 or time.perf_counter() - start < 0.2:
        call()
        calls_made += 1
    elapsed = time.perf_counter() - start
    print(f"     {name:24s} {elapsed / calls_made * 1e3:8.1f} ms a call  {(count[0] - before) / elapsed / 1e6:.2f} M/s")
stop = True
spinner.join()
shutil.rmtree(small)

print(f"\nload average {os.getloadavg()[0]:.2f} at the end")
print(f"two_thread_speedup: {speedup:.2f}")
print(f"python_overhead_percent: {100 * fair:.1f}")
