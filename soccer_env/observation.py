"""Per-robot observation vectors (team attacking frame) and the global state (world frame).

The **team frame** is the world frame for blue and the world frame turned by pi about
the centre spot for yellow (x -> -x, y -> -y, yaw -> yaw + pi), so both teams attack +x
and one policy plays either side. The **robot frame** has x along the robot's heading
(its kicker) and y to its left. Units: m, m/s, rad/s, s.

`observation_features` / `state_features` are the single source of the layouts: the
docs/api.md table is generated from them, the spaces' bounds come from them, and tests check
the vectors against them. Values are clipped to the bounds (documented per feature).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from soccer_env import kernels
from soccer_env.config import RobotSpec, RulesSpec
from soccer_env.field import FieldSpec
from soccer_env.physics import BallGeometry, Physics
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


# Layout of the per-field source vector every observation and the state are gathered from.
# x, y, yaw, vx, vy, omega first: one copy each from qpos and qvel.
_ROBOT_SRC = ("x", "y", "yaw", "vx", "vy", "omega", "cos_yaw", "sin_yaw", "holding", "kick_ready")
_ROBOT_FLIP = (True, True, False, True, True, False, True, True, False, False)  # sign flips in yellow's frame
_BALL_SRC = ("x", "y", "z", "vx", "vy", "vz")
_BALL_FLIP = (True, True, False, True, True, False)
_REL_SRC = ("fwd", "left", "dist", "in_zone")
_GAME_SRC = ("restart_ours_blue", "restart_blue", "restart_yellow", "setpiece_time_left", "last_touch_ours_blue",
             "last_touch_blue", "last_touch_yellow", "goals_blue", "goals_yellow", "time_left")


class ObservationBuilder:
    """Builds team observations and the state from `Physics` + `Referee` (batched).

    Once per step a *source* vector per field is assembled in the world frame (robots,
    ball, ball relative to each robot, phase, game values) and clipped; every
    observation entry is then ``sign * source[index]`` (yellow's frame flips the sign of
    positions, velocities and headings), so a team's whole (B, n, D) observation is one
    gather. The index tables are built from the same feature names as
    `observation_features`, and checked against its bounds at construction.
    """

    def __init__(self, physics: Physics, referee: Referee, field: FieldSpec, robot: RobotSpec,
                 rules: RulesSpec) -> None:
        self.phys, self.ref, self.robot, self.rules = physics, referee, robot, rules
        nb, ny = physics.n_blue, physics.n_yellow
        N = nb + ny
        self.sizes = (nb, ny)
        self.members = (np.arange(nb), np.arange(nb, N))
        self.features = (observation_features(field, rules, nb, ny), observation_features(field, rules, ny, nb))
        self.dims = tuple(len(f) for f in self.features)
        self.lows, self.highs = zip(*(bounds(f) for f in self.features))
        self.state_layout = state_features(field, rules, nb, ny)
        self.state_low, self.state_high = bounds(self.state_layout)
        self.mates = tuple(np.array([[m for m in mem if m != i] for i in mem]).reshape(len(mem), len(mem) - 1)
                           for mem in self.members)
        self.slices = (slice(0, nb), slice(nb, N))
        self._eye = np.eye(len(PHASES))
        self._live = np.array([p not in (PLAY, DROPPED_BALL) for p in range(len(PHASES))], dtype=float)
        # Source offsets.
        self._o_ball = N * len(_ROBOT_SRC)
        self._o_rel = self._o_ball + len(_BALL_SRC)
        self._o_phase = self._o_rel + N * len(_REL_SRC)
        self._o_game = self._o_phase + len(PHASES)
        self.source_dim = self._o_game + len(_GAME_SRC)
        self._index, self._sign = zip(*(self._gather_table(t) for t in (0, 1)))
        self._state_index = self._state_table()
        self._src_low, self._src_high = self._source_bounds(field, rules)
        for t in (0, 1):  # the gather must reproduce the documented bounds
            ix, sg = self._index[t], self._sign[t]
            lo = np.minimum(self._src_low[ix] * sg, self._src_high[ix] * sg)
            if not np.allclose(lo, self.lows[t][None, :]):
                raise AssertionError("observation gather table disagrees with observation_features")
        self._cache: dict[str, np.ndarray] = {}
        B = physics.num_fields
        self._src = np.zeros((B, self.source_dim))
        self._game_version = -1
        self._senses: list = [None, None]  # per team: its `soccer_env.partial.TeamSenses` (`attach`)
        self._make_views()

    def _make_views(self) -> None:
        """Views of the source buffer, one per block (also after unpickling, which would
        turn views into separate arrays)."""
        src = self._src
        B, N = src.shape[0], sum(self.sizes)
        self._views = (
            src[:, : self._o_ball].reshape(B, N, len(_ROBOT_SRC)),
            src[:, self._o_ball:self._o_rel],
            src[:, self._o_rel:self._o_phase].reshape(B, N, len(_REL_SRC)),
            src[:, self._o_phase:self._o_game],
            src[:, self._o_game:],
        )
        if not all(np.shares_memory(v, src) for v in self._views):
            raise RuntimeError("source views must share the buffer")

    def __getstate__(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k != "_views"}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._make_views()

    # ------------------------------------------------------------------ tables
    def _robot(self, g: int, name: str) -> int:
        return g * len(_ROBOT_SRC) + _ROBOT_SRC.index(name)

    def _add_robot(self, idx: list[int], sgn: list[float], r: int, names: tuple[str, ...], flip: float) -> None:
        for name in names:
            idx.append(self._robot(r, name))
            sgn.append(flip if _ROBOT_FLIP[_ROBOT_SRC.index(name)] else 1.0)

    def _gather_table(self, t: int) -> tuple[np.ndarray, np.ndarray]:
        """(n, D) source indices and signs of team ``t``'s observations."""
        flip = -1.0 if t == 1 else 1.0
        rows_i, rows_s = [], []
        for k, g in enumerate(self.members[t]):
            idx: list[int] = []
            sgn: list[float] = []
            self._add_robot(idx, sgn, g, ("x", "y", "cos_yaw", "sin_yaw", "vx", "vy", "holding", "omega",
                                          "kick_ready"), flip)
            for j in range(len(_BALL_SRC)):
                idx.append(self._o_ball + j)
                sgn.append(flip if _BALL_FLIP[j] else 1.0)
            for j in range(len(_REL_SRC)):
                idx.append(self._o_rel + g * len(_REL_SRC) + j)
                sgn.append(1.0)
            for r in list(self.mates[t][k]) + list(self.members[1 - t]):
                self._add_robot(idx, sgn, r, ("x", "y", "cos_yaw", "sin_yaw", "vx", "vy", "holding"), flip)
            for j in range(len(PHASES)):
                idx.append(self._o_phase + j)
                sgn.append(1.0)
            game = self._o_game
            own, other = ("goals_blue", "goals_yellow") if t == 0 else ("goals_yellow", "goals_blue")
            for name, sign in (("restart_ours_blue", flip), ("setpiece_time_left", 1.0),
                               ("last_touch_ours_blue", flip), (own, 1.0), (other, 1.0), ("time_left", 1.0)):
                idx.append(game + _GAME_SRC.index(name))
                sgn.append(sign)
            rows_i.append(idx)
            rows_s.append(sgn)
        return np.array(rows_i), np.array(rows_s)

    def _state_table(self) -> np.ndarray:
        idx: list[int] = []
        for g in range(sum(self.sizes)):
            idx += [self._robot(g, n) for n in ("x", "y", "cos_yaw", "sin_yaw", "vx", "vy", "omega", "holding")]
        idx += [self._o_ball + j for j in range(len(_BALL_SRC))]
        idx += [self._o_phase + j for j in range(len(PHASES))]
        idx += [self._o_game + _GAME_SRC.index(n) for n in ("restart_blue", "restart_yellow", "setpiece_time_left",
                                                            "last_touch_blue", "last_touch_yellow", "goals_blue",
                                                            "goals_yellow", "time_left")]
        return np.array(idx)

    def _source_bounds(self, field: FieldSpec, rules: RulesSpec) -> tuple[np.ndarray, np.ndarray]:
        xl, yl = field.x_limit, field.y_limit
        reach = math.hypot(2 * xl, 2 * yl)
        v, w = ROBOT_SPEED_BOUND, ROBOT_TURN_BOUND
        rb = [(-xl, xl), (-yl, yl), (-np.inf, np.inf), (-v, v), (-v, v), (-w, w), (-1, 1), (-1, 1), (0, 1), (0, 1)]
        bb = [(-xl, xl), (-yl, yl), (0, BALL_HEIGHT_BOUND)] + [(-BALL_SPEED_BOUND, BALL_SPEED_BOUND)] * 3
        relb = [(-reach, reach), (-reach, reach), (0, reach), (0, 1)]
        gb = [(-1, 1), (0, 1), (0, 1), (0, rules.setpiece_time), (-1, 1), (0, 1), (0, 1), (0, SCORE_BOUND),
              (0, SCORE_BOUND), (0, rules.duration)]
        b = rb * sum(self.sizes) + bb + relb * sum(self.sizes) + [(0, 1)] * len(PHASES) + gb
        arr = np.array(b, dtype=float)
        return arr[:, 0], arr[:, 1]

    # ------------------------------------------------------------------ per step
    def invalidate(self) -> None:
        """Forget the per-step source (call after the state changed)."""
        self._cache = {}

    def _shared(self) -> dict[str, np.ndarray]:
        """The clipped source vector (B, S) and the robot-ball distances, once per step.

        Written into views of one preallocated buffer (no concatenation): the buffer is
        reused every step, which is safe because observations are gathered copies.
        """
        if self._cache:
            return self._cache
        phys, ref = self.phys, self.ref
        R, ball, rel, phase, game = self._views
        geo = phys.update_geometry()
        kernels.fill_source(phys.robot_pose(), phys.robot_vel(), phys.holding, phys.kick_timer, phys.ball_pos(),
                            phys.ball_vel(), phys.cos_yaw, phys.sin_yaw, geo.fwd, geo.side, geo.dist, geo.in_zone,
                            R, ball, rel)
        live = self._live[ref.phase]
        if ref.version != self._game_version:  # phase, restart team, last touch or score changed
            self._game_version = ref.version
            phase[:] = self._eye[ref.phase]
            rt, lt = ref.restart_team, ref.last_touch_team
            np.multiply(live, rt == 0, out=game[:, 1])
            np.multiply(live, rt == 1, out=game[:, 2])
            np.subtract(game[:, 1], game[:, 2], out=game[:, 0])
            np.equal(lt, 0, out=game[:, 5], casting="unsafe")
            np.equal(lt, 1, out=game[:, 6], casting="unsafe")
            np.subtract(game[:, 5], game[:, 6], out=game[:, 4])
            game[:, 7:9] = ref.score
        game[:, 3] = live * np.maximum(self.rules.setpiece_time - ref.restart_clock, 0.0)
        game[:, 9] = np.maximum(self.rules.duration - ref.clock, 0.0)
        src = self._src
        kernels.clip_rows(src, self._src_low, self._src_high)
        self._cache = {"src": src, "dist": geo.dist}
        return self._cache

    def geometry(self) -> BallGeometry:
        """The ball relative to every robot at the current state (for `Physics.control`)."""
        self._shared()
        return self.phys.geometry

    def distances(self) -> np.ndarray:
        """(B, N) planar robot-centre to ball-centre distances, m."""
        return self._shared()["dist"]

    def attach(self, t: int, senses, added: list[Feature]) -> None:
        """Observe team ``t`` through ``senses`` (a `soccer_env.partial.TeamSenses`): `team`
        returns its perceived observations and the layout gains the ``added`` columns."""
        feats, dims, lows, highs = map(list, (self.features, self.dims, self.lows, self.highs))
        feats[t] = feats[t] + added
        dims[t] = len(feats[t])
        lows[t], highs[t] = bounds(feats[t])
        self.features, self.dims, self.lows, self.highs = map(tuple, (feats, dims, lows, highs))
        self._senses[t] = senses

    def team(self, t: int) -> np.ndarray:
        """(B, n_t, D_t) float32 observations of team ``t`` (0 blue, 1 yellow); through the
        team's senses when the sensing or radio section is on (`attach`)."""
        senses = self._senses[t]
        if senses is not None:
            return senses.observe(self.true_team(t))
        return self.true_team(t)

    def true_team(self, t: int) -> np.ndarray:
        """(B, n_t, D_t) float32 full-information observations of team ``t`` (the env's own columns)."""
        src = self._shared()["src"]
        out = np.empty((src.shape[0],) + self._index[t].shape, dtype=np.float32)
        np.multiply(src[:, self._index[t]], self._sign[t], out=out, casting="same_kind")
        return out

    def state(self) -> np.ndarray:
        """(B, state_dim) float32 global state in the world frame."""
        return self._shared()["src"][:, self._state_index].astype(np.float32)
