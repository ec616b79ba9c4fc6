#!/usr/bin/python3
"""Plots a multiarm plan (the DESIGN.md trajectory JSON).

    tools/plot_plan.py PLAN.json --out DIR [--scene SCENE.yaml]

Writes into DIR:
  <robot>_joints.png   per robot: positions, velocities and accelerations of every joint against time,
                       with the joint limits drawn (1600 x 900 px)
  distance.png         the robot-robot minimum distance against time with the safety distance, when the
                       plan carries `report.min_distance_series`; otherwise the figure says so (1000 x 500 px)
  collision_map.png    the collision map over the two robots' path parameters with the schedule drawn on
                       it, only when the plan carries `report.collision_map` (800 x 800 px)

Limits come from, in this order: the plan's `report.joint_limits`
({robot: {lower, upper, velocity, acceleration}: lists in joint_names order}); else the scene (--scene, or
the plan's `scene` field taken as a path or as the name of environments/<name>.yaml), its URDFs' <limit>
tags and the scene's overrides; else they are not drawn and the figure says so.
Optional report fields read: joint_limits, safety_distance_m, min_distance_series ({t, distance_m, pairs?}),
collision_map ({robots, s1, s2, collides[i][j] for s1[i], s2[j], schedule: {t?, s1, s2}}).
Exit code 2 with one line on stderr on bad input.
"""
import argparse
import json
import math
import os
import pathlib
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parent.parent
DPI = 100
JOINTS_SIZE = (16, 9)
DISTANCE_SIZE = (10, 5)
MAP_SIZE = (8, 8)


class InputError(Exception):
    pass


def load_plan(path):
    try:
        with open(path) as f:
            plan = json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON: {e}")
    if not isinstance(plan, dict) or not isinstance(plan.get("robots"), list):
        raise InputError(f"{path}: 'robots' must be a list (DESIGN.md trajectory format)")
    if not plan["robots"]:
        reason = f" ({plan['reason']})" if plan.get("reason") else ""
        raise InputError(f"{path}: status '{plan.get('status', '?')}'{reason}: the plan has no trajectories to plot")
    for i, r in enumerate(plan["robots"]):
        for key in ("name", "joint_names", "points"):
            if key not in r:
                raise InputError(f"{path}: robots[{i}].{key} is missing")
        n = len(r["joint_names"])
        if not r["points"]:
            raise InputError(f"{path}: robots[{i}].points is empty")
        for k, p in enumerate(r["points"]):
            if "t" not in p or "positions" not in p:
                raise InputError(f"{path}: robots[{i}].points[{k}] needs 't' and 'positions'")
            for key in ("positions", "velocities", "accelerations"):
                if key in p and len(p[key]) != n:
                    raise InputError(f"{path}: robots[{i}].points[{k}].{key} has {len(p[key])} entries, "
                                     f"joint_names has {n}")
    plan.setdefault("report", {})
    return plan


# ---- limits ---------------------------------------------------------------------------------------

def urdf_limits(urdf_path):
    """{joint: {lower, upper, velocity}} from a URDF's <limit> tags."""
    try:
        root = ET.parse(urdf_path).getroot()
    except (OSError, ET.ParseError) as e:
        raise InputError(f"{urdf_path}: cannot read URDF: {e}")
    out = {}
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if limit is None or joint.get("type") not in ("prismatic", "revolute"):
            continue
        entry = {k: float(limit.get(k)) for k in ("lower", "upper", "velocity") if limit.get(k) is not None}
        entry["type"] = joint.get("type")
        out[joint.get("name")] = entry
    return out


def apply_override(limits, joints, override, key):
    """A scene override (scene.yaml `velocity_limits` / `acceleration_limits`): one number for every
    joint, or a list in joint order."""
    if isinstance(override, (int, float)):
        override = [override] * len(joints)
    if isinstance(override, list):
        for name, value in zip(joints, override):
            limits.setdefault(name, {})[key] = float(value)


