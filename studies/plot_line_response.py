#!/usr/bin/env python3
"""Figure of a line-response study (railquake line-response): per motion, the maximum
lateral displacement of each block relative to its ground and the maximum kink angle at
each joint, along the line (paper Fig. 10, its structure rows).

usage: plot_line_response.py BLOCKS.csv JOINTS.csv OUT_STEM   (writes OUT_STEM.png, .svg)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_io import save_whole


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    if len(argv) != 4:
        print("usage: plot_line_response.py BLOCKS.csv JOINTS.csv OUT_STEM", file=sys.stderr)
        return 2
    try:
        blocks, joints = read(argv[1]), read(argv[2])
        motions = list(dict.fromkeys(r["motion"] for r in blocks))
        fig, axes = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
        for m in motions:
            b = [r for r in blocks if r["motion"] == m]
            j = [r for r in joints if r["motion"] == m]
            axes[0].plot([float(r["x_centre_m"]) for r in b], [1e3 * float(r["max_displacement_m"]) for r in b],
                         ".-", ms=3, lw=0.8, label=m)
            axes[1].plot([float(r["x_m"]) for r in j], [1e3 * float(r["max_angle_rad"]) for r in j],
                         ".-", ms=3, lw=0.8, label=m)
        special = [r for r in blocks if r["motion"] == motions[0] and r["type"] in ("river_bridge", "over_bridge")]
        for ax in axes:
            for r in special:
                ax.axvline(float(r["x_centre_m"]), color="0.85" if r["type"] == "over_bridge" else "0.7",
                           lw=3 if r["type"] == "river_bridge" else 1.5, zorder=0)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        axes[0].set_ylabel("max lateral displacement\nrelative to ground [mm]")
        axes[1].set_ylabel("max kink angle\nat joints [mrad]")
        axes[1].set_xlabel("x along the line [m]  (grey: river bridges wide, over bridges narrow)")
        fig.suptitle("Structure response along the line")
        fig.tight_layout()
        save_whole(fig, argv[3] + ".png", dpi=150)
        save_whole(fig, argv[3] + ".svg")
    except (OSError, KeyError, ValueError, IndexError) as e:
        print(f"plot_line_response.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
