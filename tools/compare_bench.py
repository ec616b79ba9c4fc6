#!/usr/bin/python3
"""Compares two `multiarm bench` output directories up to row order and wall-clock times.

usage: compare_bench.py A B

Checks that comparison.csv, comparison.md and runs.csv hold the same rows once the wall-clock
columns (planning times) are left out, and that every OMPL log (<experiment>.log) of one has its
experiment in the other with the same planners and as many runs each. When a directory holds
results.db (`multiarm bench --merge`), it must hold one experiment per log with all their runs.
Prints what differs; exit 0 when nothing does, 1 otherwise. Used by the shard/merge and Slurm
tests; handy after a cluster campaign too (the merged run against a local one).
"""
import csv
import glob
import os
import sqlite3
import sys

TIME_CSV_COLUMNS = {"median_time_s", "p90_time_s", "planning_time_s"}
TIME_MD_COLUMNS = {"median time [ms]", "p90 time [ms]"}


def csv_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if name not in TIME_CSV_COLUMNS]
    return [tuple(r[i] for i in keep) for r in rows[:1]], sorted(tuple(r[i] for i in keep) for r in rows[1:])


def md_rows(path):
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if l.startswith("|")]
    cells = [[c.strip() for c in l.strip("|").split("|")] for l in lines]
    keep = [i for i, name in enumerate(cells[0]) if name not in TIME_MD_COLUMNS]
    return [tuple(r[i] for i in keep) for r in cells[:2]], sorted(tuple(r[i] for i in keep) for r in cells[2:])


def log_planners(path):
    """{planner: run count} of an OMPL benchmark log."""
    with open(path) as f:
        lines = f.read().split("\n")
    i = next(k for k, l in enumerate(lines) if l.endswith(" planners") and l.split()[0].isdigit())
    planners = {}
    i += 1
    for _ in range(int(lines[i - 1].split()[0])):
        name = lines[i]
        i += 1
        i += int(lines[i].split()[0]) + 1  # common properties
        i += int(lines[i].split()[0]) + 1  # run properties
        runs = int(lines[i].split()[0])
        i += runs + 1
        if lines[i] != ".":
            i += int(lines[i].split()[0]) + 1
            i += int(lines[i].split()[0]) + 1
        assert lines[i] == ".", f"{path}: malformed log near line {i + 1}"
        i += 1
        planners[name] = planners.get(name, 0) + runs
    return planners


def main(a, b):
    problems = []
    for name, read in (("comparison.csv", csv_rows), ("runs.csv", csv_rows), ("comparison.md", md_rows)):
        ha, ra = read(os.path.join(a, name))
        hb, rb = read(os.path.join(b, name))
        if ha != hb:
            problems.append(f"{name}: headers differ: {ha} vs {hb}")
        for row in sorted(set(ra) ^ set(rb)):
            problems.append(f"{name}: only in {a if row in ra else b}: {','.join(row)}")
        if len(ra) != len(rb):
            problems.append(f"{name}: {len(ra)} rows in {a}, {len(rb)} in {b}")
    logs = {}
    for d in (a, b):
        logs[d] = {os.path.basename(p): log_planners(p) for p in glob.glob(os.path.join(d, "*.log"))}
    if set(logs[a]) != set(logs[b]):
        problems.append(f"OMPL logs differ: {sorted(logs[a])} vs {sorted(logs[b])}")
    for name in set(logs[a]) & set(logs[b]):
        if logs[a][name] != logs[b][name]:
            problems.append(f"{name}: planners and runs differ: {logs[a][name]} vs {logs[b][name]}")
    for d in (a, b):
        db = os.path.join(d, "results.db")
        if not os.path.exists(db):
            continue
        c = sqlite3.connect(db)
        experiments = c.execute("select count(*) from experiments").fetchone()[0]
        runs = c.execute("select count(*) from runs").fetchone()[0]
        want = sum(sum(p.values()) for p in logs[d].values())
        if experiments != len(logs[d]) or runs != want:
            problems.append(f"{db}: {experiments} experiments and {runs} runs, expected {len(logs[d])} and {want}")
        else:
            print(f"{db}: {experiments} experiment(s), {runs} runs")
    for p in problems:
        print(p)
    if not problems:
        print(f"{a} and {b} agree (up to row order and wall times)")
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
