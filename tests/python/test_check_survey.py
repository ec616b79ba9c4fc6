"""check() and plan_survey() from Python: the verdict of `multiarm check --trajectory` for a
file, a PlanResult and a SurveyResult; a broken plan fails it; a survey's traces."""
import json

import numpy as np
import pytest

from conftest import SAND_POOL, load_json, run_cli


def test_check_of_a_file_is_the_clis_verdict(multiarm, sand_pool, tmp_path):
    out = tmp_path / "plan.json"
    r = multiarm.plan(sand_pool, "crossing")
    r.save(out)  # a pathlib.Path
    verdict = multiarm.check(sand_pool, str(out))
    _, text, _ = run_cli("check", SAND_POOL, "--trajectory", str(out))
    assert verdict == json.loads(text)
    assert verdict["ok"] is True and verdict["certified_from"] == "piecewise_polynomial"
    # The result itself: the same checks on the document it would write.
    direct = multiarm.check(sand_pool, r)
    assert direct["ok"] is True
    assert direct["checks"] == verdict["checks"]


def test_a_plan_past_a_joint_limit_fails_the_check(multiarm, sand_pool, tmp_path):
    doc = multiarm.plan(sand_pool, "crossing").to_json()
    for r in doc["robots"]:
        del r["piecewise_polynomial"]  # the samples alone, one of them past the upper limit
    robot = doc["robots"][0]
    upper = sand_pool.robots[0].upper[0]
    robot["points"][len(robot["points"]) // 2]["positions"][0] = upper + 0.5
    path = tmp_path / "broken.json"
    path.write_text(json.dumps(doc))
    verdict = multiarm.check(sand_pool, str(path))
    assert verdict["ok"] is False
    assert verdict["checks"]["position_limits"]["ok"] is False
    rc, text, _ = run_cli("check", SAND_POOL, "--trajectory", str(path), check=False)
    assert rc == 1 and json.loads(text) == verdict


def test_check_of_a_bad_file_is_a_value_error(multiarm, sand_pool, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text("{\"robots\": 3}")
    with pytest.raises(ValueError, match="robots"):
        multiarm.check(sand_pool, str(path))


def test_a_survey_is_planned_checked_and_its_traces_match_the_cli(multiarm, sand_pool, tmp_path):
    s = multiarm.plan_survey(sand_pool, "cmp_center")
    assert s.solved and s.survey == "cmp_center"
    t = np.asarray(s.trigger_times)
    assert np.all(np.diff(t) > 0)
    traces = s.traces
    assert traces["transmitter"].shape == (len(t), 3)
    np.testing.assert_array_equal(traces["t"], t)
    verdict = multiarm.check(sand_pool, s)
    assert verdict["ok"] is True and verdict["checks"]["survey_stations"]["ok"] is True
    out = tmp_path / "survey.json"
    run_cli("survey", SAND_POOL, "--survey", "cmp_center", "--out", str(out))
    assert load_json(out)["survey"]["trigger_times"] == list(t)
    with pytest.raises(ValueError, match="from_line"):
        multiarm.plan_survey(sand_pool, from_line=-1)
