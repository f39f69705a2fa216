#!/usr/bin/python3
"""Work-precision and scaling figures from bench_integrators' CSV files.

usage: benchmarks/plot_integrators.py [RESULTS_DIR]   (default benchmarks/results)

Reads integrators*.csv (work precision; bench_integrators writes one per problem) and, when
present, scaling.csv; writes
work_precision_<problem>.png/.svg (CPU time against the error of the maximum, left, and
against the history error, right; one line per setting family, failures left out and
listed in the title) and scaling.png/.svg. Needs matplotlib (Debian: python3-matplotlib).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

results = sys.argv[1] if len(sys.argv) > 1 else "benchmarks/results"


def number(text):
    try:
        v = float(text)
    except ValueError:
        return math.nan
    return v


def load(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]


rows = []
for name in sorted(os.listdir(results)):
    if name.startswith("integrators") and name.endswith(".csv"):
        rows += load(os.path.join(results, name))
problems = []
for r in rows:
    if r["problem"] not in problems:
        problems.append(r["problem"])

for problem in problems:
    mine = [r for r in rows if r["problem"] == problem and r["method"] not in ("reference", "reference_check")]
    families = []
    for r in mine:
        if r["method"] not in families:
            families.append(r["method"])
    failed = [f"{r['method']} {r['setting']}" for r in mine if r["status"] != "ok"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    for ax, column, label in ((axes[0], "err_peak_mm", "error of the maximum wheel lateral displacement [mm]"),
                              (axes[1], "err_hist_mm", "max error of the history over the output grid [mm]")):
        for fam in families:
            pts = [(number(r[column]), number(r["cpu_s"])) for r in mine
                   if r["method"] == fam and r["status"] == "ok"]
            pts = [(e, c) for e, c in pts if e > 0 and c > 0 and math.isfinite(e) and math.isfinite(c)]
            if not pts:
                continue
            style = "--" if fam.startswith(("newmark", "hht")) else "-"
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, marker="o", ms=3, label=fam)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label if problem != "block" else label.replace("wheel lateral", "block"))
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("CPU time of the integration [s]")
    if problem == "coupled":
        for ax in axes:
            ax.axvline(1.0, color="grey", lw=0.8)
    axes[1].legend(fontsize=7, loc="upper right")
    title = f"work precision: {problem}"
    if failed:
        title += f"  (failed: {', '.join(failed[:4])}{' ...' if len(failed) > 4 else ''})"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(results, f"work_precision_{problem}.{ext}"), dpi=120)
    plt.close(fig)

scaling_path = os.path.join(results, "scaling.csv")
if os.path.exists(scaling_path):
    srows = [r for r in load(scaling_path) if r["status"] == "ok"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    cars = [r for r in srows if r["sweep"] == "cars"]
    axes[0].loglog([number(r["cars"]) for r in cars], [number(r["cpu_per_sim_s"]) for r in cars], "o-")
    axes[0].set_xlabel("cars")
    axes[0].set_ylabel("CPU per simulated second [s]")
    margin = [r for r in srows if r["sweep"] == "margin"]
    axes[1].loglog([number(r["dofs"]) for r in margin], [number(r["cpu_per_sim_s"]) for r in margin], "o-")
    axes[1].set_xlabel("DOFs (8 cars, longer section)")
    for ax in axes:
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("coupled sub case, default IDA: cost per simulated second", fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(results, f"scaling.{ext}"), dpi=120)
    plt.close(fig)

# Equal accuracy: for each problem, error measure and level, the cheapest passing setting of
# each kind (error <= level) and the ratio of the best IDA to the best Newmark-type setting.
levels = (1.0, 0.1, 0.01)
lines = ["| problem | error measure | <= [mm] | cheapest IDA (CPU s) | cheapest Newmark/HHT (CPU s) | IDA / Newmark |",
         "|---|---|---|---|---|---|"]
for problem in problems:
    mine = [r for r in rows if r["problem"] == problem and r["method"] not in ("reference", "reference_check")
            and r["status"] == "ok"]
    for column in ("err_peak_mm", "err_hist_mm"):
        for level in levels:
            def best(pred):
                cands = [r for r in mine if pred(r["method"]) and number(r[column]) <= level]
                return min(cands, key=lambda r: number(r["cpu_s"])) if cands else None
            i = best(lambda m: m.startswith("ida"))
            n = best(lambda m: m.startswith(("newmark", "hht")))
            fmt = lambda r: f"{r['method']} {r['setting']} ({number(r['cpu_s']):.3g})" if r else "none"
            ratio = f"{number(i['cpu_s']) / number(n['cpu_s']):.2f}" if i and n else "-"
            lines.append(f"| {problem} | {column[:-3]} | {level:g} | {fmt(i)} | {fmt(n)} | {ratio} |")
with open(os.path.join(results, "integrators_summary.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
