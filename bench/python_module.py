#!/usr/bin/env python3
"""The Python module's cost and its GIL release (measured, never asserted).

1. Call overhead: coscad.simulate() on the basic case (RK4, three cycles;
   the result converted to dicts and NumPy arrays) against the CLI's own
   in-process simulate time of the same case (`coscad simulate --repeat N`,
   solver.wall_time_repeats_s: simulate_case alone, no process start, no
   output). Medians of N runs each.
2. GIL release: four basic RK45 runs on one thread, then on two threads
   (two runs each); the ratio is the speed-up threads get on two free
   cores. And a pure-Python thread counting while a run goes on.

Usage: PYTHONPATH=build/python python3 bench/python_module.py [build/bin/coscad] [N]
"""
import json
import statistics
import subprocess
import sys
import threading
import time

import coscad

cli = sys.argv[1] if len(sys.argv) > 1 else "build/bin/coscad"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 15

doc = json.loads(subprocess.run([cli, "simulate", "--repeat", str(n), "--json", "-"], check=True,
                                capture_output=True, text=True).stdout)
cli_s = statistics.median(doc["solver"]["wall_time_repeats_s"])
coscad.simulate()  # first touch of memory, as the CLI's first repeat
py_times = []
for _ in range(n):
    start = time.perf_counter()
    coscad.simulate()
    py_times.append(time.perf_counter() - start)
py_s = statistics.median(py_times)
print(f"basic case, median of {n}: CLI in-process simulate {cli_s * 1e3:.2f} ms, "
      f"coscad.simulate() {py_s * 1e3:.2f} ms, overhead {100 * (py_s / cli_s - 1):+.1f} %")

sets = {"solver.method": "rk45"}


def runs(k):
    for _ in range(k):
        coscad.simulate(sets=sets)


start = time.perf_counter()
runs(4)
one = time.perf_counter() - start
threads = [threading.Thread(target=runs, args=(2,)) for _ in range(2)]
start = time.perf_counter()
for t in threads:
    t.start()
for t in threads:
    t.join()
two = time.perf_counter() - start
print(f"four basic RK45 runs: one thread {one:.3f} s, two threads {two:.3f} s, speed-up {one / two:.2f}x")

# The GIL is free during a run: a pure-Python thread keeps counting while
# the main thread simulates (it would stand still if the GIL were held).
stop = False
count = [0]


def spin():
    while not stop:
        count[0] += 1


spinner = threading.Thread(target=spin)
spinner.start()
time.sleep(0.05)
before = count[0]
start = time.perf_counter()
coscad.simulate(sets=sets)
elapsed = time.perf_counter() - start
during = count[0] - before
stop = True
spinner.join()
print(f"a Python thread counted {during} times during one {elapsed * 1e3:.0f} ms RK45 run (GIL released)")
