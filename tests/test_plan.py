"""`soccer_env.plan.run_plan` in-process (no Ray needed): plan order, store and resume,
progress; and the pairing plan (`plan_pairing` -> `run_batch` -> `combine`)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from soccer_env.evaluation import BatchSpec, check_portable, combine, plan_pairing, play_pairing, run_batch
from soccer_env.plan import run_plan, task_key


def square(spec: dict) -> int:
    return spec["x"] ** 2


def test_results_in_plan_order_and_progress():
    calls = []
    specs = [{"x": x, "seed": 10 + i} for i, x in enumerate([3, 1, 2])]
    out = run_plan(specs, square, progress=lambda done, total: calls.append((done, total)))
    assert out == [9, 1, 4]
    assert calls == [(1, 3), (2, 3), (3, 3)]
    assert run_plan([], square) == []


def test_store_resume_runs_only_missing(tmp_path):
    ran = []

    def fn(spec):
        ran.append(spec["x"])
        return {"x": spec["x"], "arr": np.arange(spec["x"])}

    specs = [{"x": x} for x in range(4)]
    first = run_plan(specs, fn, store=tmp_path)
    assert ran == [0, 1, 2, 3]
    files = sorted(tmp_path.glob("task-*.pkl"))
    assert [f.name for f in files] == [task_key(i, s) for i, s in enumerate(specs)]
    files[2].unlink()
    ran.clear()
    calls = []
    second = run_plan(specs, fn, store=tmp_path, progress=lambda d, t: calls.append((d, t)))
    assert ran == [2]
    assert calls == [(3, 4), (4, 4)]  # the loaded ones in one call, then the one run
    assert all(a["x"] == b["x"] and np.array_equal(a["arr"], b["arr"]) for a, b in zip(first, second))
    ran.clear()
    run_plan(specs, fn, store=tmp_path)
    assert ran == []  # everything finished: nothing runs


def test_store_ignores_changed_spec_and_broken_file(tmp_path):
    ran = []

    def fn(spec):
        ran.append(spec)
        return spec["x"]

    run_plan([{"x": 1}, {"x": 2}], fn, store=tmp_path)
    (tmp_path / task_key(0, {"x": 1})).write_bytes(b"truncated")  # an interrupted write of old code
    ran.clear()
    assert run_plan([{"x": 1}, {"x": 5}], fn, store=tmp_path) == [1, 5]
    assert ran == [{"x": 1}, {"x": 5}]
    assert not list(tmp_path.glob(".tmp-*"))


def test_task_error_propagates_and_keeps_finished(tmp_path):
    def fn(spec):
        if spec == 1:
            raise RuntimeError("boom")
        return spec

    with pytest.raises(RuntimeError, match="boom"):
        run_plan([0, 1, 2], fn, store=tmp_path)
    assert len(list(tmp_path.glob("task-*.pkl"))) == 1


def test_pairing_plan_matches_play_pairing():
    kw = dict(matches=5, duration=4.0, team_size=2, fields=2, seed=7, nthread=1)
    specs = plan_pairing("chase", "random", **kw)
    assert [(s.a_blue, s.count, s.batch_seed) for s in specs] == [(True, 2, 7), (True, 1, 8), (False, 2, 9)]
    pickle.loads(pickle.dumps(specs))  # name specs travel to other processes
    direct = combine(specs, [run_batch(s) for s in specs])
    via = play_pairing("chase", "random", **kw)
    a, b = direct.figures(), via.figures()
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b
    assert np.array_equal(direct.batch_seed, via.batch_seed)


def test_ray_refuses_team_objects():
    from soccer_env.teams import make_team

    specs = plan_pairing(make_team("chase"), "random", matches=2, duration=1.0, team_size=1, fields=1)
    assert isinstance(specs[0], BatchSpec)
    with pytest.raises(TypeError, match="by name"):
        check_portable(specs)
    check_portable(plan_pairing("chase", "random", matches=2, duration=1.0, team_size=1, fields=1))


def test_train_seeds_command_line(tmp_path):
    from training import train as tr

    rest, seeds, ray = tr._split_seeds(["--config", "motion_smoke", "--seeds", "0", "1", "2", "--ray", "--n-steps",
                                        "32"])
    assert rest == ["--config", "motion_smoke", "--n-steps", "32"] and seeds == [0, 1, 2] and ray == "local"
    assert tr._split_seeds(["--ray", "10.0.0.1:6379", "--seeds", "4"])[1:] == ([4], "10.0.0.1:6379")
    assert tr.main(["--config", "motion_smoke", "--ray"]) == 2  # --ray needs --seeds
    cfg, _, _ = tr.parse_args(["--config", "motion_smoke", "--runs-dir", str(tmp_path)])
    auto = tr.seed_configs(cfg, [3, 4], named=False)
    assert [c.seed for c in auto] == [3, 4]
    assert [c.name.split("__")[:2] for c in auto] == [["motion_smoke", "3"], ["motion_smoke", "4"]]
    cfg.name = "mine"
    assert [c.name for c in tr.seed_configs(cfg, [3, 4], named=True)] == ["mine__seed3", "mine__seed4"]
    assert all(c.runs_dir == str(tmp_path.resolve()) for c in auto)
