"""The catalogue's accuracy measures and reference files (README.md in this folder).

Channels: every observable of a problem that is a displacement or rotation (the names
without "force"): wheel lateral displacement relative to the rail and rise, body sway and
roll, block displacement, beam deflection, block tilt. They are compared on the
problem's reference grid (INTERVAL below).

Measures, for a run against the reference:
  scd_end   significant correct digits at t_end in the IVP Test Set's mixed convention,
            -log10 max_i |x_i - r_i| / (1 + |r_i|) over the channels (Mazzia & Magherini);
  scd_max   the same on the channels' maxima over time, max_t |x_i(t)|;
  err_mm    max over the grid and the channels of |x_i(t) - r_i(t)| in mm (mrad for
            rotations): this project's measure, what a derailment verdict reads.
"""
import csv
import json
import math
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# Reference grid [s] per problem: fine enough to carry the peaks (a wheel's flange contact
# lasts ~50 ms; the rocking block's impacts are resolved by the maxima only), coarse enough
# to keep the files small.
INTERVAL = {
    "fryba": 0.0019214058386251095,  # T_1 / 640
    "rocking_block": 0.002,
    "yielding_block": 0.01,
    "car_flange": 0.01,
    "car_derailment": 0.01,
    "coupled_sub_case": 0.05,
}


def channels(names):
    return [k for k, n in enumerate(names) if "force" not in n]


def load_reference(name):
    """(meta dict, t array, channel names, values (k, m)) of a problem's reference."""
    d = os.path.join(HERE, name)
    with open(os.path.join(d, "reference.json")) as f:
        meta = json.load(f)
    with open(os.path.join(d, "reference.csv")) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, body = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    return meta, body[:, 0], header[1:], body[:, 1:]


def scd(x, r):
    err = np.max(np.abs(np.asarray(x) - np.asarray(r)) / (1.0 + np.abs(np.asarray(r))))
    return math.inf if err == 0 else -math.log10(err)


def measures(t, values, ref_t, ref_values, t_end=None):
    """scd_end, scd_max, err_mm of a run (t, values: (k, m) channels) against the reference,
    on the reference grid points the run covers. NaN when the run does not reach them."""
    if len(t) == 0:
        return math.nan, math.nan, math.nan
    idx = []
    for i, tr in enumerate(ref_t):
        j = int(np.searchsorted(t, tr - 1e-9))
        if j < len(t) and abs(t[j] - tr) <= 1e-7:
            idx.append((i, j))
    if not idx:
        return math.nan, math.nan, math.nan
    ri = np.array([i for i, _ in idx])
    rj = np.array([j for _, j in idx])
    diff = np.abs(values[rj] - ref_values[ri])
    err_mm = 1000.0 * float(np.max(diff))
    covered_end = ri[-1] == len(ref_t) - 1
    scd_end = scd(values[rj[-1]], ref_values[-1]) if covered_end else math.nan
    scd_max = scd(np.max(np.abs(values[rj]), axis=0), np.max(np.abs(ref_values[ri]), axis=0)) if covered_end else math.nan
    return scd_end, scd_max, err_mm
