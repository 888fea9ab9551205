"""Perceptual and motor schemas (docs/schema.md, "Schemas").

A **perceptual schema** maps the cycle's world `World` to (B, n) bool: what robot i
senses (its own perception, the fused ball, what it heard). A **motor schema** maps it to
a `behaviours.Command` for every robot (normalised robot-frame velocity, kick, lob,
dribbler), built from CAMBADA's motion helpers (`agents.cambada.behaviours`). A
behaviour pairs one of each (`BEHAVIOURS`); positions are in the team frame (x towards
the goal attacked), m; times s.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.geometry import norm2
from agents.cambada.passing import kick_power
from agents.cambada.setplay import BALL_MOVING, KICKOFF_PASS, toucher_replacer
from agents.cambada.roles import R
from agents.schema.exchange import MASTER, SUPPORTER
from soccer_env.referee import DROPPED_BALL, KICKOFF, PLAY

RECEIVE_REACH = 1.5
"""ballComing: the ball's path passes the robot within this, m."""
KICK_NOW_OWN_GOAL = 35.0
"""kickNow kicks along its heading only when it points more than this (degrees) away from
the direction of the own goal centre."""
KICK_NOW_POWER = 0.5
"""kickNow's power when it kicks along its heading, away from its target."""
HOLD_SPOT = 1.5
"""A supporter this near its spot stands still while a teammate holds the ball, m."""
NO_CHECK = -1.0
"""`bh.kick_at`'s ``clear_length`` that checks no corridor ahead (the kick fires into
whatever is there: a lob over it, or a kick that must go now)."""


@dataclasses.dataclass
class World:
    """One cycle's inputs of the schemas, per field and robot (team frame)."""

    view: Any             # the TeamView
    params: Any           # SchemaParams
    robot: Any            # RobotSpec
    now: float
    ball: np.ndarray      # (B, n, 2) fused ball, m
    ball_vel: np.ndarray  # (B, n, 2) m/s
    ball_known: np.ndarray  # (B, n)
    sees: np.ndarray      # (B, n) own perception sees the ball now
    mates: np.ndarray     # (B, n, n, 2) teammates as robot i knows them (seen, else their report)
    mate_ok: np.ndarray   # (B, n, n) known (never itself)
    mate_holds: np.ndarray  # (B, n, n) robot i believes teammate j has the ball
    obstacles: np.ndarray  # (B, n, n + m, 2)
    obstacle_ok: np.ndarray  # (B, n, n + m)
    opps: np.ndarray      # (B, n, m, 2)
    opp_ok: np.ndarray    # (B, n, m)
    field_player: np.ndarray  # (n,) bool
    goalie: int
    role: np.ndarray      # (B, n) the protocol role this cycle
    barred: np.ndarray    # (B, n) the set-piece taker that may not touch the ball again
    last_sp_ours: np.ndarray  # (B,) the last restart was our set piece
    mate_out: np.ndarray = None  # (B, n, n) teammate j may not go for the ball (barred taker, just passed)

    @property
    def B(self) -> int:
        return self.ball.shape[0]

    @property
    def n(self) -> int:
        return self.ball.shape[1]

    @property
    def goal(self) -> np.ndarray:
        return np.array([self.view.field.half_length, 0.0])

    @property
    def own_goal(self) -> np.ndarray:
        return np.array([-self.view.field.half_length, 0.0])


# ---------------------------------------------------------------------- perceptual schemas
def see_ball(w: World) -> np.ndarray:
    """seeBall: the robot's own camera sees the ball this cycle."""
    return w.sees


def ball_known(w: World) -> np.ndarray:
    """ballKnown: the fused ball (own or teammates' measurements) is fresh."""
    return w.ball_known


def have_ball(w: World) -> np.ndarray:
    """haveBall: the dribbler holds the ball (the robot's ball sensor)."""
    return np.asarray(w.view.holding, bool)


def mate_has_ball(w: World) -> np.ndarray:
    """mateHasBall: some teammate holds the ball, as the robot sees or heard it."""
    return w.mate_holds.any(-1)


def ball_in_our_half(w: World) -> np.ndarray:
    """ballInOurHalf: the fused ball lies at x < 0."""
    return w.ball[..., 0] < 0


