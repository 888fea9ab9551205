"""FieldOfView: each robot observes the ball and the other robots through its own vision.

    env = FieldOfView(soccer_env.parallel_env(team_size=3), fov=180.0, range=8.0, noise_per_m=0.02,
                      occlusion=True, seed=0)

The perception model is `soccer_env.perception` (a robot sees an object within ``fov``
degrees centred on its heading, within ``range`` m, not hidden behind another robot's
disc when ``occlusion``; position noise std ``noise_base + noise_per_m * distance`` m).
All positions are in the robot's team attacking frame, as in the unwrapped observation.

What changes in the original columns (everything else passes through exactly):

* **ball** (``ball_x .. ball_vz``) and every **robot block** (``mate{k}_*``, ``opp{k}_*``):
  when the object is perceived now, its columns are the true values with the noisy
  perceived position in ``x, y`` (clipped to the field bounds); when it is not, all its
  columns keep the values of the last time it was perceived (zeros before the first
  sighting: "at the centre spot, at rest").
* ``ball_fwd``, ``ball_left``, ``ball_dist`` are recomputed from the robot's current
  (exact) pose and the reported ``ball_x, ball_y``, so they stay consistent with them;
  where the reported position is the true one they are the env's exact values.
* ``self_*`` (the robot's own localisation and odometry), ``ball_in_zone`` (the
  dribbler's ball sensor), the game phase and the score are exact, as the referee and
  the robot's own sensors give them.

Added columns, one per object, after the original ones (s, range [0, ``max_age``]):
``age_ball``, then ``age_mate{k}`` for each teammate slot and ``age_opp{k}`` for each
opponent, in the order of the blocks: time since the object was last perceived, 0 while
it is perceived, growing by the control period otherwise, ``max_age`` (the cap) before
its first sighting in the episode.

With ``fov=360``, infinite range, no noise and no occlusion the original columns are
exactly the unwrapped env's and every age is 0. Noise is drawn from a generator seeded
by ``seed`` and reseeded by ``reset(seed=...)``; equal seeds give equal observations.
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from soccer_env.checks import check_number, positive
from soccer_env.observation import Feature
from soccer_env.perception import OCCLUDER_RADIUS, PerceptionModel, SensorSpec
from soccer_env.wrappers.base import SoccerWrapper, column, feature_layout

_ROBOT_COLS = ("x", "y", "cos_yaw", "sin_yaw", "vx", "vy", "holding")
_BALL_HELD = ("ball_x", "ball_y", "ball_z", "ball_vx", "ball_vy", "ball_vz")
_BALL_REL = ("ball_fwd", "ball_left", "ball_dist")


def _robot_prefixes(features: list[Feature]) -> list[str]:
    """``mate{k}_`` and ``opp{k}_`` prefixes in column order."""
    out = []
    for f in features:
        if f.name.endswith("_holding") and not f.name.startswith("self_"):
            out.append(f.name[: -len("holding")])
    return out


class FieldOfView(SoccerWrapper):
    """Limited, noisy, occluded perception of ball and robots, with ages (see module doc).

    Args:
        env: a `soccer_env.parallel_env(...)` or a wrapper of one.
        fov: field of view centred on the heading, degrees in [0, 360].
        range: perception range, m (>= 0; inf: unlimited).
        noise_base: position noise std at distance 0, m (>= 0).
        noise_per_m: growth of the noise std per metre of distance, m/m (>= 0).
        occlusion: robots (discs of ``occluder_radius`` m) hide what is behind them.
        seed: seed of the noise generator (combined with the seed given to ``reset``).
        max_age: cap of the age columns, s (> 0); also their value before a first sighting.
        occluder_radius: radius of an occluding robot, m.

    Raises:
        ValueError: an argument out of range (fov outside [0, 360], negative range/noise).
        TypeError: ``env`` is not a soccer env.
    """

    _salt = 0x464F56

    def __init__(self, env: Any, fov: float = 360.0, range: float = math.inf,  # noqa: A002 (the documented name)
                 noise_base: float = 0.0, noise_per_m: float = 0.0, occlusion: bool = False, seed: int | None = None,
                 max_age: float = 10.0, occluder_radius: float = OCCLUDER_RADIUS) -> None:
        check_number("max_age", max_age, positive("s"))
        self.sensor = SensorSpec(fov=fov, range=range, noise_base=noise_base, noise_per_m=noise_per_m,
                                 occlusion=occlusion, occluder_radius=occluder_radius)
        self.max_age = float(max_age)
        super().__init__(env, seed)
        self.model = PerceptionModel(self.sensor, seed)
        self._build_tables()

    def _prefixes(self, agent: str) -> list[str]:
        return _robot_prefixes(feature_layout(self.env, agent))

    def _extra_features(self, agent: str) -> list[Feature]:
        feats = [Feature("age_ball", "-", "s", 0.0, self.max_age, "time since the ball was last perceived")]
        for p in self._prefixes(agent):
            kind, k = re.fullmatch(r"(mate|opp)(\d+)_", p).groups()
            what = "teammate slot" if kind == "mate" else "opponent"
            feats.append(Feature(f"age_{kind}{k}", "-", "s", 0.0, self.max_age,
                                 f"time since {what} {k} was last perceived"))
        return feats

    def _build_tables(self) -> None:
        agents = self.possible_agents
        inner = [feature_layout(self.env, a) for a in agents]
        f0 = inner[0]
        self._dim = len(f0)
        if any(len(f) != self._dim for f in inner):
            raise ValueError("FieldOfView needs observations of equal length for all agents")
        self._own = [column(f0, n) for n in ("self_x", "self_y", "self_cos_yaw", "self_sin_yaw")]
        for f in inner:  # shared columns must agree between teams
            if [column(f, n) for n in ("self_x", "self_y", "ball_x", "ball_fwd")] != \
                    [column(f0, n) for n in ("self_x", "self_y", "ball_x", "ball_fwd")]:
                raise ValueError("FieldOfView: agents' observation layouts disagree")
        self._ball = [column(f0, n) for n in _BALL_HELD]
        self._rel = [column(f0, n) for n in _BALL_REL]
        blocks = [[[column(f, p + c) for c in _ROBOT_COLS] for p in _robot_prefixes(f)] for f in inner]
        self._blocks = np.array(blocks)                          # (A, R, 7) column indices
        A, R, _ = self._blocks.shape
        self._rows = np.arange(A)[:, None, None]
        self._pos_bounds = (np.stack([self._low[a][: self._dim] for a in agents]),
                            np.stack([self._high[a][: self._dim] for a in agents]))
        self._held_mask = np.zeros((A, 1 + R, self._dim), dtype=bool)  # [agent, object, column]
        self._held_mask[:, 0, self._ball] = True
        for a in range(A):
            for r in range(R):
                self._held_mask[a, 1 + r, self._blocks[a, r]] = True
        self._last = np.zeros((A, self._dim))

    def _start(self, seed: int | None) -> None:
        if seed is not None:
            self.model.reseed(self._reset_seed(seed))
        self.model.reset()
        self._last = np.zeros_like(self._last)
        self._first = True

    def _transform(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        X = self._stack(obs)                                     # (A, D) float64
        own = X[:, self._own[:2]]
        c, s = X[:, self._own[2]], X[:, self._own[3]]
        yaw = np.arctan2(s, c)
        ball = X[:, self._ball[:2]]
        robots = X[self._rows, self._blocks[:, :, :2]]   # (A, R, 2)
        targets = np.concatenate([ball[:, None], robots], axis=1)
        occluders = np.concatenate([own[:, None], robots], axis=1)
        dt = 0.0 if self._first else self.dt
        self._first = False
        sight = self.model.sense(own[:, None], yaw[:, None], targets, occluders, dt)
        seen, pos, age = sight.seen[:, 0], sight.pos[:, 0], sight.age[:, 0]   # (A, 1+R), (A, 1+R, 2)
        keep_true = (seen[:, :, None] & self._held_mask).any(1)    # held columns of seen objects
        held_cols = self._held_mask.any(1)
        out = np.where(held_cols & ~keep_true, self._last, X)
        # Perceived positions (noisy when seen; the memory when not), clipped to the field.
        lo, hi = self._pos_bounds
        out[:, self._ball[0]], out[:, self._ball[1]] = pos[:, 0, 0], pos[:, 0, 1]
        out[self._rows[:, :, 0], self._blocks[:, :, 0]] = pos[:, 1:, 0]
        out[self._rows[:, :, 0], self._blocks[:, :, 1]] = pos[:, 1:, 1]
        np.clip(out, lo, hi, out=out, where=held_cols)
        self._last = out.copy()
        # Ball relative to the robot's current pose, from the reported ball position.
        dx, dy = out[:, self._ball[0]] - own[:, 0], out[:, self._ball[1]] - own[:, 1]
        exact = (out[:, self._ball[0]] == X[:, self._ball[0]]) & (out[:, self._ball[1]] == X[:, self._ball[1]])
        rel = (c * dx + s * dy, -s * dx + c * dy, np.hypot(dx, dy))
        for col, value in zip(self._rel, rel):
            out[:, col] = np.where(exact, X[:, col], value)
        ages = np.minimum(age, self.max_age)
        return self._split(np.concatenate([out, ages], axis=1))


__all__ = ["FieldOfView"]
