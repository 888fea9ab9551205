"""What the opponent styles `keeper` and `zonal` share (docs/styles.md): beliefs, the team
picture their coordination reads, the goalkeeper, ball play, set pieces and the rule filters.

Everything is in the team's attacking frame (x towards the goal attacked, our goal at
x = -half_length), metres, seconds, radians; arrays have a leading field dimension B and
are computed for all fields at once (loops only over the <= 5 robots).

**Beliefs.** Without the env's sensing section every robot perceives everything exactly,
and the styles read the view's state directly. Under sensing each robot believes its own
sighting of the ball while it is fresher than what its teammates report over the team's
radio (``view.radio``: each robot broadcasts only its own sighting and its age, so beliefs
cannot echo), teammates where it sees them and their radio pose otherwise, opponents where
it saw them in the last `OPP_MEMORY` s.

**The team picture.** The coordination of a style (who goes for the ball, who holds which
spot) is a function of a picture: the ball, the teammates and the opponents. Without
sensing every robot's picture is the same, so it is computed once per field (F = B rows);
under sensing each robot computes it from its own belief (F = B * n rows, one per field and
observer) and acts on its own row, so robots may disagree as real robots do.

**Per cycle** (`StyleTeam.act`): beliefs and picture; the set-piece memory (taker,
receiver, the taker barred from a second touch); the style's roles (`StyleTeam.assign`,
per picture row); each robot's command for its role; the rule filters last (our half until
a kickoff is in play, the goal and penalty areas, their set piece's circle).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.kernels import keep_out_boxes, keep_out_circles
from agents.cambada.passing import kick_power
from agents.cambada.setplays import respect_their_circle
from agents.styles import kernels as K
from soccer_env.config import RobotSpec
from soccer_env.referee import CORNER, DROPPED_BALL, GOAL_KICK, KICKOFF, PLAY
from soccer_env.teams import TeamView

ACT_DIM = 6
KEEPER, CHASER, SWEEPER, SUPPORT, SHAPE, TAKER, RECEIVER, BLOCK, VOLLEY = range(9)
ROLE_NAMES = ("keeper", "chaser", "sweeper", "support", "shape", "taker", "receiver", "block", "volley")
"""Role indices (`StyleTeam.role`): the goalkeeper; the robot going for the ball; the
keeper style's sweeper and supporters; the zonal style's robots holding shape; our set
piece's taker and receiver; the robot standing off the ball at their set piece; the
receiver of a volley set play once the pass is under way (`StyleTeam.volley_spot`)."""
PLACES = np.isin(np.arange(9), [SWEEPER, SUPPORT, SHAPE, RECEIVER, BLOCK])
"""Roles that place themselves at their target (`StyleTeam.plan`), by role index."""
VOLLEY_TIME = 2.5
"""Longest a volley set play's receiver waits for the pass once the ball is in play, s."""

BALL_DECEL = 0.5
"""Rolling deceleration of the ball assumed in predictions, m/s^2 (`BallSpec`: about 0.5)."""
SAMPLES = np.array([0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.3, 1.6, 2.0, 2.5, 3.0, 4.0])
"""Times at which a robot's interception of the rolling ball is checked, s."""
CIRCLE = 3.5
"""Radius of the circle round the ball kept at their set pieces, m (the rule: 3 m)."""
KICKOFF_LINE = -0.3
"""Until a kickoff is in play no robot heads past this x, m (the taker: `TAKER_LINE`)."""
TAKER_LINE = -0.12
"""Our kickoff taker keeps its centre at x <= this until the ball is in play, m."""
HOLD_STILL = 0.3
"""While a teammate holds the ball the robots placing themselves move at most at this
fraction of the top speed (a pass needs a still receiver)."""
KICK_AWAY = 0.4
"""Dribbler off this long after a kick (the ball is still in the kick zone next cycle), s."""
OFF_BALL = 1.0
"""At our set piece every robot but the taker, and in play the taker until another robot
touched the ball, keep this far from it, m."""
AREA_MARGIN = 0.3
"""Robots keep their centres this far outside the areas they may not be in, m."""
AREA_STAY = 8.0
"""A robot leaves a penalty area after this long in it, s (the rule: 10 s)."""
RELEASE_HOLDING = 0.9
"""A holder this close to the dribble limit lets the ball go whatever it planned, m."""
RELEASE_CONTACT = 1.6
"""A robot in contact with the ball without holding it (pushed along with it by an
opponent) lets it go this far before the dribble limit, m: being pushed, it cannot stop."""
DRIBBLE_MARGIN = 0.7
"""A holder lets the ball go this far (plus its braking distance) before the dribble limit, m."""
OPP_MEMORY = 2.0
"""Under sensing an opponent seen within this long is an obstacle and a threat, s."""
BALL_LOST = 3.0
"""Under sensing a ball nobody saw for this long is lost: robots turn to look for it, s."""
MSG = 8
"""Radio payload: own ball sighting (x, y, vx, vy, age) and own pose (x, y, yaw)."""
SHOT_YS = np.array([-0.7, -0.35, 0.0, 0.35, 0.7])
"""Shot targets across the goal mouth, fractions of half the goal width."""
SHOT, PASS, CLEAR, DRIBBLE = range(4)
"""What a robot means to do with the ball (`BallPlan.kind`)."""


def roll_power(distance: np.ndarray | float, robot: RobotSpec) -> np.ndarray:
    """Flat-kick power that makes the ball stop after ``distance`` m (rolling at `BALL_DECEL`)."""
    v0 = np.sqrt(2 * BALL_DECEL * np.asarray(distance, float))
    return np.clip((v0 - robot.min_kick_speed) / (robot.flat_kick_speed - robot.min_kick_speed), 0.02, 1.0)


def norm(v: np.ndarray) -> np.ndarray:
    """Length of planar vectors (..., 2)."""
    return np.hypot(v[..., 0], v[..., 1])


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(norm(v), 1e-9)[..., None]


def roll(p: np.ndarray, v: np.ndarray, t: np.ndarray | float, decel: float = BALL_DECEL) -> np.ndarray:
    """Where a ball at ``p`` (..., 2) rolling at ``v`` (..., 2) m/s is after ``t`` s (broadcast
    with p's leading shape), decelerating at ``decel`` until it stops."""
    speed = norm(v)
    tt = np.minimum(t, speed / decel)
    s = speed * tt - 0.5 * decel * tt * tt
    return p + unit(v) * s[..., None]


