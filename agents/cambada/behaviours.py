"""CAMBADA behaviours as batched motion primitives (docs/domain.md §3.4).

Every function works on (B, n) arrays in the team frame (x towards the goal attacked) and
returns motion commands in the env's normalised units: a `Command` of velocity
(vx, vy, omega in [-1, 1], robot frame), kick power (<= 0: none), lob, dribbler.

* ``move`` (bMove / bMoveToAbs): go to an absolute target facing a point, avoiding
  obstacles (robots, radius 0.30 m) and optionally the ball.
* ``passive_intercept`` (bPassiveInter): go to the closest point of the ball's path, wait.
* ``approach_and_catch`` (bCatchBall / approach): reach the ball from behind with respect to
  an aim point, dribbler on.
* ``dribble`` (bDribble): carry the held ball towards a point, turning within the
  held-ball limits.
* ``kick_at`` (bKick): fire only when the heading error is below ``KICK_TOLERANCE`` and no
  obstacle blocks the first metre.
* ``goalie_defend`` (bGoalieDefend): stand between ball and goal centre on an arc.

`arbitrate` is the priority/commitment rule: the running behaviour keeps going while its
commitment condition holds, unless a higher-priority behaviour's invocation turns true.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from agents.cambada.geometry import flat_rows, norm2
from agents.cambada.kernels import approach_rows, goalie_defend_rows, kick_rows, move_rows

from soccer_env.config import RobotSpec

KICK_TOLERANCE = np.radians(4.0)
"""Largest heading error for a kick, rad."""
OBSTACLE_RADIUS = 0.30
"""Obstacle radius used for avoidance, m."""


@dataclasses.dataclass
class Command:
    """(B, n) motion commands; `to_actions` packs them into (B, n, 6)."""

    vel: np.ndarray        # (B, n, 3) vx, vy, omega normalised, robot frame
    kick: np.ndarray       # (B, n) power, <= 0 none
    lob: np.ndarray        # (B, n) bool
    dribble: np.ndarray    # (B, n) bool

    @classmethod
    def zeros(cls, B: int, n: int) -> Command:
        return cls(np.zeros((B, n, 3)), np.full((B, n), -1.0), np.zeros((B, n), bool), np.zeros((B, n), bool))

    @classmethod
    def moving(cls, vel: np.ndarray, dribble: bool | np.ndarray = False) -> Command:
        """Velocity ``vel`` (..., 3) without kicking; dribbler as given (bool or array)."""
        shape = vel.shape[:-1]
        drib = np.full(shape, dribble) if isinstance(dribble, bool) else np.broadcast_to(dribble, shape).copy()
        return cls(vel, np.full(shape, -1.0), np.zeros(shape, bool), drib)

    def where(self, mask: np.ndarray, other: Command) -> Command:
        """``other`` where ``mask`` (B, n), else self."""
        return Command(np.where(mask[..., None], other.vel, self.vel), np.where(mask, other.kick, self.kick),
                       np.where(mask, other.lob, self.lob), np.where(mask, other.dribble, self.dribble))

    def update(self, mask: np.ndarray, other: Command) -> None:
        """In place: ``other`` where ``mask`` (B, n) (`where` without new arrays; for a
        Command whose arrays nobody else holds)."""
        np.copyto(self.vel, other.vel, where=mask[..., None])
        np.copyto(self.kick, other.kick, where=mask)
        np.copyto(self.lob, other.lob, where=mask)
        np.copyto(self.dribble, other.dribble, where=mask)

    def to_actions(self) -> np.ndarray:
        out = np.empty(self.kick.shape + (6,))
        out[..., :3] = self.vel
        out[..., 3] = self.kick
        out[..., 4] = np.where(self.lob, 1.0, -1.0)
        out[..., 5] = np.where(self.dribble, 1.0, -1.0)
        return out


def wrap(a: np.ndarray) -> np.ndarray:
    """Angle to (-pi, pi]."""
    return (a + np.pi) % (2 * np.pi) - np.pi


def heading_to(pos: np.ndarray, point: np.ndarray) -> np.ndarray:
    d = point - pos
    return np.arctan2(d[..., 1], d[..., 0])


def move(pos: np.ndarray, yaw: np.ndarray, target: np.ndarray, face: np.ndarray, obstacles: np.ndarray,
         obstacle_ok: np.ndarray, robot: RobotSpec, ball: np.ndarray | None = None,
         ball_radius: float | np.ndarray = 0.6, max_speed: float | np.ndarray = 1.0, brake: float = 2.5,
         keep_out: np.ndarray | None = None, keep_out_radius: float = 3.2, velocity: np.ndarray | None = None,
         mask: np.ndarray | None = None) -> np.ndarray:
    """bMove (see `_move`), computed only for the robots in ``mask`` (B, n) when given (zeros
    elsewhere), by the compiled `kernels.move_rows`."""
    lead = yaw.shape
    if mask is None:
        mask = np.ones(lead, bool)
    out = np.zeros(lead + (3,))
    if not mask.any():
        return out
    K = obstacles.shape[-2]
    extra = ball is not None
    M = int(mask.sum())

    def rows(x, tail):
        if isinstance(x, (float, int)):  # a scalar: no broadcast
            return np.full((M,) + tail, float(x))
        x = np.asarray(x, float)
        if x.shape != lead + tail:
            x = np.broadcast_to(x, lead + tail)
        return x[mask]

    obs = np.empty((M, K + extra, 2))
    obs[:, :K] = rows(obstacles, (K, 2))
    ok = np.empty((M, K + extra), bool)
    ok[:, :K] = (obstacle_ok if obstacle_ok.shape == lead + (K,) else np.broadcast_to(obstacle_ok, lead + (K,)))[mask]
    radius = np.full((M, K + extra), OBSTACLE_RADIUS + robot.radius + 0.35)
    if extra:
        obs[:, K] = rows(ball, (2,))
        ok[:, K] = True
        radius[:, K] = rows(ball_radius, ())
    centre = rows(keep_out, (2,)) if keep_out is not None else np.full((M, 2), 1e9)
    actual = rows(velocity, (2,)) if velocity is not None else np.zeros((M, 2))
    res = np.empty((M, 3))
    move_rows(rows(pos, (2,)), rows(yaw, ()), rows(target, (2,)), rows(face, ()), obs, ok, radius,
              rows(max_speed, ()), float(brake), centre, float(keep_out_radius), actual, robot.max_speed,
              robot.max_turn_rate, robot.max_turn_accel, robot.max_accel, res)
    out[mask] = res
    return out


def _move(pos: np.ndarray, yaw: np.ndarray, target: np.ndarray, face: np.ndarray, obstacles: np.ndarray,
          obstacle_ok: np.ndarray, robot: RobotSpec, ball: np.ndarray | None = None,
          ball_radius: float | np.ndarray = 0.6,
          max_speed: float | np.ndarray = 1.0, brake: float = 2.5, keep_out: np.ndarray | None = None,
          keep_out_radius: float = 3.2, velocity: np.ndarray | None = None) -> np.ndarray:
    """bMove: (B, n, 3) normalised velocity towards ``target`` (B, n, 2), turning to ``face`` (B, n) rad.

    ``obstacles`` (B, n, K, 2) with ``obstacle_ok`` (B, n, K) repel within 0.9 m and deflect
    sideways; ``ball`` (B, n, 2) adds the ball as an obstacle of ``ball_radius`` (ball avoidance).
    Speed falls off as sqrt(2 * brake * distance) near the target (m/s^2). ``keep_out``
    (B, n, 2) is a hard constraint: near that circle of ``keep_out_radius`` the inward part
    of the velocity is removed (the robot slides along it), the robot brakes outwards when
    its actual ``velocity`` (B, n, 2) m/s would carry it in, and a robot inside is pushed out.
    """
    to = target - pos
    dist = norm2(to)
    unit = to / np.maximum(dist, 1e-9)[..., None]
    max_speed = np.asarray(max_speed, dtype=float)  # scalar or (B, n)
    speed = np.minimum(max_speed * robot.max_speed, np.sqrt(2 * brake * dist)) / robot.max_speed
    v = unit * speed[..., None]
    obs = obstacles
    ok = obstacle_ok
    radius = np.full(ok.shape, OBSTACLE_RADIUS + robot.radius + 0.35)
    if ball is not None:
        obs = np.concatenate([obs, ball[..., None, :]], axis=-2)
        ok = np.concatenate([ok, np.ones(ok.shape[:-1] + (1,), bool)], axis=-1)
        radius = np.concatenate([radius, np.broadcast_to(np.asarray(ball_radius, float), ok.shape[:-1] + (1,))],
                                axis=-1)
    away = pos[..., None, :] - obs
    d = norm2(away)
    strength = np.where(ok & (d > 1e-6), np.clip((radius - d) / radius, 0.0, 1.0), 0.0)
    # Only obstacles that are not behind us relative to the target push.
    ahead = (-(away * unit[..., None, :]).sum(-1)) > -0.2
    strength *= ahead & (dist[..., None] > 0.2)
    au = away / np.maximum(d, 1e-9)[..., None]
    side = np.stack([-au[..., 1], au[..., 0]], -1)
    side *= np.sign((side * unit[..., None, :]).sum(-1, keepdims=True) + 1e-9)
    push = ((au + side) * strength[..., None]).sum(-2)
    v = v + push * 1.2
    norm = norm2(v)[..., None]
    cap = max_speed[..., None] if max_speed.ndim else max_speed
    v = np.where(norm > cap, v / np.maximum(norm, 1e-9) * cap, v)
    if keep_out is not None:
        v = respect_circle(pos, v, keep_out, keep_out_radius, robot, velocity)
    return _robot_frame(v, yaw, face, robot)


def respect_circle(pos: np.ndarray, v: np.ndarray, centre: np.ndarray, radius: float, robot: RobotSpec,
                    actual: np.ndarray | None) -> np.ndarray:
    """Normalised velocity that does not enter the circle: the inward command is removed
    near it, and the robot brakes outwards when its actual inward speed (m/s) would carry
    it in before it can stop (at the acceleration limit); a robot inside is pushed out."""
    out = pos - centre
    d = norm2(out)[..., None]
    u = out / np.maximum(d, 1e-9)
    margin = d - radius
    inward = np.minimum((v * u).sum(-1, keepdims=True), 0.0)
    v = np.where(margin < 0.6, v - inward * u, v)
    v_in = 0.0 if actual is None else np.maximum(-(actual * u).sum(-1, keepdims=True), 0.0)
    stop = v_in**2 / (2 * robot.max_accel) + 0.1
    return np.where((margin < stop) | (margin < 0), v + u * 0.35, v)


def respect_box(pos: np.ndarray, v: np.ndarray, lo: np.ndarray, hi: np.ndarray, robot: RobotSpec,
                actual: np.ndarray | None, approach: float = 2.0) -> np.ndarray:
    """Normalised world velocity ``v`` (..., 2) that does not take the robot's centre ``pos``
    (..., 2) into the axis-aligned box [``lo``, ``hi``] (..., 2) (m, any frame; a far corner
    makes it a half-plane): the command towards it is limited to the speed that stops at
    its side at ``approach`` m/s^2 (0.05 m short), the robot brakes outwards when its
    actual velocity ``actual`` (..., 2) m/s would carry it in at its acceleration limit,
    and a robot inside heads out through the nearest side at full speed."""
    q = np.clip(pos, lo, hi)
    out = pos - q
    d = norm2(out)
    faces = np.stack([pos[..., 0] - lo[..., 0], hi[..., 0] - pos[..., 0], pos[..., 1] - lo[..., 1],
                      hi[..., 1] - pos[..., 1]], -1)
    normals = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])
    inside = d < 1e-9
    u = np.where(inside[..., None], normals[np.argmin(faces, -1)], out / np.maximum(d, 1e-9)[..., None])
    margin = np.where(inside, -faces.min(-1), d)[..., None]
    allow = np.sqrt(2 * approach * np.maximum(margin - 0.05, 0.0)) / robot.max_speed
    excess = np.maximum(-(v * u).sum(-1, keepdims=True) - allow, 0.0)
    v = v + excess * u
    v_in = 0.0 if actual is None else np.maximum(-(actual * u).sum(-1, keepdims=True), 0.0)
    stop = v_in**2 / (2 * robot.max_accel) + 0.05
    v = np.where((margin < stop) & (v_in > 0), v + u * 0.35, v)
    return np.where(margin < 0, u, v)


def in_world(vel: np.ndarray, yaw: np.ndarray, fn) -> np.ndarray:
    """The normalised robot-frame velocity commands ``vel`` (..., 3) of robots heading
    ``yaw`` (...) rad, with ``fn`` applied to their linear part in the world (team) frame
    ((..., 2) -> (..., 2)), kept normalised; angular velocity kept."""
    c, s = np.cos(yaw), np.sin(yaw)
    world = np.stack([c * vel[..., 0] - s * vel[..., 1], s * vel[..., 0] + c * vel[..., 1]], -1)
    world = fn(world)
    world = world / np.maximum(np.hypot(world[..., 0], world[..., 1]), 1.0)[..., None]
    out = vel.copy()
    out[..., 0] = c * world[..., 0] + s * world[..., 1]
    out[..., 1] = -s * world[..., 0] + c * world[..., 1]
    return out


def _robot_frame(v_world: np.ndarray, yaw: np.ndarray, face: np.ndarray, robot: RobotSpec,
                 turn_gain: float = 6.0, holding: bool = False) -> np.ndarray:
    """World velocity -> robot frame, plus a turn rate that can stop on ``face``: the rate
    is limited to sqrt(2 * alpha * error) with the (held-ball) angular acceleration alpha."""
    c, s = np.cos(yaw), np.sin(yaw)
    out = np.empty(yaw.shape + (3,))
    out[..., 0] = c * v_world[..., 0] + s * v_world[..., 1]
    out[..., 1] = -s * v_world[..., 0] + c * v_world[..., 1]
    err = wrap(face - yaw)
    alpha = robot.ball_max_turn_accel if holding else robot.max_turn_accel
    w_max = robot.ball_max_turn_rate if holding else robot.max_turn_rate
    rate = np.minimum(np.minimum(turn_gain * np.abs(err), 0.8 * np.sqrt(2 * alpha * np.abs(err))), w_max)
    out[..., 2] = np.sign(err) * rate / robot.max_turn_rate
    return out


def passive_intercept(pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray, ball_vel: np.ndarray,
                      obstacles: np.ndarray, obstacle_ok: np.ndarray, robot: RobotSpec) -> np.ndarray:
    """bPassiveInter: to the closest point of the ball's path (straight line), facing the ball."""
    speed = norm2(ball_vel)
    u = ball_vel / np.maximum(speed, 1e-9)[..., None]
    along = np.maximum(((pos - ball) * u).sum(-1), 0.0)
    point = np.where((speed > 0.3)[..., None], ball + u * along[..., None], ball)
    return move(pos, yaw, point, heading_to(pos, ball), obstacles, obstacle_ok, robot)


