"""Compiled (numba) kernels of the CAMBADA role choice and pass protocol, fused (issue 17).

Each kernel does, in one call over every field and robot, what a chain of small numpy
calls did; it repeats the numpy reference's float operations in the same order (the rules
of `agents.cambada.kernels`: no fastmath, ``hypot`` / ``sqrt`` / ``cos`` / ``sin`` / ``%``
as numpy gives them here, argmin / argmax the first extreme, ``arctan2`` left to numpy
outside the kernels), so the results are equal bit for bit and the behaviour fingerprints
do not change. They call the existing kernels (`kernels.time_to_ball_rows`,
`kernels.believed_fastest_rows`, `kernels.move_rows`, `kernels.approach_rows`,
`kernels.kick_rows`) on gathered rows. The references (``*_numpy``) sit next to their
callers and tests/test_cambada_kernels_roles.py compares them:

* Striker choice (`CambadaTeam._times`, `CambadaTeam._striker_roles`): `times_belief`,
  `times_implicit`, `times_explicit` (the times to the ball each robot knows, one per
  coordination strategy), `striker_roles_rows` (eligible, hysteresis credit, believed
  fastest, roles), `had_role_rows` (`CambadaTeam._had_role`);
* pass protocol (`passing`): `pass_roles_rows` (`pass_roles`, `PassProtocol.incoming`),
  `update_passers_rows` (`PassProtocol.update_passers`), the Passer in three steps around
  numpy's ``arctan2`` (`passer_aim_rows`, `passer_want_rows`, `passer_kick_rows`) and the
  Receiver in two (`receiver_aim_rows`, `receiver_rows`).

Units: m, s, rad, m/s, team frame (x towards the goal attacked), as the references.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from agents.cambada.kernels import approach_rows, believed_fastest_rows, kick_rows, move_rows, time_to_ball_rows
from agents.cambada.roles import R

_jit = numba.njit(cache=True, nogil=True, fastmath=False)

STRATEGY_CODE = {"explicit": 0, "implicit": 1, "implicit+belief": 2}
"""The coordination strategies' codes for `striker_roles_rows`."""
FLAG_VALUES = (0, 1, 2, 3)
"""The pass flags (`passing.NONE`, ``READY``, ``TRYING``, ``PASSED``); passing.py checks they agree."""
_NONE, _READY, _TRYING, _PASSED = FLAG_VALUES
_STRIKER, _SUPPORTER, _PASSER, _RECEIVER = R["striker"], R["supporter"], R["passer"], R["receiver"]


@_jit
def rounds_to(x, k):
    """``np.round(x) == k`` for a float x and an int k (round half to even; nan: False)."""
    lo, hi = k - 0.5, k + 0.5
    if k % 2 == 0:
        return lo <= x <= hi
    return lo < x < hi


@_jit
def _same_bits(a, b):
    """Floats a and b have the same bits (nan never: a conservative answer)."""
    return a == b and (a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b))


@_jit
def _field_alike(b, mates, yaw, vel, ball, ball_vel):
    """Every observer's row of field b is, bit for bit, observer 0's: mates (B, n, k, 2), yaw
    (B, n, k), vel (B, n, k, 2), ball / ball_vel (B, n, 2) (`team._rows_alike` per field)."""
    n, k = yaw.shape[1], yaw.shape[2]
    for i in range(1, n):
        for a in range(2):
            if not (_same_bits(ball[b, i, a], ball[b, 0, a]) and _same_bits(ball_vel[b, i, a], ball_vel[b, 0, a])):
                return False
        for j in range(k):
            if not (_same_bits(mates[b, i, j, 0], mates[b, 0, j, 0])
                    and _same_bits(mates[b, i, j, 1], mates[b, 0, j, 1])
                    and _same_bits(yaw[b, i, j], yaw[b, 0, j]) and _same_bits(vel[b, i, j, 0], vel[b, 0, j, 0])
                    and _same_bits(vel[b, i, j, 1], vel[b, 0, j, 1])):
                return False
    return True


