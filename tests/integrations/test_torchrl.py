"""TorchRL: PettingZooWrapper over soccer_env.parallel_env, check_env_specs, a rollout, MAPPO-style collection."""

import math

import pytest

pytest.importorskip("torchrl")
pytest.importorskip("tensordict")

from tests.integrations.conftest import run_example  # noqa: E402

pytestmark = pytest.mark.integrations

def test_wrapper_specs_and_rollout():
    ns = run_example("torchrl")
    td = ns["td"]
    assert td.batch_size == (20,)
    assert td["blue", "observation"].shape[:2] == (20, 2)
    assert td["blue", "action"].shape == (20, 2, 6)
    assert ("next", "blue", "reward") in td.keys(True)
    assert td["next", "state"].shape[0] == 20
    # numeric infos reach the tensordict
    assert ("next", "blue", "info", "score") in td.keys(True)


def test_mappo_style_collection_two_iterations():
    ns = run_example("torchrl", "torchrl-mappo")
    assert ns["iterations"] == 2
    batch = ns["batch"]
    assert batch.batch_size == (40,)
    assert ("blue", "advantage") in batch.keys(True)
    assert len(ns["losses"]) == 2
    for step in ns["losses"]:
        assert all(math.isfinite(v) for v in step.values()), step
