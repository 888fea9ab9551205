"""Partial observability of one team on B fields: the runtime of the ``sensing`` and
``radio`` sections (`soccer_env.sensing`, docs/sensing.md).

`TeamSenses` is owned by `soccer_env.vector.SoccerVectorEnv`, one per team whose sections
are on. Every control cycle, after the physics and the referee, `TeamSenses.update`
perceives the ball and all robots from every robot of the team (`soccer_env.kernels.sense`: the
model of `soccer_env.perception.visible`, compiled, per-field field of view and range), draws the position noise, and
keeps per observer and object the last perceived values and the age since last seen.
From that state it gives

* `TeamSenses.observe`: the team's observation vectors with the ball and the robot blocks
  replaced by what each robot perceives (held when not seen), and the added columns of
  `added_features` (ages, the radio's teammate messages);
* `TeamSenses.perception`: a `soccer_env.perception.Perception` for the team's `TeamView`
  (what CAMBADA's world model and any other team reads);
* `TeamSenses.channel`: radio channels with this team's link quality and latency for a
  team's own payloads (CAMBADA's messages).

Frames: the team's attacking frame (`soccer_env.observation`); m, rad, s.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from soccer_env import kernels
from soccer_env.comms import TeamRadio
from soccer_env.observation import Feature
from soccer_env.perception import Perception
from soccer_env.sensing import RadioSpec, SensingSpec, is_random, resolve

_ROBOT_COLS = ("x", "y", "cos_yaw", "sin_yaw", "vx", "vy", "holding")
_BALL_COLS = ("ball_x", "ball_y", "ball_z", "ball_vx", "ball_vy", "ball_vz")
_BALL_REL = ("ball_fwd", "ball_left", "ball_dist")
MESSAGE_FIELDS = ("x", "y", "cos_yaw", "sin_yaw", "ball_x", "ball_y", "ball_age", "intention")
"""The fixed part of a radio packet (then ``radio.message_dims`` learned values)."""
NO_INTENTION = -1.0
"""Intention before a robot's first action in the episode."""


def added_features(field: Any, n: int, m: int, sensing: SensingSpec | None, radio: RadioSpec | None,
                   intention_top: float, intention_text: str) -> list[Feature]:
    """The columns the sections add after the env's own (name, frame, unit, range, meaning).

    Args:
        n, m: own robots and opponents. intention_top: largest intention value (the role
        level's last action index, 1 at the motion level), described by ``intention_text``.
    """
    xl, yl = field.x_limit, field.y_limit
    feats: list[Feature] = []
    if sensing is not None:
        cap = sensing.max_age
        feats.append(Feature("age_ball", "-", "s", 0.0, cap, "time since the robot last perceived the ball "
                                                             "(0 while seen; max_age before the first sighting)"))
        feats += [Feature(f"age_mate{k}", "-", "s", 0.0, cap, f"time since the robot last perceived teammate slot {k}")
                  for k in range(n - 1)]
        feats += [Feature(f"age_opp{k}", "-", "s", 0.0, cap, f"time since the robot last perceived opponent {k}")
                  for k in range(m)]
    if radio is not None:
        ball_age = (0.0, sensing.max_age) if sensing is not None else (0.0, 0.0)
        for k in range(n - 1):
            p, who = f"msg{k}_", f"teammate slot {k}"
            feats += [
                Feature(p + "x", "team", "m", -xl, xl, f"{who}'s reported position x"),
                Feature(p + "y", "team", "m", -yl, yl, f"{who}'s reported position y"),
                Feature(p + "cos_yaw", "team", "-", -1, 1, f"cosine of {who}'s reported heading"),
                Feature(p + "sin_yaw", "team", "-", -1, 1, f"sine of {who}'s reported heading"),
                Feature(p + "ball_x", "team", "m", -xl, xl, f"{who}'s own ball estimate x"),
                Feature(p + "ball_y", "team", "m", -yl, yl, f"{who}'s own ball estimate y"),
                Feature(p + "ball_age", "-", "s", *ball_age, f"age of {who}'s ball estimate when sent (0 without sensing)"),
                Feature(p + "intention", "-", "-", NO_INTENTION, intention_top,
                        f"{who}'s intention: {intention_text}; -1 none yet"),
            ]
            feats += [Feature(p + f"m{j}", "-", "-", -1, 1, f"{who}'s learned message value {j}")
                      for j in range(radio.message_dims)]
            feats.append(Feature(p + "age", "-", "s", 0.0, radio.max_age,
                                 f"time since {who}'s last received packet was sent (max_age: none yet)"))
    return feats


