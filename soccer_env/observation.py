"""Per-robot observation vectors (team attacking frame) and the global state (world frame).

The **team frame** is the world frame for blue and the world frame turned by pi about
the centre spot for yellow (x -> -x, y -> -y, yaw -> yaw + pi), so both teams attack +x
and one policy plays either side. The **robot frame** has x along the robot's heading
(its kicker) and y to its left. Units: m, m/s, rad/s, s.

`observation_features` / `state_features` are the single source of the layouts: the
README table is generated from them, the spaces' bounds come from them, and tests check
the vectors against them. Values are clipped to the bounds (documented per feature).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from soccer_env.config import RobotSpec, RulesSpec
from soccer_env.field import FieldSpec
from soccer_env.physics import Physics
from soccer_env.referee import DROPPED_BALL, PHASES, PLAY, Referee


@dataclasses.dataclass(frozen=True)
class Feature:
    """One entry of an observation or state vector."""

    name: str
    frame: str
    unit: str
    low: float
    high: float
    description: str


ROBOT_SPEED_BOUND = 6.0
"""Bound on robot velocity features, m/s (controllers stop at 3 m/s; collisions can exceed)."""
ROBOT_TURN_BOUND = 12.0
"""Bound on robot angular velocity features, rad/s."""
BALL_SPEED_BOUND = 20.0
"""Bound on ball velocity features, m/s."""
BALL_HEIGHT_BOUND = 10.0
"""Bound on ball height, m."""
SCORE_BOUND = 1000.0


def _robot_block(prefix: str, field: FieldSpec, who: str, self_block: bool) -> list[Feature]:
    xl, yl = field.x_limit, field.y_limit
    f = [
        Feature(f"{prefix}x", "team", "m", -xl, xl, f"{who} position along the attack direction"),
        Feature(f"{prefix}y", "team", "m", -yl, yl, f"{who} position across the field"),
        Feature(f"{prefix}cos_yaw", "team", "-", -1, 1, f"cosine of {who} heading"),
        Feature(f"{prefix}sin_yaw", "team", "-", -1, 1, f"sine of {who} heading"),
        Feature(f"{prefix}vx", "team", "m/s", -ROBOT_SPEED_BOUND, ROBOT_SPEED_BOUND, f"{who} velocity x"),
        Feature(f"{prefix}vy", "team", "m/s", -ROBOT_SPEED_BOUND, ROBOT_SPEED_BOUND, f"{who} velocity y"),
        Feature(f"{prefix}holding", "-", "0/1", 0, 1, f"{who} holds the ball with its dribbler"),
    ]
    if self_block:
        f += [
            Feature(f"{prefix}omega", "-", "rad/s", -ROBOT_TURN_BOUND, ROBOT_TURN_BOUND, "own angular velocity"),
            Feature(f"{prefix}kick_ready", "-", "0/1", 0, 1, "own kicker has recharged"),
        ]
    return f


def observation_features(field: FieldSpec, rules: RulesSpec, n_team: int, n_opp: int) -> list[Feature]:
    """Layout of the observation of a robot with ``n_team - 1`` teammates and ``n_opp`` opponents.

    Teammate slots follow robot indices with the observer left out; opponents by index.
    """
    xl, yl = field.x_limit, field.y_limit
    reach = math.hypot(2 * xl, 2 * yl)
    feats = _robot_block("self_", field, "own", True)
    feats += [
        Feature("ball_x", "team", "m", -xl, xl, "ball position x"),
        Feature("ball_y", "team", "m", -yl, yl, "ball position y"),
        Feature("ball_z", "world", "m", 0, BALL_HEIGHT_BOUND, "ball centre height"),
        Feature("ball_vx", "team", "m/s", -BALL_SPEED_BOUND, BALL_SPEED_BOUND, "ball velocity x"),
        Feature("ball_vy", "team", "m/s", -BALL_SPEED_BOUND, BALL_SPEED_BOUND, "ball velocity y"),
        Feature("ball_vz", "world", "m/s", -BALL_SPEED_BOUND, BALL_SPEED_BOUND, "ball velocity z"),
        Feature("ball_fwd", "robot", "m", -reach, reach, "ball ahead of the robot (robot frame x)"),
        Feature("ball_left", "robot", "m", -reach, reach, "ball to the robot's left (robot frame y)"),
        Feature("ball_dist", "-", "m", 0, reach, "planar distance robot centre to ball centre"),
        Feature("ball_in_zone", "-", "0/1", 0, 1, "ball is in the robot's kicker/dribbler zone"),
    ]
    for k in range(n_team - 1):
        feats += _robot_block(f"mate{k}_", field, f"teammate slot {k}", False)
    for k in range(n_opp):
        feats += _robot_block(f"opp{k}_", field, f"opponent {k}", False)
    feats += [Feature(f"phase_{p}", "-", "0/1", 0, 1, f"game phase is {p}") for p in PHASES]
    feats += [
        Feature("restart_ours", "-", "-1/0/1", -1, 1, "set piece for us (+1), them (-1), none/dropped (0)"),
        Feature("setpiece_time_left", "-", "s", 0, rules.setpiece_time, "time the taking team has left"),
        Feature("last_touch_ours", "-", "-1/0/1", -1, 1, "last touch by us (+1), them (-1), nobody (0)"),
        Feature("goals_for", "-", "goals", 0, SCORE_BOUND, "goals scored by our team"),
        Feature("goals_against", "-", "goals", 0, SCORE_BOUND, "goals conceded by our team"),
        Feature("time_left", "-", "s", 0, rules.duration, "match time left"),
    ]
    return feats


def state_features(field: FieldSpec, rules: RulesSpec, n_blue: int, n_yellow: int) -> list[Feature]:
    """Layout of the global state (world frame; blue attacks +x)."""
    xl, yl = field.x_limit, field.y_limit
    feats: list[Feature] = []
    for team, n in (("blue", n_blue), ("yellow", n_yellow)):
        for i in range(n):
            p = f"{team}_{i}_"
            feats += [
                Feature(p + "x", "world", "m", -xl, xl, "position x"),
                Feature(p + "y", "world", "m", -yl, yl, "position y"),
                Feature(p + "cos_yaw", "world", "-", -1, 1, "cosine of heading"),
                Feature(p + "sin_yaw", "world", "-", -1, 1, "sine of heading"),
                Feature(p + "vx", "world", "m/s", -ROBOT_SPEED_BOUND, ROBOT_SPEED_BOUND, "velocity x"),
                Feature(p + "vy", "world", "m/s", -ROBOT_SPEED_BOUND, ROBOT_SPEED_BOUND, "velocity y"),
                Feature(p + "omega", "world", "rad/s", -ROBOT_TURN_BOUND, ROBOT_TURN_BOUND, "angular velocity"),
                Feature(p + "holding", "-", "0/1", 0, 1, "holds the ball"),
            ]
    feats += [
        Feature("ball_x", "world", "m", -xl, xl, "ball x"),
        Feature("ball_y", "world", "m", -yl, yl, "ball y"),
        Feature("ball_z", "world", "m", 0, BALL_HEIGHT_BOUND, "ball height"),
        Feature("ball_vx", "world", "m/s", -BALL_SPEED_BOUND, BALL_SPEED_BOUND, "ball velocity x"),
        Feature("ball_vy", "world", "m/s", -BALL_SPEED_BOUND, BALL_SPEED_BOUND, "ball velocity y"),
        Feature("ball_vz", "world", "m/s", -BALL_SPEED_BOUND, BALL_SPEED_BOUND, "ball velocity z"),
    ]
    feats += [Feature(f"phase_{p}", "-", "0/1", 0, 1, f"game phase is {p}") for p in PHASES]
    feats += [
        Feature("restart_blue", "-", "0/1", 0, 1, "set piece for blue"),
        Feature("restart_yellow", "-", "0/1", 0, 1, "set piece for yellow"),
        Feature("setpiece_time_left", "-", "s", 0, rules.setpiece_time, "time the taking team has left"),
        Feature("last_touch_blue", "-", "0/1", 0, 1, "blue touched the ball last"),
        Feature("last_touch_yellow", "-", "0/1", 0, 1, "yellow touched the ball last"),
        Feature("goals_blue", "-", "goals", 0, SCORE_BOUND, "blue's score"),
        Feature("goals_yellow", "-", "goals", 0, SCORE_BOUND, "yellow's score"),
        Feature("time_left", "-", "s", 0, rules.duration, "match time left"),
    ]
    return feats


def bounds(features: list[Feature]) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) float32 arrays of a layout."""
    low = np.array([f.low for f in features], dtype=np.float32)
    high = np.array([f.high for f in features], dtype=np.float32)
    return low, high