def ball_distance(w: World) -> np.ndarray:
    """(B, n) m from the robot to its fused ball."""
    return norm2(w.ball - w.view.pos)


def mate_ball_distance(w: World) -> np.ndarray:
    """(B, n, n) m from each teammate (as robot i knows it) to robot i's fused ball; inf
    for unknown teammates and the goalkeeper."""
    d = norm2(w.mates - w.ball[:, :, None, :])
    ok = w.mate_ok & w.field_player[None, None, :]
    if w.mate_out is not None:
        ok &= ~w.mate_out
    return np.where(ok, d, np.inf)


def nearest_to_ball(w: World) -> np.ndarray:
    """nearestToBall (implicit coordination): no field player the robot knows of is nearer
    to its fused ball (ties: the lower index)."""
    mine = ball_distance(w)
    others = mate_ball_distance(w)
    lower = np.arange(w.n)[None, None, :] < np.arange(w.n)[None, :, None]
    beaten = (others < mine[..., None] - 1e-9) | ((np.abs(others - mine[..., None]) <= 1e-9) & lower)
    return w.field_player[None] & ~beaten.any(-1)


def our_set_piece(w: World) -> np.ndarray:
    """ourSetPiece: a set piece of ours not yet in play (B, n)."""
    v = w.view
    sp = (v.phase != PLAY) & (v.phase != DROPPED_BALL) & (v.restart_ours > 0)
    return np.broadcast_to(sp[:, None], (w.B, w.n))


def their_set_piece(w: World) -> np.ndarray:
    """theirSetPiece: a set piece of theirs not yet in play (B, n)."""
    v = w.view
    sp = (v.phase != PLAY) & (v.phase != DROPPED_BALL) & (v.restart_ours < 0)
    return np.broadcast_to(sp[:, None], (w.B, w.n))


def kickoff_wait(w: World) -> np.ndarray:
    """kickoffWait: a kickoff not yet in play (every robot stays in its own half)."""
    r = w.view.rules
    on = (w.view.phase == KICKOFF) & bool(r is None or r.kickoff_positions)
    return np.broadcast_to(on[:, None], (w.B, w.n))


def may_touch(w: World) -> np.ndarray:
    """mayTouch: not the taker of our last set piece before a teammate touched the ball."""
    return ~w.barred


def goal_counts(w: World) -> np.ndarray:
    """goalCounts: a goal the robot scored now would count (``rules.goal_touches``)."""
    r = w.view.rules
    need = 0 if r is None else min(r.goal_touches, w.n)
    touched = np.asarray(w.view.touched, bool)
    return touched.sum(1, keepdims=True) + ~touched >= need


def _carry_within(w: World, margin: float) -> np.ndarray:
    """(B, n) the robot's carry (``view.carried``, m) is within ``margin`` m plus its braking
    distance (speed^2 / 6) of ``rules.dribble_limit``; all False without the limit."""
    r = w.view.rules
    if r is None or r.dribble_limit <= 0:
        return np.zeros((w.B, w.n), bool)
    brake = norm2(w.view.vel[..., :2]) ** 2 / 6.0
    return np.asarray(w.view.carried) > r.dribble_limit - margin - brake


def near_dribble_limit(w: World) -> np.ndarray:
    """nearDribbleLimit: the carry is within ``dribble_margin`` of the dribble limit
    (`_carry_within`)."""
    return _carry_within(w, w.params.dribble_margin)


def must_release(w: World) -> np.ndarray:
    """mustRelease: the carry is within ``release_margin`` of the dribble limit
    (`_carry_within`): the holder kicks now, wherever it faces."""
    return _carry_within(w, w.params.release_margin)


def opponent_distance(w: World) -> np.ndarray:
    """(B, n) m from the robot to the nearest opponent it knows of (inf: none)."""
    d = norm2(w.opps - w.view.pos[:, :, None, :])
    return np.where(w.opp_ok, d, np.inf).min(-1)


def pressed(w: World) -> np.ndarray:
    """pressed: a known opponent is within ``press_distance`` of the robot."""
    return opponent_distance(w) < w.params.press_distance


