"""Strategic positioning: formations as data files (``formations/*.json``).

A positioning has a home position, a region it may move in and ball-attraction factors
(docs/domain.md §3.6): ``target = home + (attx * ball_x, atty * ball_y)``, clamped to the
region, then pushed out of both penalty areas enlarged by 0.5 m. Files give positions as
fractions of the half length (x) and half width (y) in the team frame (x towards the goal
attacked), so one file serves every field size. Positionings are listed in priority order
for 1-4 field players (the goalkeeper has none).
"""

from __future__ import annotations

import json
import pathlib

import numpy as np

from soccer_env.field import FieldSpec

FORMATION_DIR = pathlib.Path(__file__).parent / "formations"


def available() -> list[str]:
    """Names of the shipped formations."""
    return sorted(p.stem for p in FORMATION_DIR.glob("*.json"))


class Formation:
    """One formation scaled to a field (see module doc)."""

    def __init__(self, name: str, field: FieldSpec) -> None:
        path = FORMATION_DIR / f"{name}.json"
        if not path.exists():
            raise ValueError(f"unknown formation {name!r}; available: {available()}")
        data = json.loads(path.read_text())
        self.name, self.field = name, field
        scale = np.array([field.half_length, field.half_width])
        self._sets = {}
        for k, positionings in data["positionings"].items():
            home = np.array([p["home"] for p in positionings]) * scale
            region = np.array([p["region"] for p in positionings]) * np.repeat(scale, 2)
            att = np.array([p["attraction"] for p in positionings])
            self._sets[int(k)] = (home, region, att, [p["name"] for p in positionings])

    def names(self, k: int) -> list[str]:
        """Names of the positionings for ``k`` field players, in priority order."""
        return self._sets[self._key(k)][3]

    def _key(self, k: int) -> int:
        if k < 1:
            raise ValueError("a formation needs at least one field player")
        return min(k, max(self._sets))

    def targets(self, ball: np.ndarray, k: int) -> np.ndarray:
        """(B, k, 2) target of each positioning for ``ball`` (B, 2) in the team frame, m."""
        home, region, att, _ = self._sets[self._key(k)]
        t = home[None] + att[None] * ball[:, None, :]
        t[..., 0] = np.clip(t[..., 0], region[:, 0], region[:, 1])
        t[..., 1] = np.clip(t[..., 1], region[:, 2], region[:, 3])
        return push_out_of_areas(t, self.field)[:, :k]

    def table(self, k: int) -> np.ndarray:
        """The positionings of `targets` for ``k`` field players as the compiled kernels take
        them (`kernels_support.formation_target_rows`): (min(k, P), 11) read-only, per
        positioning home (x, y), region (x_lo, x_hi, y_lo, y_hi), attraction (x, y), m, and in
        every row this field's half length and the penalty area's depth and half width
        enlarged by `push_out_of_areas`' 0.5 m margin. Built once per k."""
        tables = self.__dict__.setdefault("_tables", {})
        out = tables.get(k)
        if out is None:
            home, region, att, _ = self._sets[self._key(k)]
            margin = 0.5
            depth = self.field.penalty_area_depth + margin
            half = self.field.penalty_area_width / 2 + margin
            out = np.empty((len(home), 11))
            out[:, 0:2], out[:, 2:6], out[:, 6:8] = home, region, att
            out[:, 8], out[:, 9], out[:, 10] = self.field.half_length, depth, half
            out = np.ascontiguousarray(out[:k])
            out.flags.writeable = False
            tables[k] = out
        return out


def push_out_of_areas(p: np.ndarray, field: FieldSpec, margin: float = 0.5) -> np.ndarray:
    """Move points (..., 2) inside either penalty area (enlarged by ``margin``) to its front edge."""
    depth = field.penalty_area_depth + margin
    half = field.penalty_area_width / 2 + margin
    out = p.copy()
    for side in (-1.0, 1.0):
        edge = side * (field.half_length - depth)
        inside = (side * p[..., 0] > side * edge) & (np.abs(p[..., 1]) < half)
        out[..., 0] = np.where(inside, edge, out[..., 0])
    return out
