"""Compiled (numba) kernels of CAMBADA's perception phase, fused (issue 17).

`perceive_cycle` (any perception) and `perceive_full` (a full perception,
`soccer_env.partial.FullPerception`, whose per-observer arrays it spreads from the truth
itself, `spread_truth`) do in one call, through `_perceive_core`, what
`CambadaTeam._perceive_reference` does with a chain of numpy calls and smaller kernels,
before the roles are assigned:

* the world-model update (`worldmodel.WorldModel.update`): the sighting noise in force
  (`WorldModel.set_sight_noise`), the teammates (the full, exact perception copied, or the
  sightings and radio reports fused by inverse variance, `WorldModel._fuse_mates` and
  `worldmodel.fuse`), the opponents' last sightings, the ball belief (`kernels.integrate_ball`);
* the cycle's shared inputs (`cycle.Cycle.build`: `kernels.cycle_estimates`) and the
  cached properties later phases read (`Cycle.goal_counts`, `Cycle.near_dribble_limit`,
  `Cycle.kickoff_line`, `Cycle.their_circle`);
* the times to the ball each robot knows (`CambadaTeam._times`: `kernels_roles.times_belief`,
  `times_implicit` or `times_explicit` by the coordination strategy);
* the coach (`positioning.Coach.update`: `kernels_support.coach_rows`).

`message_rows` builds the radio messages (`WorldModel.message`) and the own times to the
ball `CambadaTeam._broadcast` announces.

Every output goes into two flat buffers (float64, bool) allocated once per
`CambadaTeam.reset` (the shapes are fixed between resets; `cycle.CycleBuffers` holds them
and the named views, `FLOAT_BUFFERS` / `BOOL_BUFFERS` their layout), so the call takes few
arguments. The float operations are the references' in the same order (the rules of
`agents.cambada.kernels`: sums of at most 7 terms left to right, ``sqrt`` / ``hypot`` as
numpy gives them here, no ``arctan2``), so the results are equal bit for bit;
tests/test_cambada_fused_perceive.py compares `perceive_cycle` and `perceive_full` with
`CambadaTeam._perceive_reference` and `message_rows` with `WorldModel.message`, on random
inputs and on every call of short games. The references stay the numpy code next to their
callers. numba's cache sees this file only: after a change to a kernel called here
(`kernels.integrate_ball`, `kernels.cycle_estimates`, the ``times_*`` of `kernels_roles`,
`kernels_support.coach_rows`) delete the ``*.nbi`` / ``*.nbc`` files (docs/cambada.md).

Units: m, s, rad, m/s, team frame (x towards the goal attacked), as the references.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from agents.cambada.kernels import cycle_estimates, integrate_ball
from agents.cambada.kernels_roles import times_belief, times_explicit, times_implicit
from agents.cambada.kernels_support import coach_rows

_jit = numba.njit(cache=True, nogil=True, fastmath=False)

# Layout of the argument ``consts`` (float64) of `perceive_cycle` / `perceive_full`.
C_STALENESS, C_FAKE, C_REPORT_VAR, C_FAR, C_GOAL_X, C_GUARD, C_DRIBBLE_LINE, C_DT, C_PERIOD, C_SIZE = range(10)
# Layout of ``iconsts`` (int64).
(I_GOALIE, I_PLAY, I_DROPPED, I_KICKOFF, I_NEED, I_DRIBBLE, I_KICKOFF_RULE, I_STRATEGY, I_HAS_BALL_AGE,
 I_HAS_MATE_AGE, I_HAS_OPP_AGE, I_SIZE) = range(12)
# Rows of the (B,) bool buffer ``flags``, the (B, n) bool ``robot_flags``, the (B, n, 2) ``balls``.
F_OWN_SP, F_OPP_SP, F_GOAL_OPEN, F_KICKOFF_LINE, F_EXACT = range(5)
R_GOAL_OPEN_OWN, R_GOAL_COUNTS, R_NEAR_DRIBBLE, R_BALL_KNOWN = range(4)
V_BALL, V_CIRCLE, V_WM_BALL, V_WM_BALL_VEL = range(4)
# Packet columns of ``cols`` (int64): x, y, yaw, vx, vy, time_to_ball, then the seven of
# `worldmodel._BALL_COLUMNS` (x, y, ball_x, ball_y, ball_vx, ball_vy, sees_ball).
P_X, P_Y, P_YAW, P_VX, P_VY, P_TIME = range(6)

FLOAT_BUFFERS = ("sight_noise", "mates", "mate_yaw", "mate_vel", "wm_opps", "balls", "opps", "team_vecs", "team_opps",
                 "obstacles", "times", "seen_ball", "seen_ball_vel", "seen_mates", "seen_mate_yaw", "seen_mate_vel",
                 "seen_opps")
BOOL_BUFFERS = ("mate_ok", "robot_flags", "flags", "opp_known", "team_known", "obstacle_ok", "fresh", "known",
                "sees_ball", "sees_mate", "sees_opp")
"""The kernels' output arrays in the order they lie in the flat float64 and bool buffers
(`buffer_shapes`, `cycle.CycleBuffers`): the world model's (sight noise, teammates,
opponents, in ``balls`` its ball), the cycle's, the times, and a full perception's
per-observer arrays (``seen_*``, ``sees_*``: all True)."""


def buffer_shapes(B: int, n: int, m: int) -> dict[str, tuple[int, ...]]:
    """The shape of every array of `FLOAT_BUFFERS` and `BOOL_BUFFERS` for B fields, n robots
    and m opponents (as `_carve_float` / `_carve_bool` cut them)."""
    return {"sight_noise": (B, 2), "mates": (B, n, n, 2), "mate_yaw": (B, n, n), "mate_vel": (B, n, n, 2),
            "wm_opps": (B, n, m, 2), "balls": (4, B, n, 2), "opps": (B, n, m, 2), "team_vecs": (2, B, 2),
            "team_opps": (B, m, 2), "obstacles": (B, n, n + m, 2), "times": (B, n, n), "seen_ball": (B, n, 2),
            "seen_ball_vel": (B, n, 2), "seen_mates": (B, n, n, 2), "seen_mate_yaw": (B, n, n),
            "seen_mate_vel": (B, n, n, 2), "seen_opps": (B, n, m, 2),
            "mate_ok": (B, n, n), "robot_flags": (4, B, n), "flags": (5, B), "opp_known": (B, n, m),
            "team_known": (B, m), "obstacle_ok": (B, n, n + m), "fresh": (B, n, n), "known": (B, n, n),
            "sees_ball": (B, n), "sees_mate": (B, n, n), "sees_opp": (B, n, m)}


def buffer_offsets(B: int, n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """(len + 1,) int64 start offsets of the `FLOAT_BUFFERS` and the `BOOL_BUFFERS` in their
    flat buffers (the last entry: the buffer's size)."""
    shapes = buffer_shapes(B, n, m)
    out = []
    for names in (FLOAT_BUFFERS, BOOL_BUFFERS):
        sizes = [int(np.prod(shapes[k])) for k in names]
        out.append(np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64))
    return out[0], out[1]


