#!/usr/bin/env python3
"""Plots a shake-table study: limit amplitude (and table acceleration) against frequency,
one line per running speed, the derailment mode marked at each point.

usage: plot_shake_table.py RESULTS.csv OUT_PREFIX   ->  OUT_PREFIX.png, OUT_PREFIX.svg
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_io import save_whole


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    rows = list(csv.DictReader(open(argv[1], newline="")))
    if not rows:
        sys.stderr.write(f"{argv[1]}: no rows\n")
        return 1
    speeds = sorted({float(r["speed_kmh"]) for r in rows})
    markers = {"lower_centre_rolling": "v", "upper_centre_rolling": "^", "none": "o"}
    fig, (ax_a, ax_g) = plt.subplots(1, 2, figsize=(11, 4.2))
    for v in speeds:
        pts = [r for r in rows if float(r["speed_kmh"]) == v and r["status"] == "found"]
        f = [float(r["frequency_hz"]) for r in pts]
        a = [1e3 * float(r["limit_amplitude_m"]) for r in pts]
        g = [float(r["limit_acceleration_gal"]) for r in pts]
        line, = ax_a.plot(f, a, "-", label=f"{v:g} km/h")
        ax_g.plot(f, g, "-", color=line.get_color(), label=f"{v:g} km/h")
        for r, fi, ai, gi in zip(pts, f, a, g):
            m = markers.get(r["mode"], "o")
            ax_a.plot(fi, ai, m, color=line.get_color())
            ax_g.plot(fi, gi, m, color=line.get_color())
        capped = [r for r in rows if float(r["speed_kmh"]) == v and r["status"] != "found"]
        for r in capped:
            # Empty where not known (no derailing or no safe amplitude was found).
            at = r["safe_amplitude_m"] or r["limit_amplitude_m"] or "0"
            ax_a.annotate(r["status"], (float(r["frequency_hz"]), 1e3 * float(at)),
                          fontsize=6, rotation=90)
    ax_a.set_xlabel("frequency [Hz]")
    ax_a.set_ylabel("limit amplitude [mm]")
    ax_g.set_xlabel("frequency [Hz]")
    ax_g.set_ylabel("limit table acceleration [gal]")
    for ax in (ax_a, ax_g):
        ax.grid(True, alpha=0.3)
        ax.legend(title="speed; v lower-, ^ upper-centre rolling", fontsize=7, title_fontsize=7)
    fig.suptitle("railquake shake-table study: derailment (lateral > 70 mm, climb-over or overturning)")
    fig.tight_layout()
    for ext in ("png", "svg"):
        save_whole(fig, f"{argv[2]}.{ext}", dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
