#!/usr/bin/python3
"""The work-precision figures of the catalogue (benchmarks/problems/README.md), in the style
of benchmarks/plot_integrators.py: per problem, CPU time against scd at t_end (left) and
against the mm error (right), one line per integrator family (IDA, Newmark, HHT-alpha,
scipy's Radau, BDF, LSODA), failures left out of the lines and named in the title.
Reads benchmarks/results/external_<name>.csv, writes external_<name>.png/.svg there.
Needs matplotlib (Debian: python3-matplotlib).

    benchmarks/external/plot_work_precision.py
"""
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "results")
STYLE = {"ida": "C0-", "newmark": "C1--", "hht": "C2--", "scipy_radau": "C3-.", "scipy_bdf": "C4-.",
         "scipy_lsoda": "C5-."}


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


for name in sorted(os.listdir(RESULTS)):
    if not (name.startswith("external_") and name.endswith(".csv")) or name == "external_cross_check.csv":
        continue
    problem = name[len("external_"):-4]
    with open(os.path.join(RESULTS, name), newline="") as f:
        rows = list(csv.DictReader(f))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    failed = []
    for fam, style in STYLE.items():
        pts = [(number(r["cpu_s"]), number(r["scd_end"]), number(r["err_mm"])) for r in rows
               if r["method"] == fam and r["status"] == "ok"]
        failed += [f"{fam} {r['setting']} ({r['status']})" for r in rows if r["method"] == fam and r["status"] != "ok"]
        if not pts:
            continue
        pts.sort()
        axes[0].semilogx([p[0] for p in pts], [p[1] for p in pts], style, marker="o", ms=3, label=fam)
        axes[1].loglog([p[0] for p in pts], [p[2] for p in pts], style, marker="o", ms=3, label=fam)
    axes[0].set_xlabel("CPU time [s]")
    axes[0].set_ylabel("scd at t_end (mixed)")
    axes[1].set_xlabel("CPU time [s]")
    axes[1].set_ylabel("max error over the grid [mm or mrad]")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    title = f"{problem}: work precision against the committed reference"
    if failed:
        title += "\nfailed: " + ", ".join(failed[:6]) + (" ..." if len(failed) > 6 else "")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(RESULTS, f"external_{problem}.{ext}"), dpi=120)
    plt.close(fig)
    print(f"external_{problem}.png")
