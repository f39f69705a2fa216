#!/usr/bin/env python3
"""Work precision of every integrator on the catalogue problems: the built-in IDA (rtol
1e-3 .. 1e-6, max order 2, displacement error test), Newmark and HHT-alpha (alpha -0.05)
at fixed steps, and scipy's Radau, BDF and LSODA on the explicit form (drivers.py), each
against the problem's committed reference (benchmarks/problems/<name>/reference.csv) in
the measures of benchmarks/problems/catalogue.py (scd at t_end and on the maxima, the
mm error), with its CPU time (the built-ins: the integrator's own thread CPU time; scipy:
process CPU time of the Python loop, the evaluations through the module included).
Failures are kept as failures (status failed / budget, with the message). One CSV per
problem, benchmarks/results/external_<name>.csv, in the columns of bench_integrators'
CSVs where they mean the same.

    PYTHONPATH=build/bench/python benchmarks/external/work_precision.py [--budget S] [NAME ...]
"""
import argparse
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "problems"))
import catalogue  # noqa: E402
import drivers  # noqa: E402
import railquake  # noqa: E402

IDA_RTOLS = [1e-3, 1e-4, 1e-5, 1e-6]
STEPS = {"fryba": [0.0019214058386251095 * f for f in (1, 0.5, 0.25)], "rocking_block": [1e-4, 5e-5, 2.5e-5],
         "yielding_block": [1e-3, 5e-4, 2.5e-4], "car_flange": [4e-4, 2e-4, 1e-4],
         "car_derailment": [4e-4, 2e-4, 1e-4], "coupled_sub_case": [2e-4]}
SCIPY_RTOLS = [1e-3, 1e-5]
FIELDS = ["problem", "method", "setting", "dofs", "simulated_s", "cpu_s", "status", "scd_end", "scd_max",
          "err_mm", "steps", "res_evals", "jac_evals", "lin_setups", "restarts", "message"]


def settings(name):
    for r in IDA_RTOLS:
        yield "ida", f"rtol={r:.0e}", lambda p, dt, r=r: drivers.run_builtin(p, "ida", dt, rtol=r, atol=r * 1e-3)
    for h in STEPS[name]:
        for fam in ("newmark", "hht"):
            yield fam, f"h={h:.3g}", lambda p, dt, h=h, fam=fam: drivers.run_builtin(p, fam, dt, step=h, max_halvings=6)
    for solver in ("radau", "bdf", "lsoda"):
        for r in SCIPY_RTOLS:
            yield f"scipy_{solver}", f"rtol={r:.0e}", \
                lambda p, dt, r=r, s=solver: drivers.run_scipy(p, s, r, r * 1e-3, dt, cpu_budget=BUDGET)


def main():
    global BUDGET
    ap = argparse.ArgumentParser()
    ap.add_argument("--budget", type=float, default=120.0, help="CPU seconds per scipy run (then: status budget)")
    ap.add_argument("names", nargs="*")
    a = ap.parse_args()
    BUDGET = a.budget
    for name in a.names or list(catalogue.INTERVAL):
        meta, ref_t, ref_names, ref_vals = catalogue.load_reference(name)
        p = railquake.Problem(name)
        ch = catalogue.channels(p.observable_names)
        assert [p.observable_names[k] for k in ch] == ref_names, name
        out = os.path.join(HERE, "..", "results", f"external_{name}.csv")
        with open(out + ".tmp", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            for method, setting, run in settings(name):
                r = run(p, catalogue.INTERVAL[name])
                e_end, e_max, e_mm = catalogue.measures(r.t, r.obs[:, ch] if len(r.t) else r.obs, ref_t, ref_vals)
                ok = r.status == "ok"
                row = {"problem": name, "method": method, "setting": setting, "dofs": p.n,
                       "simulated_s": f"{p.t_end - p.t0:.6g}", "cpu_s": f"{r.cpu:.4g}", "status": r.status,
                       "scd_end": f"{e_end:.3f}" if ok else "", "scd_max": f"{e_max:.3f}" if ok else "",
                       "err_mm": f"{e_mm:.4g}" if ok else "", "steps": r.steps, "res_evals": r.nfev,
                       "jac_evals": r.njev, "lin_setups": r.nlu, "restarts": r.restarts,
                       "message": r.message.replace("\n", " ")[:200] if not ok else ""}
                w.writerow(row)
                f.flush()
                print(" ".join(f"{row[k]}" for k in FIELDS[:10]), row["message"], flush=True)
        os.replace(out + ".tmp", out)


BUDGET = 120.0
if __name__ == "__main__":
    main()
