"""The pass protocol over the team radio (docs/domain.md §3.8).

Pass flags per robot (`FLAGS`): READY (receiver aligned and waiting), TRYING_TO_PASS
(passer aligning to its receiver), BALL_PASSED (kick made). The Passer sets
TRYING_TO_PASS with its receiver's index, aligns, waits for that receiver's READY, kicks,
sets BALL_PASSED and returns to its position. The Receiver, seeing a TRYING_TO_PASS aimed
at it, aligns to the passer, sets READY and, once BALL_PASSED, catches the ball. The pass
is aborted (all back to free play) when the ball leaves a ``corridor`` around the pass
line after the kick, when the passer has not kicked within ``align_time``, or when the
ball has been moving for ``flight_time`` without being caught.

A receiving spot is good when it is ``min_distance``-``max_distance`` from the ball, its
line from the ball passes opponents at ``clearance`` or more, and it lies further
towards the opponent goal than the passer (facing the goal).

The protocol's state (`PassProtocol` ``flag``, ``target``, ``clock``, ``origin``) changes
only through its methods: `PassProtocol.start` (the Striker chose a pass),
`PassProtocol.update_passers` (kick, abort, done) and `PassProtocol.update_receivers`
(READY). The behaviours `passer` and `receiver` compute the robots' commands and call them.

`pass_roles`, `PassProtocol.update_passers`, `passer` and `receiver` are compiled
(`kernels_roles`; ``arctan2`` by numpy between the kernels), equal bit for bit to their
numpy references (``*_numpy``).
"""

from __future__ import annotations

import numpy as np

from agents.cambada.geometry import norm2
from agents.cambada.kernels import choose_receiver_rows
from agents.cambada.kernels_roles import (FLAG_VALUES, pass_roles_rows, passer_aim_rows, passer_kick_rows,
                                          passer_want_rows, receiver_aim_rows, receiver_rows, update_passers_rows)

from agents.cambada import behaviours as bh
from agents.cambada.behaviours import path_clear
from agents.cambada.cycle import Cycle
from agents.cambada.roles import R
from agents.cambada.worldmodel import MSG
from soccer_env.config import RobotSpec

NONE, READY, TRYING, PASSED = 0, 1, 2, 3
FLAGS = ("none", "ready", "trying_to_pass", "ball_passed")
assert (NONE, READY, TRYING, PASSED) == FLAG_VALUES  # the kernels' copy


def kick_power(distance: np.ndarray, min_speed: float, max_speed: float, arrive: float | np.ndarray = 1.5,
               decel: float = 0.4) -> np.ndarray:
    """Kick power in (0, 1] so a flat pass over ``distance`` m arrives at about ``arrive`` m/s
    (the ball decelerating at ``decel`` m/s^2; kick speeds ``min_speed``-``max_speed`` m/s)."""
    v0 = np.sqrt(arrive**2 + 2 * decel * distance) + 0.8
    return np.clip((v0 - min_speed) / (max_speed - min_speed), 0.02, 1.0)


