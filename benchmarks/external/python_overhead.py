#!/usr/bin/env python3
"""The Python call path's overhead, side by side in one process: the same call (residual,
iteration matrix, explicit right-hand side) at the same state of four catalogue problems,
timed from C++ (the module's _cpp_seconds_per_call: the library called in a C++ loop,
thread CPU time) and through the module from Python (timeit, process CPU time); each the
best of 5 repeats of 2000 calls. The iteration matrix is timed twice from Python: as a
scipy.sparse.csc_matrix (`jacobian`) and as its values alone (`jacobian_values`).
benchmarks/bench_problem.cpp times the C++ calls with Google Benchmark as well
(benchmarks/results/problem_calls.csv). Writes benchmarks/results/python_overhead.csv.

    PYTHONPATH=build/bench/python benchmarks/external/python_overhead.py
"""
import csv
import os
import time
import timeit

import numpy as np

import railquake

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "..", "results")
NAMES = ["fryba", "rocking_block", "yielding_block", "car_flange"]


def main():
    rows = []
    for name in NAMES:
        p = railquake.Problem(name)
        y = p.y0 + 1e-4 * np.sin(1.0 + np.arange(p.n))
        yp = p.yp0
        t = p.t0 + 0.1 * (p.t_end - p.t0)
        calls = {"residual": lambda: p.residual(t, y, yp), "jacobian": lambda: p.jacobian(t, y, yp, 250.0),
                 "jacobian_values": lambda: p.jacobian_values(t, y, yp, 250.0), "rhs": lambda: p.rhs(t, y)}
        for call, fn in calls.items():
            n = 2000
            best = min(timeit.repeat(fn, number=n, repeat=5, timer=time.process_time)) / n
            base = call.replace("_values", "")
            c = min(p._p._cpp_seconds_per_call(base, t, y, yp, 250.0, n) for _ in range(5))
            rows.append({"problem": name, "call": call, "n": p.n, "nnz": p.nnz, "cpp_us": c * 1e6,
                         "python_us": best * 1e6, "overhead_us": (best - c) * 1e6, "ratio": best / c})
            print(f"{name:15s} {call:9s} C++ {c * 1e6:9.2f} us  Python {best * 1e6:9.2f} us  x{best / c:6.2f}")
    with open(os.path.join(RESULTS, "python_overhead.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})


if __name__ == "__main__":
    main()
