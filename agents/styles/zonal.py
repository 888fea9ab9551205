"""The "zonal" style: a goalkeeper and a zonal defence that plays forward once it wins the ball.

Team frame (x towards the goal attacked), metres, seconds. The field is divided into zones,
fixed per number of field players k (`ZONES`: lanes across the width times depth bands
along the length, the band boundary at x = ``band`` x half length), each owned by one field
player (robot 1 the first zone, robot 2 the second, ...). Every cycle, per picture row:

* robot 0 (of a team of >= 2) is the goalkeeper (`common.StyleTeam.keeper_command`);
* only the owner of the zone the ball will be in ``lookahead`` s from now engages it
  (presses, tackles, takes it); last cycle's engager keeps it while the ball stays within
  ``hysteresis_m`` m of its zone; a teammate holding the ball keeps it; an owner that may
  not touch the ball (our set piece's taker, the passer of a pass under way) hands it to
  the teammate that reaches it first;
* every other field player holds shape: its zone's anchor point moved ``shift`` (x, y) of
  the way towards the ball, and without the ball at least ``gap`` m behind it (between the
  ball and our goal: a compact block); when we have the ball, the front band moves
  ``advance`` m up and may be ahead of it.

With the ball it plays forward: a shot when a goal would count, else a pass to the most
advanced teammate with an open lane at least ``forward`` m further up, else in our half a
lob upfield ``lob_length`` m ahead (into the lane of our most advanced teammate), else it
dribbles on.
"""

from __future__ import annotations

import numpy as np
from agents.cambada import behaviours as bh

from agents.styles.common import SHAPE, Picture, StyleTeam, norm, roll

B_ = None  # marker for the band boundary in `ZONES`
ZONES: dict[int, tuple[tuple[float | None, float | None, float, float], ...]] = {
    1: ((-1.0, 1.0, -1.0, 1.0),),
    2: ((-1.0, 1.0, 0.0, 1.0), (-1.0, 1.0, -1.0, 0.0)),
    3: ((B_, 1.0, -1.0, 1.0), (-1.0, B_, 0.0, 1.0), (-1.0, B_, -1.0, 0.0)),
    4: ((B_, 1.0, 0.0, 1.0), (-1.0, B_, 0.0, 1.0), (-1.0, B_, -1.0, 0.0), (B_, 1.0, -1.0, 0.0)),
}
"""Zones per number of field players: (x_lo, x_hi, y_lo, y_hi) as fractions of the half
length and half width; ``None`` is the band boundary (the ``band`` option). Field player
j (in robot order) owns zone j: with the kickoff formation (robot 1 at the centre spot,
robots 2 and 3 to the left and right, robot 4 deep) each starts near its zone. More field
players than 4 share the 4-zone grid cyclically (the grid is fixed per team size)."""


