#!/usr/bin/env python3
"""Cross-check of the references with a solver nobody here wrote: on every catalogue
problem, one scipy solver at a tight tolerance (drivers.run_scipy, the accepted-step call
after each step) over the problem's whole window, against the committed reference, in the
measures of benchmarks/problems/catalogue.py, beside the reference's own error estimate
(its distance from the Newmark check). Writes benchmarks/results/external_cross_check.csv.

    PYTHONPATH=build/bench/python benchmarks/external/cross_check.py [--budget S] [NAME ...]
"""
import argparse
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "problems"))
import catalogue  # noqa: E402
import drivers  # noqa: E402
import railquake  # noqa: E402

# The solver and rtol per problem, the tightest each affords in minutes (the work-precision
# tables): Radau on the small ones and the flange-regime car, LSODA on the beam (Radau's
# error test on all 160 velocities makes it slow there), BDF on the derailing car and the
# coupled case. atol = 1e-3 rtol.
CHOICE = {"fryba": ("lsoda", 1e-7), "rocking_block": ("radau", 1e-8), "yielding_block": ("radau", 1e-8),
          "car_flange": ("radau", 1e-7), "car_derailment": ("bdf", 1e-6), "coupled_sub_case": ("bdf", 1e-5)}
FIELDS = ["problem", "solver", "rtol", "status", "cpu_s", "steps", "scd_end", "scd_max", "err_mm",
          "reference_scd_end", "reference_err_mm", "message"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--budget", type=float, default=3600.0)
    ap.add_argument("names", nargs="*")
    a = ap.parse_args()
    path = os.path.join(HERE, "..", "results", "external_cross_check.csv")
    old = {}
    if os.path.exists(path):
        with open(path) as f:
            old = {r["problem"]: r for r in csv.DictReader(f)}
    for name in a.names or list(CHOICE):
        solver, rtol = CHOICE[name]
        meta, ref_t, ref_names, ref_vals = catalogue.load_reference(name)
        p = railquake.Problem(name)
        ch = catalogue.channels(p.observable_names)
        r = drivers.run_scipy(p, solver, rtol, rtol * 1e-3, catalogue.INTERVAL[name], cpu_budget=a.budget)
        ok = r.status == "ok"
        e = catalogue.measures(r.t, r.obs[:, ch], ref_t, ref_vals) if ok else ("", "", "")
        est = meta["error_estimate"]
        old[name] = {"problem": name, "solver": solver, "rtol": f"{rtol:.0e}", "status": r.status,
                     "cpu_s": f"{r.cpu:.4g}", "steps": r.steps,
                     "scd_end": f"{e[0]:.3f}" if ok else "", "scd_max": f"{e[1]:.3f}" if ok else "",
                     "err_mm": f"{e[2]:.4g}" if ok else "", "reference_scd_end": f"{est['scd_end']:.3f}",
                     "reference_err_mm": f"{est['err_mm']:.4g}", "message": r.message[:200]}
        print(old[name], flush=True)
        with open(path + ".tmp", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            for k in CHOICE:
                if k in old:
                    w.writerow(old[k])
        os.replace(path + ".tmp", path)


if __name__ == "__main__":
    main()