@_jit
def _predict(P, Y, V, BL, BV, prm, out):
    """`kernels.time_to_ball_rows` of the gathered rows with the packed analytic model ``prm``
    (`prediction.AnalyticTimeToBall.packed`)."""
    time_to_ball_rows(P, Y, V, BL, BV, prm[0], prm[1], prm[2], prm[3], int(prm[4]), prm[5], prm[6], prm[7], out)


@_jit
def _put(P, Y, V, BL, BV, r, px, py, yw, vx, vy, bx, by, bvx, bvy):
    P[r, 0], P[r, 1], Y[r], V[r, 0], V[r, 1] = px, py, yw, vx, vy
    BL[r, 0], BL[r, 1], BV[r, 0], BV[r, 1] = bx, by, bvx, bvy


@_jit
def _observed(mates, yaw, vel, ball, ball_vel, own_pos, own_yaw, own_vel, own, skip_diag, prm, times):
    """Fill times (B, n, k) with the analytic times of ``mates`` / ``yaw`` / ``vel`` for each
    observer's ``ball`` / ``ball_vel`` (B, n, 2) (fields whose observers' rows are all alike:
    observer 0's times repeated, the same numbers); with ``own`` (B, n) bool, also the own
    times (``own_pos`` (B, n, 2), ``own_yaw`` (B, n), ``own_vel`` (B, n, 2)) on the diagonal
    where ``own`` is set. ``skip_diag``: the diagonal of the observed times is not needed."""
    B, n, k = yaw.shape
    alike = np.empty(B, np.bool_)
    M = 0
    for b in range(B):
        alike[b] = _field_alike(b, mates, yaw, vel, ball, ball_vel)
        M += k if alike[b] else (n * k - (n if skip_diag else 0))
        for i in range(n):
            if own[b, i]:
                M += 1
    P, Y, V, BL, BV, out = np.empty((M, 2)), np.empty(M), np.empty((M, 2)), np.empty((M, 2)), np.empty((M, 2)), \
        np.empty(M)
    r = 0
    for b in range(B):
        for i in range(1 if alike[b] else n):
            for j in range(k):
                if skip_diag and j == i and not alike[b]:
                    continue
                _put(P, Y, V, BL, BV, r, mates[b, i, j, 0], mates[b, i, j, 1], yaw[b, i, j], vel[b, i, j, 0],
                     vel[b, i, j, 1], ball[b, i, 0], ball[b, i, 1], ball_vel[b, i, 0], ball_vel[b, i, 1])
                r += 1
        for i in range(n):
            if own[b, i]:
                _put(P, Y, V, BL, BV, r, own_pos[b, i, 0], own_pos[b, i, 1], own_yaw[b, i], own_vel[b, i, 0],
                     own_vel[b, i, 1], ball[b, i, 0], ball[b, i, 1], ball_vel[b, i, 0], ball_vel[b, i, 1])
                r += 1
    _predict(P, Y, V, BL, BV, prm, out)
    r = 0
    for b in range(B):
        if alike[b]:
            for j in range(k):
                for i in range(n):
                    times[b, i, j] = out[r]
                r += 1
        else:
            for i in range(n):
                for j in range(k):
                    if skip_diag and j == i:
                        continue
                    times[b, i, j] = out[r]
                    r += 1
        for i in range(n):
            if own[b, i]:
                times[b, i, i] = out[r]
                r += 1


@_jit
def times_belief(mates, yaw, vel, mate_ok, ball, ball_vel, prm, times, known):
    """Implicit+belief (`CambadaTeam._times`): the fused world model's teammates ``mates``
    (B, n, n, 2) m, ``yaw`` (B, n, n) rad, ``vel`` (B, n, n, 2) m/s, ``mate_ok`` (B, n, n),
    each robot's ball ``ball`` / ``ball_vel`` (B, n, 2); writes times (B, n, n) s (analytic
    model ``prm``) and known (B, n, n) (``mate_ok`` or itself)."""
    B, n = ball.shape[0], ball.shape[1]
    none = np.zeros((B, n), np.bool_)
    _observed(mates, yaw, vel, ball, ball_vel, ball, ball[:, :, 0], ball, none, False, prm, times)
    for b in range(B):
        for i in range(n):
            for j in range(n):
                known[b, i, j] = mate_ok[b, i, j] or i == j


