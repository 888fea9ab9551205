"""What a robot perceives: field of view, range, distance-dependent noise, occlusion (batched).

A robot at ``p`` with heading ``yaw`` perceives an object at ``q`` when

* the bearing of ``q`` in the robot frame is within ``fov / 2`` of the heading
  (``fov`` in degrees, 0-360; 360 sees all around, 0 sees nothing off the exact heading);
* ``|q - p| <= range`` (m);
* with occlusion on, no other robot's disc (radius ``occluder_radius``, m) crosses the
  segment ``p -> q`` closer to ``p`` than ``q``: the disc centre projects onto the
  segment strictly between its ends and lies within ``occluder_radius`` of it. An occluder
  at exactly the observer's or the object's own position is that robot itself and never
  occludes. Occlusion uses the true positions.

A perceived position is the true one plus isotropic Gaussian noise (independent in x and
y) of standard deviation ``noise_base + noise_per_m * distance`` (m); headings and
velocities of perceived objects are exact. Frames: whatever 2-D frame the caller uses
(the team's attacking frame in the env); angles in radians, except ``fov`` in degrees.

Three levels of use, all batched over a leading field dimension B (numpy, no loop over
fields):

* `visible` / `snapshot`: pure functions of one static snapshot (no memory). ``fov`` and
  ``max_range`` may be scalars or (B,) arrays, one value per field, so a sweep over the
  field of view runs as one call with the grid folded into B.
* `PerceptionModel`: a seeded, stateful model that also keeps, per observer and object,
  the last perceived position and the **age since last seen** (s): 0 while seen, grown by
  ``dt`` at every call that does not see it, ``inf`` before the first sighting (and after
  `PerceptionModel.reset`). Never-seen objects have last perceived position (0, 0).
* `TeamPerception`: the CAMBADA world model's `Perception` (per-observer ball, teammates
  and opponents with visibility masks) from a team's true state, through a
  `PerceptionModel`. Equal seeds give equal noise, hence equal perceptions.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from soccer_env.checks import Bound, check_bool, check_number, is_number, non_negative, positive

OCCLUDER_RADIUS = 0.26
"""Default radius of the disc a robot hides things behind, m (0.24 m hull plus a margin)."""

_SAME = 1e-9  # an occluder this close to the observer or the object is that robot itself, m


@dataclasses.dataclass(frozen=True)
class SensorSpec:
    """A robot's vision (see module doc). Defaults: full information."""

    fov: float = 360.0
    """Field of view centred on the heading, degrees in [0, 360]."""
    range: float = math.inf
    """Largest distance at which an object is perceived, m (>= 0)."""
    noise_base: float = 0.0
    """Standard deviation of the position noise at distance 0, m (>= 0)."""
    noise_per_m: float = 0.0
    """Growth of the noise standard deviation per metre of distance, m/m (>= 0)."""
    occlusion: bool = False
    """Robots hide objects behind them."""
    occluder_radius: float = OCCLUDER_RADIUS
    """Radius of an occluding robot disc, m (> 0)."""

    def __post_init__(self) -> None:
        check_number("fov", self.fov, Bound(0.0, 360.0, "degrees", lo_closed=True))
        if not (is_number(self.range) and self.range == math.inf):  # inf: no range limit
            check_number("range", self.range, non_negative("m"))
        check_number("noise_base", self.noise_base, non_negative("m"))
        check_number("noise_per_m", self.noise_per_m, non_negative("m/m"))
        check_bool("occlusion", self.occlusion)
        check_number("occluder_radius", self.occluder_radius, positive("m"))

    @property
    def noisy(self) -> bool:
        return self.noise_base > 0 or self.noise_per_m > 0

    def noise_std(self, distance: np.ndarray) -> np.ndarray:
        """Position noise standard deviation (m, per axis) at ``distance`` (m)."""
        return self.noise_base + self.noise_per_m * np.asarray(distance)


def _check_fov(fov: Any) -> None:
    f = np.asarray(fov, dtype=float)
    if not np.all((f >= 0) & (f <= 360)):  # also rejects NaN
        raise ValueError(f"fov must be in [0, 360] degrees, got {fov}")


def _check_range(max_range: Any) -> None:
    r = np.asarray(max_range, dtype=float)
    if not np.all(r >= 0):
        raise ValueError(f"range must be >= 0 m, got {max_range}")


def _per_field(value: Any, B: int) -> np.ndarray:
    """A scalar or (B,) parameter as a (B or 1, 1, 1) array broadcasting over (B, n, k)."""
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        return v.reshape(1, 1, 1)
    if v.shape != (B,):
        raise ValueError(f"a per-field parameter must be a scalar or have shape ({B},), got {v.shape}")
    return v.reshape(B, 1, 1)


