"""Communication: each robot hears its teammates over a lossy, delayed team radio.

    env = Communication(FieldOfView(soccer_env.parallel_env(team_size=3), fov=120.0), period=0.1,
                        quality=0.8, latency=0.05, seed=0)

Every ``period`` s (at the first control step at least ``period`` after the previous send;
at every step with ``period=0``) each controlled robot broadcasts one message over its
team's `soccer_env.comms.TeamRadio`; each packet reaches each teammate independently with
probability ``quality``, ``latency`` s after it was sent (delivered at the first control
step at or after that time). A receiver keeps the newest message that arrived from each
teammate. ``quality=1, latency=0`` is lossless and immediate.

**The message** of robot j, taken from its observation after the step (so, over a
`FieldOfView`, its *perceived* ball), all in the team's attacking frame:

* ``x, y`` (m), ``cos_yaw, sin_yaw``: j's own pose (its ``self_*`` columns);
* ``ball_x, ball_y`` (m): j's ball estimate (the ``ball_x, ball_y`` of its observation);
* ``ball_age`` (s): the age of that estimate (j's ``age_ball`` under a `FieldOfView`, else 0);
* ``intention``: what j commanded at the step just taken. At ``action_level="motion"``: 1
  if its dribbler command was on (it is going for or keeping the ball), else 0. At
  ``"role"``: the index of the CAMBADA role it chose (`agents.cambada.ROLES`). -1 before
  its first action in the episode.

**Added columns**, per teammate slot k (the same slot order as the ``mate{k}_`` blocks:
team robots by index with the observer left out), after all inner columns:
``msg{k}_x, msg{k}_y, msg{k}_cos_yaw, msg{k}_sin_yaw, msg{k}_ball_x, msg{k}_ball_y,
msg{k}_ball_age, msg{k}_intention`` (the last message received from that teammate;
zeros before the first one) and ``msg{k}_age`` (s since that message was *sent*, capped
at ``max_age``; ``max_age`` before the first one).

Packet drops come from generators seeded by ``seed`` and reseeded by ``reset(seed=...)``;
equal seeds give equal observations.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from soccer_env.checks import Bound, check_number, non_negative, positive
from soccer_env.comms import TeamRadio
from soccer_env.config import TEAMS
from soccer_env.observation import Feature
from soccer_env.wrappers.base import SoccerWrapper, column, feature_layout

MESSAGE_FIELDS = ("x", "y", "cos_yaw", "sin_yaw", "ball_x", "ball_y", "ball_age", "intention")
"""Layout of a radio message (see module doc)."""
_SOURCE = ("self_x", "self_y", "self_cos_yaw", "self_sin_yaw", "ball_x", "ball_y")
NO_INTENTION = -1.0
"""Intention before a robot's first action in the episode."""


