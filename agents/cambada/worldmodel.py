"""Each robot's own belief of itself, the ball, its teammates and the opponents.

Arrays carry a field dimension B and an *observer* dimension (the robot whose belief it
is): ``ball`` (B, n, 2), ``mates`` (B, n, n, 2) (observer, teammate), and so on. A belief is
built from the robot's own perception and from its teammates' radio reports
(`soccer_env.comms.TeamRadio`):

* **Ball integration** (docs/domain.md §3.5): a robot that does not see the ball takes its
  teammates' reports no older than ``staleness`` s, computes their mean and standard
  deviation, discards outliers (farther than max(2 std, 0.5 m) from the mean) and uses the
  report of the remaining teammate closest to the ball; the goalie's report is used only
  when no field player reports. The same check validates a robot's own ball: when at
  least two consistent teammates disagree with it by more than ``fake_ball_distance``, it
  is rejected as a fake ball.
* **Teammates** (belief exchange): the robot's own last sighting of a teammate and the
  teammate's last radio report (its own localisation), each extrapolated with its velocity
  to now and fused by inverse variance: a sighting's std is ``sight_noise`` (base + per
  metre, the perception's noise), a report's ``report_std``, and both grow with age by
  unmodelled acceleration. With exact perception the sighting wins; a teammate neither
  seen nor heard for ``staleness`` s counts as not playing (``mate_ok`` False).
  ``sight_noise`` is per field (B, 2): the env's sensing section in force
  (``TeamView.sensing_noise``), passed to every `WorldModel.update`.

The perception is the env's (``TeamView.perception``; `soccer_env.partial.full_perception`
without the sensing section). With full perception and a lossless radio every robot's
belief is the true state.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from agents.cambada.kernels import integrate_ball

from soccer_env.perception import Perception  # noqa: F401  (re-exported: the class lives with the model)

# Radio message layout (float vector) sent by every robot each radio period.
MSG = {name: i for i, name in enumerate(
    ("x", "y", "yaw", "vx", "vy", "ball_x", "ball_y", "ball_vx", "ball_vy", "sees_ball", "role", "pass_flag",
     "pass_target", "time_to_ball"))}
MSG_SIZE = len(MSG)
_BALL_COLUMNS = np.array([MSG[k] for k in ("x", "y", "ball_x", "ball_y", "ball_vx", "ball_vy", "sees_ball")], np.int64)
"""The packet columns `kernels.integrate_ball` reads."""


def _finite(x: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(x), x, 0.0)


def _drift_var(age: np.ndarray, accel: float = 4.0) -> np.ndarray:
    """Variance (m^2) an estimate gains in ``age`` s from unmodelled acceleration (m/s^2)."""
    return (0.5 * accel * _finite(age) ** 2) ** 2 + np.where(np.isfinite(age), 0.0, np.inf)


def fuse(p1: np.ndarray, var1: np.ndarray, p2: np.ndarray, var2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverse-variance fusion of two position estimates (..., 2) with variances (...) m^2;
    an infinite variance means "no estimate". Returns the fused position (``p1`` where
    neither exists) and whether ``p1`` weighs at least as much as ``p2``."""
    w1 = np.where(np.isfinite(var1), 1.0 / np.maximum(var1, 1e-12), 0.0)
    w2 = np.where(np.isfinite(var2), 1.0 / np.maximum(var2, 1e-12), 0.0)
    tot = w1 + w2
    out = np.where((tot > 0)[..., None], (w1[..., None] * p1 + w2[..., None] * p2) / np.maximum(tot, 1e-300)[..., None],
                   p1)
    return out, w1 >= w2