@_jit
def _finite(x):
    return x if math.isfinite(x) else 0.0


@_jit
def _drift_var(age):
    """`worldmodel._drift_var` (accel 4 m/s^2) of one age, s -> m^2."""
    a = _finite(age)
    t = 2.0 * (a * a)  # (0.5 * accel) * age ** 2
    return t * t + (0.0 if math.isfinite(age) else np.inf)


@_jit
def _weight(var):
    """`worldmodel.fuse`'s weight of one variance (0 for none)."""
    return 1.0 / max(var, 1e-12) if math.isfinite(var) else 0.0


@_jit
def _fuse_mates_rows(pos, seen_mates, seen_yaw, seen_vel, sees_mate, mate_age, has_mate_age, inbox, age, noise,
                     exact, staleness, report_var, cols, mates, mate_yaw, mate_vel, mate_ok):
    """`WorldModel._fuse_mates`: each teammate from the robot's sighting (``mate_age`` (B, n,
    n) s old, or now where seen without ages) and the teammate's last report (``age`` s old),
    extrapolated to now and fused by inverse variance (`worldmodel.fuse`); exact sightings
    (``exact`` (B,) fields without noise) taken as they are. Writes mates (B, n, n, 2),
    mate_yaw (B, n, n), mate_vel (B, n, n, 2), mate_ok (B, n, n)."""
    B, n = sees_mate.shape[0], sees_mate.shape[1]
    cx, cy, cyaw, cvx, cvy = cols[P_X], cols[P_Y], cols[P_YAW], cols[P_VX], cols[P_VY]
    for b in range(B):
        base, per_m = noise[b, 0], noise[b, 1]
        for i in range(n):
            for j in range(n):
                eye = i == j
                if eye:
                    s_age = 0.0
                elif has_mate_age:
                    s_age = mate_age[b, i, j]
                else:
                    s_age = 0.0 if sees_mate[b, i, j] else np.inf
                r_age = np.inf if eye else age[b, i, j]
                sk = _finite(min(s_age, staleness))
                rk = _finite(min(r_age, staleness))
                smx, smy = seen_mates[b, i, j, 0], seen_mates[b, i, j, 1]
                svx, svy = seen_vel[b, i, j, 0], seen_vel[b, i, j, 1]
                spx, spy = smx + svx * sk, smy + svy * sk
                rvx, rvy = inbox[b, i, j, cvx], inbox[b, i, j, cvy]
                rpx, rpy = inbox[b, i, j, cx] + rvx * rk, inbox[b, i, j, cy] + rvy * rk
                dx, dy = smx - pos[b, i, 0], smy - pos[b, i, 1]
                d = math.sqrt(dx * dx + dy * dy)
                sd = base + per_m * d
                s_var = sd * sd + _drift_var(s_age)
                r_var = report_var + _drift_var(r_age)
                if not s_age <= staleness:
                    s_var = np.inf
                if not r_age <= staleness:
                    r_var = np.inf
                w1, w2 = _weight(s_var), _weight(r_var)
                tot = w1 + w2
                if tot > 0:
                    den = max(tot, 1e-300)
                    fx, fy = (w1 * spx + w2 * rpx) / den, (w1 * spy + w2 * rpy) / den
                else:
                    fx, fy = spx, spy
                by_sight = w1 >= w2
                if exact[b] and (sees_mate[b, i, j] or eye):
                    fx, fy = smx, smy
                    by_sight = True
                mates[b, i, j, 0], mates[b, i, j, 1] = fx, fy
                if by_sight:
                    mate_yaw[b, i, j] = seen_yaw[b, i, j]
                    mate_vel[b, i, j, 0], mate_vel[b, i, j, 1] = svx, svy
                else:
                    mate_yaw[b, i, j] = inbox[b, i, j, cyaw]
                    mate_vel[b, i, j, 0], mate_vel[b, i, j, 1] = rvx, rvy
                mate_ok[b, i, j] = math.isfinite(s_var) or math.isfinite(r_var)