class PassProtocol:
    """Pass flags, targets and clocks of every robot on B fields."""

    def __init__(self, num_fields: int, n: int, corridor: float = 1.0, align_time: float = 1.5,
                 flight_time: float = 9.0, min_distance: float = 2.0, max_distance: float = 7.0,
                 clearance: float = 1.0) -> None:
        self.corridor, self.align_time, self.flight_time = corridor, align_time, flight_time
        self.min_distance, self.max_distance, self.clearance = min_distance, max_distance, clearance
        self.flag = np.zeros((num_fields, n), dtype=np.int64)
        self.target = np.full((num_fields, n), -1)
        self.clock = np.zeros((num_fields, n))
        self.origin = np.zeros((num_fields, n, 2))

    def reset(self, fields: np.ndarray) -> None:
        """Forget every pass on ``fields`` (a new episode)."""
        self.flag[fields] = NONE
        self.target[fields] = -1
        self.clock[fields] = 0.0

    def start(self, start: np.ndarray, receiver: np.ndarray) -> None:
        """Robots ``start`` (B, n) bool begin a pass to teammate ``receiver`` (B, n): TRYING,
        aligning from now on."""
        self.flag = np.where(start, TRYING, self.flag)
        self.target = np.where(start, receiver, self.target)
        self.clock = np.where(start, 0.0, self.clock)

    def update_passers(self, dt: float, kick: np.ndarray, pos: np.ndarray, holding: np.ndarray, ball: np.ndarray,
                       receiver_pos: np.ndarray, receiver_holds: np.ndarray) -> np.ndarray:
        """One cycle of every passer's state after ``dt`` s: a TRYING robot whose kick
        command fires (``kick`` (B, n) power > 0) becomes PASSED, from ``pos`` (B, n, 2);
        a pass ends (NONE, no target) when the passer lost the ball while aligning
        (``holding`` (B, n)), took longer than ``align_time``, or after the kick when the
        ``ball`` (B, n, 2) left the corridor to ``receiver_pos`` (B, n, 2), the receiver
        caught it (``receiver_holds`` (B, n)) or it flew longer than ``flight_time``.
        Returns (B, n) bool, the robots that were TRYING this cycle. Compiled
        (`kernels_roles.update_passers_rows`, in place), equal to `update_passers_numpy`."""
        B, n = self.flag.shape
        lead, vec = (B, n), (B, n, 2)

        def fit(x, shape, dtype=float):
            x = np.asarray(x, dtype)
            return x if x.shape == shape else np.broadcast_to(x, shape)

        trying = np.empty(lead, bool)
        update_passers_rows(float(dt), fit(kick, lead), fit(pos, vec), fit(holding, lead, bool), fit(ball, vec),
                            fit(receiver_pos, vec), fit(receiver_holds, lead, bool), float(self.align_time),
                            float(self.flight_time), float(self.corridor), self.flag, self.target, self.clock,
                            self.origin, trying)
        return trying

    def update_passers_numpy(self, dt: float, kick: np.ndarray, pos: np.ndarray, holding: np.ndarray,
                             ball: np.ndarray, receiver_pos: np.ndarray, receiver_holds: np.ndarray) -> np.ndarray:
        """The numpy reference of `update_passers` (it replaces the state arrays)."""
        self.clock = self.clock + dt
        trying = self.flag == TRYING
        fire = trying & (kick > 0)
        self.origin = np.where(fire[..., None], pos, self.origin)
        lost = trying & ~holding
        slow = trying & (self.clock > self.align_time)
        passed = self.flag == PASSED
        off = passed & self.off_corridor(ball, receiver_pos)
        caught = passed & receiver_holds
        late = passed & (self.clock > self.flight_time)
        done = lost | slow | off | caught | late
        self.flag = np.where(fire, PASSED, np.where(done, NONE, self.flag))
        self.clock = np.where(fire, 0.0, self.clock)
        self.target = np.where(self.flag == NONE, -1, self.target)
        return trying

    def update_receivers(self, incoming: np.ndarray, passed: np.ndarray, aligned: np.ndarray) -> None:
        """READY for a robot with a pass ``incoming`` (B, n) (the passer's index, -1 none)
        not yet kicked (``passed`` (B, n) bool) once ``aligned`` (B, n) to its passer; a READY
        robot nobody passes to any more goes back to NONE."""
        self.flag = np.where((incoming >= 0) & ~passed & aligned & (self.flag == NONE), READY,
                             np.where((incoming < 0) & (self.flag == READY), NONE, self.flag))

    def choose_receiver(self, pos: np.ndarray, mates: np.ndarray, mate_ok: np.ndarray, opps: np.ndarray,
                        opp_ok: np.ndarray, eligible: np.ndarray, ahead: float = 0.5) -> np.ndarray:
        """(B, n) best receiver index for each robot as a passer (-1: no good spot); see
        `choose_receiver_numpy`. Compiled (`kernels.choose_receiver_rows`), equal to it."""
        out = np.empty(eligible.shape, np.int64)
        choose_receiver_rows(pos, mates, mate_ok, opps, opp_ok, eligible, float(ahead), float(self.min_distance),
                             float(self.max_distance), float(self.clearance), out)
        return out

    def choose_receiver_numpy(self, pos: np.ndarray, mates: np.ndarray, mate_ok: np.ndarray, opps: np.ndarray,
                              opp_ok: np.ndarray, eligible: np.ndarray, ahead: float = 0.5) -> np.ndarray:
        """(B, n) best receiver index for each robot as a passer (-1: no good spot).

        ``mates`` (B, n, n, 2) as each robot believes; ``eligible`` (B, n) field players;
        a receiver stands at least ``ahead`` m further towards the attacked goal (x) than
        the passer (negative: that far behind at most).
        """
        B, n = pos.shape[:2]
        a = np.broadcast_to(pos[:, :, None, :], mates.shape)
        d = norm2(mates - a)
        forward = mates[..., 0] > a[..., 0] + ahead
        ok = mate_ok & eligible[:, None, :] & forward & (d >= self.min_distance) & (d <= self.max_distance)
        ok &= ~np.eye(n, dtype=bool)[None]
        if not ok.any():
            return np.full((B, n), -1)
        obs = np.broadcast_to(opps[:, :, None], (B, n, n) + opps.shape[2:])
        obs_ok = np.broadcast_to(opp_ok[:, :, None], (B, n, n, opps.shape[2]))
        clear = path_clear(a, mates, obs, obs_ok, self.clearance)
        score = np.where(ok & clear, mates[..., 0], -np.inf)
        best = np.argmax(score, axis=-1)
        good = np.isfinite(np.take_along_axis(score, best[..., None], -1)[..., 0])
        return np.where(good, best, -1)

    def incoming(self, inbox_flag: np.ndarray, inbox_target: np.ndarray, fresh: np.ndarray) -> np.ndarray:
        """(B, n) index of the teammate passing to each robot (-1 none), from the radio."""
        n = inbox_flag.shape[-1]
        me = np.arange(n)[None, :, None]
        aimed = fresh & ((inbox_flag == TRYING) | (inbox_flag == PASSED)) & (np.round(inbox_target) == me)
        who = np.argmax(aimed, axis=-1)
        return np.where(aimed.any(-1), who, -1)

    def off_corridor(self, ball: np.ndarray, receiver_pos: np.ndarray) -> np.ndarray:
        """(B, n) bool: for each passer, the ball (B, n, 2) left the corridor around the
        line from where it kicked (``origin``) to its receiver (B, n, 2)."""
        a, b = self.origin, receiver_pos
        ab = b - a
        L = np.maximum(norm2(ab), 1e-9)
        u = ab / L[..., None]
        rel = ball - a
        t = (rel * u).sum(-1)
        lateral = np.abs(rel[..., 0] * u[..., 1] - rel[..., 1] * u[..., 0])
        return (lateral > self.corridor) | (t < -self.corridor) | (t > L + 2 * self.corridor)


