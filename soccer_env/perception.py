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

`visible` and `snapshot` are pure functions of one static snapshot (no memory), batched
over a leading field dimension B; ``fov`` and ``max_range`` may be scalars or (B,) arrays,
one value per field, so a sweep over the field of view runs as one call with the grid
folded into B (the static coordination experiment, `benchmarks.coordination`). The env's
perception with memory and ages, per team and per control cycle, is the same model in
`soccer_env.partial.TeamSenses` (compiled: `soccer_env.kernels.sense`); what a team
perceives reaches it as a `Perception` (`TeamView.perception`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from soccer_env.sensing import OCCLUDER_RADIUS, SensingSpec


_SAME = 1e-9  # an occluder this close to the observer or the object is that robot itself, m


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
             sensor: SensingSpec | None = None, occluders: np.ndarray | None = None,
             rng: np.random.Generator | None = None, fov: Any = None, max_range: Any = None) -> Snapshot:
    """Visibility and noisy positions of one static snapshot (pure given ``rng``).

    Shapes as in `visible`. ``sensor`` (a `soccer_env.sensing.SensingSpec` with numbers
    for values; default full information) gives the noise and
    whether ``occluders`` are used; ``fov`` / ``max_range`` (scalar or (B,)) override the
    sensor's values, e.g. for a per-field sweep. Noise is drawn from ``rng`` (required
    when the sensor is noisy): one standard normal per observer, object and axis.
    """
    sensor = SensingSpec() if sensor is None else sensor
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
        pos += rng.standard_normal(pos.shape) * (sensor.noise_base + sensor.noise_per_m * dist)[..., None]
    return Snapshot(seen=seen, pos=pos, distance=dist)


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


__all__ = ["OCCLUDER_RADIUS", "visible", "Snapshot", "snapshot", "Perception"]