@_jit
def spread_truth(pos, yaw, vel, ball_pos, ball_vel, opp_pos, ball, ball_v, mates, mate_yaw, mate_vel, opps):
    """The per-observer arrays of a full perception (`soccer_env.partial.FullPerception`) from
    its sources: pos (B, n, 2), yaw (B, n), vel (B, n, 2), ball_pos / ball_vel (B, >= 2),
    opp_pos (B, m, 2) repeated for every observer into ball / ball_v (B, n, 2), mates
    (B, n, n, 2), mate_yaw (B, n, n), mate_vel (B, n, n, 2), opps (B, n, m, 2)."""
    B, n = yaw.shape
    m = opp_pos.shape[1]
    for b in range(B):
        for i in range(n):
            for a in range(2):
                ball[b, i, a], ball_v[b, i, a] = ball_pos[b, a], ball_vel[b, a]
            for j in range(n):
                mates[b, i, j, 0], mates[b, i, j, 1] = pos[b, j, 0], pos[b, j, 1]
                mate_yaw[b, i, j] = yaw[b, j]
                mate_vel[b, i, j, 0], mate_vel[b, i, j, 1] = vel[b, j, 0], vel[b, j, 1]
            for k in range(m):
                opps[b, i, k, 0], opps[b, i, k, 1] = opp_pos[b, k, 0], opp_pos[b, k, 1]