@_jit
def times_implicit(pos, yaw, vel, ball, ball_vel, mates, mate_yaw, mate_vel, sees, prm, times, known):
    """Pure implicit (`coordination.knowledge` "implicit"): each robot's own time from its
    pose ``pos`` (B, n, 2), ``yaw`` (B, n), ``vel`` (B, n, 2) and ball ``ball`` / ``ball_vel``
    (B, n, 2) on the diagonal, the perceived teammates' (``mates`` (B, n, n, 2), ``mate_yaw``
    (B, n, n), ``mate_vel`` (B, n, n, 2)) elsewhere; known = ``sees`` (B, n, n) or itself."""
    B, n = yaw.shape
    mine = np.ones((B, n), np.bool_)
    _observed(mates, mate_yaw, mate_vel, ball, ball_vel, pos, yaw, vel, mine, True, prm, times)
    for b in range(B):
        for i in range(n):
            for j in range(n):
                known[b, i, j] = sees[b, i, j] or i == j


@_jit
def times_explicit(pos, yaw, vel, ball, ball_vel, announced_self, announced, heard, prm, times, known):
    """Explicit (`coordination.knowledge` "explicit"): the times the teammates announced
    (``announced`` (B, n, n) s as received), known where ``heard`` (B, n, n); on the diagonal
    the robot's own last announcement ``announced_self`` (B, n) s, or where it has none
    (not finite) its own analytic time now (pose ``pos`` / ``yaw`` / ``vel``, ball
    ``ball`` / ``ball_vel``, as `times_implicit`)."""
    B, n = yaw.shape
    M = 0
    for b in range(B):
        for i in range(n):
            if not math.isfinite(announced_self[b, i]):
                M += 1
    P, Y, V, BL, BV, out = np.empty((M, 2)), np.empty(M), np.empty((M, 2)), np.empty((M, 2)), np.empty((M, 2)), \
        np.empty(M)
    r = 0
    for b in range(B):
        for i in range(n):
            if not math.isfinite(announced_self[b, i]):
                _put(P, Y, V, BL, BV, r, pos[b, i, 0], pos[b, i, 1], yaw[b, i], vel[b, i, 0], vel[b, i, 1],
                     ball[b, i, 0], ball[b, i, 1], ball_vel[b, i, 0], ball_vel[b, i, 1])
                r += 1
    if M:
        _predict(P, Y, V, BL, BV, prm, out)
    r = 0
    for b in range(B):
        for i in range(n):
            for j in range(n):
                times[b, i, j] = announced[b, i, j]
                known[b, i, j] = heard[b, i, j] or i == j
            if math.isfinite(announced_self[b, i]):
                times[b, i, i] = announced_self[b, i]
            else:
                times[b, i, i] = out[r]
                r += 1


@_jit
def had_role_rows(role_id, prev_role, heard_role, fresh, out):
    """`CambadaTeam._had_role`: out (B, n, n) robot i believes teammate j had ``role_id``
    last cycle: its own ``prev_role`` (B, n) for itself, for the others a ``fresh`` (B, n, n)
    report ``heard_role`` (B, n, n) (the packets' role column) of it."""
    B, n = prev_role.shape
    for b in range(B):
        for i in range(n):
            for j in range(n):
                if i == j:
                    out[b, i, j] = prev_role[b, i] == role_id
                else:
                    out[b, i, j] = fresh[b, i, j] and rounds_to(heard_role[b, i, j], role_id)