def _column(features: list[Feature], name: str) -> int:
    for i, f in enumerate(features):
        if f.name == name:
            return i
    raise KeyError(name)


class TeamSenses:
    """Perception with memory and the team radio of one team (module doc).

    Args:
        team: 0 blue, 1 yellow. sensing, radio: the team's sections (either may be None).
        num_fields, n, m: fields, own robots, opponents.
        features: the team's own observation layout (`soccer_env.observation.observation_features`).
        mates: (n, n-1) the teammate of each observer's mate slot (`ObservationBuilder.mates`, local).
        truth: callables of the team-frame true state: ``pos`` (B, n, 2), ``yaw`` (B, n), ``vel``
            (B, n, 3), ``opp_pos``, ``opp_yaw``, ``opp_vel``, ``ball_pos`` (B, 3), ``ball_vel`` (B, 3).
        dt: control period, s. low, high: bounds of the team's own observation columns.
        world: the `soccer_env.physics.Physics` (world-frame arrays the perception reads).
        robots: (n + m,) global robot indices, the team's first, then the opponents.
    """

    def __init__(self, team: int, sensing: SensingSpec | None, radio: RadioSpec | None, num_fields: int, n: int,
                 m: int, features: list[Feature], mates: np.ndarray, truth: dict, dt: float, low: np.ndarray,
                 high: np.ndarray, world: Any = None, robots: np.ndarray | None = None) -> None:
        self.team, self.sensing, self.radio_spec = team, sensing, radio
        self.B, self.n, self.m, self.dt = num_fields, n, m, dt
        self.truth = truth
        self.k = 1 + n + m                                               # objects: ball, own robots, opponents
        self._low, self._high = low.astype(np.float64), high.astype(np.float64)
        D = len(features)
        self.D = D
        self._ball = np.array([_column(features, c) for c in _BALL_COLS], dtype=np.int64)
        self._rel = np.array([_column(features, c) for c in _BALL_REL], dtype=np.int64)
        self._self = np.array([_column(features, "self_" + c) for c in ("x", "y", "cos_yaw", "sin_yaw")],
                              dtype=np.int64)
        prefixes = [f"mate{s}_" for s in range(n - 1)] + [f"opp{j}_" for j in range(m)]
        self._blocks = np.array([[_column(features, p + c) for c in _ROBOT_COLS] for p in prefixes],
                                dtype=int).reshape(len(prefixes), len(_ROBOT_COLS))
        # Object of every held column, per observer: ball 0, own robot j -> 1 + j, opponent j -> 1 + n + j.
        obj = np.full((n, D), -1)
        obj[:, self._ball] = 0
        for i in range(n):
            for s in range(n - 1):
                obj[i, self._blocks[s]] = 1 + int(mates[i, s])
            for j in range(m):
                obj[i, self._blocks[n - 1 + j]] = 1 + n + j
        self._held = obj >= 0                                             # (n, D)
        self._obj = np.maximum(obj, 0)
        # (n, R) object of each robot block of each observer's observation.
        self._slot_obj = np.concatenate([1 + mates.reshape(n, n - 1), np.broadcast_to(1 + n + np.arange(m), (n, m))],
                                        axis=1).astype(int)
        self._mates = mates
        self._recv = np.broadcast_to(np.arange(n)[:, None], mates.shape)
        self._block_xy = np.ascontiguousarray(self._blocks[:, :2], dtype=np.int64).reshape(-1, 2)
        self._age_objs = np.concatenate([np.zeros((n, 1), int), self._slot_obj], axis=1) if sensing is not None \
            else np.zeros((n, 0), int)
        self._radio_from = D + self._age_objs.shape[1]
        per_mate = len(MESSAGE_FIELDS) + 1 + (radio.message_dims if radio is not None else 0)
        self._width = self._radio_from + (per_mate * (n - 1) if radio is not None else 0)
        self._no_noise = np.zeros((1, 1, 1, 2))
        self._all_rows = np.arange(num_fields, dtype=np.int64)
        self.world = world
        self._robots = np.asarray(robots, dtype=np.int64)
        self._sign = 1.0 if team == 0 else -1.0
        self._yaw_off = 0.0 if team == 0 else float(np.pi)
        self.intention = np.full((num_fields, n), NO_INTENTION)
        self.message = np.zeros((num_fields, n, 0 if radio is None else radio.message_dims))
        self.reseed(np.random.SeedSequence())

    # ------------------------------------------------------------------ episodes
    def reseed(self, seed: np.random.SeedSequence) -> None:
        """Restart every generator (noise, per-episode draws, radios) from ``seed``."""
        self._seed = seed
        self._channels: dict[tuple[str, bytes], tuple[TeamRadio, np.ndarray]] = {}
        self._all_fields: dict[str, TeamRadio] = {}  # the channels on all fields, by name (a shortcut)
        noise, draws, radio = seed.spawn(3)
        self._noise = np.random.default_rng(noise)
        self._draws = np.random.default_rng(draws)
        self._radio_seed = radio
        self._params = self._resolve_all(np.arange(self.B), first=True)
        self.now = 0.0
        self.obs_radio = None
        if self.radio_spec is not None:
            self.obs_radio = self.channel("observation", len(MESSAGE_FIELDS) + self.radio_spec.message_dims)
        self._clear(None)

    def _resolve_all(self, fields: np.ndarray, first: bool = False) -> dict[str, np.ndarray]:
        params = {} if first else self._params
        for spec in (self.sensing, self.radio_spec):
            if spec is None:
                continue
            for name, value in spec.per_field().items():
                if first:
                    params[name] = resolve(value, self.B, self._draws, f"{spec.SECTION}.{name}")
                elif is_random(value):
                    params[name][fields] = self._draws.uniform(value.lo, value.hi, len(fields))
        if "fov" in params:
            params["cos_half"] = np.cos(np.radians(params["fov"]) / 2)
            params["all_round"] = params["fov"] >= 360.0
        return params

    def begin(self, fields: np.ndarray) -> None:
        """New episodes on ``fields``: new draws of ranged options, memory and radios cleared."""
        self._resolve_all(fields)
        for ch, idx in self._channels.values():
            local = np.flatnonzero(np.isin(idx, fields))
            if len(local):
                ch.reset(local)
                if self.radio_spec is not None:
                    ch.set_links(local, self._params["quality"][idx[local]], self._params["latency"][idx[local]])
        self._clear(fields)

    def _clear(self, fields: np.ndarray | None) -> None:
        sl = slice(None) if fields is None else fields
        if fields is None:
            B, n, k = self.B, self.n, self.k
            self.age = np.full((B, n, k), np.inf)
            self.pos = np.zeros((B, n, k, 2))
            self.vel = np.zeros((B, n, k, 2))
            self.yaw = np.zeros((B, n, k))
            self.seen = np.zeros((B, n, k), bool)
            self._last = np.zeros((B, n, self.D))
        else:
            self.age[sl] = np.inf
            self.pos[sl] = self.vel[sl] = self.yaw[sl] = 0.0
            self.seen[sl] = False
            self._last[sl] = 0.0
        self.intention[sl] = NO_INTENTION
        self.message[sl] = 0.0
        self._cache: dict[str, Any] = {}

    @property
    def seed(self) -> np.random.SeedSequence:
        """The seed sequence of the current generators (`reseed`)."""
        return self._seed

    def __getstate__(self) -> dict:
        """Pickle support: everything but ``truth`` (closures over the env), which the env
        sets again after unpickling."""
        return {k: v for k, v in self.__dict__.items() if k != "truth"}

    @property
    def params(self) -> dict[str, np.ndarray]:
        """The per-field values in force, name -> (B,) (read-only view)."""
        return self._params

    # ------------------------------------------------------------------ per cycle
    def update(self, fields: np.ndarray | None = None, start: bool = True) -> None:
        """Perceive now from every robot: all fields after a control cycle (their ages grow
        by ``dt``), or only ``fields``: with ``start`` their episode just began (memory
        cleared first), else the situation was rewritten mid-episode (`soccer_env.scenario.place`:
        seen objects are refreshed, the rest keep their memory and ages)."""
        self._cache = {}
        if fields is None:
            self.now += self.dt
        if self.sensing is None:
            return
        s, p, w = self.sensing, self._params, self.world
        noisy = s.noisy
        noise = self._noise.standard_normal(self.seen.shape + (2,)) if noisy else self._no_noise
        rows = self._all_rows if fields is None else np.asarray(fields, dtype=np.int64)
        dt = self.dt if fields is None else (-1.0 if start else 0.0)  # kernels.sense: < 0 clears, 0 refreshes
        kernels.sense(w.robot_pose(), w.robot_vel(), w.ball_pos(), w.ball_vel(), self._robots, self.n, self._sign,
                      self._yaw_off, p["cos_half"], p["all_round"], p["range"], s.occlusion, s.occluder_radius, noise,
                      p["noise_base"], p["noise_per_m"], noisy, rows, dt, self.seen,
                      self.age, self.pos, self.vel, self.yaw)

    def set_actions(self, intention: np.ndarray, message: np.ndarray | None) -> None:
        """What each robot commanded this step: its intention (B, n) and learned message (B, n, k)."""
        self.intention[:] = intention
        if message is not None and message.shape[-1]:
            np.clip(message, -1.0, 1.0, out=self.message)

    # ------------------------------------------------------------------ outputs
    def observe(self, base: np.ndarray) -> np.ndarray:
        """(B, n, D + added) float32 observations from the team's full-information ones (B, n, D)."""
        out = self._cache.get("obs")
        if out is not None:
            return out
        out = np.empty((self.B, self.n, self._width), dtype=np.float32)
        D = self.D
        if self.sensing is not None:
            kernels.sensed_observation(base.astype(np.float64), self._held, self._obj, self.seen, self._last, self.pos,
                                       self._ball[:2], self._block_xy, self._slot_obj, self._self, self._rel,
                                       self._low, self._high, self.age, self._age_objs, float(self.sensing.max_age),
                                       out)
        else:
            out[:, :, :D] = base
        if self.radio_spec is not None:
            self._radio_columns(out)
        self._cache["obs"] = out
        return out

    def _radio_columns(self, out: np.ndarray) -> None:
        """Send this cycle's packets (when the period has come) and write into ``out``
        (B, n, width) float32 the newest packet of each teammate slot and its age."""
        spec, n, radio = self.radio_spec, self.n, self.obs_radio
        if radio.due(self.now):
            msg = np.empty((self.B, n, radio.size))
            msg[:, :, :4] = out[:, :, self._self]
            msg[:, :, 4:6] = out[:, :, self._ball[:2]]
            msg[:, :, 6] = out[:, :, self.D] if self.sensing is not None else 0.0
            msg[:, :, 7] = self.intention
            msg[:, :, 8:] = self.message
            radio.send(self.now, msg)
        inbox, age = radio.receive(self.now)
        if n == 1:
            return
        K = radio.size
        block = out[:, :, self._radio_from:].reshape(self.B, n, n - 1, K + 1)
        block[..., :K] = inbox[:, self._recv, self._mates]
        block[..., K] = np.minimum(age[:, self._recv, self._mates], spec.max_age)

    def perception(self) -> Perception:
        """What each robot perceives this cycle (`soccer_env.perception.Perception`, team frame)."""
        if "perception" in self._cache:
            return self._cache["perception"]
        T, n = self.truth, self.n
        pos, yaw, vel = T["pos"](), T["yaw"](), T["vel"]()[..., :2]
        if self.sensing is None:
            per = full_perception(pos, yaw, vel, T["ball_pos"](), T["ball_vel"](), T["opp_pos"]())
        else:
            mates = slice(1, 1 + n)
            opps = slice(1 + n, None)
            per = Perception(pos=pos, yaw=yaw, vel=vel, ball=self.pos[:, :, 0], ball_vel=self.vel[:, :, 0],
                             sees_ball=self.seen[:, :, 0], mates=self.pos[:, :, mates], mate_yaw=self.yaw[:, :, mates],
                             mate_vel=self.vel[:, :, mates], sees_mate=self.seen[:, :, mates],
                             opps=self.pos[:, :, opps], sees_opp=self.seen[:, :, opps], ball_age=self.age[:, :, 0],
                             mate_age=self.age[:, :, mates], opp_age=self.age[:, :, opps])
        self._cache["perception"] = per
        return per

    def channel(self, name: str, size: int, fields: np.ndarray | None = None) -> TeamRadio:
        """A radio channel of this team for a payload of ``size`` floats on all fields (or
        the given field indices, in that order), with the team's period, per-field quality
        and latency (the ``radio`` section; lossless and immediate when it is off), seeded
        from the env's reset seed and the name. The env resets it on every field whose
        episode starts and after every env reset makes new channels. Equal names and
        fields give the same channel."""
        if fields is None:  # the common case, without building the key's array every cycle
            ch = self._all_fields.get(name)
            if ch is not None and ch.size == size:
                return ch
        idx = np.arange(self.B) if fields is None else np.asarray(fields, dtype=int)
        key = (name, idx.tobytes())
        entry = self._channels.get(key)
        if entry is None:
            spec = self.radio_spec or RadioSpec()
            p = self._params
            salt = [int(b) for b in name.encode()] + [int(i) for i in idx] if fields is not None else \
                [int(b) for b in name.encode()]
            seed = np.random.SeedSequence(self._radio_seed.entropy, spawn_key=self._radio_seed.spawn_key + tuple(salt))
            ch = TeamRadio(len(idx), self.n, size, spec.period, p["quality"][idx] if "quality" in p else 1.0,
                           p["latency"][idx] if "latency" in p else 0.0, seed)
            self._channels[key] = entry = (ch, idx)
            if fields is None:
                self._all_fields[name] = ch
        elif entry[0].size != size:
            raise ValueError(f"radio channel {name!r} carries {entry[0].size} values, asked for {size}")
        return entry[0]