def approach_and_catch(pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray, ball_vel: np.ndarray,
                       aim: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray, robot: RobotSpec,
                       behind: float | np.ndarray = 0.5, mask: np.ndarray | None = None) -> Command:
    """Reach the ball from behind with respect to ``aim`` (B, n, 2), facing it, dribbler on
    within 1.2 m; only the robots in ``mask`` (B, n) move (the others get zero velocity).
    Compiled (`kernels.approach_rows`), equal to the numpy reference `_approach_and_catch`."""
    lead = yaw.shape
    K = obstacles.shape[-2]

    def flat(x, tail, dtype=float):
        return flat_rows(x, lead, tail, dtype)

    M = int(np.prod(lead))
    vel, drib = np.empty((M, 3)), np.empty(M, bool)
    behind_rows = np.asarray(behind, float)
    if behind_rows.ndim == len(lead) + 1:  # (..., 1) like the reference's broadcast
        behind_rows = behind_rows[..., 0]
    approach_rows(flat(pos, (2,)), flat(yaw, ()), flat(ball, (2,)), flat(ball_vel, (2,)), flat(aim, (2,)),
                  flat(behind_rows, ()),
                  flat(obstacles, (K, 2)), flat(obstacle_ok, (K,), bool),
                  flat(True if mask is None else mask, (), bool), OBSTACLE_RADIUS + robot.radius + 0.35,
                  robot.max_speed, robot.max_turn_rate, robot.max_turn_accel, robot.max_accel, vel, drib)
    return Command.moving(vel.reshape(lead + (3,)), drib.reshape(lead))


