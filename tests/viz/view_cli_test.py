#!/usr/bin/python3
"""ctest: `multiarm view` refuses what it cannot show with one line on stderr and exit code 2, and
--export writes a complete folder with the scene and the plan inlined.

    view_cli_test.py --cli MULTIARM --scene SCENE.yaml --fixtures FIXTURES_DIR --out OUT_DIR
"""
import argparse
import json
import pathlib
import shutil
import subprocess
import sys

failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures += 1


def main():
    ap = argparse.ArgumentParser()
    for k in ("cli", "scene", "fixtures", "out"):
        ap.add_argument("--" + k, required=True)
    a = ap.parse_args()
    fixtures, out = pathlib.Path(a.fixtures), pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)

    def view(*args):
        return subprocess.run([a.cli, "view", *map(str, args)], capture_output=True, text=True, timeout=30)

    bad = out / "not_json.json"
    bad.write_text("{ not json")
    cases = [
        ((out / "missing.yaml", fixtures / "minimal_plan.json", "--export", out / "x"), "missing.yaml"),
        ((a.scene, out / "missing_plan.json", "--export", out / "x"), "missing_plan.json"),
        ((a.scene, bad, "--export", out / "x"), "not valid JSON"),
        ((a.scene, fixtures / "other_scene_plan.json", "--export", out / "x"), "three_gantries"),
        ((a.scene, fixtures / "minimal_plan.json", "--port", "70000"), "--port"),
        ((a.scene, fixtures / "minimal_plan.json", "--bogus", "1"), "--bogus"),
        ((), "missing SCENE"),
    ]
    for args, expect in cases:
        r = view(*args)
        lines = r.stderr.strip().splitlines()
        check(r.returncode == 2 and len(lines) == 1 and expect in lines[0] and r.stdout == "",
              f"view {' '.join(map(str, args))}: exit 2, one line naming '{expect}' (got {r.returncode}: {r.stderr.strip()})")
    check(not (out / "x").exists(), "nothing exported on bad input")

    # A plan that was not found has nothing to show: its status and reason are the message.
    unsolved = out / "no_solution.json"
    unsolved.write_text(json.dumps({"scene": "sand_pool", "problem": "head_on", "strategy": "time-adjust",
                                    "profile": "spline", "status": "no_solution", "reason": "head-on collision",
                                    "robots": [], "report": {}}))
    r = view(a.scene, unsolved, "--export", out / "x")
    check(r.returncode == 2 and "no_solution" in r.stderr and "head-on collision" in r.stderr,
          f"no_solution plan: status and reason on stderr ({r.stderr.strip()})")

    # A plan whose robots or joints are not the scene's.
    plan = json.loads((fixtures / "minimal_plan.json").read_text())
    plan["robots"][1]["joint_names"][2] = "z_axle"
    wrong_joint = out / "wrong_joint.json"
    wrong_joint.write_text(json.dumps(plan))
    r = view(a.scene, wrong_joint, "--export", out / "x")
    check(r.returncode == 2 and "robots[1].joint_names[2]" in r.stderr and "z_axle" in r.stderr,
          f"unknown joint named with its key path ({r.stderr.strip()})")

    # A good export: the page files and data.js with the scene (URDF text inlined) and the plan.
    r = view(a.scene, fixtures / "full_plan.json", "--export", out / "export")
    check(r.returncode == 0 and r.stderr == "", f"export exits 0 ({r.stderr.strip()})")
    for name in ("index.html", "viewer.js", "viewer.css", "data.js"):
        check((out / "export" / name).is_file() and (out / "export" / name).stat().st_size > 0, f"export/{name} written")
    data_js = (out / "export" / "data.js").read_text() if (out / "export" / "data.js").is_file() else ""
    prefix = "window.MULTIARM_DATA = "
    check(data_js.startswith(prefix), "data.js assigns window.MULTIARM_DATA")
    if data_js.startswith(prefix):
        data = json.loads(data_js[len(prefix):].rstrip().rstrip(";"))
        names = [rb["name"] for rb in data["scene"]["robots"]]
        check(names[:2] == ["transmitter", "receiver"], f"scene robots {names}")
        check(all("<robot" in rb["urdf"] and len(rb["quaternion"]) == 4 for rb in data["scene"]["robots"]),
              "every robot carries its URDF text and base pose")
        check(len(data["scene"]["obstacles"]) > 0 and all("shape" in o for o in data["scene"]["obstacles"]),
              "obstacles exported")
        check(data["plan"]["problem"] == "crossing" and data["error"] is None, "plan inlined, no error")
    html = (out / "export" / "index.html").read_text() if (out / "export" / "index.html").is_file() else ""
    check('type="module"' not in html and "http" not in html.split("<body>")[-1],
          "the page loads only local classic scripts (opens from disk)")
    print("view_cli_test: " + ("all checks passed" if failures == 0 else f"{failures} check(s) failed"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