def visible(observer_pos: np.ndarray, observer_yaw: np.ndarray, target_pos: np.ndarray, fov: Any = 360.0,
            max_range: Any = math.inf, occluders: np.ndarray | None = None,
            occluder_radius: float = OCCLUDER_RADIUS) -> np.ndarray:
    """Which objects each observer perceives in one static snapshot (pure, no noise).

    Args:
        observer_pos: (B, n, 2) observer positions, m.
        observer_yaw: (B, n) observer headings, rad (same frame).
        target_pos: (B, k, 2) object positions, m, shared by all observers of a field.
        fov: field of view, degrees in [0, 360]; scalar or (B,) per field.
        max_range: perception range, m; scalar or (B,) per field.
        occluders: (B, r, 2) centres of the robot discs that hide objects, or None for no
            occlusion. Observers and target robots may be among them (see module doc).
        occluder_radius: disc radius, m.

    Returns:
        (B, n, k) bool: ``[b, i, j]`` is True when observer i perceives object j on field b.
    """
    _check_fov(fov)
    _check_range(max_range)
    p = np.asarray(observer_pos, dtype=float)
    q = np.asarray(target_pos, dtype=float)
    yaw = np.asarray(observer_yaw, dtype=float)
    B = p.shape[0]
    rel = q[:, None, :, :] - p[:, :, None, :]                       # (B, n, k, 2)
    dist = np.hypot(rel[..., 0], rel[..., 1])                       # (B, n, k)
    ahead = rel[..., 0] * np.cos(yaw)[..., None] + rel[..., 1] * np.sin(yaw)[..., None]
    fov_b = _per_field(fov, B)
    seen = (ahead >= np.cos(np.radians(fov_b) / 2) * dist) | (fov_b >= 360.0)
    seen &= dist <= _per_field(max_range, B)
    if occluders is not None:
        seen &= ~_occluded(p, q, rel, dist, np.asarray(occluders, dtype=float), occluder_radius)
    return seen


def _occluded(p: np.ndarray, q: np.ndarray, rel: np.ndarray, dist: np.ndarray, occ: np.ndarray,
              radius: float) -> np.ndarray:
    """(B, n, k) True where a disc of ``occ`` (B, r, 2) lies on the segment observer -> object."""
    u = rel / np.maximum(dist, 1e-12)[..., None]                   # (B, n, k, 2) unit directions
    oc = occ[:, None, :, :] - p[:, :, None, :]                      # (B, n, r, 2) occluders from observer
    along = np.einsum("bnkd,bnrd->bnkr", u, oc)                     # (B, n, k, r) projection on the segment
    oc2 = (oc ** 2).sum(-1)[:, :, None, :]                          # (B, n, 1, r)
    perp2 = oc2 - along ** 2
    blocks = (along > 0) & (along < dist[..., None]) & (perp2 < radius ** 2)
    self_disc = oc2 < _SAME ** 2                                    # the observer's own disc
    target_disc = ((occ[:, None, :, :] - q[:, :, None, :]) ** 2).sum(-1)[:, None] < _SAME ** 2  # (B, 1, k, r)
    return (blocks & ~self_disc & ~target_disc).any(-1)


@dataclasses.dataclass
class Snapshot:
    """One perception of objects by observers (see `snapshot`)."""

    seen: np.ndarray      # (B, n, k) bool
    pos: np.ndarray       # (B, n, k, 2) perceived positions (true + noise), m; also where not seen
    distance: np.ndarray  # (B, n, k) true distance observer -> object, m


def snapshot(observer_pos: np.ndarray, observer_yaw: np.ndarray, target_pos: np.ndarray,
             sensor: SensorSpec | None = None, occluders: np.ndarray | None = None,
             rng: np.random.Generator | None = None, fov: Any = None, max_range: Any = None) -> Snapshot:
    """Visibility and noisy positions of one static snapshot (pure given ``rng``).

    Shapes as in `visible`. ``sensor`` (default `SensorSpec()`) gives the noise and
    whether ``occluders`` are used; ``fov`` / ``max_range`` (scalar or (B,)) override the
    sensor's values, e.g. for a per-field sweep. Noise is drawn from ``rng`` (required
    when the sensor is noisy): one standard normal per observer, object and axis.
    """
    sensor = SensorSpec() if sensor is None else sensor
    fov = sensor.fov if fov is None else fov
    max_range = sensor.range if max_range is None else max_range
    p = np.asarray(observer_pos, dtype=float)
    q = np.asarray(target_pos, dtype=float)
    occ = occluders if sensor.occlusion else None
    seen = visible(p, observer_yaw, q, fov, max_range, occ, sensor.occluder_radius)
    rel = q[:, None, :, :] - p[:, :, None, :]
    dist = np.hypot(rel[..., 0], rel[..., 1])
    pos = np.broadcast_to(q[:, None, :, :], rel.shape).copy()
    if sensor.noisy:
        if rng is None:
            raise ValueError("a noisy sensor needs rng (a numpy Generator)")
        pos += rng.standard_normal(pos.shape) * sensor.noise_std(dist)[..., None]
    return Snapshot(seen=seen, pos=pos, distance=dist)