def _approach_and_catch(pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray, ball_vel: np.ndarray,
                        aim: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray, robot: RobotSpec,
                        behind: float | np.ndarray = 0.5, mask: np.ndarray | None = None) -> Command:
    """The numpy reference of `approach_and_catch`."""
    lead = ball + ball_vel * np.clip(norm2(ball - pos) / robot.max_speed, 0, 1.0)[..., None]
    to_aim = aim - lead
    to_aim /= np.maximum(norm2(to_aim)[..., None], 1e-9)
    rel = lead - pos
    dist = norm2(rel)
    behind = np.broadcast_to(np.asarray(behind, float), dist.shape + (1,))
    behind_ok = ((rel * to_aim).sum(-1) > 0.7 * dist) | (behind[..., 0] <= 0)
    spot = np.where((behind_ok | (dist < 0.45))[..., None], lead, lead - behind * to_aim)
    face = np.where(dist < 1.0, heading_to(pos, aim), heading_to(pos, lead))
    # Go around the ball (as an obstacle) until behind it; robots at the ball do not repel.
    avoid = np.where((behind_ok | (dist < 0.6))[..., None], np.full_like(ball, 1e6), ball)
    contesting = norm2(obstacles - ball[..., None, :]) < 0.9
    vel = move(pos, yaw, spot, face, obstacles, obstacle_ok & ~contesting, robot, ball=avoid, ball_radius=0.45,
               brake=6.0, mask=mask)
    # A contested ball is fought for at full push: keep driving through it.
    fight = (contesting & obstacle_ok).any(-1) & (dist < 1.0)
    v_lin = vel[..., :2]
    norm = norm2(v_lin)[..., None]
    boost = np.where(fight[..., None], v_lin / np.maximum(norm, 1e-9), v_lin)
    vel[..., :2] = np.where((norm > 1e-6), boost, v_lin)
    return Command.moving(vel, dist < 1.2)