@_jit
def _perceive_core(pos, yaw, vel, sees_ball, seen_ball, seen_ball_vel, ball_age, seen_mates, seen_mate_yaw,
                   seen_mate_vel, sees_mate, mate_age, sees_opp, seen_opps, opp_age, inbox, age, noise, phase,
                   restart_ours, touched, carried, view_vel, view_pos, consts, iconsts, cols, prm, announced,
                   field_player, table, coach_clock, positioning, sight_noise, wm_mates, wm_mate_yaw, wm_mate_vel,
                   mate_ok, wm_opps, balls, robot_flags, flags, opps, opp_known, team_vecs, team_opps, team_known,
                   obstacles, obstacle_ok, fresh, times, known):
    """One perception cycle (module doc), in place.

    Inputs: the perception (`soccer_env.perception.Perception`: pos (B, n, 2), yaw (B, n),
    vel (B, n, 2), sees_ball (B, n), seen_ball / seen_ball_vel (B, n, 2), ball_age (B, n),
    seen_mates (B, n, n, 2), seen_mate_yaw (B, n, n), seen_mate_vel (B, n, n, 2), sees_mate
    (B, n, n), mate_age (B, n, n), sees_opp (B, n, m), seen_opps (B, n, m, 2), opp_age
    (B, n, m); the ages read only where ``iconsts`` says the perception has them); the radio's
    inbox (B, n, n, K) and age (B, n, n) s; noise (B, 2) the sighting noise in force (m, m/m);
    the view's phase, restart_ours (B,), touched (B, n) bool (read with the goal-touches
    rule), carried (B, n) m (read with the dribble limit), view_vel (B, n, 3), view_pos (B, n,
    2) m (the estimates' and the coach's robots); ``consts`` / ``iconsts`` (layouts ``C_*`` /
    ``I_*``), packet columns ``cols`` (``P_*``), the analytic time model ``prm``
    (`prediction.AnalyticTimeToBall.packed`; strategy -1: no times), announced (B, n) s the
    robots' last announced times, field_player (n,), the coach's formation ``table`` (P, 11),
    clock (B,) s and positioning (B, n) (both updated).

    State updated in place: sight_noise (B, 2), the world model's teammates wm_mates,
    wm_mate_yaw, wm_mate_vel, mate_ok and opponents wm_opps (B, n, m, 2); in ``balls``
    (4, B, n, 2) the world model's ball and its velocity (rows ``V_WM_BALL``,
    ``V_WM_BALL_VEL``: the last belief, updated). Written: balls' rows ``V_BALL`` (the
    cycle's per-robot ball) and ``V_CIRCLE`` (`Cycle.their_circle`); robot_flags (4, B, n)
    (``R_*``), flags (5, B) (``F_*``), opps, opp_known, team_vecs (2, B, 2) (team ball and
    its velocity), team_opps, team_known, obstacles, obstacle_ok, fresh, times and known
    (B, n, n). Returns whether every field's sightings are exact."""
    B, n = sees_ball.shape
    m = sees_opp.shape[2]
    staleness = consts[C_STALENESS]
    has_ball_age, has_mate_age, has_opp_age = iconsts[I_HAS_BALL_AGE] != 0, iconsts[I_HAS_MATE_AGE] != 0, \
        iconsts[I_HAS_OPP_AGE] != 0
    exact = flags[F_EXACT]
    # The sighting noise in force (`WorldModel.set_sight_noise`).
    all_exact = True
    for b in range(B):
        sight_noise[b, 0], sight_noise[b, 1] = noise[b, 0], noise[b, 1]
        exact[b] = not (noise[b, 0] != 0.0 or noise[b, 1] != 0.0)
        all_exact = all_exact and exact[b]
    # Teammates: a full, exact perception as it is, else fused with the reports.
    copy = not has_mate_age and all_exact
    if copy:
        for b in range(B):
            for i in range(n):
                for j in range(n):
                    copy = copy and sees_mate[b, i, j]
    if copy:
        for b in range(B):
            for i in range(n):
                for j in range(n):
                    wm_mates[b, i, j, 0], wm_mates[b, i, j, 1] = seen_mates[b, i, j, 0], seen_mates[b, i, j, 1]
                    wm_mate_yaw[b, i, j] = seen_mate_yaw[b, i, j]
                    wm_mate_vel[b, i, j, 0], wm_mate_vel[b, i, j, 1] = seen_mate_vel[b, i, j, 0], \
                        seen_mate_vel[b, i, j, 1]
                    mate_ok[b, i, j] = True
    else:
        _fuse_mates_rows(pos, seen_mates, seen_mate_yaw, seen_mate_vel, sees_mate, mate_age, has_mate_age, inbox, age,
                         sight_noise, exact, staleness, consts[C_REPORT_VAR], cols, wm_mates, wm_mate_yaw,
                         wm_mate_vel, mate_ok)
    # Opponents: the last sighting of each.
    for b in range(B):
        for i in range(n):
            for k in range(m):
                if sees_opp[b, i, k]:
                    wm_opps[b, i, k, 0], wm_opps[b, i, k, 1] = seen_opps[b, i, k, 0], seen_opps[b, i, k, 1]
    wm_ball, wm_ball_vel = balls[V_WM_BALL], balls[V_WM_BALL_VEL]
    integrate_ball(inbox, age, staleness, iconsts[I_GOALIE], sees_ball, seen_ball, seen_ball_vel, consts[C_FAKE],
                   cols[6:], wm_ball, wm_ball_vel, robot_flags[R_BALL_KNOWN])
    # The cycle's estimates, obstacles, goal checks, packet freshness and set pieces.
    cycle_estimates(view_pos, sees_ball, seen_ball, seen_ball_vel, ball_age, has_ball_age, sees_opp, seen_opps, opp_age,
                    has_opp_age, wm_ball, wm_opps, wm_mates, mate_ok, consts[C_FAR], consts[C_GOAL_X],
                    consts[C_GUARD], balls[V_BALL], opps, opp_known, team_vecs[0], team_vecs[1], team_opps, team_known,
                    obstacles, obstacle_ok, flags[F_GOAL_OPEN], robot_flags[R_GOAL_OPEN_OWN], age, staleness, phase,
                    restart_ours, iconsts[I_PLAY], iconsts[I_DROPPED], fresh, flags[F_OWN_SP], flags[F_OPP_SP])
    # The cached properties of `Cycle`.
    need, dribble, kickoff_rule = iconsts[I_NEED], iconsts[I_DRIBBLE] != 0, iconsts[I_KICKOFF_RULE] != 0
    line = consts[C_DRIBBLE_LINE]
    circle = balls[V_CIRCLE]
    for b in range(B):
        flags[F_KICKOFF_LINE, b] = kickoff_rule and phase[b] == iconsts[I_KICKOFF]
        count = 0
        if need > 1:
            for i in range(n):
                if touched[b, i]:
                    count += 1
        for i in range(n):
            robot_flags[R_GOAL_COUNTS, b, i] = need <= 1 or count + (0 if touched[b, i] else 1) >= need
            if dribble:
                h = math.hypot(view_vel[b, i, 0], view_vel[b, i, 1])
                robot_flags[R_NEAR_DRIBBLE, b, i] = carried[b, i] > line - h * h / 6.0
            else:
                robot_flags[R_NEAR_DRIBBLE, b, i] = False
            for a in range(2):
                circle[b, i, a] = wm_ball[b, i, a] if flags[F_OPP_SP, b] else 1e6
    # The times to the ball each robot knows.
    strategy = iconsts[I_STRATEGY]
    if strategy == 2:
        times_belief(wm_mates, wm_mate_yaw, wm_mate_vel, mate_ok, wm_ball, wm_ball_vel, prm, times, known)
    elif strategy == 1:
        times_implicit(pos, yaw, vel, wm_ball, wm_ball_vel, seen_mates, seen_mate_yaw, seen_mate_vel, sees_mate, prm,
                       times, known)
    elif strategy == 0:
        times_explicit(pos, yaw, vel, wm_ball, wm_ball_vel, announced, inbox[:, :, :, cols[P_TIME]], fresh, prm,
                       times, known)
    # The coach.
    coach_rows(table, team_vecs[0], view_pos, field_player, coach_clock, consts[C_DT], consts[C_PERIOD], positioning)
    return all_exact