@dataclasses.dataclass
class Sighting:
    """Output of `PerceptionModel.sense` (per observer and object)."""

    seen: np.ndarray  # (B, n, k) bool: perceived at this call
    pos: np.ndarray   # (B, n, k, 2) perceived now if seen, else last perceived ((0, 0) if never), m
    age: np.ndarray   # (B, n, k) s since last seen: 0 if seen, inf if never seen


class PerceptionModel:
    """Seeded perception with memory: last perceived positions and ages (see module doc).

        model = PerceptionModel(SensorSpec(fov=180, noise_per_m=0.02), seed=0)
        s = model.sense(observer_pos, observer_yaw, target_pos, occluders=robots, dt=0.04)

    One model follows one set of observers and objects: the (B, n, k) shape is fixed by
    the first `sense` after construction or `reset()`.
    """

    def __init__(self, sensor: SensorSpec | None = None, seed: int | np.random.SeedSequence | None = None) -> None:
        self.sensor = SensorSpec() if sensor is None else sensor
        self.rng = np.random.default_rng(seed)
        self.reset()

    def reseed(self, seed: int | np.random.SeedSequence | None) -> None:
        """Restart the noise generator from ``seed``."""
        self.rng = np.random.default_rng(seed)

    def reset(self, fields: np.ndarray | None = None) -> None:
        """Forget everything (all fields, or the given field indices)."""
        if fields is None or not hasattr(self, "age"):
            self.age: np.ndarray | None = None
            self.pos: np.ndarray | None = None
        elif self.age is not None:
            self.age[fields] = np.inf
            self.pos[fields] = 0.0

    def sense(self, observer_pos: np.ndarray, observer_yaw: np.ndarray, target_pos: np.ndarray,
              occluders: np.ndarray | None = None, dt: float = 0.0) -> Sighting:
        """Perceive ``target_pos`` (B, k, 2) from every observer (B, n, 2), (B, n) rad.

        ``dt`` (s) is the time since the previous call: unseen objects age by it.
        ``occluders`` (B, r, 2) are used when the sensor has occlusion on.
        """
        shot = snapshot(observer_pos, observer_yaw, target_pos, self.sensor, occluders, self.rng)
        if self.age is None:
            self.age = np.full(shot.seen.shape, np.inf)
            self.pos = np.zeros(shot.pos.shape)
        elif self.age.shape != shot.seen.shape:
            raise ValueError(f"this model follows (fields, observers, objects) = {self.age.shape}, got "
                             f"{shot.seen.shape}; call reset() first")
        seen = shot.seen
        self.age = np.where(seen, 0.0, self.age + dt)
        self.pos = np.where(seen[..., None], shot.pos, self.pos)
        return Sighting(seen=seen, pos=self.pos.copy(), age=self.age.copy())


@dataclasses.dataclass
class Perception:
    """What each robot of a team perceives itself this cycle (team frame, m, rad, m/s).

    Arrays have a field dimension B and an observer dimension n. Where an object is not
    seen, the value is its last perceived one (zeros if never); the ``*_age`` arrays (s
    since last seen, inf if never; None when not tracked) say how old it is.
    """

    pos: np.ndarray       # (B, n, 2) own position
    yaw: np.ndarray       # (B, n)
    vel: np.ndarray       # (B, n, 2)
    ball: np.ndarray      # (B, n, 2) seen ball position (per observer)
    ball_vel: np.ndarray  # (B, n, 2)
    sees_ball: np.ndarray  # (B, n) bool
    mates: np.ndarray     # (B, n, n, 2) seen teammate positions (observer, teammate)
    mate_yaw: np.ndarray  # (B, n, n)
    mate_vel: np.ndarray  # (B, n, n, 2)
    sees_mate: np.ndarray  # (B, n, n) bool
    opps: np.ndarray      # (B, n, m, 2) seen opponents
    sees_opp: np.ndarray  # (B, n, m) bool
    ball_age: np.ndarray | None = None  # (B, n) s
    mate_age: np.ndarray | None = None  # (B, n, n) s
    opp_age: np.ndarray | None = None   # (B, n, m) s

    def part(self, block: slice | np.ndarray) -> Perception:
        """The fields ``block`` of every array."""
        return Perception(**{f.name: (None if (v := getattr(self, f.name)) is None else v[block])
                             for f in dataclasses.fields(self)})


