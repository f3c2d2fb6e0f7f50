"""The Python package on the query crate's fixture (a 3 x 3 x 16 cm bar): plans agree with the
CLI's, poses and joints are numpy arrays, tasks in the task format plan, errors raise with the
planner's message, and one planner serves several threads."""

import json
import subprocess
import threading

import numpy as np
import pytest

import regrasp

# The bar on its -x face (placement 2) turned onto its -y face (placement 4) at one spot: one
# regrasp at the station.
START = (2, 0.5, 0.1, 0.0)
GOAL = (4, 0.5, 0.1, 0.0)


def without_timing(plan):
    d = dict(plan)
    d.pop("timing")
    return d


def test_a_plan_is_the_clis_plan_with_numpy_poses_and_joints(fixture_db, cell, query_bin):
    planner = regrasp.Planner(fixture_db, cell)
    plan = planner.plan("bar", "plane+gripper", 0, START, GOAL)
    assert plan.found and plan.reason is None and plan.regrasps == 1
    assert len(plan.steps) == 2 * (plan.regrasps + 1)
    assert [s.action for s in plan.steps] == ["pick", "place", "pick", "place"]
    assert plan.steps[1].support in ("plane", "gripper") and plan.steps[1].node is not None
    for s in plan.steps:
        assert s.joints.shape == (6,) and s.joints.dtype == np.float64
        for pose in (s.object_pose, s.tcp_pose):
            assert pose.shape == (4, 4)
            np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
            np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-12)
    # The same task through the CLI gives the same plan, step for step.
    out = subprocess.run(
        [str(query_bin), "plan", "--db", str(fixture_db), "--cell", str(cell), "--object", "bar",
         "--supports", "plane,gripper", "--k", "0", "--start", ",".join(map(str, START)), "--goal", ",".join(map(str, GOAL))],
        capture_output=True, text=True, check=True,
    )
    assert without_timing(json.loads(out.stdout)) == without_timing(plan.to_dict())
    # The numpy views hold the JSON's numbers.
    d = plan.to_dict()
    np.testing.assert_array_equal(plan.steps[2].lift_joints, d["steps"][2]["lift_joints"])
    np.testing.assert_array_equal(plan.steps[3].object_pose, np.array(d["steps"][3]["object_pose"]))
    # The part stays where it was placed until it is picked again.
    np.testing.assert_array_equal(plan.steps[1].object_pose, plan.steps[2].object_pose)
    # The plan is executable: a transit before each step and home, and a timed trajectory whose
    # arrays hold the JSON's numbers and end at the execution time.
    assert len(plan.transits) == len(plan.steps) + 1
    assert plan.transits[0]["waypoints"][-1] == d["steps"][0]["approach_joints"]
    t, joints, width, segment = plan.trajectory
    assert joints.shape == (len(t), 6) and width.shape == t.shape and len(segment) == len(t)
    assert np.all(np.diff(t) > 0) and t[-1] == pytest.approx(plan.execution_time_s)
    np.testing.assert_array_equal(joints[3], d["trajectory"][3]["joints"])
    assert segment[0] == "home" and "transit" in segment


def test_a_task_with_a_measured_start_and_a_free_goal_plans(fixture_db, cell):
    planner = regrasp.Planner(fixture_db, cell)
    placements = planner.placements("bar")
    assert [s for _, s, _ in placements] == ["plane"] * 6 + ["gripper"]
    # The bar on its -x face at (0.5, 0.1), measured 1 degree off about x through its centre.
    station_t_object = placements[2][2]
    rest = station_t_object.copy()
    rest[:2, 3] += [0.5, 0.1]
    a = np.radians(1.0)
    tilt = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    measured = rest.copy()
    measured[:3, :3] = tilt @ rest[:3, :3]
    # Upright, 0.25 m above the table (a free goal).
    free = placements[0][2].copy()
    free[:3, 3] += [0.45, -0.3, 0.25]
    task = {"object": "bar", "supports": "plane+gripper", "k": 0, "start": {"pose": measured}, "goal": [{"pose": free}]}
    plan = planner.plan_task(task)
    assert plan.found, plan.reason
    assert plan.start["placement"] == 2 and abs(plan.start["snap_angle"] - a) < 1e-9
    assert plan.goal["index"] == 0 and plan.goal["placement"] is None
    last = plan.steps[-1]
    assert (last.action, last.support, last.placement) == ("place", "goal", None)
    np.testing.assert_allclose(last.object_pose, free, atol=1e-12)
    # JSON text works as well as a dict.
    same = planner.plan_task(json.dumps({**task, "start": {"pose": measured.tolist()}, "goal": {"pose": free.tolist()}}))
    assert [s.grasp for s in same.steps] == [s.grasp for s in plan.steps]


