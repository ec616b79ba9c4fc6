#!/usr/bin/python3
"""Plans every problem of the sand pool with both strategies and draws the comparison.

usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/compare_strategies.py
           [--scene environments/sand_pool.yaml] [--seed 1] [--time-limit 5] [--out compare_strategies.png]

Time adjustment keeps each gantry's path and shifts its timing (the collision map's delay or a
space-time schedule); path modification lets OMPL change the paths in the composite space.
Prints one row per problem and strategy (status, makespan, clearance, planning time), re-checks
every solved plan with multiarm.check(), and writes a matplotlib figure: makespan and planning
time per problem, the two strategies side by side, unsolved plans marked. Exit 1 when a solved
plan does not pass the independent check.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import multiarm  # noqa: E402

STRATEGIES = ["time-adjust", "path-modify"]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=os.path.join(here, "..", "..", "environments", "sand_pool.yaml"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=5.0)
    ap.add_argument("--out", default="compare_strategies.png")
    args = ap.parse_args()

    scene = multiarm.Scene.from_file(args.scene)
    rows, bad = [], 0
    print(f"{'problem':<12} {'strategy':<12} {'status':<12} {'makespan [s]':>12} {'clearance [m]':>14} {'time [ms]':>10}")
    for problem in scene.problems:
        for strategy in STRATEGIES:
            r = multiarm.plan(scene, problem, strategy=strategy, seed=args.seed, time_limit=args.time_limit)
            report = r.report
            makespan = report["makespan_s"] if r.solved else float("nan")
            clearance = report["min_clearance_m"] if r.solved else float("nan")
            ms = 1e3 * report["planning_time_s"]
            if r.solved and not multiarm.check(scene, r)["ok"]:
                bad += 1
                print(f"{problem.name}: the {strategy} plan does not pass multiarm.check", file=sys.stderr)
            status = str(r.status).split(".")[-1]
            rows.append((problem.name, strategy, status, makespan, ms))
            print(f"{problem.name:<12} {strategy:<12} {status:<12} {makespan:>12.2f} {clearance:>14.4f} {ms:>10.1f}")

    names = [p.name for p in scene.problems]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    width = 0.38
    for k, strategy in enumerate(STRATEGIES):
        mine = [r for r in rows if r[1] == strategy]
        x = [i + (k - 0.5) * width for i in range(len(names))]
        makespans = [r[3] if r[2] == "solved" else 0.0 for r in mine]
        axes[0].bar(x, makespans, width, label=strategy)
        axes[1].bar(x, [r[4] for r in mine], width, label=strategy)
        for xi, r in zip(x, mine):
            if r[2] != "solved":
                axes[0].text(xi, 0.5, r[2].replace("_", " "), rotation=90, ha="center", va="bottom", fontsize=8)
    axes[0].set_ylabel("makespan [s]")
    axes[1].set_ylabel("planning time [ms]")
    axes[1].set_yscale("log")
    for ax in axes:
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=20)
        ax.legend()
    fig.suptitle(f"{scene.name}: time adjustment vs path modification (seed {args.seed})")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"figure: {args.out}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