def ball_coming(w: World) -> np.ndarray:
    """ballComing: the fused ball rolls (over 0.8 m/s) towards the robot and passes within
    `RECEIVE_REACH` m of it (a pass to it, or a ball to intercept)."""
    speed = norm2(w.ball_vel)
    u = w.ball_vel / np.maximum(speed, 1e-9)[..., None]
    rel = w.view.pos - w.ball
    along = (rel * u).sum(-1)
    miss = np.abs(rel[..., 0] * u[..., 1] - rel[..., 1] * u[..., 0])
    return w.ball_known & (speed > 0.8) & (along > 0.3) & (miss < RECEIVE_REACH)


def in_kick_zone(w: World) -> np.ndarray:
    """inKickZone: the robot's own perceived ball lies in its kicker's zone (ahead within
    90 % of ``robot.grab_angle`` and 2 cm short of ``robot.grab_distance``, a margin for its
    noise): a kick commanded now is fired."""
    per = w.view.perception
    rel = per.ball - w.view.pos
    c, s = np.cos(w.view.yaw), np.sin(w.view.yaw)
    fwd = rel[..., 0] * c + rel[..., 1] * s
    side = -rel[..., 0] * s + rel[..., 1] * c
    zone = ((norm2(rel) < w.robot.grab_distance - 0.02) & (fwd > 0)
            & (np.abs(side) <= fwd * np.tan(0.9 * w.robot.grab_angle)))
    return zone & per.sees_ball


def in_shot_range(w: World) -> np.ndarray:
    """inShotRange: the goal centre is within ``shot_range``."""
    return norm2(w.goal - w.view.pos) < w.params.shot_range


def shot_clear(w: World) -> np.ndarray:
    """shotClear: the best path to the goal mouth (`_shot_paths`) passes every known
    opponent at ``shot_clearance`` m or more."""
    return _shot_paths(w)[1] >= w.params.shot_clearance


def is_master(w: World) -> np.ndarray:
    """isMaster: the dynamic-role level gave the robot the master role."""
    return w.role == MASTER


def is_supporter(w: World) -> np.ndarray:
    """isSupporter: the robot plays supporter."""
    return w.role == SUPPORTER


def is_goalie(w: World) -> np.ndarray:
    """isGoalie: the robot is the team's goalkeeper."""
    return np.broadcast_to(np.arange(w.n)[None] == w.goalie, (w.B, w.n))


PERCEPTUAL: dict[str, Callable[[World], np.ndarray]] = {
    "seeBall": see_ball, "ballKnown": ball_known, "haveBall": have_ball, "mateHasBall": mate_has_ball,
    "ballInOurHalf": ball_in_our_half, "nearestToBall": nearest_to_ball, "ourSetPiece": our_set_piece,
    "theirSetPiece": their_set_piece, "kickoffWait": kickoff_wait, "mayTouch": may_touch,
    "goalCounts": goal_counts, "nearDribbleLimit": near_dribble_limit, "inShotRange": in_shot_range,
    "inKickZone": in_kick_zone, "ballComing": ball_coming, "mustRelease": must_release, "pressed": pressed,
    "shotClear": shot_clear,
    "isMaster": is_master, "isSupporter": is_supporter, "isGoalie": is_goalie,
}
"""Every perceptual schema by name (the perception level evaluates them all each cycle)."""


# ---------------------------------------------------------------------- motor schemas
AIM_POINTS = 7
"""Aim points across the goal mouth the shot chooses from (posts less `AIM_INSET`)."""
AIM_INSET = 0.2
"""The outermost aim points lie this far inside the posts, m."""


def _shot_paths(w: World) -> tuple[np.ndarray, np.ndarray]:
    """(B, n, 2) the aim point on the goal line whose path from the robot passes the known
    opponents widest, and (B, n) that clearance (m; 9 with none known). Computed once per
    cycle (cached on ``w``)."""
    cached = getattr(w, "_shot_cache", None)
    if cached is not None:
        return cached
    fs = w.view.field
    ys = np.linspace(-(fs.goal_width / 2 - AIM_INSET), fs.goal_width / 2 - AIM_INSET, AIM_POINTS)
    pts = np.stack([np.full(AIM_POINTS, fs.half_length), ys], -1)              # (P, 2)
    a = w.view.pos[:, :, None, :]                                               # (B, n, 1, 2)
    ab = pts[None, None] - a                                                    # (B, n, P, 2)
    L = np.maximum(norm2(ab), 1e-9)
    u = ab / L[..., None]
    rel = w.opps[:, :, None, :, :] - a[..., None, :]                            # (B, n, 1, m, 2)
    t = np.clip((rel * u[..., None, :]).sum(-1), 0.0, L[..., None])             # (B, n, P, m)
    gap = norm2(rel - u[..., None, :] * t[..., None])
    gap = np.where(w.opp_ok[:, :, None, :] & (t > 0.3), gap, 9.0).min(-1)      # (B, n, P)
    # Ties (several open paths): the one nearest the middle of the open stretch.
    score = np.minimum(gap, 1.5) - 0.01 * np.abs(np.arange(AIM_POINTS) - (AIM_POINTS - 1) / 2)
    best = np.argmax(score, -1)
    out = pts[best], np.take_along_axis(gap, best[..., None], -1)[..., 0]
    w._shot_cache = out
    return out