def test_bad_input_raises_with_the_planners_message_and_no_plan_is_data(fixture_db, cell):
    planner = regrasp.Planner(fixture_db, cell)
    with pytest.raises(regrasp.RegraspError, match="unknown object `nut`"):
        planner.plan("nut", "plane", 0, START, GOAL)
    with pytest.raises(regrasp.RegraspError, match="bad support set `plane,table`"):
        planner.plan("bar", "plane,table", 0, START, GOAL)
    with pytest.raises(regrasp.RegraspError, match="start placement 6 of `bar` is a gripper placement"):
        planner.plan("bar", "plane", 0, (6, 0.5, 0.1, 0.0), GOAL)
    with pytest.raises(regrasp.RegraspError, match=r"goal\[0\]: missing `yaw`"):
        planner.plan_task({"object": "bar", "start": {"placement": 2, "x": 0.5, "y": 0.1, "yaw": 0}, "goal": [{"placement": 4, "x": 0.5, "y": 0.1}]})
    with pytest.raises(regrasp.RegraspError, match="cannot open"):
        regrasp.Planner("/nonexistent/regrasp.sqlite", cell)
    far = planner.plan("bar", "plane", 0, (0, 1.15, 0.9, 0.0), (0, 0.5, 0.0, -1.0))
    assert not far.found and far.reason_code == "start_unreachable" and far.steps == [] and "unreachable" in far.reason


def test_random_tasks_are_seeded(fixture_db, cell):
    planner = regrasp.Planner(fixture_db, cell)
    a = planner.random("bar", "plane+gripper", 6, 40, seed=3)
    b = planner.random("bar", "plane+gripper", 6, 40, seed=3)
    assert len(a) == 40
    assert [(s, g, p.found, p.regrasps) for s, g, p in a] == [(s, g, p.found, p.regrasps) for s, g, p in b]
    assert any(p.found for _, _, p in a)
    # Each is the plan of its task.
    s, g, p = next(t for t in a if t[2].found)
    assert [x.grasp for x in planner.plan("bar", "plane+gripper", 6, s, g).steps] == [x.grasp for x in p.steps]


def test_one_planner_serves_several_threads_with_the_sequential_results(fixture_db, cell):
    planner = regrasp.Planner(fixture_db, cell)
    tasks = [(s, g) for s, g, _ in planner.random("bar", "plane+pin+gripper", 0, 60, seed=5)]
    sequential = [planner.plan("bar", "plane+pin+gripper", 0, s, g).to_json() for s, g in tasks]
    results = [None] * len(tasks)

    def work(offset):
        for i in range(offset, len(tasks), 4):
            results[i] = planner.plan("bar", "plane+pin+gripper", 0, *tasks[i]).to_json()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    strip = lambda j: without_timing(json.loads(j))
    assert [strip(r) for r in results] == [strip(r) for r in sequential]


def test_a_plan_exports_for_the_controller_as_the_library_does(fixture_db, cell, query_bin, tmp_path):
    planner = regrasp.Planner(fixture_db, cell)
    plan = planner.plan("bar", "plane+gripper", 0, START, GOAL)
    csv = planner.export(plan, "csv").splitlines()
    rows = [l for l in csv if l and not l.startswith("#")]
    header, data = rows[0].split(","), [r.split(",") for r in rows[1:]]
    assert "time_s" in header[0] or header[0].startswith("t"), header
    times = [float(r[0]) for r in data]
    assert all(b > a for a, b in zip(times, times[1:])), "times strictly increase"
    rapid = planner.export(plan, "rapid", name="bar_task")
    assert rapid.count("MODULE bar_task") == 1 and "ENDMODULE" in rapid and "MoveAbsJ" in rapid
    # The same files as the CLI writes from the plan's JSON.
    (tmp_path / "plan.json").write_text(plan.to_json())
    subprocess.run([str(query_bin), "export", "--plan", str(tmp_path / "plan.json"), "--cell", str(cell), "--out", str(tmp_path), "--name", "bar_task"], check=True, capture_output=True)
    assert (tmp_path / "bar_task.mod").read_text() == rapid
    # The plan's JSON round trip may change a float's last bit: compare the numbers to 1e-12.
    def close(a, b):
        if isinstance(a, dict):
            return a.keys() == b.keys() and all(close(a[k], b[k]) for k in a)
        if isinstance(a, list):
            return len(a) == len(b) and all(close(x, y) for x, y in zip(a, b))
        if isinstance(a, float) or isinstance(b, float):
            return abs(a - b) <= 1e-12 * max(1.0, abs(a))
        return a == b
    assert close(json.loads((tmp_path / "bar_task.json").read_text()), json.loads(planner.export(plan, "json", name="bar_task")))
    with pytest.raises(regrasp.RegraspError):
        planner.export(plan, "pdf")
    with pytest.raises(regrasp.RegraspError):
        planner.export(planner.plan("bar", "plane", 0, (0, 1.15, 0.9, 0.0), GOAL), "csv")
