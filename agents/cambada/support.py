"""Supporters and the Barrier: the robots not going for the ball. Team frame (x towards the
goal attacked; our goal at x = -half_length), metres.

* **Supporter**: to its positioning of the formation (assigned by the coach,
  `positioning.Coach`), facing the ball, kept out of the set-piece circle at their set
  pieces; with ``guards``, while an opponent is at the ball in open play, the supporters
  closest to the shooting line stand on it at ``guard_distances`` from the ball.
* **Barrier** (their set pieces): field players take `setplays.barrier_spots` in priority
  order, greedily by distance in each robot's belief, and stand there facing the ball.
"""

from __future__ import annotations

import functools

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.cycle import Cycle
from agents.cambada.formation import Formation
from agents.cambada.geometry import norm2
from agents.cambada.kernels_support import barrier_role_rows, barrier_rows, packed_params, supporter_rows
from agents.cambada.params import SupportParams
from agents.cambada.positioning import assign
from agents.cambada.roles import R
from agents.cambada.setplays import BARRIER_DISTANCE, barrier_spots, keep_away
from soccer_env.config import RobotSpec
from soccer_env.referee import PLAY

GUARD_TRIGGER = 0.6
"""An opponent this close to the ball (in open play) sends the guards to the shooting line, m."""


def ball_heading(c: Cycle) -> np.ndarray:
    """(B, n) each robot's heading to the ball it believes (``c.wm.ball``), rad, by numpy's
    arctan2 (`behaviours.heading_to`; the kernels leave arctan2 to numpy); computed once per
    cycle (kept on ``c``) for the Supporters, the Barrier and the Goalie."""
    face = c.__dict__.get("_ball_heading")
    if face is None:
        face = c.__dict__["_ball_heading"] = bh.heading_to(c.view.pos, c.wm.ball)
    return face


