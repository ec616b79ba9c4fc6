#!/usr/bin/python3
"""Draws a planned GPR survey: the station map and the antennas' height and speed over time.

    tools/plot_survey.py TRACES.csv --out SURVEY.png [--height H] [--speed V]

TRACES.csv is what `multiarm survey SCENE --traces TRACES.csv` writes (header
trace,line,t,tx_x,tx_y,tx_z,rx_x,rx_y,rx_z,mid_x,mid_y,offset,speed; positions from forward
kinematics of the plan at the trigger times). Left: the transmitter (red), receiver (blue) and
midpoint (black) positions of every trace, lines joined in acquisition order. Right, top: both
antennas' heights at the triggers (with the requested --height when given); bottom: the
transmitter's speed at the triggers (with --speed). Exit code 2 with one line on stderr on bad input.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HEADER = "trace,line,t,tx_x,tx_y,tx_z,rx_x,rx_y,rx_z,mid_x,mid_y,offset,speed".split(",")


class InputError(Exception):
    pass


def read_traces(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError("%s: cannot read (%s)" % (path, e.strerror))
    if not rows or rows[0] != HEADER:
        raise InputError("%s: not a traces.csv (header must be %s)" % (path, ",".join(HEADER)))
    out = {k: [] for k in HEADER}
    for number, row in enumerate(rows[1:], 2):
        if len(row) != len(HEADER):
            raise InputError("%s: line %d: expected %d fields, got %d" % (path, number, len(HEADER), len(row)))
        for key, cell in zip(HEADER, row):
            try:
                out[key].append(float(cell))
            except ValueError:
                raise InputError("%s: line %d: %s is not a number (%r)" % (path, number, key, cell))
    if not out["trace"]:
        raise InputError("%s: no traces" % path)
    return out


def plot(t, out_path, height, speed):
    fig = plt.figure(figsize=(13, 6), dpi=100)
    grid = fig.add_gridspec(2, 2, width_ratios=[1.2, 1])
    ax = fig.add_subplot(grid[:, 0])
    lines = sorted(set(int(x) for x in t["line"]))
    for i, line in enumerate(lines):
        idx = [k for k, x in enumerate(t["line"]) if int(x) == line]
        label = i == 0
        ax.plot([t["tx_x"][k] for k in idx], [t["tx_y"][k] for k in idx], ".-", color="tab:red", ms=3, lw=0.6,
                label="transmitter" if label else None)
        ax.plot([t["rx_x"][k] for k in idx], [t["rx_y"][k] for k in idx], ".-", color="tab:blue", ms=3, lw=0.6,
                label="receiver" if label else None)
        ax.plot([t["mid_x"][k] for k in idx], [t["mid_y"][k] for k in idx], ".", color="black", ms=2,
                label="midpoint" if label else None)
    ax.set_xlabel("world x [m]")
    ax.set_ylabel("world y [m]")
    ax.set_aspect("equal")
    ax.set_title("%d traces on %d line(s)" % (len(t["trace"]), len(lines)))
    ax.legend(loc="best")
    ax.grid(alpha=0.3)
    hz = fig.add_subplot(grid[0, 1])
    hz.plot(t["t"], t["tx_z"], ".", color="tab:red", ms=3, label="transmitter")
    hz.plot(t["t"], t["rx_z"], ".", color="tab:blue", ms=2, label="receiver")
    if height is not None:
        hz.axhline(height, color="gray", lw=0.8, ls="--", label="requested")
    hz.set_ylabel("antenna bottom z [m]")
    hz.legend(loc="best")
    hz.grid(alpha=0.3)
    sp = fig.add_subplot(grid[1, 1], sharex=hz)
    sp.plot(t["t"], t["speed"], ".", color="tab:red", ms=3, label="transmitter speed at the trigger")
    if speed is not None:
        sp.axhline(speed, color="gray", lw=0.8, ls="--", label="survey speed")
    sp.set_xlabel("trigger time t [s]")
    sp.set_ylabel("speed [m/s]")
    sp.legend(loc="best")
    sp.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("traces")
    parser.add_argument("--out", required=True, help="image file (.png, .pdf, .svg)")
    parser.add_argument("--height", type=float, help="requested antenna bottom z [m] (surface + height)")
    parser.add_argument("--speed", type=float, help="survey speed [m/s] (continuous mode)")
    args = parser.parse_args()
    try:
        plot(read_traces(args.traces), args.out, args.height, args.speed)
    except InputError as e:
        print("plot_survey.py: error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
