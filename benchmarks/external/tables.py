#!/usr/bin/env python3
"""The tables of benchmarks/problems/README.md: the references (each problem's
reference.json), the cross-check (results/external_cross_check.csv), the work precision (benchmarks/results/external_<name>.csv, from
work_precision.py) and the Python call path's overhead (results/python_overhead.csv).
Writes them between the README's BEGIN/END markers and into
benchmarks/results/external_tables.md (stdlib only).

    benchmarks/external/tables.py
"""
import csv
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "..", "results")
PROBLEMS = os.path.join(HERE, "..", "problems")
ORDER = ["fryba", "rocking_block", "yielding_block", "car_flange", "car_derailment", "coupled_sub_case"]


def fmt(v, digits=3):
    try:
        x = float(v)
    except ValueError:
        return v
    return f"{x:.{digits}g}"


def reference_table():
    out = ["| problem | n | t0 .. t_end [s] | reference | its steps, CPU [s] | check | check CPU [s] | "
           "distance: scd_end, scd_max, mm |", "|---|---|---|---|---|---|---|---|"]
    for name in ORDER:
        with open(os.path.join(PROBLEMS, name, "reference.json")) as f:
            m = json.load(f)
        r, c, e = m["reference"], m["check"], m["error_estimate"]
        ro = ", ".join(f"{k} {v:g}" for k, v in r["options"].items() if k != "max_steps")
        co = ", ".join(f"{k} {v:g}" for k, v in c["options"].items())
        out.append(f"| {name} | {m['n']} | {m['t0']:.4g} .. {m['t_end']:.4g} | {r['integrator']} {ro} | "
                   f"{r['steps']}, {r['cpu_s']:.3g} | {c['integrator']} {co} | {c['cpu_s']:.3g} | "
                   f"{fmt(e['scd_end'])}, {fmt(e['scd_max'])}, {fmt(e['err_mm'])} |")
    return out


def work_precision_tables():
    out = []
    for name in ORDER:
        path = os.path.join(RESULTS, f"external_{name}.csv")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rows = list(csv.DictReader(f))
        out += [f"#### {name}", "", "| method | setting | status | CPU [s] | scd_end | scd_max | err [mm] | steps | "
                "evaluations |", "|---|---|---|---|---|---|---|---|---|"]
        for r in rows:
            status = r["status"] if r["status"] == "ok" else f"**{r['status']}**: {r['message'][:90]}"
            out.append(f"| {r['method']} | {r['setting']} | {status} | {fmt(r['cpu_s'])} | {fmt(r['scd_end'])} | "
                       f"{fmt(r['scd_max'])} | {fmt(r['err_mm'])} | {r['steps']} | {r['res_evals']} |")
        out.append("")
    return out[:-1]


def overhead_table():
    path = os.path.join(RESULTS, "python_overhead.csv")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    out = ["| problem | n | call | C++ [us] | Python [us] | overhead [us] | ratio |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['problem']} | {r['n']} | {r['call']} | {r['cpp_us']} | {r['python_us']} | "
                   f"{r['overhead_us']} | {r['ratio']} |")
    return out


def cross_check_table():
    path = os.path.join(RESULTS, "external_cross_check.csv")
    with open(path) as f:
        rows = {r["problem"]: r for r in csv.DictReader(f)}
    out = ["| problem | solver, rtol | status | CPU [s] | steps | scd_end | scd_max | err [mm] | "
           "the reference's own estimate: scd_end, err [mm] |", "|---|---|---|---|---|---|---|---|---|"]
    for name in ORDER:
        if name not in rows:
            continue
        r = rows[name]
        status = r["status"] if r["status"] == "ok" else f"**{r['status']}**: {r['message'][:80]}"
        out.append(f"| {name} | {r['solver']} {r['rtol']} | {status} | {fmt(r['cpu_s'])} | {r['steps']} | "
                   f"{fmt(r['scd_end'])} | {fmt(r['scd_max'])} | {fmt(r['err_mm'])} | "
                   f"{fmt(r['reference_scd_end'])}, {fmt(r['reference_err_mm'])} |")
    return out


def main():
    sections = {"reference_table": reference_table(), "cross_check_table": cross_check_table(),
                "work_precision_tables": work_precision_tables(), "overhead_table": overhead_table()}
    readme = os.path.join(PROBLEMS, "README.md")
    with open(readme) as f:
        text = f.read()
    for tag, lines in sections.items():
        begin, end = f"<!-- BEGIN {tag} -->", f"<!-- END {tag} -->"
        a, b = text.index(begin), text.index(end)
        text = text[:a] + begin + "\n" + "\n".join(lines) + "\n" + text[b:]
    with open(readme + ".tmp", "w") as f:
        f.write(text)
    os.replace(readme + ".tmp", readme)
    out = ["<!-- made by benchmarks/external/tables.py -->", ""]
    for lines in sections.values():
        out += lines + [""]
    with open(os.path.join(RESULTS, "external_tables.md"), "w") as f:
        f.write("\n".join(out))


if __name__ == "__main__":
    main()