def _of_teammate(x: np.ndarray, who: np.ndarray) -> np.ndarray:
    """(B, n, ...) robot i's entry for teammate ``who[b, i]`` of ``x`` (B, n, n, ...)."""
    return np.take_along_axis(x, who[..., None], axis=2)[..., 0]


_PASSER_TOLERANCE = np.radians(6)
"""The Passer's kick tolerance, rad."""
_RECEIVER_ALIGNED = np.radians(15)
"""The Receiver is aligned to its passer within this, rad."""
_PACKED: dict = {}
"""Packed kernel parameters per (kind, id(robot), ...) (`_packed`)."""


def _packed(key: tuple, robot: RobotSpec, make) -> np.ndarray:
    """The float64 parameter array for ``key`` and ``robot`` (made once by ``make()``; the
    robot is kept with it, so its id is not reused)."""
    got = _PACKED.get(key)
    if got is None or got[0] is not robot:
        got = _PACKED[key] = (robot, np.array(make(), float))
    return got[1]


def passer(c: Cycle, p: PassProtocol, robot: RobotSpec, role_is_passer: np.ndarray, cmd: bh.Command) -> bh.Command:
    """The Passer (`Cycle` ``c``): align to the receiver and kick once its READY arrives over
    the radio; `PassProtocol.update_passers` then moves every pass on. ``cmd`` (B, n) stays
    for every robot but the Passers still TRYING. Compiled (`kernels_roles.passer_aim_rows`,
    `kernels_roles.passer_want_rows`, `kernels_roles.passer_kick_rows`; the two headings by
    numpy's arctan2 between them), equal to `passer_numpy`."""
    view, wm = c.view, c.wm
    pos, hold = view.pos, view.holding
    B, n = p.flag.shape
    prm = _packed(("passer", id(robot), view.dt, p.align_time, p.flight_time, p.corridor), robot, lambda: (
        _PASSER_TOLERANCE, 1.0, robot.ball_max_turn_accel, robot.ball_max_turn_rate, robot.max_turn_rate, view.dt,
        p.align_time, p.flight_time, p.corridor))
    rpos, rholds, delta = np.empty((B, n, 2)), np.empty((B, n), bool), np.empty((2, B, n))
    if not passer_aim_rows(p.flag, p.target, p.clock, p.origin, wm.mates, pos, hold, wm.ball, prm, rpos, rholds,
                           delta):
        return cmd  # only passes in flight: no kick to aim (moved on without one)
    power, want = np.empty((B, n)), np.empty((2, B, n))
    passer_want_rows(np.arctan2(delta[1], delta[0]), delta, view.vel[..., :2], float(robot.min_kick_speed),
                     float(robot.flat_kick_speed), power, want)
    out = bh.Command(np.empty((B, n, 3)), np.empty((B, n)), np.empty((B, n), bool), np.empty((B, n), bool))
    passer_kick_rows(pos, view.yaw, np.arctan2(want[1], want[0]), hold, c.inbox, c.fresh, MSG["pass_flag"], power,
                     c.obstacles, c.obstacle_ok, prm, wm.ball, rpos, rholds, role_is_passer, p.flag, p.target,
                     p.clock, p.origin, cmd.vel, cmd.kick, cmd.lob, cmd.dribble, out.vel, out.kick, out.lob,
                     out.dribble)
    return out


