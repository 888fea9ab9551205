"""The "keeper" style: a goalkeeper, a sweeper, and the rest on the ball and ahead of it.

Team frame (x towards the goal attacked), metres, seconds. Roles per picture row
(`common.StyleTeam.plan`), every cycle:

* robot 0 (of a team of >= 2) is the goalkeeper (`StyleTeam.keeper_command`);
* the field player that reaches the rolling ball first (`StyleTeam.reach`, last cycle's
  ball robot credited ``hysteresis`` s) goes for it;
* of the other field players (if any) the one nearest its spot (last cycle's sweeper
  credited 1 m) is the sweeper, on the line from the ball to the centre of our
  goal ``sweeper_share`` of the way out from the goal, at least ``sweeper_gap`` behind the
  ball, outside our penalty area;
* the others take supporting spots ``support_ahead`` m ahead of the ball, ``support_wide``
  m to either side (one supporter: towards the middle), outside the penalty areas.

The robot with the ball shoots when a goal would count and the lane is open; passes when
it has to let the ball go (the goal would not count yet, the dribble limit is near, an
opponent is on it) or when a teammate is clearly better placed (``better`` m further
forward with a wide lane); otherwise it dribbles towards the goal.
"""

from __future__ import annotations

import numpy as np

from agents.cambada import behaviours as bh
from agents.styles import kernels as K
from agents.styles.common import SUPPORT, SWEEPER, Picture, StyleTeam


class KeeperTeam(StyleTeam):
    """The keeper style (see module doc). Options besides `StyleTeam`'s:

    Args:
        sweeper_share: where the sweeper stands on the line from our goal centre to the
            ball, as a fraction of that line (0: at the goal, 1: at the ball).
        sweeper_gap: the sweeper stays at least this far behind the ball (x), m.
        support_ahead: supporters stand this far ahead of the ball (x), m.
        support_wide: and this far to either side of it (y), m.
        better: a holder passes by choice to a teammate at least this much further forward
            (x) with a lane of at least 1.5 m, m.
        shot_range: as `StyleTeam`'s, here 9 m by default (the keeper style shoots from
            further out than the zonal one).
        **common: `StyleTeam` options (shot_range, pass_range, lane, keeper_*, hysteresis,
            robot, radio_channel).
    """

    name = "keeper"

    def __init__(self, sweeper_share: float = 0.4, sweeper_gap: float = 2.0, support_ahead: float = 3.5,
                 support_wide: float = 3.0, better: float = 2.5, shot_range: float = 9.0, **common) -> None:
        super().__init__(shot_range=shot_range, **common)
        self.sweeper_share, self.sweeper_gap = float(sweeper_share), float(sweeper_gap)
        self.support_ahead, self.support_wide, self.better = float(support_ahead), float(support_wide), float(better)

    def style_memory(self, F: int) -> None:
        self.sweeper = np.full(F, -1)

    def style_reset_rows(self, rows: np.ndarray) -> None:
        self.sweeper[rows] = -1

    def choose_engager(self, pic: Picture, times: np.ndarray, ok: np.ndarray) -> np.ndarray:
        F, n = pic.F, self.n
        t = times - self.hysteresis * (np.arange(n)[None] == self.engager[:, None])
        # A teammate holding the ball keeps it.
        t = np.where(pic.holding & ok, -1.0, t)
        t = np.where(ok, t, np.inf)
        j = np.argmin(t, 1)
        return np.where(np.isfinite(t[np.arange(F), j]), j, -1)

    def assign(self, pic: Picture, role: np.ndarray, target: np.ndarray, engager: np.ndarray, times: np.ndarray,
               point: np.ndarray) -> None:
        fs, n = self.fs, self.n
        k = int(self.field_player.sum())
        if k < 2:
            return
        F = pic.F
        free = self.field_player[None] & (np.arange(n)[None] != engager[:, None])
        # Spots in order of importance: the sweeper's, then the supporters' (as many as can
        # be free: with no robot on the ball one more): towards the middle, the other side,
        # further up the middle (`kernels.keeper_spots_rows`).
        spots = np.empty((F, k, 2))
        K.keeper_spots_rows(np.ascontiguousarray(pic.ball, float), k, float(fs.half_length), float(fs.half_width),
                            float(fs.penalty_area_depth), fs.penalty_area_width / 2, self.sweeper_share,
                            self.sweeper_gap, self.support_ahead, self.support_wide, 0.5, spots)
        codes = np.full(k, SUPPORT)
        codes[0] = SWEEPER
        prefer = np.full((F, k), -1)
        prefer[:, 0] = self.sweeper
        got = self.greedy(pic.mates, free, spots, role, target, codes, prefer=prefer)
        self.sweeper = got[:, 0]

    def pass_choice(self, src: np.ndarray, mates: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray,
                    need: np.ndarray, me: np.ndarray, yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The pass on with the best score: its lane's clearance (up to 2 m), 0.35 per metre
        the receiver is further forward, less 0.05 per metre of length and 0.5 per radian
        the robot has to turn; now when the ball has to go or when the receiver is
        ``better`` m further forward with a lane of 1.5 m."""
        ok, lane, length = self.pass_valid(src, mates, opps, opp_ok, me)
        ahead = mates[..., 0] - src[:, None, 0]
        to = mates - src[:, None]
        turn = np.abs(bh.wrap(np.arctan2(to[..., 1], to[..., 0]) - yaw[:, None]))
        score = np.where(ok, np.minimum(lane, 2.0) + 0.35 * ahead - 0.05 * length - 0.5 * turn, -np.inf)
        j = np.argmax(score, -1)
        rows = np.arange(len(j))
        has = np.isfinite(score[rows, j])
        now = need | ((ahead[rows, j] > self.better) & (lane[rows, j] > 1.5))
        return np.where(has, j, -1), now


__all__ = ["KeeperTeam"]