class Communication(SoccerWrapper):
    """Teammates' last radio messages and their ages in every observation (see module doc).

    Args:
        env: a `soccer_env.parallel_env(...)` or a wrapper of one (e.g. `FieldOfView`).
        period: time between two broadcasts of a robot, s (>= 0).
        quality: probability that a packet reaches a teammate, in [0, 1].
        latency: delay of a packet, s (>= 0).
        seed: seed of the packet-drop generators (combined with the seed given to ``reset``).
        max_age: cap of the message-age columns, s (> 0).

    Raises:
        ValueError: an argument out of range. TypeError: ``env`` is not a soccer env.
    """

    _salt = 0x434F4D

    def __init__(self, env: Any, period: float = 0.1, quality: float = 1.0, latency: float = 0.0,
                 seed: int | None = None, max_age: float = 10.0) -> None:
        check_number("period", period, non_negative("s"))
        check_number("latency", latency, non_negative("s"))
        check_number("quality", quality, Bound(0.0, 1.0, "fraction of packets that arrive", lo_closed=True))
        check_number("max_age", max_age, positive("s"))
        self.period, self.quality, self.latency = float(period), float(quality), float(latency)
        self.max_age = float(max_age)
        super().__init__(env, seed)
        base = env.unwrapped
        self._role_level = bool(base.vec.action_layers)
        agents = self.possible_agents
        self._teams = []  # (agent rows, senders of each receiver's mate slots) per controlled team
        for team in TEAMS:
            rows = [i for i, a in enumerate(agents) if a.startswith(team + "_")]
            if rows:
                self._teams.append((np.array(rows), _others(len(rows))))
        src, age_src = [], []
        for a in agents:
            inner = feature_layout(self.env, a)
            src.append([column(inner, n) for n in _SOURCE])
            age_src.append(column(inner, "age_ball") if any(f.name == "age_ball" for f in inner) else -1)
        self._src = np.array(src)                      # (A, 6) columns of the message's first fields
        self._age_src = np.array(age_src)              # (A,) column of the ball age, -1: none
        self._rows = np.arange(len(agents))[:, None]
        self._seeds = np.random.SeedSequence(seed)
        self._radios: list[TeamRadio] = []
        self._intention = np.full(len(agents), NO_INTENTION)
        self._now = 0.0
        self._steps = 0

    def _extra_features(self, agent: str) -> list[Feature]:
        base = self.env.unwrapped
        cfg = base.config
        xl, yl = cfg.field.x_limit, cfg.field.y_limit
        team = agent.split("_")[0]
        n = cfg.sizes[TEAMS.index(team)]
        inner = feature_layout(self.env, agent)
        ball_age = next(((f.low, f.high) for f in inner if f.name == "age_ball"), (0.0, 0.0))
        if cfg.action_level == "role":
            top, what = float(base.action_space(agent).n - 1), "index of the role chosen"
        else:
            top, what = 1.0, "1 if the dribbler command was on, else 0"
        feats = []
        for k in range(n - 1):
            m = f"msg{k}_"
            who = f"teammate slot {k}"
            feats += [
                Feature(m + "x", "team", "m", -xl, xl, f"{who}'s reported position x"),
                Feature(m + "y", "team", "m", -yl, yl, f"{who}'s reported position y"),
                Feature(m + "cos_yaw", "team", "-", -1, 1, f"cosine of {who}'s reported heading"),
                Feature(m + "sin_yaw", "team", "-", -1, 1, f"sine of {who}'s reported heading"),
                Feature(m + "ball_x", "team", "m", -xl, xl, f"{who}'s ball estimate x"),
                Feature(m + "ball_y", "team", "m", -yl, yl, f"{who}'s ball estimate y"),
                Feature(m + "ball_age", "-", "s", ball_age[0], ball_age[1], f"age of {who}'s ball estimate when sent"),
                Feature(m + "intention", "-", "-", NO_INTENTION, top, f"{who}'s intention: {what}; -1 none yet"),
                Feature(m + "age", "-", "s", 0.0, self.max_age, f"time since {who}'s last received message was sent"),
            ]
        return feats

    def _start(self, seed: int | None) -> None:
        if seed is not None:
            self._seeds = self._reset_seed(seed)
        radio_seeds = self._seeds.spawn(len(self._teams))
        self._radios = [TeamRadio(1, len(rows), len(MESSAGE_FIELDS), self.period, self.quality, self.latency,
                                  seed=np.random.default_rng(s).integers(2**63))
                        for (rows, _), s in zip(self._teams, radio_seeds)]
        self._intention[:] = NO_INTENTION
        self._steps = 0
        self._now = 0.0

    def _after_step(self, actions: dict[str, Any]) -> None:
        for i, a in enumerate(self.possible_agents):
            if a in actions:
                act = actions[a]
                if self._role_level:
                    self._intention[i] = float(np.asarray(act).reshape(()))
                else:
                    self._intention[i] = 1.0 if float(np.asarray(act, dtype=float).reshape(-1)[5]) > 0 else 0.0
        self._steps += 1
        self._now = self._steps * self.dt

    def _transform(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        X = self._stack(obs)
        msgs = np.empty((len(X), len(MESSAGE_FIELDS)))
        msgs[:, :6] = X[self._rows, self._src]
        msgs[:, 6] = np.where(self._age_src >= 0, X[self._rows[:, 0], self._age_src], 0.0)
        msgs[:, 7] = self._intention
        out: dict[str, np.ndarray] = {}
        agents = self.possible_agents
        for (rows, others), radio in zip(self._teams, self._radios):
            n = len(rows)
            radio.send(self._now, msgs[rows][None])
            inbox, age = radio.receive(self._now)
            recv = np.arange(n)[:, None]
            got = inbox[0, recv, others]                                    # (n, n-1, K)
            ages = np.minimum(age[0, recv, others], self.max_age)[..., None]
            extra = np.concatenate([got, ages], axis=2).reshape(n, -1)
            out.update(self._split(np.concatenate([X[rows], extra], axis=1), [agents[i] for i in rows]))
        return out


def _others(n: int) -> np.ndarray:
    """(n, n-1): for receiver r, its teammates by index with r left out (the mate slot order)."""
    return np.array([[j for j in range(n) if j != r] for r in range(n)], dtype=int).reshape(n, n - 1)


__all__ = ["Communication", "MESSAGE_FIELDS", "NO_INTENTION"]