def passer_numpy(c: Cycle, p: PassProtocol, robot: RobotSpec, role_is_passer: np.ndarray,
                 cmd: bh.Command) -> bh.Command:
    """The numpy reference of `passer` (`PassProtocol.update_passers_numpy`)."""
    view, wm = c.view, c.wm
    pos, yaw, hold = view.pos, view.yaw, view.holding
    tgt = np.maximum(p.target, 0)
    rpos = np.take_along_axis(wm.mates, tgt[..., None, None].repeat(2, -1), axis=2)[:, :, 0]
    aligning = p.flag == TRYING
    if not aligning.any():  # only passes in flight: no kick to aim (update_passers reads none)
        p.update_passers_numpy(view.dt, np.full(aligning.shape, -1.0), pos, hold, wm.ball, rpos,
                               np.take_along_axis(view.holding, tgt, axis=1))
        return cmd
    # The receiver's READY flag as heard over the radio.
    rflag = _of_teammate(c.inbox[..., MSG["pass_flag"]], tgt)
    rfresh = _of_teammate(c.fresh, tgt)
    ready = rfresh & (np.round(rflag) == READY)
    power = kick_power(norm2(rpos - pos), robot.min_kick_speed, robot.flat_kick_speed)
    k = bh.kick_at(pos, yaw, rpos, hold & ready, power, c.obstacles, c.obstacle_ok, robot,
                   tolerance=np.radians(6), vel=view.vel[..., :2])
    trying = p.update_passers_numpy(view.dt, k.kick, pos, hold, wm.ball, rpos,
                                    np.take_along_axis(view.holding, tgt, axis=1))
    return cmd.where(role_is_passer & trying, k)