class Radio:
    """A team's radio as a `TeamView` gives it (``view.radio``): ``channel(name, size)`` is
    a `soccer_env.comms.TeamRadio` over the view's fields (`TeamSenses.channel`);
    ``part(block)`` the radio of a slice of them (a team playing some of the fields)."""

    def __init__(self, senses: TeamSenses, fields: np.ndarray | None = None) -> None:
        self._senses, self._fields = senses, fields

    def channel(self, name: str, size: int) -> TeamRadio:
        return self._senses.channel(name, size, self._fields)

    def part(self, block: slice) -> Radio:
        fields = np.arange(self._senses.B) if self._fields is None else self._fields
        return Radio(self._senses, fields[block])


def _spread(x: np.ndarray, n: int, cols: int | None = None) -> np.ndarray:
    """``x`` (B, ...) repeated n times along a new axis 1, as a read-only view with stride 0
    there (what ``np.broadcast_to(x[:, None], ...)`` gives, at a third of its cost on small
    arrays); with ``cols`` only the first ``cols`` entries of the last axis."""
    shape = x.shape[:1] + (n,) + x.shape[1:-1] + ((x.shape[-1] if cols is None else cols),)
    if not x.flags.c_contiguous:
        return np.broadcast_to((x if cols is None else x[..., :cols])[:, None], shape)
    view = np.ndarray(shape, x.dtype, x, 0, x.strides[:1] + (0,) + x.strides[1:])
    view.flags.writeable = False
    return view