def dribble(pos: np.ndarray, yaw: np.ndarray, point: np.ndarray, face: np.ndarray, obstacles: np.ndarray,
            obstacle_ok: np.ndarray, robot: RobotSpec, speed: float = 0.5, mask: np.ndarray | None = None) -> Command:
    """bDribble: carry the held ball towards ``point`` at ``speed`` (fraction of max speed)."""
    vel = move(pos, yaw, point, face, obstacles, obstacle_ok, robot, max_speed=speed, mask=mask)
    vel[..., 2] = _robot_frame(np.zeros(pos.shape), yaw, face, robot, holding=True)[..., 2]
    return Command.moving(vel, True)


def line_clear(pos: np.ndarray, yaw: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray,
               length: float = 1.0, half_width: float = 0.35) -> np.ndarray:
    """(B, n) bool: no obstacle in the corridor of ``length`` ahead of the robot."""
    c, s = np.cos(yaw)[..., None], np.sin(yaw)[..., None]
    rel = obstacles - pos[..., None, :]
    fwd = c * rel[..., 0] + s * rel[..., 1]
    lat = -s * rel[..., 0] + c * rel[..., 1]
    block = obstacle_ok & (fwd > 0.1) & (fwd < length + 0.3) & (np.abs(lat) < half_width + 0.25)
    return ~block.any(-1)