@_jit
def striker_roles_rows(strategy, times, known, field_player, blocked, prev_role, heard_role, fresh, hysteresis,
                       believed, role, eligible):
    """`CambadaTeam._eligible` and `CambadaTeam._striker_roles` fused: times (B, n, n) s and
    known (B, n, n) as `CambadaTeam._times` gives them, field_player (n,), blocked (B,) the
    Toucher barred by the double-touch rule (-1 none), prev_role (B, n) last cycle's roles,
    heard_role / fresh (B, n, n) the packets' role column and freshness, ``strategy``
    (`STRATEGY_CODE`), hysteresis s. Writes eligible (B, n, n), believed (B, n) (in place:
    read as last cycle's belief, written as this cycle's) and role (B, n): Striker for the
    robots that believe themselves fastest, Supporter for the rest."""
    B, n = prev_role.shape
    last = np.empty((B, n, n), np.bool_)
    for b in range(B):
        for i in range(n):
            for j in range(n):
                eligible[b, i, j] = known[b, i, j] and field_player[j] and not (blocked[b] == j)
                mine = believed[b, i] == j
                if strategy == 1:
                    last[b, i, j] = mine
                    continue
                if i == j:
                    had = prev_role[b, i] == _STRIKER
                else:
                    had = fresh[b, i, j] and rounds_to(heard_role[b, i, j], _STRIKER)
                if strategy == 2 and not (fresh[b, i, j] or i == j):
                    last[b, i, j] = mine
                else:
                    last[b, i, j] = had
    believed_fastest_rows(times, eligible, last, hysteresis, believed)
    for b in range(B):
        for i in range(n):
            role[b, i] = _STRIKER if believed[b, i] == i else _SUPPORTER


@_jit
def pass_roles_rows(flag, inbox, fresh, col_flag, col_target, role, out_role, incoming):
    """`passing.pass_roles`: the robots' own pass ``flag`` (B, n), radio ``inbox`` (B, n, n, K)
    (columns ``col_flag`` / ``col_target``: the senders' pass flag and target) with ``fresh``
    (B, n, n), this cycle's ``role`` (B, n). Writes incoming (B, n) the first fresh teammate
    passing to each robot (TRYING or PASSED, aimed at it; -1 none) and out_role (B, n):
    Passer for a robot TRYING or PASSED itself, else Receiver with a pass incoming, else
    ``role``."""
    B, n = flag.shape
    S = fresh.shape[2]
    for b in range(B):
        for i in range(n):
            who = -1
            for j in range(S):
                f = inbox[b, i, j, col_flag]
                if fresh[b, i, j] and (f == _TRYING or f == _PASSED) and rounds_to(inbox[b, i, j, col_target], i):
                    who = j
                    break
            incoming[b, i] = who
            if flag[b, i] == _TRYING or flag[b, i] == _PASSED:
                out_role[b, i] = _PASSER
            elif who >= 0:
                out_role[b, i] = _RECEIVER
            else:
                out_role[b, i] = role[b, i]


@_jit
def _off_corridor(ox, oy, rx, ry, bx, by, corridor):
    """`PassProtocol.off_corridor` of one passer: kicked from (ox, oy) to (rx, ry), ball at (bx, by)."""
    abx, aby = rx - ox, ry - oy
    L = max(math.hypot(abx, aby), 1e-9)
    ux, uy = abx / L, aby / L
    relx, rely = bx - ox, by - oy
    t = relx * ux + rely * uy
    lateral = abs(relx * uy - rely * ux)
    return (lateral > corridor) or (t < -corridor) or (t > L + 2 * corridor)


