"""Per-call overhead of Model.rnea from Python on the 39-DoF template: the time
per call from Python minus the time per call of the same C++ function in a C++
loop inside the same module (same build, same state). Goal: <= 2 us.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python_rnea.py

Use a Release build (scripts/demo makes build/release/python): under the
sanitizers of build/asan both figures are meaningless. Prints the medians of
REPEATS runs of CALLS calls each.
"""

import statistics
import time

import numpy as np

import bodytwin as bt

CALLS, REPEATS = 20000, 15

model = bt.fullbody_template()
rng = np.random.default_rng(7)
q, qd, qdd = (rng.uniform(-0.5, 0.5, model.nv) for _ in range(3))
rnea = model.rnea


def python_loop():
    start = time.perf_counter()
    for _ in range(CALLS):
        rnea(q, qd, qdd)
    return (time.perf_counter() - start) / CALLS


python_loop()  # warm-up
py_times, cpp_times = [], []
for _ in range(REPEATS):  # interleaved, so that a busy moment of the machine hits both alike
    py_times.append(python_loop())
    cpp_times.append(model._time_rnea(q, qd, qdd, CALLS))
py_s, cpp_s = statistics.median(py_times), statistics.median(cpp_times)
print(f"rnea, 39-DoF template, median of {REPEATS} x {CALLS} calls:")
print(f"  from Python        {py_s * 1e6:7.3f} us/call")
print(f"  C++ loop           {cpp_s * 1e6:7.3f} us/call")
print(f"  Python overhead    {(py_s - cpp_s) * 1e6:7.3f} us/call (goal <= 2 us)")