def path_clear(a: np.ndarray, b: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray,
               clearance: float = 1.0) -> np.ndarray:
    """(B, n) bool: the segment a -> b (B, n, 2) passes obstacles at >= ``clearance`` m."""
    ab = b - a
    L = np.maximum(norm2(ab), 1e-9)
    u = ab / L[..., None]
    rel = obstacles - a[..., None, :]
    t = np.clip((rel * u[..., None, :]).sum(-1), 0.0, L[..., None])
    closest = a[..., None, :] + u[..., None, :] * t[..., None]
    d = norm2(obstacles - closest)
    return ~(obstacle_ok & (d < clearance) & (t > 0.3)).any(-1)


def kick_at(pos: np.ndarray, yaw: np.ndarray, target: np.ndarray, holding: np.ndarray, power: np.ndarray,
            obstacles: np.ndarray, obstacle_ok: np.ndarray, robot: RobotSpec, tolerance: float = KICK_TOLERANCE,
            vel: np.ndarray | None = None, lob: bool = False, clear_length: float = 1.0) -> Command:
    """bKick: turn to ``target`` while holding; fire ``power`` when aligned and the first metre is clear.

    The kicker adds the robot's own velocity ``vel`` (B, n, 2) m/s to the ball, so the robot
    faces the direction that, with its motion, sends the ball at the target. The aim by
    numpy, the rest compiled (`kernels.kick_rows`); equal to `kick_at_numpy`.
    """
    face = _kick_face(pos, target, power, robot, vel, lob)
    B, n = yaw.shape
    out_vel, kick, dribble = np.empty((B, n, 3)), np.empty((B, n)), np.empty((B, n), bool)
    power = np.broadcast_to(np.asarray(power, float), (B, n))
    kick_rows(pos, np.cos(yaw), np.sin(yaw), yaw, face, np.broadcast_to(holding, (B, n)), power, obstacles,
              np.broadcast_to(obstacle_ok, obstacles.shape[:-1]), float(tolerance), float(clear_length),
              float(robot.ball_max_turn_accel), float(robot.ball_max_turn_rate), float(robot.max_turn_rate),
              out_vel, kick, dribble)
    return Command(out_vel, kick, np.full((B, n), lob), dribble)


