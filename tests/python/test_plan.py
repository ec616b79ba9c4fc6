"""plan() from Python: the CLI's plan for the same seed (samples bit for bit, the report's keys
and figures), the status enum, positions_at, the GIL released while planning and Ctrl-C
(KeyboardInterrupt) stopping a long plan, and plans from several threads at once equal to the plans
made one at a time."""
import os
import signal
import threading
import time

import numpy as np
import pytest

from conftest import SAND_POOL, load_json, run_cli

# Figures of the report that do not depend on the machine (planning times do).
DETERMINISTIC = ["makespan_s", "min_clearance_m", "certified", "start_delays_s", "tip_path_length_m",
                 "peak_acceleration_fraction", "integrated_squared_jerk", "interior_stops", "strategy", "method"]


@pytest.mark.parametrize("problem,strategy", [("crossing", "auto"), ("head_on", "path-modify"),
                                              ("acute", "time-adjust")])
def test_samples_and_report_are_the_clis_for_the_same_seed(multiarm, sand_pool, tmp_path, problem, strategy):
    out = tmp_path / "plan.json"
    run_cli("plan", SAND_POOL, "--problem", problem, "--strategy", strategy, "--seed", "3", "--out", str(out))
    cli = load_json(out)
    r = multiarm.plan(sand_pool, problem, strategy=strategy, seed=3, distance_series_dt=0.01)
    assert r.status == multiarm.PlanStatus.solved and r.solved and r.reason == ""
    assert str(r.status).endswith(cli["status"])
    assert r.collision_type == cli["collision_type"]
    samples = r.sample(0.01)
    assert list(samples) == [robot["name"] for robot in cli["robots"]]
    for robot in cli["robots"]:
        s = samples[robot["name"]]
        np.testing.assert_array_equal(s["t"], [p["t"] for p in robot["points"]])
        for key in ("positions", "velocities", "accelerations"):
            np.testing.assert_array_equal(s[key], np.array([p[key] for p in robot["points"]]))
    assert set(r.report) == set(cli["report"])
    for key in DETERMINISTIC:
        assert r.report[key] == cli["report"][key], key


def test_positions_at_starts_at_the_start_and_ends_at_the_goal(multiarm, sand_pool):
    r = multiarm.plan(sand_pool, sand_pool.problem("crossing"))
    p = sand_pool.problem("crossing")
    np.testing.assert_allclose(r.positions_at(0.0), p.start, atol=1e-9)
    np.testing.assert_allclose(r.positions_at(r.report["makespan_s"]), p.goal, atol=1e-9)
    s = r.sample(0.05)
    first = sand_pool.robots[0]
    k = len(s[first.name]["t"]) // 2
    np.testing.assert_array_equal(r.positions_at(s[first.name]["t"][k])[:first.dof], s[first.name]["positions"][k])


def test_an_unsolved_plan_has_a_reason_and_no_samples(multiarm, sand_pool):
    r = multiarm.plan(sand_pool, "head_on", strategy="time-adjust")
    assert r.status == multiarm.PlanStatus.no_solution and not r.solved and r.reason
    assert str(r.status).endswith("no_solution")
    with pytest.raises(ValueError, match="no trajectory"):
        r.sample(0.01)


def test_bad_options_are_value_errors(multiarm, sand_pool):
    for kwargs, text in [({"strategy": "fast"}, "strategy"), ({"profile": "cubic"}, "profile"),
                         ({"planner": "RRTNope"}, "planner"), ({"time_limit": -1.0}, "time_limit"),
                         ({"seed": -1}, "seed"), ({"velocity_scaling": 0.0}, "scaling"),
                         ({"path_timing": "fastest"}, "path_timing")]:
        with pytest.raises(ValueError, match=text):
            multiarm.plan(sand_pool, "crossing", **kwargs)
    with pytest.raises(TypeError):
        multiarm.plan(sand_pool, 3)


@pytest.mark.parametrize("timing", ["smooth", "time-optimal"])
def test_path_timing_is_the_clis(multiarm, sand_pool, tmp_path, timing):
    out = tmp_path / "plan.json"
    run_cli("plan", SAND_POOL, "--problem", "crossing", "--strategy", "path-modify", "--seed", "3",
            "--path-timing", timing, "--out", str(out))
    cli = load_json(out)
    r = multiarm.plan(sand_pool, "crossing", strategy="path-modify", seed=3, path_timing=timing)
    assert r.solved
    for key in DETERMINISTIC:
        assert r.report[key] == cli["report"][key], key


def test_smooth_path_timing_is_smoother_and_no_faster(multiarm, sand_pool):
    smooth = multiarm.plan(sand_pool, "crossing", strategy="path-modify", seed=3)  # the default
    fast = multiarm.plan(sand_pool, "crossing", strategy="path-modify", seed=3, path_timing="time-optimal")
    assert smooth.solved and fast.solved
    assert sum(smooth.report["integrated_squared_jerk"]) < sum(fast.report["integrated_squared_jerk"])
    assert smooth.report["makespan_s"] >= fast.report["makespan_s"]


def _ticks_during(call):
    """Runs call() while another Python thread counts; returns (result, ticks strictly inside)."""
    stamps, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            stamps.append(time.monotonic())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.05)
    start = time.monotonic()
    result = call()
    end = time.monotonic()
    stop.set()
    t.join()
    margin = 0.1 * (end - start)
    return result, sum(1 for s in stamps if start + margin < s < end - margin), end - start


def test_the_gil_is_released_while_planning(multiarm, sand_pool):
    # An anytime planner uses its whole budget; another Python thread must run meanwhile.
    r, ticks, _ = _ticks_during(lambda: multiarm.plan(sand_pool, "head_on", strategy="path-modify",
                                                      planner="RRTstar", time_limit=1.0))
    assert ticks > 10, ticks
    assert r.status in (multiarm.PlanStatus.solved, multiarm.PlanStatus.failed)


def test_keyboard_interrupt_stops_a_long_plan(multiarm, sand_pool):
    budget = 120.0
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        multiarm.plan(sand_pool, "head_on", strategy="path-modify", planner="RRTstar", time_limit=budget)
    elapsed = time.monotonic() - start
    timer.join()
    assert elapsed < budget / 4, elapsed  # stopped at a check, not at the end of its budget
    # The module works on after an interrupt.
    assert multiarm.plan(sand_pool, "crossing").solved


def test_plans_from_several_threads_at_once_are_the_plans_made_one_at_a_time(multiarm, sand_pool):
    # Path modification repairs with RRTConnect: OMPL's random numbers come from one process-wide
    # seed generator, drawn only inside each plan's seed scope (docs/python.md).
    jobs = [(problem, seed) for problem in ("crossing", "head_on", "san_diego") for seed in (1, 2, 3, 4)]

    def samples(problem, seed):
        r = multiarm.plan(sand_pool, problem, strategy="path-modify", seed=seed, time_limit=120.0)
        assert r.solved, r.reason
        return r.sample(0.05)

    alone = {job: samples(*job) for job in jobs}
    for _ in range(3):
        together = {}

        def worker(job):
            together[job] = samples(*job)

        threads = [threading.Thread(target=worker, args=(job,)) for job in jobs]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert set(together) == set(jobs)
        for job in jobs:
            for name, s in alone[job].items():
                for key in ("t", "positions", "velocities", "accelerations"):
                    np.testing.assert_array_equal(together[job][name][key], s[key], err_msg=f"{job} {name} {key}")