@_jit
def update_passers_rows(dt, kick, pos, holding, ball, receiver_pos, receiver_holds, align_time, flight_time, corridor,
                        flag, target, clock, origin, trying):
    """`PassProtocol.update_passers` in place on flag / target / clock (B, n) and origin
    (B, n, 2); kick (B, n) power, pos / ball / receiver_pos (B, n, 2) m, holding /
    receiver_holds (B, n) bool, dt / align_time / flight_time s, corridor m. Writes trying
    (B, n): the robots that were TRYING."""
    B, n = flag.shape
    for b in range(B):
        for i in range(n):
            clock[b, i] = clock[b, i] + dt
            tr = flag[b, i] == _TRYING
            trying[b, i] = tr
            fire = tr and kick[b, i] > 0
            if fire:
                origin[b, i, 0], origin[b, i, 1] = pos[b, i, 0], pos[b, i, 1]
            done = False
            if tr:
                done = (not holding[b, i]) or clock[b, i] > align_time
            elif flag[b, i] == _PASSED:
                done = (_off_corridor(origin[b, i, 0], origin[b, i, 1], receiver_pos[b, i, 0], receiver_pos[b, i, 1],
                                      ball[b, i, 0], ball[b, i, 1], corridor)
                        or receiver_holds[b, i] or clock[b, i] > flight_time)
            if fire:
                flag[b, i] = _PASSED
                clock[b, i] = 0.0
            elif done:
                flag[b, i] = _NONE
            if flag[b, i] == _NONE:
                target[b, i] = -1


@_jit
def passer_aim_rows(flag, target, clock, origin, mates, pos, holding, ball, prm, rpos, rholds, delta):
    """The Passer's first step (`passing.passer`): rpos (B, n, 2) each robot's belief of its
    pass target (``mates`` (B, n, n, 2) at max(target, 0)), rholds (B, n) whether that
    teammate holds the ball (``holding`` (B, n)), delta (2, B, n) rpos - ``pos`` (the
    heading's numpy arctan2 input). Returns whether any robot is TRYING (aligning); when
    none is, the passes in flight are moved on here (`update_passers_rows` without a kick,
    ``ball`` (B, n, 2); prm as `passer_kick_rows`) and the Passer is done."""
    B, n = flag.shape
    any_trying = False
    for b in range(B):
        for i in range(n):
            t = max(target[b, i], 0)
            rpos[b, i, 0], rpos[b, i, 1] = mates[b, i, t, 0], mates[b, i, t, 1]
            rholds[b, i] = holding[b, t]
            delta[0, b, i] = rpos[b, i, 0] - pos[b, i, 0]
            delta[1, b, i] = rpos[b, i, 1] - pos[b, i, 1]
            if flag[b, i] == _TRYING:
                any_trying = True
    if not any_trying:
        update_passers_rows(prm[5], np.full((B, n), -1.0), pos, holding, ball, rpos, rholds, prm[6], prm[7], prm[8],
                            flag, target, clock, origin, np.empty((B, n), np.bool_))
    return any_trying


@_jit
def passer_want_rows(face, delta, vel, min_speed, top_speed, power, want):
    """The Passer's second step (`passing.kick_power` and `behaviours._kick_face`): power
    (B, n) of a flat pass over |delta| (delta (2, B, n) m), want (2, B, n) the ball velocity
    to ask of the kicker, m/s: the kick at heading ``face`` (B, n) rad (numpy's arctan2) with
    that power (speeds ``min_speed``-``top_speed`` m/s) less the robot's ``vel`` (B, n, 2)."""
    B, n = face.shape
    for b in range(B):
        for i in range(n):
            d = math.hypot(delta[0, b, i], delta[1, b, i])
            v0 = math.sqrt(2.25 + 0.8 * d) + 0.8
            p = min(max((v0 - min_speed) / (top_speed - min_speed), 0.02), 1.0)
            power[b, i] = p
            speed = min_speed + min(max(p, 0.0), 1.0) * (top_speed - min_speed)
            want[0, b, i] = math.cos(face[b, i]) * speed - vel[b, i, 0]
            want[1, b, i] = math.sin(face[b, i]) * speed - vel[b, i, 1]