def _kick_face(pos: np.ndarray, target: np.ndarray, power: np.ndarray, robot: RobotSpec, vel: np.ndarray | None,
               lob: bool) -> np.ndarray:
    """(B, n) the heading of `kick_at` (rad): at ``target``, less the robot's own velocity
    ``vel`` (m/s) when given."""
    face = heading_to(pos, target)
    if vel is not None:
        top = robot.lob_kick_speed if lob else robot.flat_kick_speed
        speed = robot.min_kick_speed + np.clip(power, 0, 1) * (top - robot.min_kick_speed)
        if lob:
            speed = speed * np.cos(robot.lob_angle)
        want = np.stack([np.cos(face), np.sin(face)], -1) * speed[..., None] - vel
        face = np.arctan2(want[..., 1], want[..., 0])
    return face


def kick_at_numpy(pos: np.ndarray, yaw: np.ndarray, target: np.ndarray, holding: np.ndarray, power: np.ndarray,
                  obstacles: np.ndarray, obstacle_ok: np.ndarray, robot: RobotSpec,
                  tolerance: float = KICK_TOLERANCE, vel: np.ndarray | None = None, lob: bool = False,
                  clear_length: float = 1.0) -> Command:
    """The numpy reference of `kick_at`."""
    face = _kick_face(pos, target, power, robot, vel, lob)
    vel = _robot_frame(np.zeros(pos.shape), yaw, face, robot, holding=True)
    aligned = np.abs(wrap(face - yaw)) < tolerance
    fire = holding & aligned & line_clear(pos, yaw, obstacles, obstacle_ok, length=clear_length)
    B, n = yaw.shape
    return Command(vel, np.where(fire, power, -1.0), np.full((B, n), lob), ~fire)


def lob_power(distance: np.ndarray, robot: RobotSpec, g: float = 9.81) -> np.ndarray:
    """Kick power of a lob that lands ``distance`` m away (no drag), clipped to [0, 1]."""
    v = np.sqrt(np.maximum(distance, 0.0) * g / np.sin(2 * robot.lob_angle))
    return np.clip((v - robot.min_kick_speed) / (robot.lob_kick_speed - robot.min_kick_speed), 0.0, 1.0)


