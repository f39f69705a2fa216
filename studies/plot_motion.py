#!/usr/bin/env python3
"""Plots ground motions written by `railquake motion`.

usage: plot_motion.py spectrum SPECTRUM.csv OUT_STEM [--title T] [--tolerance R]
       plot_motion.py synth WAVE.csv SPECTRUM.csv OUT_STEM [--title T] [--tolerance R]

  spectrum  log-log 5 % pseudo-acceleration (g) against period; where the CSV has the
            target column, the target and its +-R band (dashed, shaded) between
            band_min_s and band_max_s (the whole target when those columns are absent).
  synth     acceleration time history (gal) above, the spectrum against the target below.

SPECTRUM.csv: header, then period_s,sd_m,psv_m_s,psa_m_s2,psa_g[,target_psa_m_s2,
band_min_s,band_max_s]. WAVE.csv: header "time (s),acceleration (m/s2)", two columns.
R defaults to 0.10 (the L2 targets' tolerance). Writes OUT_STEM.png (150 dpi) and
OUT_STEM.svg. Exit 0 on success; 2 with one line on stderr for bad arguments or input.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_io import save_whole

G = 9.80665  # m/s^2 per g (the writer's kStandardGravity)
SPECTRUM_COLUMNS = ["period_s", "sd_m", "psv_m_s", "psa_m_s2", "psa_g"]
TARGET_COLUMN = "target_psa_m_s2"
BAND_COLUMNS = ["band_min_s", "band_max_s"]


class BadInput(Exception):
    """One line for stderr; exit status 2."""


def parse_arguments(argv):
    usage = ("usage: plot_motion.py spectrum SPECTRUM.csv OUT_STEM | "
             "synth WAVE.csv SPECTRUM.csv OUT_STEM [--title T] [--tolerance R]")
    positional, title, tolerance = [], None, 0.10
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("--title", "--tolerance"):
            if i + 1 >= len(argv):
                raise BadInput(f"{a} needs a value; {usage}")
            if a == "--title":
                title = argv[i + 1]
            else:
                try:
                    tolerance = float(argv[i + 1])
                except ValueError:
                    raise BadInput(f"--tolerance: not a number: {argv[i + 1]!r}") from None
                if not (0.0 < tolerance < 1.0):
                    raise BadInput(f"--tolerance must be in (0, 1), got {tolerance:g}")
            i += 2
        elif a in ("-h", "--help"):
            sys.stdout.write(__doc__)
            sys.exit(0)
        elif a.startswith("--"):
            raise BadInput(f"unknown option {a}; {usage}")
        else:
            positional.append(a)
            i += 1
    if not positional or positional[0] not in ("spectrum", "synth"):
        raise BadInput(usage)
    wanted = 3 if positional[0] == "spectrum" else 4
    if len(positional) != wanted:
        raise BadInput(f"{positional[0]}: expected {wanted - 1} arguments, got {len(positional) - 1}; {usage}")
    return positional, title, tolerance


def number(text, path, line, column):
    try:
        x = float(text)
    except ValueError:
        raise BadInput(f"{path}:{line}: column '{column}': not a number: {text.strip()!r}") from None
    if not math.isfinite(x):
        raise BadInput(f"{path}:{line}: column '{column}': not finite: {text.strip()!r}")
    return x


def read_table(path):
    """(header, rows of floats with their line numbers); BadInput on anything malformed."""
    try:
        with open(path, newline="") as f:
            lines = list(csv.reader(f))
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}") from None
    except (csv.Error, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: not a CSV file: {e}") from None
    if not lines:
        raise BadInput(f"{path}: empty file")
    header = [h.strip() for h in lines[0]]
    rows = []
    for n, cells in enumerate(lines[1:], start=2):
        if not cells or all(not c.strip() for c in cells):
            continue
        if len(cells) != len(header):
            raise BadInput(f"{path}:{n}: {len(cells)} columns, the header has {len(header)}")
        rows.append((n, [number(c, path, n, h) for c, h in zip(cells, header)]))
    if not rows:
        raise BadInput(f"{path}: no data rows")
    return header, rows


def read_spectrum(path):
    header, rows = read_table(path)
    missing = [c for c in SPECTRUM_COLUMNS if c not in header]
    if missing:
        raise BadInput(f"{path}: missing column(s) {', '.join(missing)} (header: {','.join(header)})")
    col = {h: i for i, h in enumerate(header)}
    s = {"period": [], "psa_g": [], "target_g": None, "band": None}
    has_target = TARGET_COLUMN in col
    has_band = all(c in col for c in BAND_COLUMNS)
    if has_target:
        s["target_g"] = []
    previous = 0.0
    for n, r in rows:
        t = r[col["period_s"]]
        if t <= previous:
            raise BadInput(f"{path}:{n}: period_s must be > 0 and increasing, got {t:g}")
        previous = t
        psa = r[col["psa_g"]]
        if psa <= 0.0:
            raise BadInput(f"{path}:{n}: psa_g must be > 0 (log axis), got {psa:g}")
        s["period"].append(t)
        s["psa_g"].append(psa)
        if has_target:
            target = r[col[TARGET_COLUMN]]
            if target <= 0.0:
                raise BadInput(f"{path}:{n}: {TARGET_COLUMN} must be > 0, got {target:g}")
            s["target_g"].append(target / G)
    if has_target and has_band:
        lo, hi = rows[0][1][col["band_min_s"]], rows[0][1][col["band_max_s"]]
        if not (0.0 < lo < hi):
            raise BadInput(f"{path}:{rows[0][0]}: band must be 0 < band_min_s < band_max_s, got {lo:g}, {hi:g}")
        s["band"] = (lo, hi)
    elif has_target:
        s["band"] = (s["period"][0], s["period"][-1])
    return s


def read_wave(path):
    header, rows = read_table(path)
    if len(header) != 2:
        raise BadInput(f"{path}: expected 2 columns (time (s),acceleration (m/s2)), got {len(header)}")
    t = [r[0] for _, r in rows]
    a = [r[1] for _, r in rows]
    if len(t) < 2:
        raise BadInput(f"{path}: needs at least 2 samples")
    for (n, _), t0, t1 in zip(rows[1:], t, t[1:]):
        if t1 <= t0:
            raise BadInput(f"{path}:{n}: time must increase, got {t1:g} after {t0:g}")
    return t, a


def log_log_interpolate(xs, ys, x):
    """ys at x, linear in log-log between the two neighbours; None outside [xs[0], xs[-1]]."""
    if not (xs[0] <= x <= xs[-1]):
        return None
    for x0, x1, y0, y1 in zip(xs, xs[1:], ys, ys[1:]):
        if x0 <= x <= x1:
            w = math.log(x / x0) / math.log(x1 / x0)
            return math.exp((1.0 - w) * math.log(y0) + w * math.log(y1))
    return ys[-1]  # a single point: xs[0] == x


def draw_spectrum(ax, s, tolerance, label="computed"):
    ax.loglog(s["period"], s["psa_g"], "-", color="C0", lw=1.4, label=label, zorder=3)
    if s["target_g"] is not None:
        ax.loglog(s["period"], s["target_g"], "-", color="k", lw=1.0, label="target", zorder=2)
        lo, hi = s["band"]
        inside = [(t, y) for t, y in zip(s["period"], s["target_g"]) if lo < t < hi]
        # The band's edges themselves, the target interpolated in log-log (as railquake does).
        for edge in (lo, hi):
            y = log_log_interpolate(s["period"], s["target_g"], edge)
            if y is not None:
                inside.append((edge, y))
        inside.sort()
        if inside:
            tb = [t for t, _ in inside]
            low = [(1.0 - tolerance) * y for _, y in inside]
            high = [(1.0 + tolerance) * y for _, y in inside]
            pct = f"{100.0 * tolerance:g} %"
            ax.fill_between(tb, low, high, color="0.6", alpha=0.3, lw=0, zorder=1,
                            label=f"target \u00b1{pct}, {lo:g}-{hi:g} s")
            ax.loglog(tb, low, "--", color="0.35", lw=0.9, zorder=2)
            ax.loglog(tb, high, "--", color="0.35", lw=0.9, zorder=2)
            for edge in (lo, hi):
                ax.axvline(edge, color="0.5", lw=0.6, ls=":", zorder=1)
            # The worst ratio inside the band, for the reader.
            worst = max(((p / y - 1.0, t) for t, p, y in zip(s["period"], s["psa_g"], s["target_g"])
                         if lo <= t <= hi), key=lambda d: abs(d[0]), default=None)
            if worst is not None:
                ax.text(0.02, 0.03, f"worst PSA/target - 1 in band: {100.0 * worst[0]:+.1f} % at {worst[1]:.3g} s",
                        transform=ax.transAxes, fontsize=7, color="0.25")
    ax.set_xlabel("period [s]")
    ax.set_ylabel("PSA (5 %) [g]")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, loc="upper right")


def save(fig, stem):
    for ext in ("png", "svg"):
        try:
            save_whole(fig, f"{stem}.{ext}", dpi=150)
        except OSError as e:
            raise BadInput(f"{stem}.{ext}: cannot write: {e.strerror}") from None


def plot_spectrum(spectrum_csv, stem, title, tolerance):
    s = read_spectrum(spectrum_csv)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    draw_spectrum(ax, s, tolerance)
    ax.set_title(title or "response spectrum", fontsize=10)
    fig.tight_layout()
    save(fig, stem)
    plt.close(fig)


def plot_synth(wave_csv, spectrum_csv, stem, title, tolerance):
    t, a = read_wave(wave_csv)
    s = read_spectrum(spectrum_csv)
    gal = [100.0 * x for x in a]
    peak = max(range(len(gal)), key=lambda i: abs(gal[i]))
    fig, (ax_a, ax_s) = plt.subplots(2, 1, figsize=(7.5, 8.0), gridspec_kw={"height_ratios": [1, 1.4]})
    ax_a.plot(t, gal, "-", color="C0", lw=0.5)
    ax_a.plot([t[peak]], [gal[peak]], "o", color="C3", ms=4)
    ax_a.annotate(f"PGA {abs(gal[peak]):.0f} gal at {t[peak]:.2f} s", (t[peak], gal[peak]),
                  xytext=(6, -12 if gal[peak] > 0 else 6), textcoords="offset points", fontsize=7, color="C3")
    ax_a.axhline(0.0, color="0.5", lw=0.5)
    ax_a.set_xlim(t[0], t[-1])
    ax_a.set_xlabel("time [s]")
    ax_a.set_ylabel("acceleration [gal]")
    ax_a.grid(True, alpha=0.25)
    draw_spectrum(ax_s, s, tolerance, label="synthesised")
    fig.suptitle(title or "synthesised motion", fontsize=10)
    fig.tight_layout()
    save(fig, stem)
    plt.close(fig)


def main(argv):
    try:
        positional, title, tolerance = parse_arguments(argv[1:])
        if positional[0] == "spectrum":
            plot_spectrum(positional[1], positional[2], title, tolerance)
        else:
            plot_synth(positional[1], positional[2], positional[3], title, tolerance)
    except BadInput as e:
        sys.stderr.write(f"plot_motion.py: {e}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
