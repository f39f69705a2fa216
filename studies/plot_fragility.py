#!/usr/bin/env python3
"""Figures of a fragility study (railquake study report / railquake fragility): per variant
and motion, the counted damage probability of derailment and deviation at each PGA level
with the fitted lognormal curves (maximum likelihood solid, least squares dashed; paper
Fig. 12) and the expected number of damaged cars on the right axis; the PGA_L of each 25 m
evaluation unit along the line (paper Fig. 11); and, when the study has variants, their
fitted curves side by side per motion (paper Fig. 13-16: OUT_STEM_variants.png/.svg).

usage: plot_fragility.py UNITS.csv COUNTS.csv FRAGILITY.json OUT_STEM
       (writes OUT_STEM.png/.svg and OUT_STEM_pga_l.png/.svg)
"""
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_io import save_whole


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def phi(x):
    return 0.5 * math.erfc(-x / math.sqrt(2.0))


def main(argv):
    if len(argv) != 5:
        print("usage: plot_fragility.py UNITS.csv COUNTS.csv FRAGILITY.json OUT_STEM", file=sys.stderr)
        return 2
    try:
        units, counts = read(argv[1]), read(argv[2])
        with open(argv[3]) as f:
            summary = json.load(f)
        stem = argv[4]
        def label(m):
            return f"{m['variant']}: {m['name']}" if m.get("variant") else m["name"]

        def same(r, m):
            return r["motion"] == m["name"] and r.get("variant", "") == m.get("variant", "")

        motions = [label(m) for m in summary["motions"]]
        cars = summary.get("expected_running_cars", 3.674)
        colours = {"derailment": "tab:red", "deviation": "tab:blue"}

        fig, axes = plt.subplots(1, len(motions), figsize=(5.5 * len(motions), 4.2), squeeze=False)
        for ax, m in zip(axes[0], summary["motions"]):
            top = max([float(r["pga_gal"]) for r in counts if same(r, m)] or [1500.0])
            xs = [top * k / 300.0 for k in range(1, 301)]
            for state in ("derailment", "deviation"):
                pts = [r for r in counts if same(r, m) and r["state"] == state]
                if not pts:
                    continue
                c = colours[state]
                ax.plot([float(r["pga_gal"]) for r in pts], [float(r["fraction"]) for r in pts], "o", ms=3.5,
                        color=c, label=f"{state}: counted")
                curve = m[state]
                if curve["fitted"]:
                    for key, style, name in (("mle_gal", "-", "ML"), ("lsq_gal", "--", "LSQ")):
                        fit = curve[key]
                        med, zeta = fit["median"], fit["zeta"]
                        ax.plot(xs, [phi(math.log(x / med) / zeta) for x in xs], style, color=c, lw=1.2,
                                label=f"{state} {name}: median {med:.0f} gal, zeta {zeta:.2f}")
            ax.set_title(f"{label(m)} (PGV/PGA {m['pgv_m_s'] / max(m['pga_gal'], 1e-9) * 100:.3f} s)")
            ax.set_xlabel("PGA [gal]")
            ax.set_ylabel("damage probability")
            ax.set_ylim(-0.02, 1.02)
            right = ax.twinx()
            right.set_ylim(-0.02 * cars, 1.02 * cars)
            right.set_ylabel(f"expected damaged cars (x {cars:g} running)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="lower right")
        fig.suptitle(summary["name"], fontsize=10)
        fig.tight_layout()
        save_whole(fig, stem + ".png", dpi=130)
        save_whole(fig, stem + ".svg")

        fig, axes = plt.subplots(len(motions), 1, figsize=(11, 2.8 * len(motions)), sharex=True, squeeze=False)
        for ax, m, name in zip(axes[:, 0], summary["motions"], motions):
            rows = [r for r in units if same(r, m)]
            for state, key in (("derailment", "pga_l_derailment_gal"), ("deviation", "pga_l_deviation_gal")):
                x = [float(r["x_centre_m"]) for r in rows if r[key]]
                y = [float(r[key]) for r in rows if r[key]]
                ax.step(x, y, where="mid", color=colours[state], lw=1.0, label=f"PGA_L {state}")
                # failed: 0 a full result, 1 none, 2 a derailment limit without a deviation one.
                known = ("0",) if state == "deviation" else ("0", "2")
                none = [float(r["x_centre_m"]) for r in rows if not r[key] and r["failed"] in known]
                if none:
                    ax.plot(none, [0] * len(none), "|", color=colours[state], ms=6,
                            label=f"{state}: none up to the top level")
            failed = [float(r["x_centre_m"]) for r in rows if r["failed"] == "1"]
            if failed:
                ax.plot(failed, [0] * len(failed), "x", color="k", ms=4, label="no result (solver)")
            partial = [float(r["x_centre_m"]) for r in rows if r["failed"] == "2"]
            if partial:
                ax.plot(partial, [0] * len(partial), "+", color=colours["deviation"], ms=5,
                        label="deviation: no result (solver)")
            ax.set_ylabel(f"{name}\nPGA_L [gal]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="upper right")
        axes[-1, 0].set_xlabel("x along the line [m]")
        fig.tight_layout()
        save_whole(fig, stem + "_pga_l.png", dpi=130)
        save_whole(fig, stem + "_pga_l.svg")
        plt.close("all")

        variants = summary.get("variants", [])
        if len(variants) > 1:
            names = []
            for m in summary["motions"]:
                if m["name"] not in names:
                    names.append(m["name"])
            fig, axes = plt.subplots(1, len(names), figsize=(5.5 * len(names), 4.2), squeeze=False)
            styles = ["-", "--", ":", "-."]
            for ax, name in zip(axes[0], names):
                for k, m in enumerate(x for x in summary["motions"] if x["name"] == name):
                    for state in ("derailment", "deviation"):
                        curve = m[state]
                        if not curve.get("fitted"):
                            continue
                        fit = curve.get("joint_gal", curve["mle_gal"])
                        xs = [3000.0 * j / 300.0 for j in range(1, 301)]
                        ax.plot(xs, [phi(math.log(x / fit["median"]) / fit["zeta"]) for x in xs],
                                styles[k % len(styles)], color=colours[state], lw=1.2,
                                label=f"{m['variant']} {state}: {fit['median']:.0f} gal, zeta {fit['zeta']:.2f}")
                ax.set_title(name)
                ax.set_xlabel("PGA [gal]")
                ax.set_ylabel("damage probability")
                ax.grid(alpha=0.3)
                ax.legend(fontsize=6, loc="lower right")
            fig.tight_layout()
            save_whole(fig, stem + "_variants.png", dpi=130)
            save_whole(fig, stem + "_variants.svg")
    except (OSError, KeyError, ValueError, json.JSONDecodeError) as e:
        print(f"plot_fragility.py: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
