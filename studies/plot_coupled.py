#!/usr/bin/env python3
"""Figure of one coupled run (railquake coupled; paper Fig. 8): for one car, the structure's
lateral displacement under the car, the body's lateral displacement and roll, the wheel
rise and the wheel lateral displacement relative to the rail, with the moments of
derailment and of hitting the guide device marked.

usage: plot_coupled.py SERIES.csv COUPLED.json OUT_STEM   (writes OUT_STEM.png and .svg)
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_io import save_whole


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    with open(argv[2]) as f:
        run = json.load(f)
    if not rows:
        sys.stderr.write("plot_coupled.py: %s has no samples\n" % argv[1])
        return 1
    car = run["series_car"]
    verdict = run["cars"][car - 1]
    t = [float(r["t_s"]) for r in rows]
    col = lambda name, scale=1.0: [scale * float(r[name]) for r in rows]  # noqa: E731

    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t, col("deck_under_body_m", 1e3), color="0.3")
    ax[0].set_ylabel("structure under the\ncar, absolute [mm]")
    ax[1].plot(t, col("body_y_m", 1e3), label="body lateral [mm]")
    ax1b = ax[1].twinx()
    ax1b.plot(t, col("body_roll_rad", 1e3), color="tab:red", lw=0.8, label="roll [mrad]")
    ax[1].set_ylabel("body lateral [mm]")
    ax1b.set_ylabel("roll [mrad]", color="tab:red")
    for w in range(8):
        ax[2].plot(t, col("wheel%d_rise_m" % (w + 1), 1e3), lw=0.7)
        ax[3].plot(t, col("wheel%d_lateral_m" % (w + 1), 1e3), lw=0.7)
    ax[2].axhline(30.0, color="k", ls=":", lw=0.8)
    ax[2].set_ylabel("wheel rise [mm]")
    ax[3].axhline(70.0, color="k", ls=":", lw=0.8)
    ax[3].axhline(-70.0, color="k", ls=":", lw=0.8)
    ax[3].set_ylabel("wheel lateral\nvs rail [mm]")
    ax[3].set_xlabel("time [s]")
    marks = [("derailed_at_s", "derailment", "tab:red"), ("guide_hit_at_s", "hits the guide", "tab:green"),
             ("deviated_at_s", "deviation", "tab:purple")]
    for key, label, color in marks:
        if verdict.get(key) is not None:
            for a in ax:
                a.axvline(verdict[key], color=color, ls="--", lw=0.9)
            ax[0].text(verdict[key], ax[0].get_ylim()[1], " " + label, color=color, va="top", fontsize=8)
    ax[0].set_title("%s at %.0f gal, sub case %d, car %d (unit %d): %s" % (
        run["motion"], run["pga_gal"], run["sub_case"], car, verdict["unit"],
        "derailed, " + verdict["mode"] if verdict["derailed_at_s"] is not None else "stays on the rail"),
        fontsize=9)
    fig.tight_layout()
    for ext in ("png", "svg"):
        save_whole(fig, "%s.%s" % (argv[3], ext), dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
