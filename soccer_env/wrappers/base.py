"""Common base of the soccer observation wrappers: feature layouts, cached spaces, seeding."""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from pettingzoo.utils.wrappers import BaseParallelWrapper

from soccer_env.config import TEAMS
from soccer_env.observation import Feature, bounds, observation_features


def feature_layout(env: Any, agent: str) -> list[Feature]:
    """The documented features of ``agent``'s observation from ``env`` (a `SoccerParallelEnv`
    or a wrapper of one): a wrapper's `observation_features`, else the env's own table."""
    if isinstance(env, SoccerWrapper):
        return env.observation_features(agent)
    base = env.unwrapped
    cfg = base.config
    t = TEAMS.index(agent.split("_")[0])
    sizes = cfg.sizes if t == 0 else cfg.sizes[::-1]
    return observation_features(cfg.field, cfg.rules, *sizes)


def column(features: list[Feature], name: str) -> int:
    """Index of the feature called ``name``."""
    for i, f in enumerate(features):
        if f.name == name:
            return i
    raise KeyError(f"no observation feature {name!r}")


class SoccerWrapper(BaseParallelWrapper):
    """A PettingZoo parallel wrapper that appends documented columns to every observation.

    Subclasses implement `_extra_features(agent)`, `_start(seed)` (after the inner reset)
    and `_transform(obs)` (observations dict -> observations dict), and may record the
    (validated) actions in `_after_step`. Rewards, terminations, truncations, infos and ``state()``
    pass through unchanged.
    """

    _salt = 0

    def __init__(self, env: Any, seed: int | None = None) -> None:
        base = getattr(env, "unwrapped", None)
        if not hasattr(base, "config") or not hasattr(base, "vec"):
            raise TypeError(f"{type(self).__name__} wraps a soccer_env.parallel_env(...) (or a wrapper of one), "
                            f"got {type(env).__name__}")
        if any(isinstance(env.observation_space(a), gymnasium.spaces.Dict) for a in env.possible_agents):
            raise TypeError(f"{type(self).__name__} works on array observations; the env has dict observations "
                            "(observation_format='dict'): wrap the env made with the default "
                            "observation_format='box' (the action masks are in infos[agent]['action_mask'])")
        if seed is not None and (not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed must be a non-negative int or None, got {seed!r}")
        super().__init__(env)
        self.metadata = env.metadata
        self._base_seed = seed
        self.dt = float(base.vec.step_period)  # simulated time of one env step, s
        self._features: dict[str, list[Feature]] = {}
        self._spaces: dict[str, gymnasium.spaces.Box] = {}
        for a in env.possible_agents:
            feats = feature_layout(env, a) + self._extra_features(a)
            self._features[a] = feats
            low, high = bounds(feats)
            self._spaces[a] = gymnasium.spaces.Box(low, high, dtype=np.float32)
        self._low = {a: s.low for a, s in self._spaces.items()}
        self._high = {a: s.high for a, s in self._spaces.items()}
        self._stacked_bounds: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}

    # ------------------------------------------------------------------ to implement
    def _extra_features(self, agent: str) -> list[Feature]:
        raise NotImplementedError

    def _start(self, seed: int | None) -> None:
        raise NotImplementedError

    def _transform(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        raise NotImplementedError

    def _after_step(self, actions: dict[str, Any]) -> None:
        pass

    # ------------------------------------------------------------------ API
    def observation_features(self, agent: str) -> list[Feature]:
        """Every column of ``agent``'s observation (name, frame, unit, range, meaning)."""
        return self._features[self._known(agent)]

    def observation_space(self, agent: str) -> gymnasium.spaces.Box:
        """Box of ``agent``'s observation including the added columns (the same object every call)."""
        return self._spaces[self._known(agent)]

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs, infos = self.env.reset(seed=seed, options=options)
        self._start(seed)
        return self._transform(obs), infos

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        obs, rew, term, trunc, infos = self.env.step(actions)  # the env validates the actions
        self._after_step(actions)
        return self._transform(obs), rew, term, trunc, infos

    # ------------------------------------------------------------------ helpers
    def _known(self, agent: str) -> str:
        if agent not in self._spaces:
            raise KeyError(f"unknown agent {agent!r}; agents: {list(self._spaces)}")
        return agent

    def _reset_seed(self, reset_seed: int) -> np.random.SeedSequence:
        """Seed for this wrapper's generators after ``reset(seed=reset_seed)``: from the reset
        seed, a per-wrapper salt (stacked wrappers draw independent streams) and the
        wrapper's own seed. A reset without a seed continues the current streams."""
        extra = [] if self._base_seed is None else [int(self._base_seed)]
        return np.random.SeedSequence([int(reset_seed), self._salt] + extra)

    def _stack(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        try:
            return np.stack([np.asarray(obs[a], dtype=np.float64) for a in self.possible_agents])
        except KeyError as exc:
            raise KeyError(f"{type(self).__name__} needs the observations of all agents; missing {exc}") from None

    def _split(self, rows: np.ndarray, agents: list[str] | None = None) -> dict[str, np.ndarray]:
        """Observations dict of ``agents`` (default all) from their (len, dim) rows, as
        float32 clipped to the observation spaces."""
        agents = self.possible_agents if agents is None else agents
        key = tuple(agents)
        if key not in self._stacked_bounds:
            self._stacked_bounds[key] = (np.stack([self._low[a] for a in agents]),
                                         np.stack([self._high[a] for a in agents]))
        low, high = self._stacked_bounds[key]
        out = np.clip(rows.astype(np.float32), low, high)
        return dict(zip(agents, out))


__all__ = ["SoccerWrapper", "feature_layout", "column"]