def scene_limits(scene_path):
    """{robot: {joint: {lower, upper, velocity, acceleration, type}}} from a scene YAML (the format of
    README "Scenes") and its URDFs: URDF <limit> tags, narrowed by `position_limits: {lower, upper}` and
    replaced by `velocity_limits` / `acceleration_limits`. Joints in URDF order (a chain's order for
    URDFs written root to tip, like gantry.urdf)."""
    import yaml  # Debian's python3-yaml; only needed when limits come from the scene

    try:
        with open(scene_path) as f:
            scene = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        raise InputError(f"{scene_path}: cannot read scene: {e}")
    out = {}
    for i, r in enumerate(scene.get("robots", []) or []):
        if not isinstance(r, dict) or "name" not in r or "urdf" not in r:
            raise InputError(f"{scene_path}: robots[{i}] needs 'name' and 'urdf'")
        limits = urdf_limits(pathlib.Path(scene_path).parent / r["urdf"])
        joints = list(limits.keys())
        for key, field in (("velocity", "velocity_limits"), ("acceleration", "acceleration_limits")):
            if field in r:
                apply_override(limits, joints, r[field], key)
        pos = r.get("position_limits")
        if isinstance(pos, dict):
            for key in ("lower", "upper"):
                if isinstance(pos.get(key), list):
                    for name, value in zip(joints, pos[key]):
                        limits[name][key] = float(value)
        out[r["name"]] = limits
    return out


def find_scene(plan, plan_path, explicit):
    if explicit:
        if not os.path.exists(explicit):
            raise InputError(f"--scene {explicit}: no such file")
        return explicit
    name = plan.get("scene")
    if not isinstance(name, str) or not name:
        return None
    candidates = [pathlib.Path(name), pathlib.Path(plan_path).parent / name,
                  REPO / "environments" / name, REPO / "environments" / f"{name}.yaml"]
    for c in candidates:
        if c.is_file():
            return str(c)
    return None


def plan_limits(plan, plan_path, scene_arg):
    """Returns ({robot: {joint: {...}}}, where-they-came-from text)."""
    report_limits = plan["report"].get("joint_limits")
    if isinstance(report_limits, dict):
        out = {}
        for r in plan["robots"]:
            lim = report_limits.get(r["name"], {})
            out[r["name"]] = {j: {k: lim[k][i] for k in ("lower", "upper", "velocity", "acceleration")
                                  if isinstance(lim.get(k), list) and i < len(lim[k])}
                              for i, j in enumerate(r["joint_names"])}
        return out, "limits: plan report"
    scene = find_scene(plan, plan_path, scene_arg)
    if scene:
        return scene_limits(scene), f"limits: {os.path.relpath(scene)}"
    return {}, "limits: not drawn (no report.joint_limits, scene not found)"


# ---- figures --------------------------------------------------------------------------------------

def unit(name, lim):
    """Axis unit of a joint: from its URDF type when known, else the gantry's naming (x_axis... prismatic)."""
    kind = lim.get("type")
    if kind == "prismatic":
        return "m"
    if kind == "revolute":
        return "rad"
    return "m" if name.endswith("_axis") else "rad"