def segment_clearance(a: np.ndarray, b: np.ndarray, pts: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """Smallest distance from the points ``pts`` (..., K, 2) (those with ``ok`` (..., K)) to the
    segments a -> b (..., 2), m; the points behind ``a`` count only within 0.5 m of it
    (inf: no point). Compiled (`kernels.clearance_rows`), equal to `segment_clearance_numpy`."""
    lead = np.broadcast_shapes(a.shape[:-1], b.shape[:-1], pts.shape[:-2], ok.shape[:-1])
    Kp = pts.shape[-2]
    R = int(np.prod(lead))
    out = np.empty(R)
    K.clearance_rows(K.rows(a, lead + (2,)).reshape(R, 2), K.rows(b, lead + (2,)).reshape(R, 2),
                     K.rows(pts, lead + (Kp, 2)).reshape(R, Kp, 2), K.rows(ok, lead + (Kp,), np.bool_).reshape(R, Kp),
                     out)
    return out.reshape(lead)


def segment_clearance_numpy(a: np.ndarray, b: np.ndarray, pts: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """The numpy reference of `segment_clearance`."""
    ab = b - a
    L = np.maximum(norm(ab), 1e-9)
    u = ab / L[..., None]
    rel = pts - a[..., None, :]
    t = (rel * u[..., None, :]).sum(-1)
    tc = np.clip(t, 0.0, L[..., None])
    d = norm(rel - u[..., None, :] * tc[..., None])
    return np.where(ok & (t > -0.5), d, np.inf).min(-1)


def point_to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from ``p`` to the segment a -> b (all (..., 2)), m."""
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
    return norm(a + ab * t[..., None] - p)


def drive(pos: np.ndarray, yaw: np.ndarray, target: np.ndarray, face: np.ndarray, robot: RobotSpec,
          max_speed: float | np.ndarray = 1.0, brake: float | np.ndarray = 4.0) -> np.ndarray:
    """(..., 3) normalised robot-frame command straight to ``target`` (..., 2), slowing as
    sqrt(2 brake d) near it (m/s^2), turning to ``face`` (...) rad without overshoot.
    Compiled (`kernels.drive_rows`), equal to `drive_numpy`."""
    lead = yaw.shape
    R = int(np.prod(lead))
    out = np.empty((R, 3))
    K.drive_rows(K.rows(pos, lead + (2,)).reshape(R, 2), K.rows(yaw, lead).reshape(R),
                 K.rows(target, lead + (2,)).reshape(R, 2), K.rows(face, lead).reshape(R),
                 K.rows(max_speed, lead).reshape(R), K.rows(brake, lead).reshape(R),
                 float(robot.max_speed), float(robot.max_turn_rate), float(robot.max_turn_accel), out)
    return out.reshape(lead + (3,))


def drive_numpy(pos: np.ndarray, yaw: np.ndarray, target: np.ndarray, face: np.ndarray, robot: RobotSpec,
                max_speed: float | np.ndarray = 1.0, brake: float | np.ndarray = 4.0) -> np.ndarray:
    """The numpy reference of `drive`."""
    to = target - pos
    d = norm(to)
    speed = np.minimum(np.asarray(max_speed) * robot.max_speed, np.sqrt(2 * np.asarray(brake) * d)) / robot.max_speed
    v = to / np.maximum(d, 1e-9)[..., None] * speed[..., None]
    c, s = np.cos(yaw), np.sin(yaw)
    out = np.empty(np.broadcast_shapes(yaw.shape, d.shape) + (3,))
    out[..., 0] = c * v[..., 0] + s * v[..., 1]
    out[..., 1] = -s * v[..., 0] + c * v[..., 1]
    err = bh.wrap(face - yaw)
    rate = np.minimum(np.minimum(6.0 * np.abs(err), 0.8 * np.sqrt(2 * robot.max_turn_accel * np.abs(err))),
                      robot.max_turn_rate)
    out[..., 2] = np.sign(err) * rate / robot.max_turn_rate
    return out


def out_of_box(p: np.ndarray, lo: np.ndarray, hi: np.ndarray, side_x: float) -> np.ndarray:
    """Points ``p`` (..., 2) inside the box [lo, hi] moved out of it: through its front side
    (x = hi or lo, whichever faces the field centre, ``side_x`` = its sign) or its nearer
    long side, whichever is nearer."""
    inside = (p[..., 0] > lo[0]) & (p[..., 0] < hi[0]) & (p[..., 1] > lo[1]) & (p[..., 1] < hi[1])
    front = hi[0] if side_x > 0 else lo[0]
    dx = np.abs(p[..., 0] - front)
    y_side = np.where(p[..., 1] > 0, hi[1], lo[1])
    dy = np.abs(p[..., 1] - y_side)
    moved = p.copy()
    moved[..., 0] = np.where(dx <= dy, front, p[..., 0])
    moved[..., 1] = np.where(dx <= dy, p[..., 1], y_side)
    return np.where(inside[..., None], moved, p)


@dataclasses.dataclass
class Picture:
    """What the coordination reads, F rows (module doc); n own robots, m opponents."""

    ball: np.ndarray        # (F, 2)
    ball_vel: np.ndarray    # (F, 2)
    ball_known: np.ndarray  # (F,) bool
    mates: np.ndarray       # (F, n, 2) own robots (the observer at its own exact pose)
    opps: np.ndarray        # (F, m, 2)
    opp_ok: np.ndarray      # (F, m) bool
    holding: np.ndarray     # (F, n) bool
    phase: np.ndarray       # (F,) int
    own_sp: np.ndarray      # (F,) bool: our set piece (not play, not a dropped ball)
    opp_sp: np.ndarray      # (F,) bool: their set piece
    last_touch: np.ndarray  # (F,) int
    observer: np.ndarray | None  # (F,) which robot's picture (None: the team's, one row per field)

    @property
    def F(self) -> int:
        return len(self.phase)


@dataclasses.dataclass
class Belief:
    """Each robot's belief, (B, n, ...) (module doc)."""

    ball: np.ndarray       # (B, n, 2)
    ball_vel: np.ndarray   # (B, n, 2)
    ball_age: np.ndarray   # (B, n) s
    mates: np.ndarray      # (B, n, n, 2)
    opps: np.ndarray       # (B, n, m, 2)
    opp_ok: np.ndarray     # (B, n, m) bool


class StyleTeam:
    """The skeleton both styles share (module doc); a style implements `assign` and
    `pass_choice` (and may change `keeper_clear_target`).

    Args (all styles):
        shot_range: a robot shoots from at most this far from the goal centre, m.
        pass_range: (shortest, longest) pass, m.
        lane: least clearance of a pass or shot lane from any opponent, m (grows by 5 % of
            the pass length).
        keeper_depth, keeper_width: the keeper's arc before the goal centre: an ellipse of
            these semi-axes along x and y, m.
        keeper_out: the keeper clears a ball slower than this in its penalty area, m/s,
            when it is nearer to the ball than any opponent by ``keeper_margin`` m.
        keeper_margin: see ``keeper_out``, m.
        hysteresis: credit of last cycle's ball robot in the choice of the next, s.
        robot: the robots' `RobotSpec`.
        radio_channel: the team radio channel's name (under the sensing section).
    """

    name = "style"

    def __init__(self, shot_range: float = 7.5, pass_range: tuple[float, float] = (1.5, 10.0), lane: float = 0.6,
                 keeper_depth: float = 0.45, keeper_width: float = 0.8, keeper_out: float = 1.2,
                 keeper_margin: float = 1.0, hysteresis: float = 0.4, robot: RobotSpec | None = None,
                 radio_channel: str | None = None) -> None:
        self.shot_range, self.pass_range, self.lane = float(shot_range), tuple(pass_range), float(lane)
        self.keeper_depth, self.keeper_width = float(keeper_depth), float(keeper_width)
        self.keeper_out, self.keeper_margin, self.hysteresis = float(keeper_out), float(keeper_margin), float(hysteresis)
        self.robot = robot or RobotSpec()
        self.radio_channel = radio_channel or self.name

    @classmethod
    def from_spec(cls, spec: str | None = None) -> "StyleTeam":
        """The style from ``"name=value,..."`` (``make_team("keeper:shot_range=6,lane=0.7")``);
        numbers as floats, a pair as ``a/b`` (``pass_range=2/9``)."""
        if not spec:
            return cls()
        kwargs = {}
        for item in spec.split(","):
            key, eq, value = item.partition("=")
            if not eq:
                raise ValueError(f"{cls.name} options are name=value pairs, got {item!r}")
            kwargs[key.strip()] = tuple(float(v) for v in value.split("/")) if "/" in value else float(value)
        return cls(**kwargs)

    # ------------------------------------------------------------------ TeamPolicy
    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        n, m = sizes
        self.B, self.n, self.m = num_fields, n, m
        self.keeper = 0 if n >= 2 else -1
        self.field_player = np.arange(n) != self.keeper
        self.F = 0                       # picture rows, set at the first act
        self.now = 0.0
        B = num_fields
        self.pa_clock = np.zeros((B, n))          # s in a penalty area without a break
        self.commit = np.full((B, n), -1)         # the kind of ball play a holder committed to
        self.commit_to = np.full((B, n), -1)      # its pass receiver
        self.commit_aim = np.zeros((B, n, 2))     # its shot or clearance point
        self.commit_clock = np.zeros((B, n))      # s since the commitment
        self.role = np.full((B, n), SUPPORT)
        self.kick_clock = np.full((B, n), np.inf)  # s since the robot last kicked the ball
        self.prev_kick = np.zeros((B, n), bool)    # it commanded a kick last cycle
        self.last_plan = None

    def _memory(self, F: int) -> None:
        """Picture-row memory for F rows (fresh)."""
        n = self.n
        self.F = F
        self.prev_phase = np.full(F, -1)
        self.prev_ours = np.zeros(F)
        self.sp_taker = np.full(F, -1)
        self.sp_receiver = np.full(F, -1)
        self.sp_spot = np.zeros((F, 2))
        self.sp_clock = np.zeros(F)
        self.sp_volley = np.zeros(F, bool)  # our set piece is a volley set play
        self.sp_aim = np.zeros((F, 2))      # where its receiver shoots
        self.volley = np.full(F, -1)        # the volleying receiver once the ball is in play
        self.volley_clock = np.zeros(F)
        self.barred = np.full(F, -1)
        self.engager = np.full(F, -1)    # last cycle's ball robot
        self.prev_role = np.full((F, n), SUPPORT)
        self.style_memory(F)

    def style_memory(self, F: int) -> None:
        """A style's own picture-row memory (fresh)."""

    def style_reset_rows(self, rows: np.ndarray) -> None:
        """Forget a style's own memory of picture rows ``rows``."""

    def _rows(self, fields: np.ndarray) -> np.ndarray:
        """Picture rows of ``fields``."""
        if self.F == self.B:
            return fields
        return (fields[:, None] * self.n + np.arange(self.n)[None]).ravel()

    def act(self, view: TeamView) -> np.ndarray:
        B, n = view.num_fields, view.n
        self.fs, self.rules = view.field, view.rules
        F = B * n if view.sensed else B
        if self.F != F:
            self._memory(F)
        start = np.flatnonzero(view.episode_start)
        if len(start):
            rows = self._rows(start)
            self.prev_phase[rows] = -1
            self.prev_ours[rows] = 0
            self.sp_taker[rows] = self.sp_receiver[rows] = self.barred[rows] = self.engager[rows] = -1
            self.volley[rows] = -1
            self.sp_volley[rows] = False
            self.prev_role[rows] = SUPPORT
            self.style_reset_rows(rows)
            self.pa_clock[start] = 0.0
            self.commit[start] = -1
            self.kick_clock[start] = np.inf
            self.prev_kick[start] = False
        self.view = view
        self.belief = self._believe(view)
        pic = self._picture(view, self.belief)
        self._set_pieces(pic, view.dt)
        role, target = self.plan(pic)
        self.prev_role = role
        self.last_plan = (role, target)
        role, target = self._mine(role), self._mine(target)
        self.role = role
        out = self._command(view, role, target)
        self.now += view.dt
        return out

    # ------------------------------------------------------------------ beliefs and picture
    def _believe(self, view: TeamView) -> Belief:
        B, n, m = view.num_fields, view.n, view.m
        if not view.sensed:
            ball = np.broadcast_to(view.ball_pos[:, None, :2], (B, n, 2))
            bvel = np.broadcast_to(view.ball_vel[:, None, :2], (B, n, 2))
            mates = np.broadcast_to(view.pos[:, None], (B, n, n, 2))
            opps = np.broadcast_to(view.opp_pos[:, None], (B, n, m, 2))
            return Belief(ball, bvel, np.zeros((B, n)), mates, opps, np.ones((B, n, m), bool))
        seen = view.perception
        age = np.where(seen.sees_ball, 0.0, np.inf) if seen.ball_age is None else seen.ball_age
        radio = view.radio.channel(self.radio_channel, MSG)
        inbox, packet_age = radio.receive(self.now)
        heard_age = inbox[..., 4] + packet_age                  # (B, recv, send)
        heard_age = np.where(np.eye(n, dtype=bool)[None], np.inf, heard_age)
        best = np.argmin(heard_age, axis=2)                     # (B, n)
        rows, obs = np.arange(B)[:, None], np.arange(n)[None, :]
        h_age = heard_age[rows, obs, best]
        h_msg = inbox[rows, obs, best]
        use_heard = h_age < age
        ball = np.where(use_heard[..., None], roll(h_msg[..., 0:2], h_msg[..., 2:4], np.minimum(h_age, 2.0)), seen.ball)
        bvel = np.where(use_heard[..., None], h_msg[..., 2:4], seen.ball_vel)
        b_age = np.where(use_heard, h_age, age)
        # Teammates: seen recently, else their radio pose.
        mate_age = np.where(seen.sees_mate, 0.0, np.inf) if seen.mate_age is None else seen.mate_age
        radio_pose = inbox[..., 5:7]
        mates = np.where(((mate_age > 0.3) & np.isfinite(packet_age) & (packet_age < mate_age))[..., None],
                         radio_pose, seen.mates)
        eye = np.eye(n, dtype=bool)[None, :, :, None]
        mates = np.where(eye, view.pos[:, :, None, :], mates)
        opp_age = np.where(seen.sees_opp, 0.0, np.inf) if seen.opp_age is None else seen.opp_age
        opp_ok = opp_age < OPP_MEMORY
        msg = np.concatenate([seen.ball, seen.ball_vel, np.minimum(age, 1e3)[..., None], view.pos,
                              view.yaw[..., None]], -1)
        radio.send(self.now, msg)
        return Belief(ball, bvel, b_age, mates, seen.opps, opp_ok)

    def _picture(self, view: TeamView, b: Belief) -> Picture:
        B, n, m = view.num_fields, view.n, view.m
        phase, ours = view.phase, view.restart_ours
        setpiece = (phase != PLAY) & (phase != DROPPED_BALL)
        own_sp, opp_sp = setpiece & (ours > 0), setpiece & (ours < 0)
        if not view.sensed:
            return Picture(b.ball[:, 0], b.ball_vel[:, 0], np.ones(B, bool), view.pos, b.opps[:, 0], b.opp_ok[:, 0],
                           view.holding, phase, own_sp, opp_sp, view.last_touch, None)
        F = B * n

        def rep(x):
            return np.repeat(x, n, axis=0)

        return Picture(b.ball.reshape(F, 2), b.ball_vel.reshape(F, 2), b.ball_age.reshape(F) < BALL_LOST,
                       b.mates.reshape(F, n, 2), b.opps.reshape(F, m, 2), b.opp_ok.reshape(F, m), rep(view.holding),
                       rep(phase), rep(own_sp), rep(opp_sp), rep(view.last_touch), np.tile(np.arange(n), B))

    def _mine(self, x: np.ndarray) -> np.ndarray:
        """Each robot's own entry of a (F, n, ...) plan: (B, n, ...)."""
        if self.F == self.B:
            return x
        B, n = self.B, self.n
        x = x.reshape((B, n, n) + x.shape[2:])
        return x[:, np.arange(n), np.arange(n)]

    # ------------------------------------------------------------------ set-piece memory
    def _set_pieces(self, pic: Picture, dt: float) -> None:
        """Taker, receiver and spot of our set pieces; the taker barred from a second touch
        once its set piece is in play, until another robot (of either team) touches the ball."""
        went_live = (self.prev_phase != PLAY) & (self.prev_phase != DROPPED_BALL) & (self.prev_ours > 0) & (
            pic.phase == PLAY)
        restart = pic.phase != PLAY
        if went_live.any() or (self.barred >= 0).any():
            # Barred: the robot that put our set piece in play (the referee's taker: the last
            # toucher then, normally our taker).
            self.barred = np.where(went_live, pic.last_touch, self.barred)
            self.barred = np.where(restart | (pic.last_touch != self.barred), -1, self.barred)
        # The volley: from the moment the set piece goes into play until the receiver touched
        # the ball, an opponent did, the ball stopped or passed it, or `VOLLEY_TIME`.
        live_volley = went_live & self.sp_volley & (self.sp_receiver >= 0)
        if live_volley.any() or (self.volley >= 0).any():
            self.volley = np.where(live_volley, self.sp_receiver, self.volley)
            self.volley_clock = np.where(live_volley, 0.0, self.volley_clock + dt)
            v = np.maximum(self.volley, 0)
            rel = pic.mates[np.arange(pic.F), v] - pic.ball
            speed = norm(pic.ball_vel)
            passed = (rel * pic.ball_vel).sum(-1) < -0.3 * speed
            done = restart | (self.volley_clock > VOLLEY_TIME) | ((pic.last_touch != self.barred) & ~live_volley) | (
                (speed < 0.3) & ~live_volley) | passed
            self.volley = np.where(done, -1, self.volley)
        started = pic.own_sp & ((pic.phase != self.prev_phase) | (self.prev_ours <= 0))
        self.sp_clock = np.where(started, 0.0, self.sp_clock + dt)
        if started.any():
            f = np.flatnonzero(started)
            self._choose_set_piece(pic, f)
        over = ~pic.own_sp
        self.sp_taker[over] = -1
        self.sp_receiver[over] = -1
        self.prev_phase = pic.phase.copy()
        self.prev_ours = pic.own_sp * 1.0 - pic.opp_sp

    def _choose_set_piece(self, pic: Picture, f: np.ndarray) -> None:
        fs, n = self.fs, self.n
        ball, mates = pic.ball[f], pic.mates[f]
        d = norm(mates - ball[:, None])
        field = np.broadcast_to(self.field_player, d.shape)
        taker = np.argmin(np.where(field, d, np.inf), 1)
        if self.keeper >= 0:
            taker = np.where(pic.phase[f] == GOAL_KICK, self.keeper, taker)
        spot = self.receiver_spot(ball, pic.phase[f], pic.opps[f], pic.opp_ok[f])
        vspot, aim, volley = self.volley_spot(ball, pic.opps[f], pic.opp_ok[f])
        volley &= (pic.phase[f] != KICKOFF) & (pic.phase[f] != GOAL_KICK) & (int(self.field_player.sum()) >= 2)
        spot = np.where(volley[:, None], vspot, spot)
        self.sp_volley[f], self.sp_aim[f] = volley, aim
        others = field & (np.arange(n)[None] != taker[:, None])
        dr = norm(mates - spot[:, None])
        receiver = np.where(others.any(1), np.argmin(np.where(others, dr, np.inf), 1), -1)
        self.sp_taker[f], self.sp_receiver[f], self.sp_spot[f] = taker, receiver, spot

    def receiver_spot(self, ball: np.ndarray, phase: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray
                      ) -> np.ndarray:
        """(k, 2) where our set piece's receiver waits for ``ball`` (k, 2) at ``phase`` (k,):
        of the spots 3, 5 and 7 m from the ball towards the goal and up to 75 degrees aside
        (deep in our half up to 105 degrees), inside the field and out of the penalty areas, the
        one furthest from the opponents ``opps`` (k, m, 2) with some credit for progress;
        at a corner before the penalty area on the ball's side; at a kickoff (-0.5, 1.4)."""
        fs = self.fs
        hl, hw = fs.half_length, fs.half_width
        goal = np.array([hl, 0.0])
        base = np.arctan2(goal[1] - ball[:, 1], goal[0] - ball[:, 0])
        deep = ball[:, 0] < -0.5 * hl
        spread = np.where(deep, np.radians(105), np.radians(75))
        offs = np.tile(np.linspace(-1.0, 1.0, 7), 3)
        reach = np.repeat([3.0, 5.0, 7.0], 7)
        ang = base[:, None] + offs[None] * spread[:, None]                       # (k, C)
        cand = ball[:, None] + reach[None, :, None] * np.stack([np.cos(ang), np.sin(ang)], -1)
        cand = self.outside_areas(np.clip(cand, [-hl + 0.8, -hw + 0.8], [hl - 0.8, hw - 0.8]))
        d_ball = norm(cand - ball[:, None])
        d_opp = np.where(opp_ok[:, None], norm(cand[:, :, None] - opps[:, None]), np.inf).min(-1)
        score = np.minimum(d_opp, 5.0) + 0.2 * (cand[..., 0] - ball[:, None, 0]) - 0.3 * np.abs(offs)[None]
        score = np.where((d_ball > 2.0) & (d_ball < 8.0), score, score - 100.0)
        spot = cand[np.arange(len(ball)), np.argmax(score, 1)]
        corner = phase == CORNER
        spot = np.where(corner[:, None], np.stack([np.full(len(ball), hl - fs.penalty_area_depth - 1.0),
                                                   np.sign(ball[:, 1]) * 1.5], -1), spot)
        kick = phase == KICKOFF
        return np.where(kick[:, None], np.array([-0.5, 1.4]), spot)

    def volley_spot(self, ball: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The volley set play for our set piece at ``ball`` (k, 2): (k, 2) a spot 2.5-4.5 m
        from the ball, 2.5-6.5 m from the goal centre, out of the goal area, with an open
        lane to its aim in the goal mouth (``lane`` m) and the pass arriving across its
        front (not from behind: it would hit the robot's back); (k, 2) the aim; (k,) bool
        whether there is one. The receiver waits there facing the aim, kicker armed, and the
        taker passes into its kick zone: a shot at the first touch, the goal's second."""
        fs = self.fs
        hl = fs.half_length
        ang = np.linspace(-np.pi, np.pi, 16, endpoint=False)
        dist = np.repeat([2.5, 3.5, 4.5], 16)
        a = np.tile(ang, 3)
        cand = ball[:, None] + dist[None, :, None] * np.stack([np.cos(a), np.sin(a)], -1)   # (k, C, 2)
        k, C = cand.shape[:2]
        aims, clear = self.shot_choice(cand, opps[:, None], opp_ok[:, None])
        h = unit(aims - cand)
        front = cand + 0.3 * h
        p = unit(front - ball[:, None])
        across = (p * h).sum(-1) < 0.2
        gd = norm(np.array([hl, 0.0]) - cand)
        in_field = (np.abs(cand[..., 0]) < hl - 0.5) & (np.abs(cand[..., 1]) < fs.half_width - 0.5)
        ga = (cand[..., 0] > hl - fs.goal_area_depth - 0.6) & (np.abs(cand[..., 1]) < fs.goal_area_width / 2 + 0.6)
        pass_lane = segment_clearance(np.broadcast_to(ball[:, None], cand.shape), front, opps[:, None], opp_ok[:, None])
        d_opp = np.where(opp_ok[:, None], norm(cand[:, :, None] - opps[:, None]), np.inf).min(-1)
        angle_ok = hl - cand[..., 0] > 0.6 * np.abs(cand[..., 1])   # within 60 degrees of the goal's axis
        ok = across & in_field & ~ga & angle_ok & (gd > 2.5) & (gd < 6.5) & (clear > self.lane) & (
            pass_lane > self.lane) & (d_opp > 1.5)
        score = np.where(ok, np.minimum(clear, 2.0) - 0.3 * gd + 0.2 * np.minimum(d_opp, 3.0), -np.inf)
        best = np.argmax(score, 1)
        rows = np.arange(k)
        return cand[rows, best], aims[rows, best], np.isfinite(score[rows, best])

    def outside_areas(self, p: np.ndarray, margin: float = 0.5) -> np.ndarray:
        """Points ``p`` (..., 2) moved out of both penalty areas (plus ``margin`` m).
        Compiled (`kernels.outside_boxes_rows`), equal to `outside_areas_numpy`."""
        fs = self.fs
        out = np.empty((int(np.prod(p.shape[:-1])), 2))
        K.outside_boxes_rows(K.rows(p, p.shape).reshape(-1, 2), float(fs.half_length), fs.penalty_area_width / 2 + margin,
                             fs.penalty_area_depth + margin, out)
        return out.reshape(p.shape)

    def outside_areas_numpy(self, p: np.ndarray, margin: float = 0.5) -> np.ndarray:
        """The numpy reference of `outside_areas`."""
        fs = self.fs
        hl = fs.half_length
        w = fs.penalty_area_width / 2 + margin
        d = fs.penalty_area_depth + margin
        p = out_of_box(p, np.array([hl - d, -w]), np.array([hl + 5.0, w]), -1.0)
        return out_of_box(p, np.array([-hl - 5.0, -w]), np.array([-hl + d, w]), 1.0)

    # ------------------------------------------------------------------ coordination
    def reach(self, pic: Picture) -> tuple[np.ndarray, np.ndarray]:
        """(F, n) time each robot needs to reach the rolling ball, s, and (F, n, 2) where:
        the first sampled time (`SAMPLES`) by which it can be where the ball will be (at
        2.6 m/s after 0.2 s), plus up to 0.5 s to get round a ball it would meet from its
        goal side. Compiled (`kernels.reach_rows`), equal to `reach_numpy`."""
        F, n = pic.F, self.n
        t, point = np.empty((F, n)), np.empty((F, n, 2))
        K.reach_rows(np.ascontiguousarray(pic.mates, dtype=float), np.ascontiguousarray(pic.ball, dtype=float),
                     np.ascontiguousarray(pic.ball_vel, dtype=float), SAMPLES, BALL_DECEL, 2.6, 0.2, t, point)
        return t, point

    def reach_numpy(self, pic: Picture) -> tuple[np.ndarray, np.ndarray]:
        """The numpy reference of `reach`."""
        bp = roll(pic.ball[:, None, :], pic.ball_vel[:, None, :], SAMPLES[None, :])   # (F, T, 2)
        rel = bp[:, None, :, :] - pic.mates[:, :, None, :]                            # (F, n, T, 2)
        d = norm(rel)
        need = d / 2.6 + 0.2
        ok = need <= SAMPLES
        first = np.where(ok.any(-1), np.argmax(ok, -1), len(SAMPLES) - 1)
        t = np.take_along_axis(np.maximum(need, SAMPLES), first[..., None], -1)[..., 0]
        point = np.take_along_axis(bp[:, None], first[..., None, None], 2)[:, :, 0]
        towards = unit(point - pic.mates)
        around = 0.25 * (1.0 - towards[..., 0]) * (d[..., 0] > 0.6)
        return t + around, point

    def eligible(self, pic: Picture) -> np.ndarray:
        """(F, n) field players that may go for the ball (not our barred set-piece taker, not
        the robot whose pass is rolling away from it)."""
        F, n = pic.F, self.n
        idx = np.arange(n)[None]
        ok = self.field_player[None] & (idx != self.barred[:, None])
        # The passer lets its pass go: the ball moving fast away from the robot that kicked it.
        fast = norm(pic.ball_vel) > 1.5
        if fast.any():
            rows = np.arange(F)
            lt = np.maximum(pic.last_touch, 0)
            rel = pic.ball - pic.mates[rows, lt]
            away = fast & (pic.last_touch >= 0) & ((rel * pic.ball_vel).sum(-1) > 0) & ~pic.holding[rows, lt]
            ok = ok & ~(away[:, None] & (idx == lt[:, None]))
        return ok

    def plan(self, pic: Picture) -> tuple[np.ndarray, np.ndarray]:
        """(F, n) roles and (F, n, 2) targets of every robot in every picture row."""
        F, n = pic.F, self.n
        role = np.full((F, n), SUPPORT)
        target = pic.mates.copy()                                 # a robot without a spot stays
        times, point = self.reach(pic)
        ok = self.eligible(pic)
        engager = self.choose_engager(pic, times, ok)
        # In a penalty area the ball robot does not change while the ball stays there: a
        # second robot of ours in it would be one too many.
        last = self.engager
        fs = self.fs
        if ((last >= 0) & (np.abs(pic.ball[:, 0]) > fs.half_length - fs.penalty_area_depth - 0.5)).any():
            rows = np.arange(F)
            lp = pic.mates[rows, np.maximum(last, 0)]
            pa_x, pa_y = fs.half_length - fs.penalty_area_depth - 0.5, fs.penalty_area_width / 2 + 0.5
            in_pa = (np.abs(lp[:, 0]) > pa_x) & (np.abs(lp[:, 1]) < pa_y)
            ball_there = (np.abs(pic.ball[:, 0]) > pa_x) & (np.abs(pic.ball[:, 1]) < pa_y) & (
                np.sign(pic.ball[:, 0]) == np.sign(lp[:, 0]))
            stay = (last >= 0) & in_pa & ball_there & ok[rows, np.maximum(last, 0)]
            engager = np.where(stay, last, engager)
        self.keeper_go = self.keeper_takes(pic, engager)
        engager[pic.own_sp | ~pic.ball_known | (self.volley >= 0) | self.keeper_go | self.our_shot(pic)] = -1
        live = ~pic.own_sp & ~pic.opp_sp
        rows = np.arange(F)
        has = engager >= 0
        role[rows[has], engager[has]] = CHASER
        target[rows[has], engager[has]] = point[rows[has], engager[has]]
        self.engager = np.where(live, engager, -1)
        self.assign(pic, role, target, engager, times, point)
        # Our set piece: the taker and the receiver.
        sp = pic.own_sp & (self.sp_taker >= 0)
        if sp.any():
            f = np.flatnonzero(sp)
            role[f, self.sp_taker[f]] = TAKER
            target[f, self.sp_taker[f]] = pic.ball[f]
            rf = f[self.sp_receiver[f] >= 0]
            role[rf, self.sp_receiver[rf]] = RECEIVER
            target[rf, self.sp_receiver[rf]] = self.sp_spot[rf]
        if sp.any():  # nobody but the taker near the ball
            f = np.flatnonzero(sp)
            out = target[f] - pic.ball[f, None]
            near = (norm(out) < OFF_BALL + 0.3) & (role[f] != TAKER)
            target[f] = np.where(near[..., None], pic.ball[f, None] + unit(out) * (OFF_BALL + 0.3), target[f])
        vf = np.flatnonzero(self.volley >= 0)
        if len(vf):
            role[vf, self.volley[vf]] = VOLLEY
            target[vf, self.volley[vf]] = self.sp_spot[vf]
        if pic.opp_sp.any():  # their set piece: nobody goes for the ball, one blocks its way to our goal
            f = np.flatnonzero(pic.opp_sp & has)
            goal = np.array([-self.fs.half_length, 0.0])
            block = pic.ball[f] + unit(goal - pic.ball[f]) * (CIRCLE + 0.3)
            role[f, engager[f]] = BLOCK
            target[f, engager[f]] = block
            g = np.flatnonzero(pic.opp_sp)
            tg = target[g]
            out = tg - pic.ball[g, None]
            dist = norm(out)
            tg = np.where((dist < CIRCLE + 0.2)[..., None], pic.ball[g, None] + unit(out) * (CIRCLE + 0.25), tg)
            target[g] = tg
        if self.keeper >= 0:
            role[:, self.keeper] = np.where(role[:, self.keeper] == TAKER, TAKER, KEEPER)
        return role, target

    def our_shot(self, pic: Picture) -> np.ndarray:
        """(F,) bool: our robot touched the ball last and it flies at the goal mouth faster
        than 2 m/s (nobody of ours gets in its way)."""
        fs = self.fs
        vx, vy = pic.ball_vel[:, 0], pic.ball_vel[:, 1]
        going = (pic.last_touch >= 0) & (vx > 1.5) & (vx * vx + vy * vy > 4.0)
        if not going.any():
            return going
        y_line = pic.ball[:, 1] + vy * (fs.half_length - pic.ball[:, 0]) / np.maximum(vx, 1e-3)
        return going & (np.abs(y_line) < fs.goal_width / 2 + 0.3)

    def keeper_takes(self, pic: Picture, engager: np.ndarray) -> np.ndarray:
        """(F,) bool: the keeper goes out for the ball (and the field players leave it): in
        play, the ball in our penalty area, slower than ``keeper_out`` (or at the keeper),
        the keeper nearer to it than any opponent by ``keeper_margin`` and not further than
        the field player going for it; always when the ball is in our goal area."""
        F = pic.F
        if self.keeper < 0:
            return np.zeros(F, bool)
        fs = self.fs
        hl = fs.half_length
        ball = pic.ball
        in_pa = (ball[:, 0] < -hl + fs.penalty_area_depth) & (np.abs(ball[:, 1]) < fs.penalty_area_width / 2)
        if not in_pa.any():
            return in_pa
        live = ((pic.phase == PLAY) | (pic.phase == DROPPED_BALL)) & pic.ball_known
        in_ga = (ball[:, 0] < -hl + fs.goal_area_depth + 0.1) & (np.abs(ball[:, 1]) < fs.goal_area_width / 2 + 0.1)
        d_k = norm(ball - pic.mates[:, self.keeper])
        d_opp = np.where(pic.opp_ok, norm(pic.opps - ball[:, None]), np.inf).min(1)
        d_field = np.where(engager >= 0, norm(ball - pic.mates[np.arange(F), np.maximum(engager, 0)]), np.inf)
        slow = (norm(pic.ball_vel) < self.keeper_out) | (d_k < 0.6)
        first = (d_k + self.keeper_margin < d_opp) | (d_k < 0.5)
        return live & ((in_pa & slow & first & (d_k < d_field + 0.5)) | in_ga)

    def choose_engager(self, pic: Picture, times: np.ndarray, ok: np.ndarray) -> np.ndarray:
        """(F,) the robot that goes for the ball (-1: none); a style's rule."""
        raise NotImplementedError

    def assign(self, pic: Picture, role: np.ndarray, target: np.ndarray, engager: np.ndarray, times: np.ndarray,
               point: np.ndarray) -> None:
        """Fill ``role`` and ``target`` (F, n) of the robots that do not go for the ball."""
        raise NotImplementedError

    def greedy(self, mates: np.ndarray, free: np.ndarray, spots: np.ndarray, role: np.ndarray, target: np.ndarray,
               code: int | np.ndarray, prefer: np.ndarray | None = None, credit: float = 1.0) -> np.ndarray:
        """Give each of the spots (F, k, 2), in order, to the nearest robot still ``free``
        (F, n) bool (the robot ``prefer`` (F, k) held last cycle gets ``credit`` m);
        writes ``role`` = code (one, or (k,) per spot) and ``target``; returns (F, k) who
        got it (-1 none).
        Compiled (`kernels.greedy_rows`)."""
        F, k = spots.shape[:2]
        who = np.empty((F, k), np.int64)
        pref = np.full((F, k), -1, np.int64) if prefer is None else np.ascontiguousarray(prefer, np.int64)
        K.greedy_rows(np.ascontiguousarray(mates, float), np.array(free, bool), np.ascontiguousarray(spots, float),
                      pref, float(credit), who)
        r, s = np.nonzero(who >= 0)
        role[r, who[r, s]] = code if np.isscalar(code) else np.asarray(code)[s]
        target[r, who[r, s]] = spots[r, s]
        return who

    # ------------------------------------------------------------------ ball play
    def goal_counts(self, view: TeamView, f: np.ndarray, i: np.ndarray) -> np.ndarray:
        """(M,) a goal robot i of field f scored now would count (``rules.goal_touches``)."""
        r = self.rules
        need = 0 if r is None else min(r.goal_touches, self.n)
        if need <= 1:
            return np.ones(len(f), bool)
        touched = np.asarray(view.touched, bool)[f]
        return touched.sum(1) + ~touched[np.arange(len(f)), i] >= need

    def near_limit(self, view: TeamView, f: np.ndarray, i: np.ndarray) -> np.ndarray:
        """(M,) robot i of field f is within `DRIBBLE_MARGIN` and its braking distance of
        the dribble limit."""
        r = self.rules
        if r is None or r.dribble_limit <= 0:
            return np.zeros(len(f), bool)
        brake = norm(view.vel[f, i, :2]) ** 2 / (2 * 3.0)
        return np.asarray(view.carried)[f, i] > r.dribble_limit - DRIBBLE_MARGIN - brake

    def shot_choice(self, pos: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(..., 2) the point of the goal mouth (of 5 across it, 0.2 m behind the line) with
        the widest lane from ``pos`` (..., 2) past the opponents ``opps`` (..., m, 2) and
        (...) that lane's clearance, m (less 0.05 |y|: ties to the centre). Compiled
        (`kernels.shot_rows`), equal to `shot_choice_numpy`."""
        fs = self.fs
        lead = np.broadcast_shapes(pos.shape[:-1], opps.shape[:-2], opp_ok.shape[:-1])
        m = opps.shape[-2]
        R = int(np.prod(lead))
        pt, clear = np.empty((R, 2)), np.empty(R)
        K.shot_rows(K.rows(pos, lead + (2,)).reshape(R, 2), K.rows(opps, lead + (m, 2)).reshape(R, m, 2),
                    K.rows(opp_ok, lead + (m,), np.bool_).reshape(R, m), SHOT_YS * (fs.goal_width / 2),
                    float(fs.half_length + 0.2), pt, clear)
        return pt.reshape(lead + (2,)), clear.reshape(lead)

    def shot_choice_numpy(self, pos: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray
                          ) -> tuple[np.ndarray, np.ndarray]:
        """The numpy reference of `shot_choice`."""
        fs = self.fs
        ys = SHOT_YS * (fs.goal_width / 2)
        pts = np.stack([np.full(5, fs.half_length + 0.2), ys], -1)                   # (5, 2)
        a = np.broadcast_to(pos[..., None, :], pos.shape[:-1] + (5, 2))
        clear = segment_clearance_numpy(a, np.broadcast_to(pts, a.shape), opps[..., None, :, :], opp_ok[..., None, :])
        clear = clear - 0.05 * np.abs(ys)
        best = np.argmax(clear, -1)
        return pts[best], np.take_along_axis(clear, best[..., None], -1)[..., 0]

    def pass_valid(self, src: np.ndarray, mates: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray, me: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, n) bool: a pass from ``src`` (M, 2) by robot ``me`` (M,) to field player j at
        ``mates`` (M, n, 2) is on (a clear lane of the right length past ``opps`` (M, m, 2),
        j out of the penalty areas, no opponent within 0.9 m of it); (M, n) the lanes'
        clearance and length, m. Compiled (`kernels.pass_rows`), equal to
        `pass_valid_numpy`."""
        fs = self.fs
        M, n = mates.shape[:2]
        ok, clear, length = np.empty((M, n), bool), np.empty((M, n)), np.empty((M, n))
        lo, hi = self.pass_range
        K.pass_rows(np.ascontiguousarray(src, float), np.ascontiguousarray(mates, float),
                    np.ascontiguousarray(opps, float), np.ascontiguousarray(opp_ok, bool),
                    np.ascontiguousarray(me, np.int64), self.field_player, float(lo), float(hi), self.lane, 0.05, 0.9,
                    float(fs.half_length), float(fs.penalty_area_depth), fs.penalty_area_width / 2, ok, clear, length)
        return ok, clear, length

    def pass_valid_numpy(self, src: np.ndarray, mates: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray,
                         me: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The numpy reference of `pass_valid`."""
        fs, n = self.fs, self.n
        a = np.broadcast_to(src[:, None, :], mates.shape)
        clear = segment_clearance_numpy(a, mates, opps[:, None], opp_ok[:, None])
        length = norm(mates - a)
        lo, hi = self.pass_range
        ok = (length > lo) & (length < hi) & (clear > self.lane + 0.05 * length)
        ok &= (np.arange(n)[None] != me[:, None]) & self.field_player[None]
        marked = np.where(opp_ok[:, None], norm(opps[:, None] - mates[:, :, None]), np.inf).min(-1)
        ok &= marked > 0.9
        x, y = mates[..., 0], mates[..., 1]
        in_pa = (np.abs(x) > fs.half_length - fs.penalty_area_depth) & (np.abs(y) < fs.penalty_area_width / 2)
        return ok & ~in_pa, clear, length

    def pass_choice(self, src: np.ndarray, mates: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray,
                    need: np.ndarray, me: np.ndarray, yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M,) the teammate robot ``me`` (M,) heading ``yaw`` (M,) with the ball at ``src``
        (M, 2) would pass to (-1: none) and (M,) whether it should pass now rather than keep
        the ball; ``need`` (M,) bool: it has to let the ball go. A style's rule."""
        raise NotImplementedError

    def clear_choice(self, src: np.ndarray, mates: np.ndarray, opps: np.ndarray, opp_ok: np.ndarray,
                     need: np.ndarray, pressure: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M,) whether the robot with the ball at ``src`` (M, 2) would kick it upfield rather
        than keep it (it does anyway near the dribble limit without a pass), (M, 2) where
        to, (M,) power and lob. Default: when an opponent is at the ball (``pressure``) and
        no pass is on, a lob over it (`lob_upfield`, 7 m)."""
        return pressure, *self.lob_upfield(src, mates, 7.0)

    def lob_upfield(self, src: np.ndarray, mates: np.ndarray, length: float
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, 2) a lob's landing point from ``src`` (M, 2): 1 m ahead of our most advanced
        field player (``mates`` (M, n, 2)) if it is at least 2 m further up (and at most
        ``length`` + 3 m away), else ``length`` m ahead; (M,) its power and lob flag."""
        fs = self.fs
        x = np.where(self.field_player[None], mates[..., 0], -np.inf)
        mate = mates[np.arange(len(src)), np.argmax(x, -1)]
        ahead = (mate[..., 0] > src[..., 0] + 2.0) & (norm(mate - src) < length + 3.0)
        straight = np.stack([src[..., 0] + length, src[..., 1] * 0.7], -1)
        pt = np.where(ahead[..., None], mate + np.array([1.0, 0.0]), straight)
        lim = np.array([fs.half_length - fs.penalty_area_depth - 0.5, fs.half_width - 1.0])
        pt = np.clip(pt, -lim, lim)
        return pt, bh.lob_power(norm(pt - src), self.robot), np.ones(pt.shape[:-1], bool)

    def keeper_clear_target(self, pos: np.ndarray, ball: np.ndarray) -> np.ndarray:
        """(..., 2) where the keeper clears the ball to: long and wide, away from the centre."""
        fs = self.fs
        side = np.where(ball[..., 1] >= 0, 1.0, -1.0)
        return np.stack([np.full(side.shape, -fs.half_length + 10.0), side * (fs.half_width - 1.5)], -1)

    def ball_plan(self, view: TeamView, b: Belief, f: np.ndarray, i: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """What robot i of field f (M rows) does with the ball: (M,) kind (`SHOT`, `PASS`,
        `CLEAR`, `DRIBBLE`), (M, 2) the point, (M,) power and lob. A holder keeps its
        commitment (a pass re-aimed at its receiver) up to 1.5 s."""
        fs, rb = self.fs, self.robot
        M = len(f)
        rows = np.arange(M)
        pos = view.pos[f, i]
        mates, opps, opp_ok = b.mates[f, i], b.opps[f, i], b.opp_ok[f, i]
        src = b.ball[f, i]                                        # the ball leaves from where it is
        shot_pt, shot_clear = self.shot_choice(src, opps, opp_ok)
        gdist = norm(np.array([fs.half_length, 0.0]) - src)
        counts = self.goal_counts(view, f, i)
        shoot = counts & (gdist < self.shot_range) & ((shot_clear > 0.35) | (gdist < 2.5))
        limit = self.near_limit(view, f, i)
        pressure = np.where(opp_ok, norm(opps - src[:, None]), np.inf).min(-1) < 1.2
        # The ball has to go: near the dribble limit, an opponent at it, or a goal would not
        # count yet and we are within reach of a shot (further out it is carried on).
        need = limit | pressure | (~counts & (gdist < self.shot_range + 1.0))
        to, now = self.pass_choice(src, mates, opps, opp_ok, need, i, view.yaw[f, i])
        want_clear, clear_pt, clear_power, clear_lob = self.clear_choice(src, mates, opps, opp_ok, need, pressure)
        kind = np.where(shoot, SHOT, np.where((to >= 0) & now, PASS, np.where(limit | want_clear, CLEAR, DRIBBLE)))
        mate_pt = mates[rows, np.maximum(to, 0)]
        # Dribble towards the goal, short of the penalty area's front.
        drib = np.stack([np.minimum(pos[:, 0] + 2.0, fs.half_length - fs.penalty_area_depth - 0.6),
                         pos[:, 1] * 0.7], -1)
        point = np.where((kind == SHOT)[:, None], shot_pt, np.where((kind == PASS)[:, None], mate_pt,
                                                                   np.where((kind == CLEAR)[:, None], clear_pt, drib)))
        # Commitments of holders.
        hold = view.holding[f, i]
        commit, commit_to, aim, clock = self.commit[f, i], self.commit_to[f, i], self.commit_aim[f, i], \
            self.commit_clock[f, i]
        keep = hold & (commit >= 0) & (clock < 1.5)
        keep &= (commit != PASS) | (commit_to >= 0)
        keep &= (commit != SHOT) | counts
        # A committed pass keeps its aim while the receiver stays within 0.6 m of it (a
        # holder turning with the ball needs a still target), else re-aims at the receiver.
        receiver = mates[rows, np.maximum(commit_to, 0)]
        moved = norm(receiver - aim) > 0.6
        kept_pt = np.where(((commit == PASS) & moved)[:, None], receiver, aim)
        # A committed dribble gives way to a shot or a needed release.
        keep &= (commit != DRIBBLE) | ((kind == DRIBBLE) & ~limit)
        kind = np.where(keep, commit, kind)
        point = np.where(keep[:, None], np.where((kind == DRIBBLE)[:, None], drib, kept_pt), point)
        to = np.where(keep, commit_to, to)
        fresh = hold & (~keep | ((kind == PASS) & moved))
        self.commit[f, i] = np.where(hold, kind, -1)
        self.commit_to[f, i] = np.where(hold & (kind == PASS), to, -1)
        self.commit_aim[f, i] = np.where(fresh[:, None], point, aim)
        self.commit_clock[f, i] = np.where(fresh | ~hold, 0.0, clock + view.dt)
        dist = norm(point - pos)
        power = np.where(kind == SHOT, 1.0, np.where(kind == PASS, kick_power(dist, rb.min_kick_speed,
                                                                             rb.flat_kick_speed, arrive=1.8),
                                                     np.where(kind == CLEAR, clear_power, 0.0)))
        lob = (kind == CLEAR) & clear_lob
        return kind, point, power, lob

    # ------------------------------------------------------------------ commands
    def _command(self, view: TeamView, role: np.ndarray, target: np.ndarray) -> np.ndarray:
        b, rb, fs = self.belief, self.robot, self.fs
        B, n, m = self.B, self.n, self.m
        pos, yaw, hold = view.pos, view.yaw, view.holding
        vel2 = view.vel[..., :2]
        obstacles = np.concatenate([b.mates, b.opps], axis=2)
        obstacle_ok = np.concatenate([self._others(), b.opp_ok], axis=2)
        ball, bvel = b.ball, b.ball_vel
        vel = np.zeros((B, n, 3))
        kick = np.full((B, n), -1.0)
        lob = np.zeros((B, n), bool)
        drib = np.zeros((B, n), bool)
        face_ball = bh.heading_to(pos, ball)
        # Positioning roles.
        row = self._mine_rows()
        vol = self.sp_volley[row]
        placing = PLACES[role] & ~((role == RECEIVER) & vol)
        if placing.any():
            target = self.clamp_field(target)
            # While a teammate holds the ball the others move slowly: a pass needs a still
            # receiver (the holder turns with the ball towards where it is).
            slow = hold.any(1, keepdims=True) & ~hold & (view.phase == PLAY)[:, None]
            vel = bh.move(pos, yaw, target, face_ball, obstacles, obstacle_ok, rb, ball=ball, ball_radius=0.6,
                          max_speed=np.where(slow, HOLD_STILL, 1.0), mask=placing)  # zeros elsewhere
        # A volley set play's receiver: at its spot (once the pass is under way, where the
        # ball's path crosses its kick point), facing its aim, kicker armed.
        volleying = ((role == RECEIVER) & vol) | (role == VOLLEY)
        if volleying.any():
            aim = self.sp_aim[row]
            h = unit(aim - pos)
            spot = target
            moving = (role == VOLLEY) & (norm(bvel) > 0.5)
            u = unit(bvel)
            kp = spot + 0.3 * unit(aim - spot)
            on_path = ball + u * ((kp - ball) * u).sum(-1, keepdims=True)
            spot = np.where(moving[..., None], on_path - 0.3 * h, spot)
            v = drive(pos, yaw, spot, bh.heading_to(pos, aim), rb, max_speed=1.0, brake=2.5)
            vel = np.where(volleying[..., None], v, vel)
            kick = np.where(volleying, 1.0, kick)
            drib = np.where(volleying, False, drib)
        # The ball robot (one per field at most): rows (f, i).
        f, i = np.nonzero(role == CHASER)
        self.commit[~hold] = -1
        if len(f):
            self._ball_robot(view, b, f, i, vel, kick, lob, drib)
        if self.keeper >= 0:
            kv, kk, kl, kd = self.keeper_command(view, b)
            kcol = self.keeper
            is_k = role[:, kcol] == KEEPER
            if is_k.all():
                vel[:, kcol], kick[:, kcol], lob[:, kcol], drib[:, kcol] = kv, kk, kl, kd
            else:
                vel[is_k, kcol], kick[is_k, kcol], lob[is_k, kcol], drib[is_k, kcol] = kv[is_k], kk[is_k], kl[is_k], \
                    kd[is_k]
        f, i = np.nonzero(role == TAKER)
        if len(f):
            vel[f, i], kick[f, i] = self.taker_command(view, b, f, i)
            drib[f, i] = lob[f, i] = False
        self._release(view, b, role, vel, kick, drib)
        # Lost ball (sensing): turn to look for it.
        lost = b.ball_age > BALL_LOST
        if lost.any():
            vel[..., 2] = np.where(lost, 0.4, vel[..., 2])
        # A kicked ball is still in the kicker's zone at the next cycle: no dribbler for
        # `KICK_AWAY` s after a kick, or the robot would catch it again.
        # (Kicked: it commanded a kick last cycle and the ball now leaves it fast.)
        self.kick_clock += view.dt
        if self.prev_kick.any():
            rel = ball - pos
            fired = self.prev_kick & (norm(bvel) > 1.2) & ((rel * bvel).sum(-1) > 0) & (norm(rel) < 0.8)
            self.kick_clock[fired] = 0.0
            drib &= self.kick_clock >= KICK_AWAY
        self.prev_kick = kick > 0
        vel = self.obey_rules(view, vel, role)
        out = np.empty((B, n, ACT_DIM))
        out[..., :3] = vel
        out[..., 3] = kick
        out[..., 4] = np.where(lob, 1.0, -1.0)
        out[..., 5] = np.where(drib, 1.0, -1.0)
        return out

    def _ball_robot(self, view: TeamView, b: Belief, f: np.ndarray, i: np.ndarray, vel: np.ndarray,
                    kick: np.ndarray, lob: np.ndarray, drib: np.ndarray) -> None:
        """The commands of the robots going for the ball (rows f, i), written into ``vel``
        (B, n, 3), ``kick``, ``lob`` and ``drib`` (B, n): approach it from behind with
        respect to where it will go (a pass rolling at the robot: onto its path, facing it),
        kick on contact when already facing there; with the ball turn and kick, or dribble;
        near the dribble limit let it go and step off it."""
        fs, rb = self.fs, self.robot
        M = len(f)
        pos, yaw, hold = view.pos[f, i], view.yaw[f, i], view.holding[f, i]
        ball, bvel = b.ball[f, i], b.ball_vel[f, i]
        others = np.arange(self.n)[None] != i[:, None]
        obstacles = np.concatenate([b.mates[f, i], b.opps[f, i]], axis=1)[:, None]          # (M, 1, K, 2)
        obstacle_ok = np.concatenate([others, b.opp_ok[f, i]], axis=1)[:, None]
        # A robot still far from the ball heads for behind it with respect to the goal; the
        # plan (`ball_plan`) is made within 2.5 m.
        kind = np.full(M, DRIBBLE)
        point = np.broadcast_to(np.array([fs.half_length, 0.0]), (M, 2)).copy()
        power, lobbed = np.zeros(M), np.zeros(M, bool)
        near = hold | (norm(ball - pos) < 2.5)
        if near.all():
            kind, point, power, lobbed = self.ball_plan(view, b, f, i)
        elif near.any():
            kind[near], point[near], power[near], lobbed[near] = self.ball_plan(view, b, f[near], i[near])
        err = np.abs(bh.wrap(bh.heading_to(pos, point) - yaw))
        tol = np.where(kind == SHOT, np.clip(np.arctan2(0.3, norm(point - pos)), 0.04, 0.12),
                       np.where(kind == PASS, np.radians(7.0), np.radians(40.0)))
        # No opponent in the ball's first metre (a clearance: its first half metre, a lob rises).
        rel = b.opps[f, i] - pos[:, None]
        c, sn = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        fwd = c * rel[..., 0] + sn * rel[..., 1]
        lat = np.abs(c * rel[..., 1] - sn * rel[..., 0])
        reach = np.where(kind == CLEAR, 0.75, 1.1)[:, None]
        lane_ok = ~(b.opp_ok[f, i] & (fwd > 0.1) & (fwd < reach) & (lat < 0.6)).any(-1)
        v = np.zeros((M, 3))
        k = np.full(M, -1.0)
        lb = np.zeros(M, bool)
        d = np.zeros(M, bool)
        approach = ~hold
        coming = np.zeros(M, bool)
        if approach.any():
            aim = np.where((kind == DRIBBLE)[:, None], np.array([fs.half_length, 0.0]), point)
            c = bh.approach_and_catch(pos[:, None], yaw[:, None], ball[:, None], bvel[:, None], aim[:, None],
                                      obstacles, obstacle_ok, rb, mask=approach[:, None])
            v, d = c.vel[:, 0], c.dribble[:, 0]
            # A ball rolling at the robot (a pass): onto its path, facing it, dribbler on.
            to_me = pos - ball
            speed = norm(bvel)
            coming = approach & (speed > 1.0) & ((bvel * to_me).sum(-1) > 0.8 * speed * norm(to_me)) & (
                norm(to_me) < 6.0)
            if coming.any():
                catch = bh.passive_intercept(pos[:, None], yaw[:, None], ball[:, None], bvel[:, None], obstacles,
                                             obstacle_ok, rb)[:, 0]
                v = np.where(coming[:, None], catch, v)
                d = np.where(coming, norm(to_me) < 2.0, d)
            # Kick on contact when the approach ends facing the aim (no turn with the ball).
            first = approach & ~coming & (kind != DRIBBLE) & (err < tol) & lane_ok & (norm(ball - pos) < 0.6)
            k = np.where(first, power, k)
            lb = first & lobbed
        fire = np.zeros(M, bool)
        if hold.any():
            kicking = hold & (kind != DRIBBLE)
            kk = bh.kick_at(pos[:, None], yaw[:, None], point[:, None], kicking[:, None], power[:, None], obstacles,
                            obstacle_ok, rb, tolerance=0.0, vel=view.vel[f, i, None, :2])
            fire = kicking & (err < tol) & lane_ok
            v = np.where(kicking[:, None], kk.vel[:, 0], v)
            k = np.where(fire, power, k)
            lb = np.where(fire, lobbed, lb)
            d = np.where(kicking, ~fire, d)
            carry = hold & (kind == DRIBBLE)
            if carry.any():
                dr = bh.dribble(pos[:, None], yaw[:, None], point[:, None],
                                bh.heading_to(pos, np.array([fs.half_length, 0.0]))[:, None], obstacles, obstacle_ok,
                                rb, speed=0.6, mask=carry[:, None])
                v = np.where(carry[:, None], dr.vel[:, 0], v)
                d = d | carry
        vel[f, i], kick[f, i], lob[f, i], drib[f, i] = v, k, lb, d

    def _release(self, view: TeamView, b: Belief, role: np.ndarray, vel: np.ndarray, kick: np.ndarray,
                 drib: np.ndarray) -> None:
        """Any field robot near the dribble limit (``view.carried`` within `RELEASE_HOLDING`
        of it while it holds the ball, `RELEASE_CONTACT` while it is in contact without
        holding it: pushed along with it in a contest) lets the ball go, whatever its role:
        dribbler off, a soft kick if it is not facing our goal (and not kicking anyway),
        and it backs straight off the ball. Written into ``vel``, ``kick``, ``drib`` (B, n)."""
        r = self.rules
        if r is None or r.dribble_limit <= 0:
            return
        margin = np.where(view.holding, RELEASE_HOLDING, RELEASE_CONTACT)
        last = (np.asarray(view.carried) > r.dribble_limit - margin) & self.field_player[None] & (role != TAKER)
        if not last.any():
            return
        f, i = np.nonzero(last)
        pos, yaw, ball = view.pos[f, i], view.yaw[f, i], b.ball[f, i]
        upfield = np.abs(bh.wrap(yaw)) < np.radians(100)
        kick[f, i] = np.where(upfield & (kick[f, i] <= 0), 0.3, kick[f, i])
        drib[f, i] = False
        vel[f, i] = drive(pos, yaw, pos + unit(pos - ball), yaw, self.robot)

    def clamp_field(self, p: np.ndarray, margin: float = 0.5) -> np.ndarray:
        fs = self.fs
        hi = np.array([fs.half_length - margin, fs.half_width - margin])
        return np.clip(p, -hi, hi)

    def keeper_command(self, view: TeamView, b: Belief) -> tuple[np.ndarray, ...]:
        """The goalkeeper's (B, 3) command, (B,) kick, lob and dribbler (robot ``keeper``):
        on an elliptic arc before the goal centre on the ball-goal line; on the ball's path
        when it rolls at the goal; out to clear a slow ball in the penalty area it reaches
        first (kicked on contact, long and wide; or a pass to a free teammate)."""
        fs, rb, k = self.fs, self.robot, self.keeper
        hl = fs.half_length
        pos, yaw = view.pos[:, k], view.yaw[:, k]
        hold = view.holding[:, k]
        ball, bvel = b.ball[:, k], b.ball_vel[:, k]
        # The keeper stays in its penalty area.
        box_lo = np.array([-hl + 0.1, -fs.penalty_area_width / 2 + 0.3])
        box_hi = np.array([-hl + fs.penalty_area_depth - 0.3, fs.penalty_area_width / 2 - 0.3])
        target, v = np.empty((len(pos), 2)), np.empty((len(pos), 3))
        K.keeper_rows(np.ascontiguousarray(pos), np.ascontiguousarray(yaw), np.ascontiguousarray(ball),
                      np.ascontiguousarray(bvel), float(hl), self.keeper_depth, self.keeper_width, float(fs.goal_width),
                      float(fs.goal_area_depth), float(fs.goal_area_width), box_lo, box_hi, float(rb.max_speed),
                      float(rb.max_turn_rate), float(rb.max_turn_accel), target, v)
        kick = np.full(len(pos), -1.0)
        lob = np.zeros(len(pos), bool)
        drib = np.zeros(len(pos), bool)
        # Clearing a slow ball in our penalty area that the keeper reaches first.
        in_pa = (ball[:, 0] < -hl + fs.penalty_area_depth) & (np.abs(ball[:, 1]) < fs.penalty_area_width / 2)
        live = (view.phase == PLAY) | (view.phase == DROPPED_BALL)
        d_me = norm(ball - pos)
        go = self._mine(np.broadcast_to(self.keeper_go[:, None], (self.F, self.n)))[:, k] | (
            live & in_pa & (d_me < 0.45))
        if (go | hold).any():
            clear_pt = self.keeper_clear_target(pos, ball)
            # A free field player ahead of the keeper takes a pass instead.
            mates = b.mates[:, k]
            ok, lane, length = self.pass_valid(ball, mates, b.opps[:, k], b.opp_ok[:, k], np.full(len(pos), k))
            ok = ok & (length > 3.0) & (mates[..., 0] > pos[:, None, 0] + 2.0)
            score = np.where(ok, lane + 0.1 * mates[..., 0], -np.inf)
            j = np.argmax(score, -1)
            has = np.isfinite(score[np.arange(len(j)), j])
            pass_pt = mates[np.arange(len(j)), j]
            aim = np.where(has[:, None], pass_pt, clear_pt)
            power = np.where(has, kick_power(norm(pass_pt - pos), rb.min_kick_speed, rb.flat_kick_speed, arrive=2.0), 1.0)
            c = bh.approach_and_catch(pos[:, None], yaw[:, None], ball[:, None], bvel[:, None], aim[:, None],
                                      np.zeros((len(pos), 1, 1, 2)), np.zeros((len(pos), 1, 1), bool), rb)
            # Kick on contact once facing anywhere away from our goal, within 35 degrees of the aim.
            face_err = bh.wrap(bh.heading_to(pos, aim) - yaw)
            upfield = np.abs(bh.wrap(yaw)) < np.radians(75)
            fire = (go | hold) & (np.abs(face_err) < np.radians(35)) & upfield & (d_me < 0.5)
            kk = bh.kick_at(pos[:, None], yaw[:, None], aim[:, None], hold[:, None], power[:, None],
                            np.zeros((len(pos), 1, 1, 2)), np.zeros((len(pos), 1, 1), bool), rb, tolerance=0.0)
            v = np.where(go[:, None], c.vel[:, 0], v)
            v = np.where(hold[:, None], kk.vel[:, 0], v)
            drib = np.where(go, c.dribble[:, 0] & ~fire, drib) | (hold & ~fire)
            kick = np.where(fire, power, kick)
            lob = fire & ~has
            v = self._keep_in(pos, yaw, v, box_lo, box_hi, view.vel[:, k, :2])
        return v, kick, lob, drib

    def _keep_in(self, pos, yaw, v, lo, hi, actual) -> np.ndarray:
        """(B, 3) command ``v`` with no part out of the box [lo, hi] near its sides
        (`kernels.keep_in_rows`)."""
        out = np.empty(v.shape)
        K.keep_in_rows(np.ascontiguousarray(pos), np.ascontiguousarray(yaw), np.ascontiguousarray(v), lo, hi,
                       float(self.robot.max_speed), out)
        return out

    def taker_command(self, view: TeamView, b: Belief, f: np.ndarray, i: np.ndarray) -> tuple[np.ndarray, ...]:
        """Our set piece's taker (robot i of field f, M rows): (M, 3) command, (M,) kick.
        Round the ball (`line_up`) to behind it, facing where the ball goes: 1.2 m past the
        receiver towards the goal (it runs onto it), a volley receiver's kick point, without
        a receiver the goal, at a kickoff forwards and aside; once the receiver is ready
        (at its spot; a volley receiver also facing its aim) or after 4 s, in onto the ball,
        kicker armed, dribbler off: one kick, never a carry. While the ball moves it backs
        off to 1.2 m."""
        fs, rb = self.fs, self.robot
        M = len(f)
        pos, yaw, ball = view.pos[f, i], view.yaw[f, i], b.ball[f, i]
        row = self._mine_rows()[f, i]
        recv = self.sp_receiver[row]
        spot, clock, aim = self.sp_spot[row], self.sp_clock[row], self.sp_aim[row]
        has = recv >= 0
        r = np.maximum(recv, 0)
        mate = b.mates[f, i, r]
        phase = view.phase[f]
        kickoff, corner = phase == KICKOFF, phase == CORNER
        goal = np.array([fs.half_length, 0.0])
        lead = np.where((corner | (mate[:, 0] > fs.half_length - 4.0))[:, None], 0.0, 1.2) * unit(goal - mate)
        tgt = np.where(has[:, None], mate + lead, goal)
        tgt = np.where((kickoff & has)[:, None], ball + np.array([1.0, 1.2]), tgt)
        volley = self.sp_volley[row] & has
        tgt = np.where(volley[:, None], spot + 0.3 * unit(aim - spot), tgt)
        dist = norm(tgt - ball)
        v_arrive = np.sqrt(2.0 ** 2 + 2 * BALL_DECEL * dist)
        power = np.where(volley, np.clip((v_arrive - rb.min_kick_speed) / (rb.flat_kick_speed - rb.min_kick_speed),
                                         0.02, 1.0), np.where(has, roll_power(dist + 1.0, rb), 0.5))
        power = np.where(kickoff, roll_power(1.8, rb), power)
        u = unit(tgt - ball)
        r_yaw = view.yaw[f, r]
        set_up = (norm(mate - spot) < 0.3) & (np.abs(bh.wrap(bh.heading_to(spot, aim) - r_yaw)) < np.radians(10))
        ready = ~has | np.where(volley, set_up, norm(mate - spot) < 0.7) | (clock > 4.0) | kickoff
        moving = norm(b.ball_vel[f, i]) > 0.2
        target, face, speed, brake, engaged = self.line_up(pos, yaw, ball, u, bh.heading_to(ball, tgt),
                                                           ready & ~moving)
        rel = pos - ball
        target = np.where(moving[:, None], ball + unit(rel) * 1.2, target)
        face = np.where(moving, bh.heading_to(pos, ball), face)
        speed = np.where(moving, 0.6, speed)
        v = drive(pos, yaw, target, face, rb, max_speed=speed, brake=brake)
        return v, np.where(engaged, power, -1.0)

    @staticmethod
    def line_up(pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray, u: np.ndarray, face: np.ndarray, go: np.ndarray
                ) -> tuple[np.ndarray, ...]:
        """How a robot gets behind the still ``ball`` (M, 2) for a kick along ``u`` (M, 2,
        unit), facing ``face`` (M,) rad: to a spot 0.8 m behind the ball, round it by a
        waypoint 0.9 m beside it when the way passes within 0.7 m of it; on the line but not
        yet facing the kick, it holds and turns; lined up and facing, on ``go`` (once within
        0.6 m it goes on) in along the line at 0.9 m/s. Returns the `drive` target (M, 2),
        face, max_speed, brake (M,) and (M,) whether it is stepping in."""
        rel = pos - ball
        back = -(rel * u).sum(-1)                                 # how far behind the ball along the kick
        lateral = np.abs(rel[:, 0] * u[:, 1] - rel[:, 1] * u[:, 0])
        pre = ball - u * 0.8
        side = np.stack([-u[:, 1], u[:, 0]], -1)
        sgn = np.sign((rel * side).sum(-1) + 1e-9)[:, None]
        detour = (point_to_segment(ball, pos, pre) < 0.7) & (back < 0.3)
        target = np.where(detour[:, None], ball + side * sgn * 0.9 - u * 0.3, pre)
        speed = np.ones(len(pos))
        brake = np.where(detour, 20.0, 3.0)
        aligned = np.abs(bh.wrap(face - yaw)) < np.radians(5)
        in_line = (back > 0.2) & (back < 1.0) & (lateral < 0.08 + 0.05 * np.maximum(back - 0.3, 0.0))
        engaged = in_line & aligned & (go | (back < 0.6))
        hold = in_line & ~aligned
        target = np.where(hold[:, None], ball - u * np.maximum(back, 0.5)[:, None], target)
        target = np.where(engaged[:, None], ball - u * 0.1, target)
        speed = np.where(hold | engaged, 0.3, speed)
        brake = np.where(hold | engaged, 3.0, brake)
        return target, face, speed, brake, engaged

    def _others(self) -> np.ndarray:
        """(B, n, n) bool: robot j is not robot i (cached)."""
        if getattr(self, "_others_shape", None) != (self.B, self.n):
            self._others_cache = np.broadcast_to(~np.eye(self.n, dtype=bool)[None], (self.B, self.n, self.n))
            self._others_shape = (self.B, self.n)
        return self._others_cache

    def _mine_rows(self) -> np.ndarray:
        """(B, n) each robot's picture row (cached per picture layout)."""
        key = (self.B, self.n, self.F)
        if getattr(self, "_rows_key", None) != key:
            B, n = self.B, self.n
            rows = np.arange(B)[:, None] * n + np.arange(n)[None] if self.F != B else \
                np.broadcast_to(np.arange(B)[:, None], (B, n))
            self._rows_cache, self._rows_key = rows, key
        return self._rows_cache

    @staticmethod
    def _side_step(pos: np.ndarray, ball: np.ndarray, behind: np.ndarray) -> np.ndarray:
        """A waypoint 0.7 m beside the ball, on the robot's side, to go round it."""
        u = unit(behind - ball)
        side = np.stack([-u[..., 1], u[..., 0]], -1)
        s = np.sign(((pos - ball) * side).sum(-1) + 1e-9)[..., None]
        return ball + side * s * 0.7 + u * 0.3

    # ------------------------------------------------------------------ rule filters
    def obey_rules(self, view: TeamView, vel: np.ndarray, role: np.ndarray) -> np.ndarray:
        """The rule filters, last (`_boxes`, then their set piece's circle)."""
        pos = view.pos
        lo, hi = self._boxes(view, role)
        out = np.empty(vel.shape)
        keep_out_boxes(pos, vel, np.cos(view.yaw), np.sin(view.yaw), np.ascontiguousarray(view.vel[..., :2]), lo, hi,
                       2.0, self.robot.max_speed, self.robot.max_accel, out)
        # Off the ball: at our set piece everyone but the taker (nobody else puts it in play),
        # in play the barred taker (no second touch), `OFF_BALL` m.
        setpiece = (view.phase != PLAY) & (view.phase != DROPPED_BALL)
        own_sp = setpiece & (view.restart_ours > 0)
        barred = self.barred >= 0
        off = None
        if own_sp.any() or barred.any():
            off = (own_sp[:, None] & (role != TAKER)) | (np.arange(self.n)[None] == self.barred[self._mine_rows()])
        if off is not None and off.any():
            f = np.flatnonzero(off.any(1))
            centre = np.where(off[f, :, None], self.belief.ball[f], 1e6)
            sub = np.empty((len(f), self.n, 3))
            keep_out_circles(pos[f], out[f], np.cos(view.yaw[f]), np.sin(view.yaw[f]),
                             np.ascontiguousarray(view.vel[f, :, :2]), centre, OFF_BALL, self.robot.max_accel, sub)
            out[f] = sub
        opp_sp = setpiece & (view.restart_ours < 0)
        if opp_sp.any():
            f = np.flatnonzero(opp_sp)
            out[f] = respect_their_circle(pos[f], view.yaw[f], out[f], view.vel[f, :, :2],
                                          np.ascontiguousarray(self.belief.ball[f]), self.robot)
        return out

    def _geometry(self) -> np.ndarray:
        """(8, 2, 2) [lo, hi] corners of the boxes of `_boxes` (m, team frame), cached per field."""
        fs = self.fs
        if getattr(self, "_geom_key", None) == fs:
            return self._geom
        hl, m = fs.half_length, AREA_MARGIN
        w = fs.goal_width / 2 + 0.8
        boxes = [[[KICKOFF_LINE, -1e3], [1e4, 1e4]], [[TAKER_LINE, -1e3], [1e4, 1e4]],
                 [[-hl - 10.0, -w], [-hl + 0.05, w]], [[hl - 0.05, -w], [hl + 10.0, w]]]
        for side in (-1.0, 1.0):
            for depth, width in ((fs.goal_area_depth, fs.goal_area_width), (fs.penalty_area_depth, fs.penalty_area_width)):
                lo, hi = [hl - depth - m, -width / 2 - m], [hl + 3.0, width / 2 + m]
                if side < 0:
                    lo, hi = [-hi[0], lo[1]], [-lo[0], hi[1]]
                boxes.append([lo, hi])
        self._geom, self._geom_key = np.array(boxes, float), fs
        return self._geom

    def _boxes(self, view: TeamView, role: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(8, B, n, 2) lo and hi corners of the boxes each robot keeps out of (far away where
        one does not apply): until a kickoff is in play the opponents' half (beyond
        `KICKOFF_LINE`; our kickoff's taker `TAKER_LINE`); behind either goal; with the area
        rules both goal areas for the field players (the keeper may be in its own), the
        opponents' for the keeper too; a penalty area for all field players but the ball
        robot (the one going for it, a set piece's receiver, or while nobody goes for it the
        nearest), and for a robot that has been in it `AREA_STAY` s. Our set piece's taker
        is exempt from the areas until the ball is in play."""
        r, fs = self.rules, self.fs
        B, n = self.B, self.n
        pos = view.pos
        apply = np.zeros((8, B, n), bool)
        apply[2:4] = True
        if r is not None and r.kickoff_positions:
            kick = (view.phase == KICKOFF)[:, None]
            taker = (role == TAKER) & (view.restart_ours > 0)[:, None]
            apply[0] = kick & ~taker
            apply[1] = kick & taker
        if r is not None and r.area_rules:
            hl = fs.half_length
            in_pa = (np.abs(pos[..., 0]) > hl - fs.penalty_area_depth) & (
                np.abs(pos[..., 1]) < fs.penalty_area_width / 2)
            field = self.field_player[None]
            keeper = ~field & (pos[..., 0] < 0)
            self.pa_clock = np.where(in_pa & ~keeper, self.pa_clock + view.dt, 0.0)
            exempt = (role == TAKER) & (view.phase != PLAY)[:, None]
            ball_robot = role == CHASER
            nobody = ~ball_robot.any(1)
            if nobody.any():
                d_ball = np.where(field, norm(pos - self.belief.ball), np.inf)
                nearest = np.arange(n)[None] == np.argmin(d_ball, 1)[:, None]
                ball_robot = ball_robot | (nobody[:, None] & nearest & field)
            ball_robot = ball_robot | (role == VOLLEY) | (role == RECEIVER)
            free = (ball_robot & (self.pa_clock < AREA_STAY)) | exempt
            apply[4] = field & ~exempt
            apply[5] = field & ~free
            apply[6] = ~exempt
            apply[7] = field & ~free
        g = self._geometry()
        lo = np.where(apply[..., None], g[:, None, None, 0], 1e4)
        hi = np.where(apply[..., None], g[:, None, None, 1], 1e4 + 1.0)
        return lo, hi


__all__ = ["StyleTeam", "Picture", "Belief", "ROLE_NAMES", "KEEPER", "CHASER", "SWEEPER", "SUPPORT", "SHAPE", "TAKER",
           "RECEIVER", "BLOCK", "SHOT", "PASS", "CLEAR", "DRIBBLE", "roll", "norm", "unit"]