class ObservationBuilder:
    """Builds team observations and the state from `Physics` + `Referee` (batched)."""

    def __init__(self, physics: Physics, referee: Referee, field: FieldSpec, robot: RobotSpec,
                 rules: RulesSpec) -> None:
        self.phys, self.ref, self.robot, self.rules = physics, referee, robot, rules
        nb, ny = physics.n_blue, physics.n_yellow
        self.sizes = (nb, ny)
        self.members = (np.arange(nb), np.arange(nb, nb + ny))
        self.features = (observation_features(field, rules, nb, ny), observation_features(field, rules, ny, nb))
        self.dims = tuple(len(f) for f in self.features)
        self.lows, self.highs = zip(*(bounds(f) for f in self.features))
        self.state_layout = state_features(field, rules, nb, ny)
        self.state_low, self.state_high = bounds(self.state_layout)
        # Teammate slots: for each robot of a team, the other members in index order.
        self.mates = tuple(
            np.array([[m for m in mem if m != i] for i in mem]).reshape(len(mem), len(mem) - 1) for mem in self.members
        )
        self._frame_sign = (np.array([1, 1, 1, 1, 1, 1, 1, 1, 1.0]), np.array([-1, -1, -1, -1, -1, -1, 1, 1, 1.0]))
        self._ball_sign = (np.array([1, 1, 1, 1, 1, 1.0]), np.array([-1, -1, 1, -1, -1, 1.0]))
        self._cache: dict[str, np.ndarray] = {}
        self._slices = (slice(0, nb), slice(nb, nb + ny))
        self._tan_grab = math.tan(robot.grab_angle)
        self._eye = np.eye(len(PHASES))
        self._live = np.array([p not in (PLAY, DROPPED_BALL) for p in range(len(PHASES))], dtype=float)
        # Indexed by a team number -1, 0, 1 (index -1 is the last entry): 0, +1 own, -1 other.
        self._team_sign = (np.array([1.0, -1.0, 0.0]), np.array([-1.0, 1.0, 0.0]))
        self._score_order = ([0, 1], [1, 0])

    def invalidate(self) -> None:
        """Forget the per-step shared quantities (call after the state changed)."""
        self._cache = {}

    def _shared(self) -> dict[str, np.ndarray]:
        """Quantities both teams' observations and the state use, computed once per step."""
        if self._cache:
            return self._cache
        phys, ref = self.phys, self.ref
        pose, vel = phys.robot_pose(), phys.robot_vel()
        yaw = pose[..., 2]
        c, s = np.cos(yaw), np.sin(yaw)
        robots = np.concatenate((pose[..., :2], c[..., None], s[..., None], vel[..., :2],
                                 phys.holding[..., None], vel[..., 2:3], (phys.kick_timer <= 0)[..., None]), axis=-1)
        bp = phys.ball_pos()
        ball = np.concatenate((bp, phys.ball_vel()), axis=1)
        rx = bp[:, None, 0] - pose[..., 0]
        ry = bp[:, None, 1] - pose[..., 1]
        fwd = c * rx + s * ry
        side = c * ry - s * rx
        dist = np.hypot(rx, ry)
        r = self.robot
        zone = dist <= r.grab_distance
        if np.count_nonzero(zone):
            zone &= (fwd > 0) & (np.abs(side) <= fwd * self._tan_grab) & (bp[:, None, 2] <= r.grab_height)
        live = self._live[ref.phase]
        self._cache = {
            "robots": robots, "ball": ball, "rel": np.stack((fwd, side, dist, zone), axis=-1), "dist": dist,
            "phase": self._eye[ref.phase], "live": live,
            "setpiece_left": live * np.maximum(self.rules.setpiece_time - ref.restart_clock, 0.0),
            "last_team": ref.last_touch_team,
            "time_left": np.maximum(self.rules.duration - ref.clock, 0.0),
        }
        return self._cache

    def distances(self) -> np.ndarray:
        """(B, N) planar robot-centre to ball-centre distances, m."""
        return self._shared()["dist"]

    def team(self, t: int) -> np.ndarray:
        """(B, n_t, D_t) float32 observations of team ``t`` (0 blue, 1 yellow)."""
        sh = self._shared()
        ref = self.ref
        own, other = self._slices[t], self._slices[1 - t]
        n, m = self.sizes[t], self.sizes[1 - t]
        B = ref.phase.shape[0]
        out = np.empty((B, n, self.dims[t]), dtype=np.float32)
        F = sh["robots"] * self._frame_sign[t]
        out[..., 0:9] = F[:, own]
        out[..., 9:15] = (sh["ball"] * self._ball_sign[t])[:, None, :]
        out[..., 15:19] = sh["rel"][:, own]
        k = 19
        if n > 1:
            out[..., k:k + 7 * (n - 1)] = F[:, self.mates[t], :7].reshape(B, n, 7 * (n - 1))
            k += 7 * (n - 1)
        out[..., k:k + 7 * m] = F[:, other, :7].reshape(B, 1, 7 * m)
        k += 7 * m
        out[..., k:k + len(PHASES)] = sh["phase"][:, None, :]
        k += len(PHASES)
        sign = self._team_sign[t]  # lookup: team index (-1, 0, 1) -> 0, +1 own, -1 other
        out[..., k] = (sh["live"] * sign[ref.restart_team])[:, None]
        out[..., k + 1] = sh["setpiece_left"][:, None]
        out[..., k + 2] = sign[sh["last_team"]][:, None]
        out[..., k + 3:k + 5] = ref.score[:, None, self._score_order[t]]
        out[..., k + 5] = sh["time_left"][:, None]
        np.minimum(out, self.highs[t], out=out)
        np.maximum(out, self.lows[t], out=out)
        return out

    def state(self) -> np.ndarray:
        """(B, state_dim) float32 global state in the world frame."""
        sh = self._shared()
        ref = self.ref
        r = sh["robots"]
        B, N = r.shape[:2]
        per_robot = np.concatenate([r[..., 0:6], r[..., 7:8], r[..., 6:7]], axis=-1).reshape(B, N * 8)
        rt, lt = ref.restart_team, sh["last_team"]
        live = sh["live"] > 0
        game = np.stack([live & (rt == 0), live & (rt == 1), sh["setpiece_left"], lt == 0, lt == 1,
                         ref.score[:, 0], ref.score[:, 1], sh["time_left"]], axis=-1)
        out = np.concatenate([per_robot, sh["ball"], sh["phase"], game], axis=-1).astype(np.float32)
        np.clip(out, self.state_low, self.state_high, out=out)
        return out
