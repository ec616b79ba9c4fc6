#!/usr/bin/python3
"""Plots the gantry-row scaling benchmark (benchmarks/scaling_benchmark.cpp).

    tools/plot_scaling.py RESULTS.json OUT.png

RESULTS.json is Google Benchmark's JSON output (--benchmark_out=... --benchmark_out_format=json) with
runs named BM_Row_<Strategy>/gantries:N/threads:T/iterations:K and the counters `solved`, `certified`,
`makespan_s`. Writes OUT.png (planning time per plan() call against the number of gantries, log-log,
one line per strategy and thread count; 1000 x 600 px) and prints a Markdown table (time [ms] and
success per strategy, N and thread count) and, per strategy and thread count, the exponent k of the
least-squares fit time ~ N^k over the solved rows, and the time ratio from the fewest to the most
gantries. Exit code 2 with one line on stderr on bad input.
"""
import json
import math
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAME = re.compile(r"^BM_Row_(\w+)/gantries:(\d+)/threads:(\d+)")
LABELS = {"TimeAdjust": "time adjustment", "PathModify": "path modification", "Auto": "auto (default)"}


def fail(message):
    print("plot_scaling.py: error: " + message, file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        fail("%s: %s" % (path, e))
    rows = {}
    for b in data.get("benchmarks", []):
        m = NAME.match(b.get("name", ""))
        if not m or b.get("run_type", "iteration") != "iteration":
            continue
        strategy, n, threads = m.group(1), int(m.group(2)), int(m.group(3))
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        rows[(strategy, threads, n)] = {
            "ms": b["real_time"] * scale,
            "solved": b.get("solved", 0.0),
            "certified": b.get("certified", 0.0),
            "makespan": b.get("makespan_s", 0.0),
        }
    if not rows:
        fail("%s: no BM_Row_* results" % path)
    return rows


def exponent(points):
    """Least-squares slope of log(time) against log(N), or None with fewer than two points."""
    if len(points) < 2:
        return None
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    den = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / den if den > 0 else None


def main(argv):
    if len(argv) != 3:
        fail("usage: plot_scaling.py RESULTS.json OUT.png")
    rows = load(argv[1])
    series = sorted({(s, t) for s, t, _ in rows})
    counts = sorted({n for _, _, n in rows})
    fig, ax = plt.subplots(figsize=(10, 6), dpi=100)
    print("| gantries | " + " | ".join("%s, %d thread%s" % (LABELS.get(s, s), t, "" if t == 1 else "s")
                                       for s, t in series) + " |")
    print("| --- |" + " --- |" * len(series))
    for n in counts:
        cells = []
        for s, t in series:
            r = rows.get((s, t, n))
            cells.append("–" if r is None else "%.1f ms, %.0f %% solved" % (r["ms"], 100 * r["solved"]))
        print("| %d | %s |" % (n, " | ".join(cells)))
    print()
    for s, t in series:
        points = [(n, rows[(s, t, n)]["ms"]) for n in counts if (s, t, n) in rows]
        solved = [(n, ms) for n, ms in points if rows[(s, t, n)]["solved"] > 0]
        k = exponent(solved)
        ratio = solved[-1][1] / solved[0][1] if len(solved) >= 2 else float("nan")
        label = "%s, %d thread%s" % (LABELS.get(s, s), t, "" if t == 1 else "s")
        print("%s: time ~ N^%s over the solved rows; %d -> %d gantries: %.1fx" %
              (label, "%.2f" % k if k is not None else "?", solved[0][0] if solved else 0,
               solved[-1][0] if solved else 0, ratio))
        ax.plot([n for n, _ in points], [ms for _, ms in points], marker="o",
                linestyle="-" if t == 1 else "--", label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(counts)
    ax.set_xticklabels([str(n) for n in counts])
    ax.set_xlabel("gantries in the row (6 DOF each)")
    ax.set_ylabel("planning time per plan() call [ms]")
    ax.set_title("Gantry rows, problem shift_east (scaling_benchmark)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    try:
        fig.savefig(argv[2])
    except OSError as e:
        fail("%s: %s" % (argv[2], e))


if __name__ == "__main__":
    main(sys.argv)