class ZonalTeam(StyleTeam):
    """The zonal style (see module doc). Options besides `StyleTeam`'s:

    Args:
        band: the depth bands' boundary, fraction of the half length (x).
        lookahead: the ball's zone is where it will be this far ahead, s.
        hysteresis_m: last cycle's engager keeps the ball this far outside its zone, m.
        shift: (x, y) fractions of the way from a zone's anchor towards the ball a robot
            holding shape stands.
        gap: without the ball a robot holding shape stays this far behind it (x), m.
        advance: with the ball the front band's anchors move this far up (x), m.
        forward: a pass goes to a teammate at least this much further forward (x), m.
        lob_length: length of the lob upfield from our half, m.
        **common: `StyleTeam` options (shot_range, pass_range, lane, keeper_*, hysteresis,
            robot, radio_channel).
    """

    name = "zonal"

    def __init__(self, band: float = -0.15, lookahead: float = 0.6, hysteresis_m: float = 1.0,
                 shift: tuple[float, float] = (0.5, 0.4), gap: float = 1.5, advance: float = 3.0,
                 forward: float = 1.0, lob_length: float = 9.0, **common) -> None:
        super().__init__(**common)
        self.band, self.lookahead, self.hysteresis_m = float(band), float(lookahead), float(hysteresis_m)
        self.shift, self.gap, self.advance = (float(shift[0]), float(shift[1])), float(gap), float(advance)
        self.forward, self.lob_length = float(forward), float(lob_length)

    # ------------------------------------------------------------------ zones
    def zones(self) -> np.ndarray:
        """(n, 4) each robot's zone (x_lo, x_hi, y_lo, y_hi), m (the keeper's row: none);
        cached per field and team size."""
        key = (self.fs, self.n, self.band)
        if getattr(self, "_zones_key", None) != key:
            self._zones, self._zones_key = self._make_zones(), key
            self._anchors = None
        return self._zones

    def _make_zones(self) -> np.ndarray:
        fs, n = self.fs, self.n
        k = int(self.field_player.sum())
        grid = ZONES[min(max(k, 1), 4)]
        out = np.full((n, 4), np.nan)
        players = np.flatnonzero(self.field_player)
        for j, robot in enumerate(players):
            z = grid[j % len(grid)]
            x_lo, x_hi = (self.band if v is None else v for v in z[:2])
            out[robot] = (x_lo * fs.half_length, x_hi * fs.half_length, z[2] * fs.half_width, z[3] * fs.half_width)
        # The outer zones reach past the lines.
        out[:, 0] = np.where(out[:, 0] <= -fs.half_length, -1e3, out[:, 0])
        out[:, 1] = np.where(out[:, 1] >= fs.half_length, 1e3, out[:, 1])
        out[:, 2] = np.where(out[:, 2] <= -fs.half_width, -1e3, out[:, 2])
        out[:, 3] = np.where(out[:, 3] >= fs.half_width, 1e3, out[:, 3])
        return out

    def anchors(self) -> tuple[np.ndarray, np.ndarray]:
        """(n, 2) each robot's anchor point, m, and (n,) bool whether its zone is in the front
        band (reaches the opponents' half); cached with the zones."""
        z = self.zones()
        if self._anchors is None:
            self._anchors = self._make_anchors(z)
        return self._anchors

    def _make_anchors(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        fs = self.fs
        k = int(self.field_player.sum())
        front = z[:, 1] > 0.5 * fs.half_length
        back = z[:, 0] < -0.5 * fs.half_length
        x = np.where(front & back, -0.3, np.where(front, 0.1, -0.55)) * fs.half_length
        y_lo, y_hi = np.clip(z[:, 2], -fs.half_width, fs.half_width), np.clip(z[:, 3], -fs.half_width, fs.half_width)
        y = 0.5 * (y_lo + y_hi) * (0.8 if k > 1 else 1.0)
        return np.stack([x, y], -1), front & ~back if k > 2 else front

    def owner_of(self, p: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """(F, n) bool: robot j's zone (grown by ``margin`` m) holds the point p (F, 2)."""
        z = self.zones()
        x, y = p[:, None, 0], p[:, None, 1]
        return (x >= z[None, :, 0] - margin) & (x < z[None, :, 1] + margin) & (y >= z[None, :, 2] - margin) & (
            y < z[None, :, 3] + margin)

    # ------------------------------------------------------------------ coordination
    def choose_engager(self, pic: Picture, times: np.ndarray, ok: np.ndarray) -> np.ndarray:
        F, n = pic.F, self.n
        rows = np.arange(F)
        p = roll(pic.ball, pic.ball_vel, self.lookahead)
        p = np.clip(p, [-self.fs.half_length, -self.fs.half_width], [self.fs.half_length, self.fs.half_width])
        own = self.owner_of(p) & self.field_player[None]
        owner = np.where(own.any(1), np.argmax(own, 1), -1)
        last = self.engager
        keep = (last >= 0) & self.owner_of(p, self.hysteresis_m)[rows, np.maximum(last, 0)]
        who = np.where(keep, last, owner)
        # A holder keeps the ball; an owner that may not touch it hands it to the first teammate there.
        holder = pic.holding & ok
        who = np.where(holder.any(1), np.argmax(holder, 1), who)
        barred = (who < 0) | ~ok[rows, np.maximum(who, 0)]
        t = np.where(ok, times, np.inf)
        first = np.argmin(t, 1)
        first = np.where(np.isfinite(t[rows, first]), first, -1)
        return np.where(barred, first, who)

    def assign(self, pic: Picture, role: np.ndarray, target: np.ndarray, engager: np.ndarray, times: np.ndarray,
               point: np.ndarray) -> None:
        fs, n = self.fs, self.n
        F = pic.F
        anchor, front = self.anchors()
        ball = pic.ball
        ours = pic.holding.any(1) | ((pic.last_touch >= 0) & (norm(pic.ball_vel) > 0.5)) | pic.own_sp
        ax = anchor[None, :, 0] + np.where(ours[:, None] & front[None], self.advance, 0.0)
        held_x = ax + self.shift[0] * (ball[:, None, 0] - ax)
        held_y = anchor[None, :, 1] + self.shift[1] * (ball[:, None, 1] - anchor[None, :, 1])
        behind = ball[:, None, 0] - self.gap
        free_ahead = ours[:, None] & front[None]
        held_x = np.where(free_ahead, held_x, np.minimum(held_x, behind))
        held_x = np.maximum(held_x, -fs.half_length + fs.penalty_area_depth + 0.6)
        spots = self.outside_areas(np.stack([held_x, held_y], -1))
        hold = np.broadcast_to(self.field_player, (F, n)) & (np.arange(n)[None] != engager[:, None])
        role[hold] = SHAPE
        target[hold] = spots[hold]

    # ------------------------------------------------------------------ ball play
    def pass_choice(self, src: np.ndarray, mates: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray,
                    need: np.ndarray, me: np.ndarray, yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The most advanced teammate at least ``forward`` m further up with a pass on, at
        once; having to let the ball go, the most advanced with any pass on."""
        ok, lane, length = self.pass_valid(src, mates, opps, opp_ok, me)
        ahead = mates[..., 0] - src[:, None, 0]
        rows = np.arange(len(src))
        fwd = np.where(ok & (ahead > self.forward), mates[..., 0], -np.inf)
        j = np.argmax(fwd, -1)
        any_ok = np.where(ok, mates[..., 0], -np.inf)
        j_any = np.argmax(any_ok, -1)
        to = np.where(np.isfinite(fwd[rows, j]), j, np.where(need & np.isfinite(any_ok[rows, j_any]), j_any, -1))
        return to, to >= 0

    def clear_choice(self, src: np.ndarray, mates: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray,
                     need: np.ndarray, pressure: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """In our half (or with an opponent at the ball) a lob upfield ``lob_length`` m, to
        just ahead of our most advanced field player when it is further up."""
        return (src[..., 0] < 0.0) | pressure, *self.lob_upfield(src, mates, self.lob_length)


__all__ = ["ZonalTeam", "ZONES"]