def _aim(w: World) -> np.ndarray:
    """(B, n, 2) where to shoot: the goal-line point of `_shot_paths`."""
    return _shot_paths(w)[0]


def chase_ball(w: World, mask: np.ndarray) -> bh.Command:
    """chaseBall: reach the ball from behind with respect to the goal, dribbler on."""
    aim = np.broadcast_to(w.goal, w.ball.shape)
    cmd = bh.approach_and_catch(w.view.pos, w.view.yaw, w.ball, w.ball_vel, aim, w.obstacles, w.obstacle_ok,
                                w.robot, behind=w.params.behind, mask=mask)
    # At our set piece the taker arrives slowly, so that it does not push the ball into play.
    slow = our_set_piece(w) & (ball_distance(w) < 1.5)
    cmd.vel[..., :2] *= np.where(slow, 0.35, 1.0)[..., None]
    return cmd


def receive_ball(w: World, mask: np.ndarray) -> bh.Command:
    """receiveBall: step onto the rolling ball's path (the nearest point of it), facing the
    ball, dribbler on, and let it come (CAMBADA's passive intercept): a pass is received,
    not run round."""
    vel = bh.passive_intercept(w.view.pos, w.view.yaw, w.ball, w.ball_vel, w.obstacles, w.obstacle_ok, w.robot)
    return bh.Command.moving(vel, True)


def take_set_piece(w: World, mask: np.ndarray, target: np.ndarray, alone: np.ndarray) -> bh.Command:
    """takeSetPiece (our set piece's master, the taker): get behind the ball facing the
    teammate at ``target`` (B, n, 2; at the goal when ``alone`` (B, n)), step in and push it
    there with one kick for the distance, dribbler off, then stand still once the ball
    moves (one touch: docs/rules.md R4). At a kickoff the push goes to `KICKOFF_PASS`.
    CAMBADA's Toucher (`setplay.toucher_replacer`), on the taker's own belief."""
    cmd = bh.Command.zeros(w.B, w.n)
    f = np.flatnonzero(mask.any(1))
    if not len(f):
        return cmd
    taker = np.argmax(mask[f], 1)
    ball = w.ball[f, taker]
    spot = target[f, taker]
    lone = alone[f, taker]
    role = np.where(mask[f], R["toucher"], -1)
    r = w.view.rules
    kickoff = w.view.phase[f] == KICKOFF
    careful = kickoff | bool(r is not None and r.double_touch_free_kick and r.double_touch_carry)
    moving = norm2(w.ball_vel[f, taker]) > BALL_MOVING
    push_point = np.where(kickoff[:, None], np.array(KICKOFF_PASS), np.nan)
    no = np.zeros(len(f), bool)
    part = toucher_replacer(bh.Command.zeros(len(f), w.n), w.robot, w.view.pos[f], w.view.yaw[f], ball, lone, spot,
                            role, w.obstacles[f], w.obstacle_ok[f], w.view.field, ~no, no, no, no,
                            np.array([w.view.field.half_length + 0.3, 0.0]), careful=np.broadcast_to(careful, no.shape),
                            moving=moving, push_point=push_point)
    cmd.vel[f], cmd.kick[f], cmd.lob[f], cmd.dribble[f] = part.vel, part.kick, part.lob, part.dribble
    return cmd