@_jit
def passer_kick_rows(pos, yaw, face, holding, inbox, fresh, col_flag, power, obstacles, obstacle_ok, prm, ball, rpos,
                     rholds, is_passer, flag, target, clock, origin, vel, kick, lob, dribble, out_vel, out_kick,
                     out_lob, out_dribble):
    """The Passer's last step: `behaviours.kick_at` (`kernels.kick_rows`) at ``face``
    (B, n) rad (numpy's arctan2 of the ball velocity wanted) with ``power`` (B, n), firing
    only once the target's READY (``inbox`` (B, n, n, K) column ``col_flag``, ``fresh``
    (B, n, n)) was heard while ``holding`` (B, n); then `update_passers_rows` (``ball``,
    ``rpos`` (B, n, 2), ``rholds`` (B, n)) on flag / target / clock / origin; the command
    (vel (B, n, 3), kick, lob, dribble (B, n)) with the kick's where ``is_passer`` (B, n)
    and TRYING, into out_*. prm: tolerance rad, clear_length m, ball_max_turn_accel rad/s^2,
    ball_max_turn_rate rad/s, max_turn_rate rad/s, dt s, align_time s, flight_time s,
    corridor m."""
    B, n = yaw.shape
    cy, sy = np.empty((B, n)), np.empty((B, n))
    ready = np.empty((B, n), np.bool_)
    for b in range(B):
        for i in range(n):
            cy[b, i], sy[b, i] = math.cos(yaw[b, i]), math.sin(yaw[b, i])
            t = max(target[b, i], 0)
            ready[b, i] = holding[b, i] and fresh[b, i, t] and rounds_to(inbox[b, i, t, col_flag], _READY)
    kvel, kk, kd = np.empty((B, n, 3)), np.empty((B, n)), np.empty((B, n), np.bool_)
    kick_rows(pos, cy, sy, yaw, face, ready, power, obstacles, obstacle_ok, prm[0], prm[1], prm[2], prm[3], prm[4],
              kvel, kk, kd)
    trying = np.empty((B, n), np.bool_)
    update_passers_rows(prm[5], kk, pos, holding, ball, rpos, rholds, prm[6], prm[7], prm[8], flag, target, clock,
                        origin, trying)
    for b in range(B):
        for i in range(n):
            if is_passer[b, i] and trying[b, i]:
                out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2] = kvel[b, i, 0], kvel[b, i, 1], kvel[b, i, 2]
                out_kick[b, i], out_lob[b, i], out_dribble[b, i] = kk[b, i], False, kd[b, i]
            else:
                out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2] = vel[b, i, 0], vel[b, i, 1], vel[b, i, 2]
                out_kick[b, i], out_lob[b, i], out_dribble[b, i] = kick[b, i], lob[b, i], dribble[b, i]


@_jit
def receiver_aim_rows(incoming, mates, pos, inbox, col_flag, delta, passed):
    """The Receiver's first step (`passing.receiver`): delta (2, B, n) from each robot
    (``pos`` (B, n, 2)) to its passer (``mates`` (B, n, n, 2) at max(incoming, 0), the
    heading's numpy arctan2 input), passed (B, n) that passer's radio flag (``inbox``
    (B, n, n, K) column ``col_flag``) rounds to PASSED."""
    B, n = incoming.shape
    for b in range(B):
        for i in range(n):
            s = max(incoming[b, i], 0)
            delta[0, b, i] = mates[b, i, s, 0] - pos[b, i, 0]
            delta[1, b, i] = mates[b, i, s, 1] - pos[b, i, 1]
            passed[b, i] = rounds_to(inbox[b, i, s, col_flag], _PASSED)