@_jit
def _cut(buf, offs, k):
    return buf[offs[k]:offs[k + 1]]


@_jit
def _outputs(B, n, m, fbuf, foffs, bbuf, boffs):
    """The output arrays of `FLOAT_BUFFERS` and `BOOL_BUFFERS` cut from the flat buffers."""
    sight_noise = _cut(fbuf, foffs, 0).reshape((B, 2))
    mates = _cut(fbuf, foffs, 1).reshape((B, n, n, 2))
    mate_yaw = _cut(fbuf, foffs, 2).reshape((B, n, n))
    mate_vel = _cut(fbuf, foffs, 3).reshape((B, n, n, 2))
    wm_opps = _cut(fbuf, foffs, 4).reshape((B, n, m, 2))
    balls = _cut(fbuf, foffs, 5).reshape((4, B, n, 2))
    opps = _cut(fbuf, foffs, 6).reshape((B, n, m, 2))
    team_vecs = _cut(fbuf, foffs, 7).reshape((2, B, 2))
    team_opps = _cut(fbuf, foffs, 8).reshape((B, m, 2))
    obstacles = _cut(fbuf, foffs, 9).reshape((B, n, n + m, 2))
    times = _cut(fbuf, foffs, 10).reshape((B, n, n))
    mate_ok = _cut(bbuf, boffs, 0).reshape((B, n, n))
    robot_flags = _cut(bbuf, boffs, 1).reshape((4, B, n))
    flags = _cut(bbuf, boffs, 2).reshape((5, B))
    opp_known = _cut(bbuf, boffs, 3).reshape((B, n, m))
    team_known = _cut(bbuf, boffs, 4).reshape((B, m))
    obstacle_ok = _cut(bbuf, boffs, 5).reshape((B, n, n + m))
    fresh = _cut(bbuf, boffs, 6).reshape((B, n, n))
    known = _cut(bbuf, boffs, 7).reshape((B, n, n))
    return (sight_noise, mates, mate_yaw, mate_vel, mate_ok, wm_opps, balls, robot_flags, flags, opps, opp_known,
            team_vecs, team_opps, team_known, obstacles, obstacle_ok, fresh, times, known)