def _forward_open(w: World, reach: float) -> np.ndarray:
    """(B, n) heading (rad) within 100 degrees of the goal direction whose ray of ``reach``
    m passes the known obstacles widest, favouring the goal direction."""
    to_goal = bh.heading_to(w.view.pos, np.broadcast_to(w.goal, w.ball.shape))
    return bh.open_direction(w.view.pos, to_goal, w.obstacles, w.obstacle_ok, prefer=np.zeros_like(to_goal),
                             reach=reach)


def _on_field(w: World, point: np.ndarray, margin: float = 0.6) -> np.ndarray:
    fs = w.view.field
    lim = np.array([fs.half_length - margin, fs.half_width - margin])
    return np.clip(point, -lim, lim)


def carry_ball(w: World, mask: np.ndarray) -> bh.Command:
    """carryBall: dribble at ``carry_speed`` towards the goal attacked, through the most
    open direction within 100 degrees of it (`_forward_open`, 3 m reach)."""
    head = _forward_open(w, 3.0)
    target = _on_field(w, w.view.pos + np.stack([np.cos(head), np.sin(head)], -1) * 2.0)
    face = bh.heading_to(w.view.pos, target)
    return bh.dribble(w.view.pos, w.view.yaw, target, face, w.obstacles, w.obstacle_ok, w.robot,
                      speed=w.params.carry_speed, mask=mask)


def kick_to_goal(w: World, mask: np.ndarray) -> bh.Command:
    """kickToGoal: turn with the ball to the goal point of the clearest path (`_shot_paths`),
    shoot at full power (within 10 degrees, the first 0.2 m clear)."""
    return bh.kick_at(w.view.pos, w.view.yaw, _aim(w), have_ball(w), np.ones((w.B, w.n)), w.obstacles,
                      w.obstacle_ok, w.robot, tolerance=np.radians(10.0), vel=w.view.vel[..., :2],
                      clear_length=0.2)


def pass_power(distance: np.ndarray, w: World) -> np.ndarray:
    """Kick power that brings a flat pass over ``distance`` m at ``pass_end_speed`` (rolling
    deceleration 0.4 m/s^2, plus the 0.8 m/s the kick loses: `passing.kick_power`)."""
    rb = w.robot
    return kick_power(distance, rb.min_kick_speed, rb.flat_kick_speed, arrive=w.params.pass_end_speed)


def pass_to(w: World, target: np.ndarray) -> bh.Command:
    """passTo: turn with the ball to the teammate at ``target`` (B, n, 2), kick flat."""
    power = pass_power(norm2(target - w.view.pos), w)
    return bh.kick_at(w.view.pos, w.view.yaw, target, have_ball(w), power, w.obstacles, w.obstacle_ok, w.robot,
                      tolerance=np.radians(6.0), vel=w.view.vel[..., :2], clear_length=0.3)


def release_ball(w: World) -> bh.Command:
    """releaseBall: push the ball ``release_distance`` into the most open forward direction
    (`_forward_open`) so that the contact ends before the dribble limit; the master runs
    after it and may catch it again (a new carry)."""
    head = _forward_open(w, w.params.release_distance + 1.0)
    target = w.view.pos + np.stack([np.cos(head), np.sin(head)], -1) * 3.0
    power = kick_power(np.full((w.B, w.n), w.params.release_distance), w.robot.min_kick_speed,
                       w.robot.flat_kick_speed, arrive=0.5)
    return bh.kick_at(w.view.pos, w.view.yaw, target, have_ball(w), power, w.obstacles, w.obstacle_ok, w.robot,
                      tolerance=np.radians(25.0), vel=w.view.vel[..., :2], clear_length=0.3)