_ALL_SEEN: dict[tuple[int, ...], np.ndarray] = {}
"""Read-only all-True arrays by shape (the ``sees_*`` of `full_perception`)."""


def _all_seen(shape: tuple[int, ...]) -> np.ndarray:
    out = _ALL_SEEN.get(shape)
    if out is None:
        out = _ALL_SEEN[shape] = np.ones(shape, bool)
        out.flags.writeable = False
    return out


class FullPerception(Perception):
    """The `soccer_env.perception.Perception` of full information (`full_perception`): its
    per-observer arrays (``ball``, ``ball_vel``, ``sees_ball``, ``mates``, ``mate_yaw``,
    ``mate_vel``, ``sees_mate``, ``opps``, ``sees_opp``) are made on first read, each the
    read-only view `full_perception` documents; ``sources`` holds the team-frame arrays they
    repeat: (pos (B, n, 2) m, yaw (B, n) rad, vel (B, n, 2) m/s, ball_pos (B, >= 2) m,
    ball_vel (B, >= 2) m/s, opp_pos (B, m, 2) m). Built with all its fields (as
    ``dataclasses.replace`` does) it is a plain, eager Perception."""

    @property
    def untouched(self) -> bool:
        """None of the per-observer arrays has been made (read) yet: they are exactly the
        ``sources`` repeated."""
        d = self.__dict__
        return "sources" in d and d.keys().isdisjoint(_LAZY)

    def __getattr__(self, name: str):
        make = _LAZY.get(name)
        src = self.__dict__.get("sources")
        if make is None or src is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        value = self.__dict__[name] = make(*src)
        return value