class TeamPerception:
    """A team's `Perception` from its true state through a `PerceptionModel`.

        tp = TeamPerception(SensorSpec(fov=120, occlusion=True), seed=0)
        seen = tp.perceive(pos, yaw, vel, ball_pos, ball_vel, opp_pos, dt=0.04)
        seen = tp.perceive_view(view)   # from a `soccer_env.teams.TeamView`; resets started fields

    Each robot knows its own pose and velocity exactly and always "sees" itself (the
    diagonal of ``mates``). Objects are the ball, the teammates and the opponents;
    occluders are all robots. Ball and robot velocities and teammate headings are exact
    when seen and held (last perceived) otherwise.
    """

    def __init__(self, sensor: SensorSpec | None = None, seed: int | np.random.SeedSequence | None = None) -> None:
        self.model = PerceptionModel(sensor, seed)
        self._held: dict[str, np.ndarray] = {}

    @property
    def sensor(self) -> SensorSpec:
        return self.model.sensor

    def reset(self, fields: np.ndarray | None = None) -> None:
        """Forget everything (all fields, or the given field indices)."""
        self.model.reset(fields)
        if fields is None:
            self._held = {}
        else:
            for v in self._held.values():
                v[fields] = 0.0

    def perceive(self, pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball_pos: np.ndarray,
                 ball_vel: np.ndarray, opp_pos: np.ndarray, dt: float = 0.0) -> Perception:
        """Perception from the true state (team frame).

        Args:
            pos: (B, n, 2) own robots, m. yaw: (B, n) rad. vel: (B, n, 2) m/s.
            ball_pos, ball_vel: (B, 2) (extra columns, e.g. z, are ignored), m and m/s.
            opp_pos: (B, m, 2) opponents, m.
            dt: time since the previous call, s (ages grow by it).
        """
        pos = np.asarray(pos, dtype=float)[..., :2]
        vel = np.asarray(vel, dtype=float)[..., :2]
        yaw = np.asarray(yaw, dtype=float)
        ball = np.asarray(ball_pos, dtype=float)[:, None, :2]
        bvel = np.asarray(ball_vel, dtype=float)[:, :2]
        opp = np.asarray(opp_pos, dtype=float)[..., :2]
        B, n = pos.shape[0], pos.shape[1]
        robots = np.concatenate([pos, opp], axis=1)                 # (B, n + m, 2)
        s = self.model.sense(pos, yaw, np.concatenate([ball, robots], axis=1), robots, dt)
        sees_ball, sees_mate, sees_opp = s.seen[..., 0], s.seen[..., 1:1 + n].copy(), s.seen[..., 1 + n:]
        mates, age_mate = s.pos[:, :, 1:1 + n].copy(), s.age[..., 1:1 + n].copy()
        eye = np.eye(n, dtype=bool)
        sees_mate[:, eye] = True                                    # a robot knows itself exactly
        mates[:, eye] = pos
        age_mate[:, eye] = 0.0
        ball_vel_seen = self._hold("ball_vel", sees_ball, np.broadcast_to(bvel[:, None], (B, n, 2)))
        mate_yaw = self._hold("mate_yaw", sees_mate, np.broadcast_to(yaw[:, None], (B, n, n)))
        mate_vel = self._hold("mate_vel", sees_mate, np.broadcast_to(vel[:, None], (B, n, n, 2)))
        return Perception(pos=pos, yaw=yaw, vel=vel, ball=s.pos[:, :, 0], ball_vel=ball_vel_seen, sees_ball=sees_ball,
                          mates=mates, mate_yaw=mate_yaw, mate_vel=mate_vel, sees_mate=sees_mate,
                          opps=s.pos[:, :, 1 + n:], sees_opp=sees_opp, ball_age=s.age[..., 0],
                          mate_age=age_mate, opp_age=s.age[..., 1 + n:])

    def perceive_view(self, view: Any) -> Perception:
        """`perceive` from a TeamView (``dt = view.dt``); fields whose episode just
        started (``view.episode_start``) are reset first."""
        start = np.flatnonzero(view.episode_start)
        if len(start):
            self.reset(start)
        return self.perceive(view.pos, view.yaw, view.vel, view.ball_pos, view.ball_vel, view.opp_pos, view.dt)

    def _hold(self, name: str, seen: np.ndarray, value: np.ndarray) -> np.ndarray:
        last = self._held.get(name)
        if last is None or last.shape != value.shape:
            last = np.zeros(value.shape)
        extra = (1,) * (value.ndim - seen.ndim)
        out = np.where(seen.reshape(seen.shape + extra), value, last)
        self._held[name] = out
        return out.copy()


__all__ = ["OCCLUDER_RADIUS", "SensorSpec", "visible", "Snapshot", "snapshot", "Sighting", "PerceptionModel",
           "Perception", "TeamPerception"]
