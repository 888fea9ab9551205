"""Pickled and deep-copied envs step exactly like the original, and independently of it.

The physics keeps live views of MuJoCo's state (MjData arrays, `mujoco.batch.Batch` rows)
and the observation builder views of its source buffer; a copy that kept *copies* of the
views would hold robots and a ball that never move. SuperSuit's vector wrappers, RLlib and
Ray copy envs this way.
"""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import soccer_env

WARMUP = 41  # steps before the copy is taken (mid-episode)
STEPS = 500


def same(a, b, path="") -> None:
    """Assert ``a`` and ``b`` are identical: dicts, sequences, arrays (dtype and bits), numbers."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, (list, tuple)):
        assert type(a) is type(b) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape, path
        assert a.tobytes() == b.tobytes(), f"{path}: arrays differ"
    elif isinstance(a, float):
        assert isinstance(b, float) and (a == b or (a != a and b != b)), f"{path}: {a} != {b}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def vec_of(env):
    return env.vec if hasattr(env, "vec") else env


def snapshot(env) -> dict:
    """Everything that defines where the simulation goes next."""
    v = vec_of(env)
    return {"mujoco": v.physics.get_state(), "target": v.physics.target.copy(),
            "kick_timer": v.physics.kick_timer.copy(), "holding": v.physics.holding.copy(),
            "state": v.state(), "clock": v.referee.clock.copy(), "score": v.referee.score.copy()}


class Driver:
    """Steps one kind of env with actions from a given rng, resetting ended episodes."""

    def __init__(self, kind: str):
        self.kind = kind

    def action(self, env, rng):
        if self.kind == "parallel":
            space = env.action_space(env.possible_agents[0])
            if hasattr(space, "n"):
                return {a: int(rng.integers(space.n)) for a in env.agents}
            return {a: rng.uniform(-1, 1, 6) for a in env.agents}
        if self.kind == "single":
            space = env.action_space
            return int(rng.integers(space.n)) if hasattr(space, "n") else rng.uniform(-1, 1, 6)
        return rng.uniform(-1, 1, (env.num_fields, len(env.agents), 6))

    def reset(self, env, seed=None):
        return env.reset(seed=seed)

    def step(self, env, action):
        out = env.step(action)
        if self.kind == "parallel" and not env.agents:
            out = out + (env.reset(),)
        elif self.kind == "single" and (out[2] or out[3]):
            out = out + (env.reset(),)
        return out


CASES = {
    "parallel_cambada_3v3": ("parallel", lambda: soccer_env.parallel_env(team_size=3, opponent="cambada",
                                                                          duration=12.0)),
    "single_role_2v2": ("single", lambda: soccer_env.SingleRobotEnv(team_size=2, action_level="role",
                                                                     duration=30.0)),
    "vector_chase_3_fields": ("vector", lambda: soccer_env.vector_env(num_fields=3, opponent="chase", duration=6.0)),
    "parallel_role_auto_3v3": ("parallel", lambda: soccer_env.parallel_env(action_level="role", role_auto=True,
                                                                            team_size=3, duration=40.0)),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_copies_step_exactly_like_the_original(name):
    kind, make = CASES[name]
    drive = Driver(kind)
    env = make()
    drive.reset(env, seed=3)
    rng = np.random.default_rng(0)
    for _ in range(WARMUP):
        drive.step(env, drive.action(env, rng))
    pickled = pickle.loads(pickle.dumps(env))
    deep = copy.deepcopy(env)
    envs = (env, pickled, deep)
    for e in envs[1:]:
        same(snapshot(env), snapshot(e))
        assert not np.shares_memory(vec_of(e).physics.qpos, vec_of(env).physics.qpos)
    moved = 0.0
    start = vec_of(env).physics.robot_pose().copy()
    for i in range(STEPS):
        action = drive.action(env, rng)
        outs = [drive.step(e, copy.deepcopy(action)) for e in envs]
        for e, out in zip(envs[1:], outs[1:]):
            same(outs[0], out, f"step {i}")
            same(snapshot(env), snapshot(e), f"step {i}")
        moved = max(moved, float(np.abs(vec_of(env).physics.robot_pose() - start).max()))
    assert moved > 0.5  # the robots do move (a copy with dead views would fail the comparison anyway)


@pytest.mark.parametrize("name", sorted(CASES))
def test_copies_are_independent(name):
    kind, make = CASES[name]
    drive = Driver(kind)
    env = make()
    drive.reset(env, seed=1)
    rng = np.random.default_rng(2)
    for _ in range(5):
        drive.step(env, drive.action(env, rng))
    for clone in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
        before = snapshot(clone)
        for _ in range(20):
            drive.step(env, drive.action(env, rng))
        same(before, snapshot(clone))  # stepping the original leaves the copy alone
        now = snapshot(env)
        for _ in range(20):
            drive.step(clone, drive.action(clone, rng))
        same(now, snapshot(env))  # and the other way round
        assert not np.array_equal(snapshot(clone)["mujoco"], before["mujoco"])


def test_copy_before_reset_and_of_a_fresh_env():
    env = soccer_env.parallel_env(team_size=2, opponent="cambada")
    clone = pickle.loads(pickle.dumps(env))
    a, _ = env.reset(seed=5)
    b, _ = clone.reset(seed=5)
    same(a, b)
    acts = {k: np.full(6, 0.5) for k in env.agents}
    for _ in range(30):
        same(env.step(acts), clone.step(acts))


def test_physics_state_round_trip():
    env = soccer_env.vector_env(num_fields=2, opponent="chase")
    env.reset(seed=0)
    for _ in range(10):
        env.step(np.full((2, 5, 6), 0.3))
    phys = env.physics
    saved = phys.get_state()
    env.step(np.full((2, 5, 6), -0.3))
    assert not np.array_equal(saved, phys.get_state())
    phys.set_state(saved)
    same(saved, phys.get_state())
    with pytest.raises(ValueError, match="shape"):
        phys.set_state(saved[:1])


def test_copies_keep_the_shared_arrays_read_only():
    """The arrays an env returns without copying (no goals, never terminated, zero reward
    terms) stay read-only in a copy: writing into a returned array cannot corrupt later steps."""
    env = soccer_env.vector_env(num_fields=2, opponent="static", duration=2.0)
    env.reset(seed=0)
    for e in (env, pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
        _, _, term, _, info = e.step(np.zeros((2, len(e.agents), 6)))
        with pytest.raises(ValueError, match="read-only"):
            term[0] = True
        with pytest.raises(ValueError, match="read-only"):
            info["reward_terms"]["goal"][0] += 5


def test_dict_observation_spaces_are_per_agent():
    env = soccer_env.parallel_env(team_size=2, action_level="role", observation_format="dict")
    a, b = env.possible_agents[:2]
    assert env.observation_space(a)["action_mask"] is not env.observation_space(b)["action_mask"]
    assert env.observation_space(a) is env.observation_space(a)