def plot_robot(robot, limits, source, plan, out_dir):
    names = robot["joint_names"]
    t = [p["t"] for p in robot["points"]]
    rows = [("positions", "position", ""), ("velocities", "velocity", "/s"), ("accelerations", "acceleration", "/s²")]
    fig, axes = plt.subplots(3, len(names), figsize=JOINTS_SIZE, dpi=DPI, sharex=True, squeeze=False)
    for col, joint in enumerate(names):
        lim = limits.get(joint, {})
        u = unit(joint, lim)
        for row, (key, label, suffix) in enumerate(rows):
            ax = axes[row][col]
            if all(key in p for p in robot["points"]):
                ax.plot(t, [p[key][col] for p in robot["points"]], color="C0", lw=1.4)
            else:
                ax.text(0.5, 0.5, f"no {key}\nin the plan", ha="center", va="center", transform=ax.transAxes, color="gray")
            bounds = []
            if row == 0:
                bounds = [lim[k] for k in ("lower", "upper") if k in lim]
            elif row == 1 and "velocity" in lim:
                bounds = [-lim["velocity"], lim["velocity"]]
            elif row == 2 and "acceleration" in lim:
                bounds = [-lim["acceleration"], lim["acceleration"]]
            for b in bounds:
                ax.axhline(b, color="C3", ls="--", lw=1.0)
            ax.grid(True, alpha=0.3)
            if row == 0:
                ax.set_title(joint, fontsize=10)
            if col == 0:
                ax.set_ylabel(label)
            ax.annotate(f"[{u}{suffix}]", xy=(0.02, 0.92), xycoords="axes fraction", fontsize=7, color="gray")
            if row == 2:
                ax.set_xlabel("t [s]")
    fig.suptitle(f"{robot['name']} — {plan.get('scene', '?')} / {plan.get('problem', '?')} / "
                 f"{plan.get('strategy', '?')} / {plan.get('profile', '?')} ({source}; dashed red)", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    path = out_dir / f"{robot['name']}_joints.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_distance(plan, out_dir, safety):
    fig, ax = plt.subplots(figsize=DISTANCE_SIZE, dpi=DPI)
    series = plan["report"].get("min_distance_series")
    ok = (isinstance(series, dict) and isinstance(series.get("t"), list) and isinstance(series.get("distance_m"), list)
          and len(series["t"]) == len(series["distance_m"]) and series["t"])
    if ok:
        ax.plot(series["t"], series["distance_m"], color="C0", lw=1.5, label="robot–robot minimum distance")
        k = min(range(len(series["t"])), key=lambda i: series["distance_m"][i])
        pair = series.get("pairs", [None] * len(series["t"]))[k] if isinstance(series.get("pairs"), list) else None
        note = f"min {series['distance_m'][k]:.3f} m at t = {series['t'][k]:.2f} s"
        if pair:
            note += f" ({pair[0]} – {pair[1]})"
        ax.plot([series["t"][k]], [series["distance_m"][k]], "o", color="C3", label=note)
        ax.set_ylim(bottom=0)
    else:
        ax.text(0.5, 0.5, "this plan carries no distance series\n(report.min_distance_series is absent)",
                ha="center", va="center", transform=ax.transAxes, fontsize=12, color="gray")
        ax.set_xlim(0, max(plan["report"].get("makespan_s", 1.0) or 1.0, 1e-3))
        ax.set_ylim(0, max(1.0, 2 * (safety or 0)))
    if safety is not None:
        ax.axhline(safety, color="C3", ls="--", lw=1.2, label=f"safety distance {safety:.3f} m")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance [m]")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=9)
    ax.set_title(f"robot–robot minimum distance — {plan.get('scene', '?')} / {plan.get('problem', '?')}")
    fig.tight_layout()
    path = out_dir / "distance.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_collision_map(plan, out_dir):
    cmap = plan["report"].get("collision_map")
    if not isinstance(cmap, dict):
        return None
    try:
        s1, s2, grid = cmap["s1"], cmap["s2"], cmap["collides"]
    except KeyError as e:
        raise InputError(f"report.collision_map.{e.args[0]} is missing")
    if len(grid) != len(s1) or any(len(row) != len(s2) for row in grid):
        raise InputError(f"report.collision_map.collides must be {len(s1)} rows of {len(s2)} (s1 by s2)")
    robots = cmap.get("robots", ["robot 1", "robot 2"])
    fig, ax = plt.subplots(figsize=MAP_SIZE, dpi=DPI)
    # collides[i][j] is at (s1[i], s2[j]): s1 across, s2 up, obstacle region dark.
    image = [[grid[i][j] for i in range(len(s1))] for j in range(len(s2))]
    ax.imshow(image, origin="lower", extent=(s1[0], s1[-1], s2[0], s2[-1]), cmap="Greys", vmin=0, vmax=1.4,
              aspect="auto", interpolation="nearest")
    schedule = cmap.get("schedule")
    if isinstance(schedule, dict) and schedule.get("s1") and schedule.get("s2"):
        ax.plot(schedule["s1"], schedule["s2"], color="C3", lw=2, label="schedule")
        ax.legend(loc="upper left")
    ax.set_xlabel(f"path parameter of {robots[0]}")
    ax.set_ylabel(f"path parameter of {robots[1]}")
    ax.set_title("collision map (dark: collision or closer than the safety distance)")
    fig.tight_layout()
    path = out_dir / "collision_map.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def scene_safety(plan, plan_path, scene_arg):
    s = plan["report"].get("safety_distance_m")
    if isinstance(s, (int, float)) and math.isfinite(s):
        return float(s)
    scene = find_scene(plan, plan_path, scene_arg)
    if scene:
        import yaml
        with open(scene) as f:
            data = yaml.safe_load(f) or {}
        if isinstance(data.get("safety_distance"), (int, float)):
            return float(data["safety_distance"])
    return None


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("plan", help="trajectory JSON (DESIGN.md format)")
    parser.add_argument("--out", required=True, help="folder for the PNGs (created)")
    parser.add_argument("--scene", help="scene YAML for the limits and the safety distance")
    args = parser.parse_args(argv)
    try:
        plan = load_plan(args.plan)
        limits, source = plan_limits(plan, args.plan, args.scene)
        safety = scene_safety(plan, args.plan, args.scene)
        out_dir = pathlib.Path(args.out)
        out_dir.mkdir(parents=True, exist_ok=True)
        written = [plot_robot(r, limits.get(r["name"], {}), source, plan, out_dir) for r in plan["robots"]]
        written.append(plot_distance(plan, out_dir, safety))
        cmap = plot_collision_map(plan, out_dir)
        if cmap:
            written.append(cmap)
    except InputError as e:
        print(f"plot_plan: error: {e}", file=sys.stderr)
        return 2
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
