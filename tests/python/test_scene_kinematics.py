"""Scenes and kinematics from Python: what the scene file says, bad input as ValueError with the
CLI's message, forward kinematics equal to `multiarm kinematics`, the Jacobian against finite
differences."""
import json
import os

import numpy as np
import pytest

from conftest import SAND_POOL, SOURCE_DIR, cli_error, run_cli

URDF = os.path.join(SOURCE_DIR, "environments", "robots", "thesis_robot2.urdf")


def test_scene_lists_robots_problems_and_surveys(sand_pool):
    assert sand_pool.name == "sand_pool"
    assert [r.name for r in sand_pool.robots] == ["transmitter", "receiver"]
    for r in sand_pool.robots:
        assert len(r.joint_names) == r.dof == len(r.lower) == len(r.upper) == len(r.velocity)
        assert np.all(r.lower < r.upper)
        assert np.all(r.velocity > 0) and np.all(r.acceleration > 0)
    names = [p.name for p in sand_pool.problems]
    assert names[0] == "crossing" and "head_on" in names and "san_diego" in names
    p = sand_pool.problem("crossing")
    assert p.start.shape == (sand_pool.total_dof,) and p.goal.shape == (sand_pool.total_dof,)
    assert [s.name for s in sand_pool.surveys] == ["grid_common_offset", "cmp_center"]
    assert sand_pool.surveys[0].pattern == "common_offset"
    import multiarm
    import pathlib
    assert multiarm.Scene.from_file(pathlib.Path(SAND_POOL)).name == "sand_pool"  # os.PathLike too


def test_a_bad_scene_is_a_value_error_with_the_cli_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robots: [\n")
    import multiarm
    for path in (str(bad), str(tmp_path / "missing.yaml")):
        with pytest.raises(ValueError) as e:
            multiarm.Scene.from_file(path)
        assert str(e.value) == cli_error("check", path)


def test_an_unknown_problem_is_a_value_error_with_the_cli_message(sand_pool):
    import multiarm
    with pytest.raises(ValueError) as e:
        sand_pool.problem("nope")
    assert str(e.value) == cli_error("plan", SAND_POOL, "--problem", "nope")
    with pytest.raises(ValueError) as e:
        multiarm.plan(sand_pool, "nope")
    assert str(e.value) == cli_error("plan", SAND_POOL, "--problem", "nope")


def test_forward_kinematics_equals_the_kinematics_command(multiarm):
    chain = multiarm.Chain.from_urdf(URDF)
    assert chain.dof == 6 and chain.tip_link == "tool"
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(chain.lower, chain.upper)
        pose = multiarm.forward_kinematics(chain, q)
        _, out, _ = run_cli("kinematics", "--urdf", URDF, "--q", ",".join(repr(float(x)) for x in q))
        cli = json.loads(out)
        np.testing.assert_allclose(pose[:3, 3], cli["tip_position"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(pose[:3, :3], cli["tip_rotation"], rtol=0, atol=1e-12)
        np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])


def test_the_jacobians_linear_rows_are_the_tip_velocity(multiarm):
    chain = multiarm.Chain.from_urdf(URDF)
    rng = np.random.default_rng(5)
    h = 1e-6
    for _ in range(5):
        q = rng.uniform(chain.lower, chain.upper)
        J = multiarm.jacobian(chain, q)
        assert J.shape == (6, chain.dof)
        for i in range(chain.dof):
            dq = np.zeros(chain.dof)
            dq[i] = h
            dp = (multiarm.forward_kinematics(chain, q + dq)[:3, 3] - multiarm.forward_kinematics(chain, q - dq)[:3, 3]) / (2 * h)
            np.testing.assert_allclose(J[3:, i], dp, atol=1e-6)


def test_a_wrong_joint_vector_is_a_value_error(multiarm):
    chain = multiarm.Chain.from_urdf(URDF)
    with pytest.raises(ValueError, match="expected 6 values"):
        multiarm.forward_kinematics(chain, np.zeros(3))
    with pytest.raises(ValueError):
        multiarm.Chain.from_urdf(os.path.join(SOURCE_DIR, "no_such.urdf"))