def goalie_defend(pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray, ball_vel: np.ndarray, half_length: float,
                  goal_width: float, robot: RobotSpec) -> np.ndarray:
    """bGoalieDefend: on the line 0.5 m in front of the own goal where the ball-goal-centre
    line crosses it; moves to where a ball rolling at the goal would cross it. Compiled
    (`kernels.goalie_defend_rows`; the heading to the ball by numpy), equal to
    `goalie_defend_numpy`."""
    out = np.empty(yaw.shape + (3,))
    goalie_defend_rows(pos, np.cos(yaw), np.sin(yaw), yaw, heading_to(pos, ball), ball, ball_vel,
                       float(-half_length), -goal_width / 2 + 0.15, goal_width / 2 - 0.15, float(robot.max_speed),
                       float(robot.max_turn_accel), float(robot.max_turn_rate), out)
    return out


def goalie_defend_numpy(pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray, ball_vel: np.ndarray,
                        half_length: float, goal_width: float, robot: RobotSpec) -> np.ndarray:
    """The numpy reference of `goalie_defend`."""
    goal = np.array([-half_length, 0.0])
    # On the line from the goal centre to the ball, 0.5 m out ...
    to_ball = ball - goal
    u = to_ball / np.maximum(norm2(to_ball)[..., None], 1e-9)
    y = (goal + u * (0.5 / np.maximum(u[..., 0], 0.25))[..., None])[..., 1]
    # ... or where a ball rolling at the goal will cross the goalie's line.
    towards = ball_vel[..., 0] < -0.5
    t = (goal[0] + 0.5 - ball[..., 0]) / np.minimum(ball_vel[..., 0], -1e-3)
    y = np.where(towards & (t > 0), ball[..., 1] + ball_vel[..., 1] * t, y)
    y = np.clip(y, -goal_width / 2 + 0.15, goal_width / 2 - 0.15)
    target = np.stack([np.full(y.shape, goal[0] + 0.5), y], -1)
    v = target - pos
    d = norm2(v)[..., None]
    v = v / np.maximum(d, 1e-9) * np.minimum(1.0, np.sqrt(2 * 6.0 * d) / robot.max_speed)
    return _robot_frame(v, yaw, heading_to(pos, ball), robot)


def arbitrate(running: np.ndarray, commitment: np.ndarray, invocation: np.ndarray) -> np.ndarray:
    """Choose a behaviour index per robot by priority with commitment.

    Args:
        running: (B, n) index of the behaviour running last cycle (-1 none).
        commitment: (B, n, K) bool, behaviour k may keep running.
        invocation: (B, n, K) bool, behaviour k may start; lower k = higher priority.

    Returns:
        (B, n) chosen index (-1 if none applies).
    """
    K = invocation.shape[-1]
    first_inv = np.where(invocation.any(-1), np.argmax(invocation, -1), K)
    keep = (running >= 0) & np.take_along_axis(commitment, np.maximum(running, 0)[..., None], -1)[..., 0]
    keep &= first_inv >= running  # no higher-priority invocation
    return np.where(keep, running, np.where(first_inv < K, first_inv, -1))


def open_direction(pos: np.ndarray, base: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray,
                   prefer: np.ndarray | None = None, spread: float = np.radians(100), candidates: int = 11,
                   reach: float = 4.0, turn_cost: float = 0.15) -> np.ndarray:
    """(B, n) heading within ``spread`` of ``base`` (B, n) rad whose ray of ``reach`` m passes
    the obstacles widest, favouring small turns from ``base`` and headings towards ``prefer``
    (rad): where to clear a ball under pressure."""
    offsets = np.linspace(-spread, spread, candidates)
    ang = base[..., None] + offsets  # (B, n, C)
    u = np.stack([np.cos(ang), np.sin(ang)], -1)  # (B, n, C, 2)
    rel = obstacles[..., None, :, :] - pos[..., None, None, :]  # (B, n, 1, K, 2)
    t = np.clip((rel * u[..., None, :]).sum(-1), 0.0, reach)  # (B, n, C, K)
    closest = u[..., None, :] * t[..., None]
    gap = np.where(obstacle_ok[..., None, :], norm2(rel - closest), np.inf).min(-1)
    score = np.minimum(gap, 2.0) - turn_cost * np.abs(offsets)
    if prefer is not None:
        towards = np.cos(ang - prefer[..., None])
        score = score + 0.4 * towards - 5.0 * (towards < -0.2)  # never back towards our own goal
    best = np.argmax(score, axis=-1)
    return np.take_along_axis(ang, best[..., None], -1)[..., 0]
