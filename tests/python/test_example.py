"""examples/python/compare_strategies.py runs: a row per sand-pool problem and strategy, every
solved plan passes multiarm.check (its exit code), and the figure is a PNG."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_compare_strategies_plans_every_problem_and_draws_the_figure(sand_pool, tmp_path):
    png = tmp_path / "compare.png"
    script = os.path.join(SOURCE_DIR, "examples", "python", "compare_strategies.py")
    p = subprocess.run([sys.executable, script, "--out", str(png)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = [line.split() for line in p.stdout.splitlines()[1:] if line and not line.startswith("figure")]
    assert {(r[0], r[1]) for r in rows} == {(pr.name, s) for pr in sand_pool.problems for s in ("time-adjust", "path-modify")}
    # Path modification solves the head-on and San-Diego problems that timing alone cannot.
    status = {(r[0], r[1]): r[2] for r in rows}
    assert status[("head_on", "path-modify")] == "solved"
    assert status[("head_on", "time-adjust")] != "solved"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
