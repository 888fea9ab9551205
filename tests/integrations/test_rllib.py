"""RLlib: PPO, one shared policy for all agents, over ParallelPettingZooEnv (new and old API stacks)."""

import pytest

pytest.importorskip("ray.rllib")

from tests.integrations.conftest import run_example  # noqa: E402

pytestmark = pytest.mark.integrations


@pytest.fixture(scope="module")
def ray_local():
    import ray

    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False, ignore_reinit_error=True)
    yield
    ray.shutdown()


def test_ppo_new_api_stack_one_iteration(ray_local):
    ns = run_example("rllib")
    res = ns["result"]
    assert res["training_iteration"] == 1
    assert res["num_env_steps_sampled_lifetime"] >= 100
    assert "shared" in res["learners"]


def test_ppo_old_api_stack_one_iteration(ray_local):
    ns = run_example("rllib-old-stack")
    res = ns["result"]
    assert res["training_iteration"] == 1
    assert res["num_env_steps_sampled_lifetime"] >= 100
