#!/usr/bin/python3
"""Motion-quality figures of issue #15 on the sand pool, from `multiarm plan` runs.

usage: motion_quality.py [--multiarm BIN] [--scene SCENE.yaml] [--seeds 1,2,3] [--out FILE.md]

Runs path modification on the five sand-pool problems for each seed, time adjustment (default
profile) on the same problems, and time adjustment with --profile time-optimal on crossing, each
with the trajectory sampled every 1 ms (--dt 0.001), and prints a Markdown table:
  interior stops  every joint of a robot below 1e-3 (rad/s or m/s) for >= 10 ms between its first
                  and last motion (counted from the 1 ms samples, independently of the report);
  squared jerk    the report's integrated squared jerk (summed over robots), and its ratio to time
                  adjustment's on the same problem;
  peak jerk       max over joints and 1 ms samples of |da/dt| (finite differences of the sampled
                  accelerations) over the joint's jerk limit (the report's when it gives one);
  tilt            the report's worst tool tilt (worst_tilt_deg) when the binary reports it;
  makespan, planning time.
The script only reads what `multiarm plan` writes, so the same script measures an older binary.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

PROBLEMS = ["crossing", "acute", "obtuse", "head_on", "san_diego"]
STOP_SPEED = 1e-3
STOP_TIME = 0.01


def run(binary, scene, problem, strategy, seed, profile=None, time_limit=5.0):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    cmd = [binary, "plan", scene, "--problem", problem, "--strategy", strategy, "--seed", str(seed),
           "--time-limit", str(time_limit), "--dt", "0.001", "--out", out]
    if profile:
        cmd += ["--profile", profile]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    try:
        with open(out) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {"status": "error", "robots": [], "report": {}}
    finally:
        os.unlink(out)


def interior_stops(points):
    moving = [max(abs(v) for v in p["velocities"]) >= STOP_SPEED for p in points]
    times = [p["t"] for p in points]
    stops, k, n = 0, 0, len(points)
    while k < n and not moving[k]:
        k += 1
    while k < n:
        while k < n and moving[k]:
            k += 1
        if k == n:
            break
        rest = k
        while k < n and not moving[k]:
            k += 1
        if k == n:
            break
        if times[k - 1] - times[rest] >= STOP_TIME - 1e-9:
            stops += 1
    return stops


def peak_jerk(points):
    """Per joint max |Δa/Δt| over consecutive samples."""
    if len(points) < 2:
        return []
    dof = len(points[0]["accelerations"])
    peaks = [0.0] * dof
    for a, b in zip(points, points[1:]):
        dt = b["t"] - a["t"]
        if dt <= 1e-9:
            continue
        for j in range(dof):
            peaks[j] = max(peaks[j], abs(b["accelerations"][j] - a["accelerations"][j]) / dt)
    return peaks


def figures(plan, jerk_limits):
    rep = plan.get("report", {})
    stops = sum(interior_stops(r["points"]) for r in plan.get("robots", []))
    pj = 0.0
    for r, limits in zip(plan.get("robots", []), jerk_limits):
        for p, lim in zip(peak_jerk(r["points"]), limits):
            pj = max(pj, p / lim)
    return {
        "status": plan.get("status"),
        "stops": stops,
        "sq_jerk": sum(rep.get("integrated_squared_jerk", []) or [float("nan")]),
        "peak_jerk": pj,
        "tilt": max(rep["worst_tilt_deg"]) if rep.get("worst_tilt_deg") else float("nan"),
        "makespan": rep.get("makespan_s", float("nan")),
        "time": rep.get("planning_time_s", float("nan")),
    }


def jerk_limits_of(scene):
    """Per robot, per joint jerk limit: the scene's jerk_limits, else acceleration / 0.25 s."""
    import yaml  # python3-yaml (Debian)

    with open(scene) as f:
        doc = yaml.safe_load(f)
    out = []
    for r in doc["robots"]:
        lim = r.get("jerk_limits")
        acc = r["acceleration_limits"]
        acc = acc if isinstance(acc, list) else [acc] * 6
        if lim is None:
            lim = [a / 0.25 for a in acc]
        elif not isinstance(lim, list):
            lim = [lim] * len(acc)
        out.append(lim)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--multiarm", default="build/multiarm")
    ap.add_argument("--scene", default="environments/sand_pool.yaml")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--out")
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    jl = jerk_limits_of(args.scene)
    lines = ["| problem | seed | path-modify status | interior stops | squared jerk | / time-adjust | peak jerk / limit | worst tilt [deg] | makespan [s] | planning [s] |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    total_stops, worst_tilt, worst_pj, ratios, pm_times, ta_times = 0, 0.0, 0.0, [], [], []
    for problem in PROBLEMS:
        ta = figures(run(args.multiarm, args.scene, problem, "time-adjust", 1), jl)
        ta_times.append(ta["time"])
        for seed in seeds:
            pm = figures(run(args.multiarm, args.scene, problem, "path-modify", seed), jl)
            total_stops += pm["stops"]
            worst_tilt = max(worst_tilt, pm["tilt"]) if pm["tilt"] == pm["tilt"] else worst_tilt
            worst_pj = max(worst_pj, pm["peak_jerk"])
            ratio = pm["sq_jerk"] / ta["sq_jerk"] if ta["sq_jerk"] > 0 else float("nan")
            ratios.append((problem, ratio))
            pm_times.append(pm["time"])
            lines.append(f"| {problem} | {seed} | {pm['status']} | {pm['stops']} | {pm['sq_jerk']:.3g} | {ratio:.3g} | "
                         f"{pm['peak_jerk']:.3g} | {pm['tilt']:.3g} | {pm['makespan']:.2f} | {pm['time']:.3f} |")
    spline = figures(run(args.multiarm, args.scene, "crossing", "time-adjust", 1), jl)
    topt = figures(run(args.multiarm, args.scene, "crossing", "time-adjust", 1, "time-optimal"), jl)
    lines += ["", f"interior stops, path-modify, {len(PROBLEMS)} problems x seeds {args.seeds}: {total_stops}",
              f"worst peak jerk / limit (1 ms samples): {worst_pj:.3g}; worst tilt: {worst_tilt:.3g} deg",
              "squared jerk / time-adjust, crossing/acute/obtuse: " +
              ", ".join(f"{p} {r:.3g}" for p, r in ratios if p in ("crossing", "acute", "obtuse")),
              f"time-adjust crossing: default profile {spline['status']} {spline['makespan']:.2f} s, "
              f"time-optimal {topt['status']} {topt['makespan']:.2f} s "
              f"(ratio {topt['makespan'] / spline['makespan']:.3f}), peak jerk / limit {topt['peak_jerk']:.3g}",
              f"median planning time: path-modify {sorted(pm_times)[len(pm_times) // 2]:.3f} s, "
              f"time-adjust {sorted(ta_times)[len(ta_times) // 2]:.3f} s"]
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
