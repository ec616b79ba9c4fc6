#!/usr/bin/python3
"""Reproduces the thesis's section 5.3 example (figs. 5.7-5.16) with `multiarm profile`.

The tip moves x 0->10, y 0->4, z 0->6 (section 5.3.1, thesis units) with a 4-3-4 and a
3-5-3 profile on each axis (lift-off and set-down at 10 % and 90 % of the way); the joint
motion comes from theta_dot = J^-1 V_tip (eq. 5.3), integrated by eq. 5.4 with eq. 5.5's
differences, on the thesis's Cartesian robot 2. A third figure compares the four joint
profile families on one joint.

    tools/plot_profiles.py [--multiarm build/multiarm] [--urdf environments/robots/thesis_robot2.urdf]
                           [--out docs/profiles] [--durations 2,6,2] [--dt 0.01]

Writes <out>/434_tip.png, 434_joints.png, 353_tip.png, 353_joints.png, joint_profiles.png.
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIP_KNOTS = "0,1,9,10;0,0.4,3.6,4;0,0.6,5.4,6"  # x; y; z: initial, lift-off, set-down, final
AXES = ("x", "y", "z")


def run_profile(multiarm, args):
    proc = subprocess.run([multiarm, "profile"] + args, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit("multiarm profile failed (exit %d): %s" % (proc.returncode, proc.stderr.strip()))
    return json.loads(proc.stdout)


def knot_times(durations):
    t, out = 0.0, [0.0]
    for d in durations:
        t += d
        out.append(t)
    return out


def mark_knots(ax, knots):
    for k in knots[1:-1]:
        ax.axvline(k, color="0.8", lw=0.8, ls="--", zorder=0)


def plot_tip(data, label, path):
    t = [s["t"] for s in data["samples"]]
    knots = knot_times(data["durations"])
    fig, axs = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    for ax, key, unit in zip(axs, ("position", "velocity", "acceleration"), ("", "/s", "/s²")):
        for i, name in enumerate(AXES):
            ax.plot(t, [s[key][i] for s in data["samples"]], label=name)
        mark_knots(ax, knots)
        ax.set_ylabel("tip %s [unit%s]" % (key, unit))
        ax.grid(True, alpha=0.3)
    axs[0].legend(loc="upper left")
    axs[0].set_title("Tip point, %s profile on x, y, z (thesis figs. %s)" % (label, "5.7-5.9" if label == "4-3-4" else "5.13-5.15"))
    axs[-1].set_xlabel("t [s]  (dashed: lift-off and set-down)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_joints(data, label, path):
    joints = data["joints"]
    names = joints["joint_names"]
    pts = joints["points"]
    knots = knot_times(data["durations"])
    fig, axs = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    for ax, key, unit in zip(axs, ("positions", "velocities", "accelerations"), ("", "/s", "/s²")):
        rows = [p for p in pts if key in p]
        t = [p["t"] for p in rows]
        for j, name in enumerate(names):
            ax.plot(t, [p[key][j] for p in rows], label=name)
        mark_knots(ax, knots)
        ax.set_ylabel("joint %s [unit%s]" % (key[:-1] if key != "velocities" else "velocity", unit))
        ax.grid(True, alpha=0.3)
    axs[0].legend(loc="upper left", fontsize=8, ncol=2)
    axs[0].set_title("Joints of %s through dθ/dt = J⁻¹ V_tip (eq. 5.3), %s (thesis figs. %s)"
                     % (os.path.basename(joints["urdf"]), label, "5.10-5.12" if label == "4-3-4" else "5.16"))
    axs[-1].set_xlabel("t [s]  (max tip drift of eq. 5.4: %.2e)" % joints["max_tip_position_error"])
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_families(multiarm, dt, path):
    cases = [
        ("4-3-4", ["--type", "434", "--knots", "0,1,9,10", "--durations", "2,6,2"]),
        ("3-5-3", ["--type", "353", "--knots", "0,1,9,10", "--durations", "2,6,2"]),
        ("five-cubic", ["--type", "five-cubic", "--knots", "0,1,9,10", "--durations", "2,2,2,2,2"]),
        ("spline (4 knots)", ["--type", "spline", "--knots", "0,1,9,10", "--durations", "2,6,2"]),
    ]
    fig, axs = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    for label, args in cases:
        data = run_profile(multiarm, args + ["--dt", str(dt)])
        t = [s["t"] for s in data["samples"]]
        for ax, key in zip(axs, ("position", "velocity", "acceleration")):
            ax.plot(t, [s[key] for s in data["samples"]], label=label)
    for ax, key, unit in zip(axs, ("position", "velocity", "acceleration"), ("", "/s", "/s²")):
        mark_knots(ax, [0, 2, 8, 10])
        ax.set_ylabel("%s [unit%s]" % (key, unit))
        ax.grid(True, alpha=0.3)
    axs[0].legend(loc="upper left")
    axs[0].set_title("One joint, θ: 0 → 1 (lift-off) → 9 (set-down) → 10, 10 s")
    axs[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--multiarm", default=os.path.join(ROOT, "build", "multiarm"))
    ap.add_argument("--urdf", default=os.path.join(ROOT, "environments", "robots", "thesis_robot2.urdf"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "profiles"))
    ap.add_argument("--durations", default="2,6,2", help="lift-off, travel, set-down durations [s]")
    ap.add_argument("--dt", type=float, default=0.01)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for label, kind in (("4-3-4", "434"), ("3-5-3", "353")):
        data = run_profile(a.multiarm, ["--type", kind, "--tip-knots", TIP_KNOTS, "--durations", a.durations,
                                        "--dt", str(a.dt), "--urdf", a.urdf])
        plot_tip(data, label, os.path.join(a.out, kind + "_tip.png"))
        plot_joints(data, label, os.path.join(a.out, kind + "_joints.png"))
    plot_families(a.multiarm, a.dt, os.path.join(a.out, "joint_profiles.png"))
    print("wrote", ", ".join(sorted(f for f in os.listdir(a.out) if f.endswith(".png"))), "in", a.out)


if __name__ == "__main__":
    main()