@_jit
def perceive_full(pos, yaw, vel, truth_ball, truth_ball_vel, truth_opps, inbox, age, noise, phase, restart_ours,
                  touched, carried, view_vel, view_pos, consts, iconsts, cols, prm, announced, field_player, table,
                  coach_clock, positioning, fbuf, foffs, bbuf, boffs):
    """`_perceive_core` for a full perception (`soccer_env.partial.FullPerception`) from its
    sources pos (B, n, 2), yaw (B, n), vel (B, n, 2), truth_ball / truth_ball_vel (B, >= 2),
    truth_opps (B, m, 2): its per-observer arrays spread into the buffers first
    (`spread_truth`, the sees_* all True), the outputs in the flat buffers fbuf / bbuf at
    foffs / boffs (`FLOAT_BUFFERS`, `BOOL_BUFFERS`); the other arguments as `_perceive_core`'s."""
    B, n = yaw.shape
    m = truth_opps.shape[1]
    seen_ball = _cut(fbuf, foffs, 11).reshape((B, n, 2))
    seen_ball_vel = _cut(fbuf, foffs, 12).reshape((B, n, 2))
    seen_mates = _cut(fbuf, foffs, 13).reshape((B, n, n, 2))
    seen_mate_yaw = _cut(fbuf, foffs, 14).reshape((B, n, n))
    seen_mate_vel = _cut(fbuf, foffs, 15).reshape((B, n, n, 2))
    seen_opps = _cut(fbuf, foffs, 16).reshape((B, n, m, 2))
    sees_ball = _cut(bbuf, boffs, 8).reshape((B, n))
    sees_mate = _cut(bbuf, boffs, 9).reshape((B, n, n))
    sees_opp = _cut(bbuf, boffs, 10).reshape((B, n, m))
    spread_truth(pos, yaw, vel, truth_ball, truth_ball_vel, truth_opps, seen_ball, seen_ball_vel, seen_mates,
                 seen_mate_yaw, seen_mate_vel, seen_opps)
    no_age = np.zeros((1, 1, 1))
    return perceive_cycle(pos, yaw, vel, sees_ball, seen_ball, seen_ball_vel, no_age[0], seen_mates, seen_mate_yaw,
                          seen_mate_vel, sees_mate, no_age, sees_opp, seen_opps, no_age, inbox, age, noise, phase,
                          restart_ours, touched, carried, view_vel, view_pos, consts, iconsts, cols, prm, announced,
                          field_player, table, coach_clock, positioning, fbuf, foffs, bbuf, boffs)