class WorldModel:
    """Beliefs of the n robots of a team on B fields (see module doc)."""

    def __init__(self, num_fields: int, n: int, m: int, staleness: float = 2.0, fake_ball_distance: float = 1.0,
                 goalie: int | None = 0, sight_noise: Any = (0.0, 0.0), report_std: float = 0.02) -> None:
        self.B, self.n, self.m = num_fields, n, m
        self.staleness, self.fake_ball_distance, self.goalie = staleness, fake_ball_distance, goalie
        self.report_std = report_std
        self.set_sight_noise(sight_noise)
        self.ball = np.zeros((num_fields, n, 2))
        self.ball_vel = np.zeros((num_fields, n, 2))
        self.ball_known = np.zeros((num_fields, n), bool)
        self.mates = np.zeros((num_fields, n, n, 2))
        self.mate_yaw = np.zeros((num_fields, n, n))
        self.mate_vel = np.zeros((num_fields, n, n, 2))
        self.mate_ok = np.zeros((num_fields, n, n), bool)
        self.opps = np.zeros((num_fields, n, m, 2))
        self.pos = np.zeros((num_fields, n, 2))
        self.yaw = np.zeros((num_fields, n))
        self.vel = np.zeros((num_fields, n, 2))

    def set_sight_noise(self, sight_noise: Any) -> None:
        """The sighting noise model: (base m, per metre m/m), one pair or (B, 2) per field."""
        noise = np.asarray(sight_noise, dtype=float)
        if noise.shape == (self.B, 2):
            self.sight_noise = noise.copy()
        elif noise.shape == (2,):
            self.sight_noise = np.broadcast_to(noise, (self.B, 2)).copy()
        else:
            raise ValueError(f"sight_noise must be (base, per_m) or ({self.B}, 2) per field, got shape {noise.shape}")
        self._exact = ~self.sight_noise.any(-1)  # (B,) fields whose sightings are exact
        self._all_exact = bool(self._exact.all())

    def update(self, seen: Perception, inbox: np.ndarray, age: np.ndarray, sight_noise: Any = None) -> None:
        """Fuse this cycle's perception with the radio ``inbox`` (B, recv, send, K), ``age``
        (B, recv, send) s; ``sight_noise`` (B, 2) the sighting noise in force (None: keep).
        The reference of the world-model part of `kernels_perceive.perceive_cycle`
        (`CambadaTeam._perceive`, which writes these arrays into its buffers in place)."""
        if sight_noise is not None:
            self.set_sight_noise(sight_noise)
        self.pos, self.yaw, self.vel = seen.pos, seen.yaw, seen.vel
        self.seen = seen
        self._age = age
        fresh = age <= self.staleness  # (B, recv, send)
        # Teammates (belief exchange): the robot's own sighting (now, or ``mate_age`` s ago)
        # and the teammate's last report (``age`` s old), each extrapolated with its velocity
        # to now and fused by inverse variance (`fuse`); older than ``staleness`` from both
        # means not playing. Self is always known.
        if seen.mate_age is None and self._all_exact and bool(seen.sees_mate.all()):
            # Full, exact perception (the default): every teammate is seen exactly.
            self.mates, self.mate_yaw, self.mate_vel = seen.mates, seen.mate_yaw, seen.mate_vel
            self.mate_ok = np.ones(seen.sees_mate.shape, bool)
        else:
            self._fuse_mates(seen, inbox, age, np.eye(self.n, dtype=bool)[None])
        sees_opp = seen.sees_opp
        self.opps = seen.opps if sees_opp.all() else np.where(sees_opp[..., None], seen.opps, self.opps)
        self._integrate_ball(seen, inbox, fresh)

    def _fuse_mates(self, seen: Perception, inbox: np.ndarray, age: np.ndarray, eye: np.ndarray) -> None:
        """Teammates from the robot's sightings and the radio reports, fused (module doc)."""
        seen_age = np.where(seen.sees_mate, 0.0, np.inf) if seen.mate_age is None else seen.mate_age
        seen_age = np.where(eye, 0.0, seen_age)
        rep_age = np.where(eye, np.inf, age)
        s_pos = seen.mates + seen.mate_vel * _finite(np.minimum(seen_age, self.staleness))[..., None]
        r_vel = inbox[..., [MSG["vx"], MSG["vy"]]]
        r_pos = inbox[..., [MSG["x"], MSG["y"]]] + r_vel * _finite(np.minimum(rep_age, self.staleness))[..., None]
        d = np.linalg.norm(seen.mates - self.pos[:, :, None, :], axis=-1)
        base, per_m = self.sight_noise[:, 0, None, None], self.sight_noise[:, 1, None, None]
        s_var = (base + per_m * d) ** 2 + _drift_var(seen_age)
        r_var = self.report_std**2 + _drift_var(rep_age)
        s_var = np.where(seen_age <= self.staleness, s_var, np.inf)
        r_var = np.where(rep_age <= self.staleness, r_var, np.inf)
        self.mates, by_sight = fuse(s_pos, s_var, r_pos, r_var)
        if self._exact.any():  # an exact sighting is the truth: no fusion (fields without noise)
            exact = (seen.sees_mate | eye) & self._exact[:, None, None]
            self.mates = np.where(exact[..., None], seen.mates, self.mates)
            by_sight = by_sight | exact
        self.mate_yaw = np.where(by_sight, seen.mate_yaw, inbox[..., MSG["yaw"]])
        self.mate_vel = np.where(by_sight[..., None], seen.mate_vel, r_vel)
        self.mate_ok = np.isfinite(s_var) | np.isfinite(r_var)

    def _integrate_ball(self, seen: Perception, inbox: np.ndarray, fresh: np.ndarray) -> None:
        """The ball belief (``ball``, ``ball_vel``, ``ball_known``): the robot's own sighting
        unless it is fake (at least two consistent recent reports disagree by more than
        ``fake_ball_distance``), else the report of the inlier reporter closest to the ball it
        reports, else the last belief. Compiled (`kernels.integrate_ball`), bit for bit equal
        to the numpy reference `_integrate_numpy`; that one runs for 8 or more robots (numpy
        sums those pairwise)."""
        if self.n >= 8:
            return self._integrate_numpy(seen, inbox, fresh)
        ball, vel = self.ball.copy(), self.ball_vel.copy()
        known = np.empty((self.B, self.n), bool)
        integrate_ball(inbox, self._age, float(self.staleness), -1 if self.goalie is None else int(self.goalie),
                       seen.sees_ball, seen.ball, seen.ball_vel, float(self.fake_ball_distance), _BALL_COLUMNS,
                       ball, vel, known)
        self.ball, self.ball_vel, self.ball_known = ball, vel, known

    def _integrate_numpy(self, seen: Perception, inbox: np.ndarray, fresh: np.ndarray) -> None:
        """The numpy reference of `_integrate_ball`."""
        reports = inbox[..., [MSG["ball_x"], MSG["ball_y"]]]  # (B, recv, send, 2)
        rvel = inbox[..., [MSG["ball_vx"], MSG["ball_vy"]]]
        ok = fresh & (inbox[..., MSG["sees_ball"]] > 0.5)
        if self.goalie is not None and self.n > 1:  # the goalie's report is the least trusted
            field_ok = ok.copy()
            field_ok[..., self.goalie] = False
            ok = np.where(field_ok.any(-1, keepdims=True), field_ok, ok)
        cnt = ok.sum(-1)
        mean = (reports * ok[..., None]).sum(-2) / np.maximum(cnt, 1)[..., None]
        var = (((reports - mean[..., None, :]) ** 2).sum(-1) * ok).sum(-1) / np.maximum(cnt, 1)
        tol = np.maximum(2 * np.sqrt(var), 0.5)
        inlier = ok & (np.linalg.norm(reports - mean[..., None, :], axis=-1) <= tol[..., None])
        # The inlier reporter closest to the ball it reports (its own estimate is the best).
        sender_pos = inbox[..., [MSG["x"], MSG["y"]]]
        d = np.where(inlier, np.linalg.norm(sender_pos - reports, axis=-1), np.inf)
        best = np.argmin(d, axis=-1)
        have = np.isfinite(np.take_along_axis(d, best[..., None], -1)[..., 0])
        team_ball = np.take_along_axis(reports, best[..., None, None], -2)[..., 0, :]
        team_vel = np.take_along_axis(rvel, best[..., None, None], -2)[..., 0, :]
        # Fake-ball check of the robot's own ball against at least two consistent teammates.
        recent = inlier & (self._age <= 0.25)  # a ball teleported by the referee outdates older reports
        cnt_r = recent.sum(-1)
        mean_r = (reports * recent[..., None]).sum(-2) / np.maximum(cnt_r, 1)[..., None]
        fake = seen.sees_ball & (cnt_r >= 2) & (np.linalg.norm(seen.ball - mean_r, axis=-1) > self.fake_ball_distance)
        own = seen.sees_ball & ~fake
        self.ball = np.where(own[..., None], seen.ball, np.where(have[..., None], team_ball, self.ball))
        self.ball_vel = np.where(own[..., None], seen.ball_vel, np.where(have[..., None], team_vel, self.ball_vel))
        self.ball_known = own | have

    def message(self, role: np.ndarray, pass_flag: np.ndarray, pass_target: np.ndarray,
                time_to_ball: np.ndarray) -> np.ndarray:
        """(B, n, MSG_SIZE) radio messages of every robot: its own pose, the ball as it
        perceives it itself (not its fused belief, so that beliefs cannot echo each other),
        its role, pass flag and target and its predicted time to the ball. The reference of
        `kernels_perceive.message_rows` (`CambadaTeam._broadcast`)."""
        out = np.zeros((self.B, self.n, MSG_SIZE))
        out[..., MSG["x"]], out[..., MSG["y"]] = self.pos[..., 0], self.pos[..., 1]
        out[..., MSG["yaw"]] = self.yaw
        out[..., MSG["vx"]], out[..., MSG["vy"]] = self.vel[..., 0], self.vel[..., 1]
        seen = self.seen
        out[..., MSG["ball_x"]], out[..., MSG["ball_y"]] = seen.ball[..., 0], seen.ball[..., 1]
        out[..., MSG["ball_vx"]], out[..., MSG["ball_vy"]] = seen.ball_vel[..., 0], seen.ball_vel[..., 1]
        out[..., MSG["sees_ball"]] = seen.sees_ball
        out[..., MSG["role"]] = role
        out[..., MSG["pass_flag"]] = pass_flag
        out[..., MSG["pass_target"]] = pass_target
        out[..., MSG["time_to_ball"]] = time_to_ball
        return out