_LAZY = {
    "ball": lambda pos, yaw, vel, ball, ball_vel, opp: _spread(ball, pos.shape[1], 2),
    "ball_vel": lambda pos, yaw, vel, ball, ball_vel, opp: _spread(ball_vel, pos.shape[1], 2),
    "sees_ball": lambda pos, yaw, vel, ball, ball_vel, opp: _all_seen(yaw.shape),
    "mates": lambda pos, yaw, vel, ball, ball_vel, opp: _spread(pos, pos.shape[1]),
    "mate_yaw": lambda pos, yaw, vel, ball, ball_vel, opp: _spread(yaw, pos.shape[1]),
    "mate_vel": lambda pos, yaw, vel, ball, ball_vel, opp: _spread(vel, pos.shape[1]),
    "sees_mate": lambda pos, yaw, vel, ball, ball_vel, opp: _all_seen(yaw.shape + (yaw.shape[1],)),
    "opps": lambda pos, yaw, vel, ball, ball_vel, opp: _spread(opp, pos.shape[1]),
    "sees_opp": lambda pos, yaw, vel, ball, ball_vel, opp: _all_seen(yaw.shape + (opp.shape[1],)),
}
"""How `FullPerception` makes each per-observer array from its ``sources``."""


def full_perception(pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball_pos: np.ndarray, ball_vel: np.ndarray,
                    opp_pos: np.ndarray) -> Perception:
    """Perception with everything visible and exact (full information), team frame. The
    per-observer arrays are read-only views repeating the truth along the observer axis
    (stride 0), and the ``sees_*`` arrays shared read-only all-True arrays; they are made on
    first read (a `FullPerception`)."""
    per = FullPerception.__new__(FullPerception)
    per.__dict__.update(pos=pos, yaw=yaw, vel=vel, ball_age=None, mate_age=None, opp_age=None,
                        sources=(pos, yaw, vel, ball_pos, ball_vel, opp_pos))
    return per


__all__ = ["TeamSenses", "Radio", "added_features", "full_perception", "FullPerception", "MESSAGE_FIELDS",
           "NO_INTENTION"]