def supporter(c: Cycle, params: SupportParams, robot: RobotSpec, formation: Formation, positioning: np.ndarray,
              role: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(B, n, 3) velocity commands of the robots in ``mask`` (B, n) (zeros elsewhere): to the
    formation target of their ``positioning`` (B, n) (-1: stay), or a guard spot (see the
    module doc), facing the ball they believe, avoiding it (0.8 m) and the other robots, out
    of the set-piece circle at their set pieces. One compiled call
    (`kernels_support.supporter_rows`), equal to `supporter_numpy`."""
    view = c.view
    out = np.empty(mask.shape + (3,))
    supporter_rows(view.pos, view.yaw, view.vel, ball_heading(c), c.wm.ball, c.team_ball, c.team_opps, c.obstacles,
                   c.obstacle_ok, positioning, role, mask, c.field_player, c.opp_sp, view.phase,
                   _formation_table(formation, c.field_player),
                   _guard_array(params.guard_distances) if params.guards else _NO_GUARDS,
                   packed_params(view.field, robot), out)
    return out


_NO_FORMATION, _NO_GUARDS = np.zeros((0, 11)), np.zeros(0)
"""`supporter`'s formation table without field players and guard distances without guards."""


def _formation_table(formation: Formation, field_player: np.ndarray) -> np.ndarray:
    """`Formation.table` for the number of field players ``field_player`` (n,) bool marks (none:
    an empty (0, 11) table), cached on the formation per marking."""
    tables = formation.__dict__.setdefault("_support_tables", {})
    key = field_player.tobytes()
    out = tables.get(key)
    if out is None:
        k = int(field_player.sum())
        out = tables[key] = formation.table(k) if k else _NO_FORMATION
    return out


@functools.lru_cache(maxsize=16)
def _guard_array(distances: tuple[float, ...]) -> np.ndarray:
    """(G,) the guard distances as a read-only float64 array, m."""
    out = np.array(distances, float)
    out.flags.writeable = False
    return out


def barrier_roles(c: Cycle, role: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """At their set pieces, the Barrier spot each field player takes by its own belief
    (`setplays.barrier_spots` in priority order, greedily by distance to the teammates it
    believes): returns ``role`` (B, n) with Barrier for those who got a spot and Supporter
    for the rest on those fields, and (B, n, 2) the spots (the robot's position where it has
    none). One compiled call (`kernels_support.barrier_role_rows`), equal to
    `barrier_roles_numpy`; in play called inside the fused role phase
    (`kernels_rolephase.roles_phase`)."""
    if not c.opp_sp.any():
        return role, c.view.pos
    view, wm = c.view, c.wm
    out, spot = np.empty(role.shape, role.dtype), np.empty(view.pos.shape)
    barrier_role_rows(c.team_ball, view.pos, wm.mates, wm.mate_ok, c.field_player, c.opp_sp, role,
                      packed_params(view.field, None), out, spot)
    return out, spot


def barrier(c: Cycle, robot: RobotSpec, spot: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(B, n, 3) velocity commands of the Barrier robots ``mask`` (B, n) (zeros elsewhere): to
    ``spot`` (B, n, 2) facing the ball they believe, avoiding the other robots, outside the
    set-piece circle. One compiled call (`kernels_support.barrier_rows`), equal to
    `barrier_numpy`."""
    view = c.view
    out = np.empty(mask.shape + (3,))
    barrier_rows(view.pos, view.yaw, view.vel, ball_heading(c), c.wm.ball, c.obstacles, c.obstacle_ok, spot, mask,
                 c.opp_sp, packed_params(view.field, robot), out)
    return out


def supporter_numpy(c: Cycle, params: SupportParams, robot: RobotSpec, formation: Formation,
                    positioning: np.ndarray, role: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """The numpy reference of `supporter`."""
    view = c.view
    pos, ball = view.pos, c.wm.ball
    if c.k:
        targets = formation.targets(c.team_ball, c.k)
        idx = np.maximum(positioning, 0)
        tgt = targets[np.arange(c.B)[:, None], idx]  # (B, n, 2) each robot's positioning's target
        tgt = np.where((positioning >= 0)[..., None], tgt, pos)
    else:
        tgt = pos.copy()
    if c.opp_sp.any():
        tgt = np.where(c.opp_sp[:, None, None], keep_away(tgt, c.team_ball, BARRIER_DISTANCE + 0.2, view.field),
                       tgt)
    if params.guards:
        tgt = guard_targets(c, params.guard_distances, role, tgt)
    return bh.move(pos, view.yaw, tgt, bh.heading_to(pos, ball), c.obstacles, c.obstacle_ok, robot, ball=ball,
                   ball_radius=0.8, keep_out=c.their_circle, keep_out_radius=BARRIER_DISTANCE,
                   velocity=view.vel[..., :2], mask=mask)


def guard_targets(c: Cycle, distances: tuple[float, ...], role: np.ndarray, tgt: np.ndarray) -> np.ndarray:
    """(B, n, 2) ``tgt`` with the guard spots: when an opponent is at the ball in open play,
    the supporters closest to them step onto the line from the ball to our goal, at
    ``distances`` (m) from the ball, to block the shot (the team's estimates of the ball and
    the opponents, `Cycle.team_ball`)."""
    view = c.view
    fs = view.field
    ball = c.team_ball
    opp_d = norm2(c.team_opps - ball[:, None]).min(1)
    theirs = (opp_d < GUARD_TRIGGER) & ~c.opp_sp & (view.phase == PLAY)
    if not theirs.any():
        return tgt
    goal = np.array([-fs.half_length, 0.0])
    u = goal - ball
    u = u / np.maximum(norm2(u), 1e-9)[:, None]
    dists = np.array(distances)
    spots = ball[:, None, :] + dists[None, :, None] * u[:, None, :]
    free = (role == R["supporter"]) & c.field_player[None]
    got = assign(spots, view.pos, free, np.tile(np.arange(len(dists)), (c.B, 1)))
    g = np.take_along_axis(spots, np.maximum(got, 0)[..., None].repeat(2, -1), axis=1)
    return np.where((theirs[:, None] & (got >= 0))[..., None], g, tgt)


def barrier_roles_numpy(c: Cycle, role: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The numpy reference of `barrier_roles`."""
    B, n, k = c.B, c.n, c.k
    wm, pos = c.wm, c.view.pos
    if not c.opp_sp.any():
        return role, pos
    spots = barrier_spots(c.team_ball, c.view.field)
    flat = assign(np.repeat(spots[:, :k], n, axis=0), wm.mates.reshape(B * n, n, 2),
                  (wm.mate_ok & c.field_player[None, None]).reshape(B * n, n),
                  np.tile(np.arange(k), (B * n, 1))).reshape(B, n, n)
    own = flat[:, np.arange(n), np.arange(n)]
    spot = np.where((own >= 0)[..., None],
                    np.take_along_axis(spots, np.maximum(own, 0)[..., None].repeat(2, -1), axis=1), pos)
    opp_sp = c.opp_sp[:, None]
    role = np.where(opp_sp & (own >= 0), R["barrier"], np.where(opp_sp, R["supporter"], role))
    return role, spot


def barrier_numpy(c: Cycle, robot: RobotSpec, spot: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """The numpy reference of `barrier`."""
    view = c.view
    pos = view.pos
    return bh.move(pos, view.yaw, spot, bh.heading_to(pos, c.wm.ball), c.obstacles, c.obstacle_ok, robot,
                   keep_out=c.their_circle, keep_out_radius=BARRIER_DISTANCE, velocity=view.vel[..., :2],
                   mask=mask)