def receiver(c: Cycle, p: PassProtocol, robot: RobotSpec, incoming: np.ndarray,
             aim: np.ndarray, mask: np.ndarray | None = None) -> tuple[bh.Command, np.ndarray]:
    """The Receiver (`Cycle` ``c``), computed for every robot: with a pass ``incoming``
    (B, n) (the passer's index) wait facing the passer, READY once aligned
    (`PassProtocol.update_receivers`); once the passer announces the kick, catch the ball
    (dribbler on) facing ``aim`` (B, n, 2). Returns the Command and (B, n) bool, the robots
    catching a pass under way. With ``mask`` (B, n) the velocities are computed for those
    robots only (the others' are zero; the pass flags as without). Compiled
    (`kernels_roles.receiver_aim_rows`, `kernels_roles.receiver_rows`; the heading to the
    passer by numpy's arctan2 between them), equal to `receiver_numpy`."""
    view, wm = c.view, c.wm
    pos, yaw = view.pos, view.yaw
    B, n = yaw.shape
    delta, passed = np.empty((2, B, n)), np.empty((B, n), bool)
    receiver_aim_rows(incoming, wm.mates, pos, c.inbox, MSG["pass_flag"], delta, passed)
    prm = _packed(("receiver", id(robot)), robot, lambda: (
        bh.OBSTACLE_RADIUS + robot.radius + 0.35, robot.max_speed, robot.max_turn_rate, robot.max_turn_accel,
        robot.max_accel, 2.5, 3.2, _RECEIVER_ALIGNED))
    vel, catching = np.empty((B, n, 3)), np.empty((B, n), bool)
    receiver_rows(pos, yaw, np.arctan2(delta[1], delta[0]), passed, incoming,
                  np.ones((B, n), bool) if mask is None else mask, wm.ball, wm.ball_vel, aim, c.obstacles,
                  c.obstacle_ok, prm, p.flag, vel, catching)
    return bh.Command(vel, np.full((B, n), -1.0), np.zeros((B, n), bool), np.ones((B, n), bool)), catching


def receiver_numpy(c: Cycle, p: PassProtocol, robot: RobotSpec, incoming: np.ndarray,
                   aim: np.ndarray, mask: np.ndarray | None = None) -> tuple[bh.Command, np.ndarray]:
    """The numpy reference of `receiver`."""
    view, wm = c.view, c.wm
    pos, yaw = view.pos, view.yaw
    src = np.maximum(incoming, 0)
    ppos = np.take_along_axis(wm.mates, src[..., None, None].repeat(2, -1), axis=2)[:, :, 0]
    passed = np.round(_of_teammate(c.inbox[..., MSG["pass_flag"]], src)) == PASSED
    catching = (incoming >= 0) & passed
    wait = bh.move(pos, yaw, pos, bh.heading_to(pos, ppos), c.obstacles, c.obstacle_ok, robot,
                   mask=None if mask is None else mask & ~passed)
    waiting = bh.Command.moving(wait, True)
    catch = bh.approach_and_catch(pos, yaw, wm.ball, wm.ball_vel, aim, c.obstacles, c.obstacle_ok, robot, behind=0.0,
                                  mask=None if mask is None else mask & passed)
    catch.dribble[:] = True
    aligned = np.abs(bh.wrap(bh.heading_to(pos, ppos) - yaw)) < np.radians(15)
    p.update_receivers(incoming, passed, aligned)
    return waiting.where(passed, catch), catching


def pass_roles(p: PassProtocol, role: np.ndarray, inbox: np.ndarray,
               fresh: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``role`` (B, n) with the pass protocol's roles: a robot whose own flag is TRYING or
    PASSED is the Passer; one a teammate aims a pass at (as heard over the radio, ``inbox``
    (B, n, n, MSG_SIZE), ``fresh`` (B, n, n)) is the Receiver. Also returns (B, n) the
    index of the teammate passing to each robot (-1 none). Compiled
    (`kernels_roles.pass_roles_rows`), equal to `pass_roles_numpy`; in play called inside
    the fused role phase (`kernels_rolephase.roles_phase`)."""
    out, incoming = np.empty(role.shape, np.int64), np.empty(role.shape, np.int64)
    pass_roles_rows(p.flag, inbox, fresh, MSG["pass_flag"], MSG["pass_target"], role, out, incoming)
    return out, incoming


def pass_roles_numpy(p: PassProtocol, role: np.ndarray, inbox: np.ndarray,
                     fresh: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The numpy reference of `pass_roles` (`PassProtocol.incoming`)."""
    passing = (p.flag == TRYING) | (p.flag == PASSED)
    incoming = p.incoming(inbox[..., MSG["pass_flag"]], inbox[..., MSG["pass_target"]], fresh)
    role = np.where(passing, R["passer"], role)
    role = np.where((incoming >= 0) & ~passing, R["receiver"], role)
    return role, incoming