@_jit
def perceive_cycle(pos, yaw, vel, sees_ball, seen_ball, seen_ball_vel, ball_age, seen_mates, seen_mate_yaw,
                   seen_mate_vel, sees_mate, mate_age, sees_opp, seen_opps, opp_age, inbox, age, noise, phase,
                   restart_ours, touched, carried, view_vel, view_pos, consts, iconsts, cols, prm, announced,
                   field_player, table, coach_clock, positioning, fbuf, foffs, bbuf, boffs):
    """`_perceive_core` for any perception (its arrays as there), the outputs in the flat
    buffers fbuf / bbuf at foffs / boffs (`FLOAT_BUFFERS`, `BOOL_BUFFERS`)."""
    B, n = sees_ball.shape
    m = sees_opp.shape[2]
    (sight_noise, mates, mate_yaw, mate_vel, mate_ok, wm_opps, balls, robot_flags, flags, opps, opp_known, team_vecs,
     team_opps, team_known, obstacles, obstacle_ok, fresh, times, known) = _outputs(B, n, m, fbuf, foffs, bbuf, boffs)
    return _perceive_core(pos, yaw, vel, sees_ball, seen_ball, seen_ball_vel, ball_age, seen_mates, seen_mate_yaw,
                          seen_mate_vel, sees_mate, mate_age, sees_opp, seen_opps, opp_age, inbox, age, noise, phase,
                          restart_ours, touched, carried, view_vel, view_pos, consts, iconsts, cols, prm, announced,
                          field_player, table, coach_clock, positioning, sight_noise, mates, mate_yaw, mate_vel,
                          mate_ok, wm_opps, balls, robot_flags, flags, opps, opp_known, team_vecs, team_opps,
                          team_known, obstacles, obstacle_ok, fresh, times, known)


@_jit
def message_rows(pos, yaw, vel, seen_ball, seen_ball_vel, sees_ball, role, pass_flag, pass_target, times, cols,
                 own_time, out):
    """`WorldModel.message` with the own times to the ball: own_time (B, n) s the diagonal
    of times (B, n, n); out (B, n, K) every robot's message: its pose (pos (B, n, 2), yaw
    (B, n), vel (B, n, 2)), its own ball sighting (seen_ball / seen_ball_vel (B, n, 2),
    sees_ball (B, n) bool), role, pass_flag, pass_target (B, n) and own_time; ``cols``
    (14,) int64 the `worldmodel.MSG` columns in its order."""
    B, n = yaw.shape
    for b in range(B):
        for i in range(n):
            t = times[b, i, i]
            own_time[b, i] = t
            o = out[b, i]
            o[cols[0]], o[cols[1]] = pos[b, i, 0], pos[b, i, 1]
            o[cols[2]] = yaw[b, i]
            o[cols[3]], o[cols[4]] = vel[b, i, 0], vel[b, i, 1]
            o[cols[5]], o[cols[6]] = seen_ball[b, i, 0], seen_ball[b, i, 1]
            o[cols[7]], o[cols[8]] = seen_ball_vel[b, i, 0], seen_ball_vel[b, i, 1]
            o[cols[9]] = 1.0 if sees_ball[b, i] else 0.0
            o[cols[10]] = role[b, i]
            o[cols[11]] = pass_flag[b, i]
            o[cols[12]] = pass_target[b, i]
            o[cols[13]] = t
