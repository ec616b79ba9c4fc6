#!/usr/bin/python3
"""Plots the strategy comparison table of `multiarm bench`.

    tools/plot_bench.py DIR [--out OUTDIR]

Reads DIR/comparison.csv (columns: problem, strategy, success_rate, certified_rate, median_time_s,
p90_time_s, median_makespan_s, tip_path_length_m, min_clearance_m, peak_acc_ratio, squared_jerk; an
empty cell is a figure that could not be measured, e.g. the makespan of a strategy that never succeeded)
and writes into OUTDIR (default DIR):
  comparison_bars.png   one grouped bar chart per figure: problems along x, one bar per strategy
                        (1600 x 1000 px); planning time is drawn as the median with a whisker up to the
                        90th percentile
  runs_box.png          box plots of planning time and makespan per strategy, only when DIR/runs.csv
                        (one row per run: problem, strategy, planning_time_s, makespan_s) is present
                        (1200 x 500 px)
Exit code 2 with one line on stderr on bad input.
"""
import argparse
import csv
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 100
BARS_SIZE = (16, 10)
BOX_SIZE = (12, 5)
COLUMNS = ["problem", "strategy", "success_rate", "certified_rate", "median_time_s", "p90_time_s",
           "median_makespan_s", "tip_path_length_m", "min_clearance_m", "peak_acc_ratio", "squared_jerk"]
# (column, title, unit) of each bar chart; the time chart also uses p90_time_s.
PANELS = [("success_rate", "success rate", ""), ("certified_rate", "certified collision-free rate", ""),
          ("median_time_s", "planning time (median, whisker: p90)", "s"), ("median_makespan_s", "median makespan", "s"),
          ("tip_path_length_m", "tip path length", "m"), ("min_clearance_m", "minimum clearance", "m"),
          ("peak_acc_ratio", "peak acceleration / limit", ""), ("squared_jerk", "integrated squared jerk", "")]


class InputError(Exception):
    pass


def number(text, where):
    if text is None or text.strip() == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{where}: not a number: '{text}'")


def read_table(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise InputError(f"{path}: missing columns {', '.join(missing)}")
            rows = []
            for k, row in enumerate(reader, start=2):
                rows.append({c: row[c] if c in ("problem", "strategy") else number(row[c], f"{path}:{k}: {c}")
                             for c in COLUMNS})
    except FileNotFoundError:
        raise InputError(f"{path}: no such file")
    if not rows:
        raise InputError(f"{path}: no rows")
    return rows


def ordered(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def plot_bars(rows, out):
    problems = ordered(r["problem"] for r in rows)
    strategies = ordered(r["strategy"] for r in rows)
    table = {(r["problem"], r["strategy"]): r for r in rows}
    fig, axes = plt.subplots(2, 4, figsize=BARS_SIZE, dpi=DPI)
    width = 0.8 / max(len(strategies), 1)
    for ax, (column, title, unit) in zip(axes.flat, PANELS):
        for s_index, strategy in enumerate(strategies):
            xs, heights, errs = [], [], []
            for p_index, problem in enumerate(problems):
                row = table.get((problem, strategy))
                value = row[column] if row else math.nan
                xs.append(p_index + (s_index - (len(strategies) - 1) / 2) * width)
                heights.append(0.0 if math.isnan(value) else value)
                if column == "median_time_s" and row and not math.isnan(row["p90_time_s"]) and not math.isnan(value):
                    errs.append(max(row["p90_time_s"] - value, 0.0))
                else:
                    errs.append(0.0)
                if math.isnan(value):
                    ax.text(xs[-1], 0, "n/a", ha="center", va="bottom", fontsize=6, rotation=90, color="gray")
            yerr = [[0.0] * len(errs), errs] if column == "median_time_s" else None
            ax.bar(xs, heights, width=width, color=f"C{s_index}", label=strategy, yerr=yerr, capsize=2)
        ax.set_title(title, fontsize=10)
        if unit:
            ax.set_ylabel(f"[{unit}]")
        ax.set_xticks(range(len(problems)))
        ax.set_xticklabels(problems, rotation=30, ha="right", fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
        if column in ("success_rate", "certified_rate"):
            ax.set_ylim(0, 1.05)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper right", ncol=len(strategies), fontsize=9)
    fig.suptitle("multiarm bench: strategy comparison", fontsize=12)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    path = out / "comparison_bars.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_runs(runs_path, out):
    with open(runs_path, newline="") as f:
        reader = csv.DictReader(f)
        need = ["problem", "strategy", "planning_time_s", "makespan_s"]
        missing = [c for c in need if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError(f"{runs_path}: missing columns {', '.join(missing)}")
        runs = [(r["strategy"], number(r["planning_time_s"], f"{runs_path}: planning_time_s"),
                 number(r["makespan_s"], f"{runs_path}: makespan_s")) for r in reader]
    strategies = ordered(s for s, _, _ in runs)
    fig, axes = plt.subplots(1, 2, figsize=BOX_SIZE, dpi=DPI)
    for ax, index, title in ((axes[0], 1, "planning time [s]"), (axes[1], 2, "makespan [s]")):
        data = [[r[index] for r in runs if r[0] == s and not math.isnan(r[index])] or [math.nan] for s in strategies]
        ax.boxplot(data, labels=strategies)
        ax.set_title(title)
        ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    path = out / "runs_box.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dir", help="a `multiarm bench --out` folder holding comparison.csv")
    parser.add_argument("--out", help="folder for the PNGs (default: DIR)")
    args = parser.parse_args(argv)
    src = pathlib.Path(args.dir)
    out = pathlib.Path(args.out) if args.out else src
    try:
        rows = read_table(src / "comparison.csv")
        out.mkdir(parents=True, exist_ok=True)
        written = [plot_bars(rows, out)]
        if (src / "runs.csv").is_file():
            written.append(plot_runs(src / "runs.csv", out))
    except InputError as e:
        print(f"plot_bench: error: {e}", file=sys.stderr)
        return 2
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
