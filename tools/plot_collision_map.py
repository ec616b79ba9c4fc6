#!/usr/bin/python3
"""Draws a time-adjustment collision map with its schedule, labelled.

    tools/plot_collision_map.py MAP.json --out MAP.png

MAP.json is what `multiarm plan SCENE --collision-map MAP.json` writes (format in
include/multiarm/io/collision_map_json.hpp); `--collision-map MAP.png` calls this script itself.
The picture (800 x 800 px): s1 across and s2 up, each labelled as the path parameter of its
robot(s) with the nominal duration; the obstacle region dark, the uncertain cells (finest cells not
proved free beside proved-free ones) orange, the schedule red, and its method, makespan and delay
written on it. Exit code 2 with one line on stderr on bad input.
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as mpatches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402

SIZE_IN, DPI = (8, 8), 100


class InputError(Exception):
    pass


def field(data, key, where):
    if key not in data:
        raise InputError(f"{where}: missing key '{key}'")
    return data[key]


def axis_label(axis, name):
    robots = ", ".join(field(axis, "robots", name))
    return f"{name}: path parameter of {robots}  (s = τ / {field(axis, 'duration_s', name):.2f} s)"


def draw(data, out):
    n = field(data, "resolution", "map")
    if not isinstance(n, int) or n < 1:
        raise InputError(f"map: resolution must be a positive integer, got {n!r}")
    h = 1.0 / n
    fig, ax = plt.subplots(figsize=SIZE_IN, dpi=DPI)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    blocked = [mpatches.Rectangle((c[0] * h, c[1] * h), c[2] * h, c[2] * h) for c in field(data, "obstacle", "map")]
    unsure = [mpatches.Rectangle((c[0] * h, c[1] * h), h, h) for c in field(data, "uncertain", "map")]
    ax.add_collection(PatchCollection(blocked, facecolor="0.25", edgecolor="none"))
    ax.add_collection(PatchCollection(unsure, facecolor="tab:orange", edgecolor="none"))
    handles = [mpatches.Patch(color="0.25", label="obstacle region (collision or closer than the safety distance)"),
               mpatches.Patch(color="tab:orange", label="uncertain cells (not proved free at this resolution)")]
    schedule = field(data, "schedule", "map")
    if schedule.get("found"):
        (line,) = ax.plot(schedule["s1"], schedule["s2"], color="tab:red", lw=2,
                          label=f"schedule ({schedule.get('method', '?')})")
        handles.append(line)
        text = f"{schedule.get('method', '?')}: makespan {schedule.get('makespan_s', 0.0):.2f} s"
        delayed = schedule.get("delayed_axis", -1)
        if delayed in (0, 1):
            who = ", ".join(data[f"axis{delayed + 1}"]["robots"])
            text += f"\ndelay {schedule.get('delay_s', 0.0):.2f} s ({who} starts later)"
        else:
            text += "\ndelay 0 s (robots wait or slow down along the way)"
    else:
        text = "no schedule: " + str(schedule.get("reason", ""))
    ax.text(0.98, 0.02, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=11,
            bbox=dict(facecolor="white", edgecolor="0.5", alpha=0.9))
    ax.legend(handles=handles, loc="upper left", fontsize=9, framealpha=0.9)
    ax.set_xlabel(axis_label(field(data, "axis1", "map"), "s1"))
    ax.set_ylabel(axis_label(field(data, "axis2", "map"), "s2"))
    ax.set_title(f"collision map, {n} × {n} finest cells, obstacle {100 * data.get('obstacle_fraction', 0):.1f} %")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map", help="collision map JSON (multiarm plan --collision-map MAP.json)")
    parser.add_argument("--out", required=True, help="PNG to write")
    args = parser.parse_args(argv)
    try:
        with open(args.map) as f:
            data = json.load(f)
        if not isinstance(data, dict):
            raise InputError("map: the file must hold a JSON object")
        draw(data, args.out)
    except (OSError, ValueError, InputError, KeyError, TypeError, IndexError) as e:
        print(f"plot_collision_map.py: {args.map}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
