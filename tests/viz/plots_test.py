#!/usr/bin/python3
"""ctest: tools/plot_plan.py and tools/plot_bench.py on the fixtures write non-blank PNGs of the
expected sizes, degrade gracefully without the optional report fields, and reject bad input with one
line on stderr and exit code 2.

    plots_test.py --tools TOOLS_DIR --fixtures FIXTURES_DIR --out OUT_DIR
    plots_test.py --tools TOOLS_DIR --out OUT_DIR --cli MULTIARM --scene SCENE.yaml
        plans the scene's default problem with `multiarm plan` and plots that real plan instead
"""
import argparse
import json
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile

import matplotlib.image

PY = "/usr/bin/python3"
failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures += 1


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def check_png(path, size):
    check(path.is_file(), f"{path.name} written")
    if not path.is_file():
        return
    check(png_size(path) == size, f"{path.name} is {size[0]} x {size[1]} px (got {png_size(path)})")
    pixels = matplotlib.image.imread(path)
    # Not blank: a figure with drawn content has many distinct colours, a blank one has one.
    check(pixels.std() > 0.02 and len({tuple(p) for p in pixels[::23, ::23].reshape(-1, pixels.shape[2])}) > 8,
          f"{path.name} is not blank")


def run(*args):
    return subprocess.run([PY, *map(str, args)], capture_output=True, text=True, timeout=120)


def planned(tools, out, cli, scene):
    """A plan from the planner itself, in the DESIGN.md format, plotted with the scene's limits."""
    out.mkdir(parents=True)
    plan = out / "plan.json"
    r = subprocess.run([cli, "plan", scene, "--out", str(plan)], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0 and plan.is_file(), f"multiarm plan {scene} writes a plan ({r.stderr.strip()})")
    if not plan.is_file():
        return 1
    data = json.loads(plan.read_text())
    if data.get("status") != "solved":
        check(False, f"the default problem is solved (status {data.get('status')}: {data.get('reason')})")
        return 1
    r = run(tools / "plot_plan.py", plan, "--out", out / "plots", "--scene", scene)
    check(r.returncode == 0, f"plot_plan on the planned trajectory exits 0 ({r.stderr.strip()})")
    for robot in data["robots"]:
        check_png(out / "plots" / f"{robot['name']}_joints.png", (1600, 900))
    check_png(out / "plots" / "distance.png", (1000, 500))
    # A survey's trace table (issue 16): the station map and height / speed over time.
    traces = out / "traces.csv"
    r = subprocess.run([cli, "survey", scene, "--survey", "cmp_center", "--traces", str(traces)],
                       capture_output=True, text=True, timeout=300)
    check(r.returncode == 0 and traces.is_file(), f"multiarm survey {scene} writes traces.csv ({r.stderr.strip()})")
    r = run(tools / "plot_survey.py", traces, "--out", out / "survey.png", "--height", 0.65)
    check(r.returncode == 0, f"plot_survey on the planned traces exits 0 ({r.stderr.strip()})")
    check_png(out / "survey.png", (1300, 600))
    r = run(tools / "plot_survey.py", plan, "--out", out / "not_traces.png")
    check(r.returncode == 2 and "not a traces.csv" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          f"plot_survey on a plan JSON: exit 2, one line ({r.stderr.strip()})")
    print("plots_test (planned): " + ("all checks passed" if failures == 0 else f"{failures} check(s) failed"))
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tools", required=True)
    ap.add_argument("--fixtures")
    ap.add_argument("--out", required=True)
    ap.add_argument("--cli")
    ap.add_argument("--scene")
    a = ap.parse_args()
    tools, out = pathlib.Path(a.tools), pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    if a.cli:
        return planned(tools, out, a.cli, a.scene)
    fixtures = pathlib.Path(a.fixtures)

    # A plan with every optional report field: all four figures.
    r = run(tools / "plot_plan.py", fixtures / "full_plan.json", "--out", out / "full")
    check(r.returncode == 0, f"plot_plan full_plan.json exits 0 ({r.stderr.strip()})")
    for robot in ("transmitter", "receiver"):
        check_png(out / "full" / f"{robot}_joints.png", (1600, 900))
    check_png(out / "full" / "distance.png", (1000, 500))
    check_png(out / "full" / "collision_map.png", (800, 800))

    # Only the DESIGN.md fields: limits from the scene it names, no collision map, a distance figure
    # that says the series is absent.
    r = run(tools / "plot_plan.py", fixtures / "minimal_plan.json", "--out", out / "minimal")
    check(r.returncode == 0, f"plot_plan minimal_plan.json exits 0 ({r.stderr.strip()})")
    for robot in ("transmitter", "receiver"):
        check_png(out / "minimal" / f"{robot}_joints.png", (1600, 900))
    check_png(out / "minimal" / "distance.png", (1000, 500))
    check(not (out / "minimal" / "collision_map.png").exists(), "no collision_map.png without report.collision_map")

    # Bad input: one line on stderr, exit 2.
    with tempfile.TemporaryDirectory() as tmp:
        bad = pathlib.Path(tmp) / "bad.json"
        plan = json.loads((fixtures / "minimal_plan.json").read_text())
        plan["robots"][1]["points"][3]["positions"] = [0.0, 1.0]
        bad.write_text(json.dumps(plan))
        cases = [(fixtures / "no_such_plan.json", "no such file"), (bad, "robots[1].points[3].positions")]
        for path, expect in cases:
            r = run(tools / "plot_plan.py", path, "--out", pathlib.Path(tmp) / "o")
            lines = r.stderr.strip().splitlines()
            check(r.returncode == 2 and len(lines) == 1 and expect in lines[0],
                  f"plot_plan {path.name}: exit 2 and one line naming '{expect}' (got {r.returncode}: {r.stderr.strip()})")

        # plot_bench on the comparison table.
        r = run(tools / "plot_bench.py", fixtures, "--out", out / "bench")
        check(r.returncode == 0, f"plot_bench exits 0 ({r.stderr.strip()})")
        check_png(out / "bench" / "comparison_bars.png", (1600, 1000))
        broken = pathlib.Path(tmp) / "broken"
        broken.mkdir()
        (broken / "comparison.csv").write_text("problem,strategy,success_rate\ncrossing,time-adjust,1\n")
        r = run(tools / "plot_bench.py", broken)
        check(r.returncode == 2 and "missing columns" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
              f"plot_bench with missing columns: exit 2, one line ({r.stderr.strip()})")
    print("plots_test: " + ("all checks passed" if failures == 0 else f"{failures} check(s) failed"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