@_jit
def receiver_rows(pos, yaw, heading, passed, incoming, mask, ball, ball_vel, aim, obstacles, obstacle_ok, prm,
                  flag, out_vel, catching):
    """The Receiver's last step: the robots in ``mask`` (B, n) whose passer has not kicked
    (``passed`` (B, n)) wait where they are facing it (`kernels.move_rows`, ``heading``
    (B, n) rad numpy's arctan2), the others catch the ball (`kernels.approach_rows`, ``ball``
    / ``ball_vel`` / ``aim`` (B, n, 2), from no side: behind 0); out_vel (B, n, 3) (zero off
    ``mask``), catching (B, n) a pass incoming and kicked; `PassProtocol.update_receivers`
    on ``flag`` (B, n) in place (aligned: |wrap(heading - yaw)| < prm[7]). Obstacles (B, n,
    K, 2) with obstacle_ok (B, n, K). prm: obstacle radius m, max_speed m/s, max_turn_rate
    rad/s, max_turn_accel rad/s^2, max_accel m/s^2, brake m/s^2, keep-out radius m,
    alignment tolerance rad."""
    B, n = yaw.shape
    K = obstacle_ok.shape[2]
    mw, mc = 0, 0
    for b in range(B):
        for i in range(n):
            if mask[b, i]:
                if passed[b, i]:
                    mc += 1
                else:
                    mw += 1
    # Waiting: bMove to where it stands, facing its passer.
    p2, y1, face = np.empty((mw, 2)), np.empty(mw), np.empty(mw)
    obs, okk = np.empty((mw, K, 2)), np.empty((mw, K), np.bool_)
    rad, cap = np.full((mw, K), prm[0]), np.ones(mw)
    centre, actual = np.full((mw, 2), 1e9), np.zeros((mw, 2))
    # Catching: bCatchBall from no side.
    q2, y2, bl, bv, am = np.empty((mc, 2)), np.empty(mc), np.empty((mc, 2)), np.empty((mc, 2)), np.empty((mc, 2))
    obs2, ok2 = np.empty((mc, K, 2)), np.empty((mc, K), np.bool_)
    behind, every = np.zeros(mc), np.ones(mc, np.bool_)
    w, c = 0, 0
    for b in range(B):
        for i in range(n):
            if not mask[b, i]:
                continue
            if passed[b, i]:
                q2[c, 0], q2[c, 1], y2[c] = pos[b, i, 0], pos[b, i, 1], yaw[b, i]
                bl[c, 0], bl[c, 1] = ball[b, i, 0], ball[b, i, 1]
                bv[c, 0], bv[c, 1] = ball_vel[b, i, 0], ball_vel[b, i, 1]
                am[c, 0], am[c, 1] = aim[b, i, 0], aim[b, i, 1]
                for k in range(K):
                    obs2[c, k, 0], obs2[c, k, 1], ok2[c, k] = obstacles[b, i, k, 0], obstacles[b, i, k, 1], \
                        obstacle_ok[b, i, k]
                c += 1
            else:
                p2[w, 0], p2[w, 1], y1[w], face[w] = pos[b, i, 0], pos[b, i, 1], yaw[b, i], heading[b, i]
                for k in range(K):
                    obs[w, k, 0], obs[w, k, 1], okk[w, k] = obstacles[b, i, k, 0], obstacles[b, i, k, 1], \
                        obstacle_ok[b, i, k]
                w += 1
    wait = np.empty((mw, 3))
    if mw:
        move_rows(p2, y1, p2, face, obs, okk, rad, cap, prm[5], centre, prm[6], actual, prm[1], prm[2], prm[3], prm[4],
                  wait)
    catch, drib = np.empty((mc, 3)), np.empty(mc, np.bool_)
    if mc:
        approach_rows(q2, y2, bl, bv, am, behind, obs2, ok2, every, prm[0], prm[1], prm[2], prm[3], prm[4], catch, drib)
    w, c = 0, 0
    for b in range(B):
        for i in range(n):
            for a in range(3):
                out_vel[b, i, a] = 0.0
            if mask[b, i]:
                if passed[b, i]:
                    for a in range(3):
                        out_vel[b, i, a] = catch[c, a]
                    c += 1
                else:
                    for a in range(3):
                        out_vel[b, i, a] = wait[w, a]
                    w += 1
            inc = incoming[b, i]
            catching[b, i] = inc >= 0 and passed[b, i]
            aligned = abs((heading[b, i] - yaw[b, i] + math.pi) % (2 * math.pi) - math.pi) < prm[7]
            if inc >= 0 and not passed[b, i] and aligned and flag[b, i] == _NONE:
                flag[b, i] = _READY
            elif inc < 0 and flag[b, i] == _READY:
                flag[b, i] = _NONE