def kick_now(w: World, target: np.ndarray, power: np.ndarray) -> bh.Command:
    """kickNow (`mustRelease`: the dribble limit is a few centimetres away, the ball in the
    kicker's zone, held or not): kick at ``target`` (B, n, 2) with ``power`` (B, n) as soon
    as the robot faces within 100 degrees of it, whatever is in the way: any kick beats a
    free kick to the opponents. A ball off the middle of the kicker (pressed in from the
    side) is turned onto first, so that it stays in the zone."""
    zone = in_kick_zone(w) | have_ball(w)
    cmd = bh.kick_at(w.view.pos, w.view.yaw, target, zone, power, w.obstacles, w.obstacle_ok, w.robot,
                     tolerance=np.radians(100.0), vel=w.view.vel[..., :2], clear_length=NO_CHECK)
    # Facing away from the target (pushed round by an opponent; turning with the ball takes
    # too long): kick along the heading unless it points at our own goal.
    own = bh.heading_to(w.view.pos, np.broadcast_to(w.own_goal, w.ball.shape))
    safe = np.abs(bh.wrap(w.view.yaw - own)) > np.radians(KICK_NOW_OWN_GOAL)
    cmd.kick = np.where(zone & (cmd.kick < 0) & safe, KICK_NOW_POWER, cmd.kick)
    bearing = bh.wrap(bh.heading_to(w.view.pos, w.view.perception.ball) - w.view.yaw)
    off = np.abs(bearing) > np.radians(15.0)
    turn = bh._robot_frame(np.zeros(w.view.pos.shape), w.view.yaw, bh.heading_to(w.view.pos, w.view.perception.ball),
                           w.robot, holding=True)[..., 2]
    cmd.vel[..., 2] = np.where(off, turn, cmd.vel[..., 2])
    return cmd


def long_kick_target(w: World) -> np.ndarray:
    """(B, n, 2) where the long kick goes: ``long_kick`` m along the most open forward
    direction (`_forward_open`), kept on the field."""
    head = _forward_open(w, w.params.long_kick)
    return _on_field(w, w.view.pos + np.stack([np.cos(head), np.sin(head)], -1) * w.params.long_kick)


def kick_forward(w: World, target: np.ndarray) -> bh.Command:
    """kickForward (the long kick): no pass and no shot, and pressed or near the dribble
    limit: kick the ball to ``target`` (B, n, 2; `long_kick_target`, kept while the robot
    holds the ball) upfield into open space, lobbed over an opponent within 1 m of its
    first 3 m, flat otherwise; the supporters run onto it."""
    d = norm2(target - w.view.pos)
    u = (target - w.view.pos) / np.maximum(d, 1e-9)[..., None]
    lob = ~bh.path_clear(w.view.pos, w.view.pos + u * 3.0, w.opps, w.opp_ok, clearance=1.0)
    rb = w.robot
    flat_p = kick_power(d, rb.min_kick_speed, rb.flat_kick_speed, arrive=1.0)
    lob_p = bh.lob_power(d * 0.7, rb)  # lands at 70 %, rolls the rest
    args = (w.view.pos, w.view.yaw, target, have_ball(w))
    flat = bh.kick_at(*args, flat_p, w.obstacles, w.obstacle_ok, rb, tolerance=np.radians(15.0),
                      vel=w.view.vel[..., :2], clear_length=0.4)
    lobbed = bh.kick_at(*args, lob_p, w.obstacles, w.obstacle_ok, rb, tolerance=np.radians(15.0),
                        vel=w.view.vel[..., :2], lob=True, clear_length=NO_CHECK)
    return flat.where(lob, lobbed)


def _clamp(w: World, spot: np.ndarray) -> np.ndarray:
    fs = w.view.field
    lo = np.array([-fs.half_length + fs.penalty_area_depth + 0.5, -fs.half_width + 0.5])
    hi = np.array([fs.half_length - fs.penalty_area_depth - 0.5, fs.half_width - 0.5])
    return np.clip(spot, lo, hi)


def support_spots(w: World, rank: np.ndarray) -> np.ndarray:
    """(B, n, 2) the supporter of ``rank`` (0, 1, ...) goes: rank 0 ahead of the ball and to
    the open side, rank 1 behind it on the other side, rank 2+ between ball and own goal."""
    s = w.params.support_distance
    # The open side is away from the near touch line; with the ball near the middle
    # (|y| < 1.5 m) each supporter keeps the side it is on, so it does not swing across.
    own_side = np.where(w.view.pos[..., 1] >= w.ball[..., 1], 1.0, -1.0)
    side = np.where(np.abs(w.ball[..., 1]) < 1.5, own_side, np.where(w.ball[..., 1] > 0, -1.0, 1.0))
    ahead = w.ball + np.stack([np.full(side.shape, s), side * s], -1)
    back = w.ball + np.stack([np.full(side.shape, -s), -side * s], -1)
    defend = w.own_goal + 0.4 * (w.ball - w.own_goal)
    spot = np.where((rank == 0)[..., None], ahead, np.where((rank == 1)[..., None], back, defend))
    return _clamp(w, spot)


