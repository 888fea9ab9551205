"""The batch work on Ray (docs/cluster.md): a local Ray of 2 CPUs started here; every run
is compared with the same plan run in-process (identical figures), a worker killed mid-run
is retried, and a run with a store resumes from its finished tasks."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

pytest.importorskip("ray")

from benchmarks import coordination, coordination_grid  # noqa: E402
from benchmarks.tournament import main as tournament_main  # noqa: E402
from benchmarks.tournament import tournament  # noqa: E402
from soccer_env.evaluation import combine, plan_pairing, play_pairing, run_batch  # noqa: E402
from soccer_env.plan import run_plan  # noqa: E402

pytestmark = pytest.mark.integrations
LIMIT_S = 180
"""The whole module fails (SIGALRM) rather than hang past this (it takes ~15 s on 2 cores)."""

SMALL = dict(matches=4, duration=3.0, team_size=2, fields=1, seed=5, nthread=1)
"""A tournament of several tasks per pairing (1 field a batch)."""


@pytest.fixture(scope="module")
def ray_local():
    import signal

    import ray

    def too_long(signum, frame):
        raise TimeoutError(f"tests/integrations/test_ray.py took more than {LIMIT_S} s")

    previous = signal.signal(signal.SIGALRM, too_long)
    signal.alarm(LIMIT_S)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def _figures(result) -> dict:
    """`to_dict` (a tournament) or `figures` (a pairing) without wall times."""
    d = json.loads(json.dumps(result.to_dict() if hasattr(result, "to_dict") else result.figures()))
    d.pop("wall_time_s", None)
    for p in d.get("pairings", []):
        p.pop("wall_time_s")
    return d


def test_tournament_on_ray_equals_local(ray_local):
    teams = ["chase", "static", "random"]
    local = tournament(teams, **SMALL)
    seen = []
    on_ray = tournament(teams, ray="local", on_task=lambda done, total: seen.append((done, total)), **SMALL)
    assert _figures(on_ray) == _figures(local)
    assert seen == [(i, 12) for i in range(1, 13)]  # 3 pairings x 4 batches, as they finished
    for a, b in zip(local.pairings, on_ray.pairings):
        assert np.array_equal(a.goals, b.goals) and np.array_equal(a.batch_seed, b.batch_seed)


def test_tournament_cli_on_ray(ray_local, tmp_path, capsys):
    argv = ["chase", "random", "--matches", "2", "--duration", "2", "--team-size", "1", "--fields", "1",
            "--no-plot", "--json", "--out", str(tmp_path / "out")]
    assert tournament_main(argv + ["--ray", "--store", str(tmp_path / "store")]) == 0
    on_ray = json.loads(capsys.readouterr().out)
    assert len(list((tmp_path / "store").glob("task-*.pkl"))) == 2
    assert tournament_main(argv) == 0
    local = json.loads(capsys.readouterr().out)
    for d in (on_ray, local):
        d.pop("wall_time_s")
        for p in d["pairings"]:
            p.pop("wall_time_s")
    assert on_ray == local


def test_killed_worker_is_retried(ray_local, tmp_path):
    specs = plan_pairing("chase", "random", **SMALL)
    marker = str(tmp_path / "died")

    def dies_once(spec):
        if spec.batch_seed == specs[1].batch_seed and not os.path.exists(marker):
            open(marker, "w").close()
            os._exit(1)  # the worker process dies mid-run
        return run_batch(spec)

    parts = run_plan(specs, dies_once, ray="local", retries=2)
    assert os.path.exists(marker)
    assert _figures(combine(specs, parts)) == _figures(play_pairing("chase", "random", **SMALL))


def test_resume_runs_only_missing_tasks(ray_local, tmp_path):
    specs = plan_pairing("static", "chase", **SMALL)
    calls = tmp_path / "calls"
    calls.mkdir()

    def counted(spec):
        (calls / f"{spec.batch_seed}-{len(os.listdir(calls))}").touch()
        return run_batch(spec)

    store = tmp_path / "store"
    first = run_plan(specs, counted, ray="local", store=store)
    assert len(list(calls.iterdir())) == len(specs)
    files = sorted(store.glob("task-*.pkl"))
    assert len(files) == len(specs)
    files[2].unlink()  # as if the run had been interrupted before that task finished
    for f in calls.iterdir():
        f.unlink()
    second = run_plan(specs, counted, ray="local", store=store)
    ran = [f.name.split("-")[0] for f in calls.iterdir()]
    assert ran == [str(specs[2].batch_seed)]
    assert _figures(combine(specs, second)) == _figures(combine(specs, first)) == _figures(
        play_pairing("static", "chase", **SMALL))


def test_static_grid_on_ray_equals_local(ray_local):
    kw = dict(robots=3, trials=20, seed=2, progress=False, chunk=500)
    local = coordination.static(**kw)
    on_ray = coordination.static(ray="local", **kw)
    assert on_ray["rows"] == local["rows"] and on_ray["shape"] == local["shape"]
    for s in local["success"]:
        assert np.array_equal(on_ray["success"][s], local["success"][s])


def test_play_grid_on_ray_equals_local(ray_local):
    kw = dict(teams=["explicit", "implicit"], qualities=(0.0, 1.0), fovs=(90.0, 360.0), fields=2, duration=2.0,
              progress=False)
    local = coordination_grid.grid(**kw)
    on_ray = coordination_grid.grid(ray="local", **kw)
    assert on_ray["rows"] == local["rows"] and on_ray["teams"] == local["teams"]


def test_training_seeds_as_ray_tasks(ray_local, tmp_path):
    """``soccer-env train --seeds 0 1 --ray``: one run per seed, each in its own directory,
    trained by Ray tasks, each for the step budget with the seed it was given."""
    from training.train import train_seeds

    argv = ["--config", "motion_smoke", "--runs-dir", str(tmp_path), "--name", "tiny", "--team-size", "1",
            "--total-steps", "64", "--opponent", "static", "--eval-reference", "none", "--eval-every", "0",
            "--no-progress"]
    assert train_seeds(argv, [0, 1], ray="local") == 0
    for k in (0, 1):
        run = tmp_path / f"tiny__seed{k}"
        assert (run / "model.zip").stat().st_size > 1000
        summary = json.loads((run / "summary.json").read_text())
        assert summary["steps"] >= 64
        assert f"seed: {k}" in (run / "config.yaml").read_text()