def approach_support(w: World, rank: np.ndarray, mask: np.ndarray) -> bh.Command:
    """approachBall (supporter): go to the support spot of ``rank``, facing the ball,
    keeping 1 m off the ball. While a teammate holds the ball a supporter within
    `HOLD_SPOT` m of its spot stands still, a steady target for the pass."""
    spot = support_spots(w, rank)
    steady = mate_has_ball(w) & (norm2(spot - w.view.pos) < HOLD_SPOT)
    spot = np.where(steady[..., None], w.view.pos, spot)
    vel = bh.move(w.view.pos, w.view.yaw, spot, bh.heading_to(w.view.pos, w.ball), w.obstacles, w.obstacle_ok,
                  w.robot, ball=w.ball, ball_radius=1.0, mask=mask)
    return bh.Command.moving(vel)


def give_way(w: World, mask: np.ndarray) -> bh.Command:
    """giveWay: the set-piece taker that may not touch the ball again backs straight away
    from it, facing it; a robot near the dribble limit in contact with a ball it does not
    hold (a ball fight) steps sideways out of the ball's way, to the side with fewer
    known opponents, so the contact ends."""
    away = w.view.pos - w.ball
    dist = np.maximum(norm2(away), 1e-9)[..., None]
    back = w.ball + away / dist * 1.5
    perp = np.stack([-away[..., 1], away[..., 0]], -1) / dist
    opp_side = ((w.opps - w.view.pos[:, :, None, :]) * perp[:, :, None, :]).sum(-1)
    crowd = np.where(w.opp_ok & (norm2(w.opps - w.view.pos[:, :, None, :]) < 2.0), np.sign(opp_side), 0.0).sum(-1)
    side = np.where(crowd > 0, -1.0, 1.0)[..., None]
    step = w.view.pos + side * perp * 1.0 + away / dist * 0.3
    spot = np.where(w.barred[..., None], back, step)
    vel = bh.move(w.view.pos, w.view.yaw, spot, bh.heading_to(w.view.pos, w.ball), w.obstacles, w.obstacle_ok,
                  w.robot, mask=mask)
    return bh.Command.moving(vel)


def play_defensive(w: World, mask: np.ndarray) -> bh.Command:
    """playDefensive: stand between the ball and the own goal, 40 % of the way out."""
    spot = _clamp(w, w.own_goal + 0.4 * (w.ball - w.own_goal))
    vel = bh.move(w.view.pos, w.view.yaw, spot, bh.heading_to(w.view.pos, w.ball), w.obstacles, w.obstacle_ok,
                  w.robot, ball=w.ball, ball_radius=1.0, mask=mask)
    return bh.Command.moving(vel)


def keep_goal(w: World) -> bh.Command:
    """keepGoal: the goalkeeper on its arc between ball and goal centre."""
    fs = w.view.field
    vel = bh.goalie_defend(w.view.pos, w.view.yaw, w.ball, w.ball_vel, fs.half_length, fs.goal_width, w.robot)
    return bh.Command.moving(vel)


def stand_off(w: World, rank: np.ndarray, mask: np.ndarray) -> bh.Command:
    """standOff (their set piece): the support spots of a defending team, 3.5 m or more
    from the ball (the circle itself is kept by the reactive level)."""
    spot = w.own_goal + 0.5 * (w.ball - w.own_goal) + np.stack([np.zeros(rank.shape), (rank - 1.0) * 1.5], -1)
    far = norm2(spot - w.ball) < 3.6
    push = w.ball + (spot - w.ball) / np.maximum(norm2(spot - w.ball), 1e-9)[..., None] * 3.8
    spot = _clamp(w, np.where(far[..., None], push, spot))
    vel = bh.move(w.view.pos, w.view.yaw, spot, bh.heading_to(w.view.pos, w.ball), w.obstacles, w.obstacle_ok,
                  w.robot, ball=w.ball, ball_radius=3.6, mask=mask)
    return bh.Command.moving(vel)


__all__ = ["World", "PERCEPTUAL", "chase_ball", "receive_ball", "take_set_piece", "carry_ball", "kick_to_goal", "pass_to", "pass_power",
           "release_ball", "kick_now", "kick_forward", "long_kick_target", "support_spots", "approach_support", "play_defensive", "keep_goal", "stand_off"]
