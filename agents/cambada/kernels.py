"""Compiled (numba) kernels of the CAMBADA team's hottest numpy code.

`move_rows` computes, row by row, what `behaviours._move` computes with numpy,
`approach_rows` what `behaviours._approach_and_catch` computes, and `time_to_ball_rows` what
`prediction.AnalyticTimeToBall.predict_numpy` computes (tests check that they agree to
1e-9; float rounding differs in the last digits, so long games diverge chaotically): at
several calls per cycle over (robots x obstacles) or (observer x teammate) arrays, numpy's
per-operation overhead dominated the CAMBADA team's time.

The kernels after those (``_jit``) remove the team's fixed per-call cost at small B (issue
17): each repeats its numpy reference's float operations in the same order, so the results
are equal bit for bit and the behaviour fingerprints (`benchmarks.fingerprint`) do not
change. The rules they keep: sums over at most 7 terms left to right (numpy's for fewer
than 8), argmin / argmax the first extreme with numpy's nan rule (`np_argmin`), ``hypot``,
``sqrt``, ``cos``, ``sin`` and ``%`` as libm and numpy give them here (checked bit for bit),
but ``arctan2`` left to numpy (numpy's differs from libm's in the last bit for ~8 % of
inputs), and ties that numpy's unstable argsort breaks its own way handed back to numpy
(`area_boxes`). Each has its numpy reference next to its caller (``*_numpy``) and
tests/test_cambada_kernels.py compares them, on random inputs and on every call in play:

* world model and cycle: `integrate_ball` (`WorldModel._integrate_ball`), `cycle_estimates`
  (`Cycle.build`: the estimates, obstacles and goal checks);
* roles: `believed_fastest_rows`, `greedy_assign` (`positioning.assign`),
  `barrier_spot_rows` and `keep_away_rows` (`setplays`), `replacer_spot_rows`,
  `double_touch_rows` (`setplay.SetPlay`), `choose_receiver_rows` (passes);
* behaviours: `shot_aim_rows`, `kick_rows` (`behaviours.kick_at`), `goalie_defend_rows`;
* last filters: `keep_out_boxes` with `area_boxes` (`CambadaTeam._obey_rules_numpy`'s boxes:
  the kickoff half and the areas), `keep_out_circles` (`setplays.respect_their_circle`), and
  both fused with the penalty-area clock in `obey_rules_rows` (`CambadaTeam._last_filters`);
* the glue of `CambadaTeam.act`: `behave_masks` (the role masks of `_behave`) and
  `finish_cycle` (approaching robots, pass flags, coordination counts, the actions).

The whole behaviours are compiled in the sibling modules, each one call per behaviour or
role step: `kernels_roles` (times to the ball, Striker choice, pass protocol),
`kernels_setplay`, `kernels_support` (Supporter, Barrier, Goalie, coach) and
`kernels_striker`; they call the row kernels here (`move_rows`, `avoid_push`,
`approach_rows`, `kick_rows`, `time_to_ball_rows`, ...). numba's cache sees changes to a
kernel's own file only: after changing one of these, delete the ``__pycache__/*.nbi`` /
``*.nbc`` files (docs/cambada.md).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def move_rows(pos, yaw, target, face, obstacles, ok, radius, max_speed, brake, centre, keep_radius, actual,
              v_max, w_max, turn_accel, accel, out):
    """bMove for M robots: pos (M, 2), yaw (M,), target (M, 2), face (M,), obstacles (M, K, 2),
    ok (M, K) bool, radius (M, K), max_speed (M,), centre (M, 2) keep-out centres (far away
    for none), actual (M, 2) robot velocities m/s; writes out (M, 3) normalised vx, vy, omega."""
    M, K = ok.shape
    for i in range(M):
        tx, ty = target[i, 0] - pos[i, 0], target[i, 1] - pos[i, 1]
        dist = math.sqrt(tx * tx + ty * ty)
        ux, uy = tx / max(dist, 1e-9), ty / max(dist, 1e-9)
        speed = min(max_speed[i] * v_max, math.sqrt(2 * brake * dist)) / v_max
        vx, vy = ux * speed, uy * speed
        px, py = 0.0, 0.0
        if dist > 0.2:
            for k in range(K):
                if not ok[i, k]:
                    continue
                hit, gx, gy = avoid_push(pos[i, 0] - obstacles[i, k, 0], pos[i, 1] - obstacles[i, k, 1], ux, uy,
                                         radius[i, k])
                if hit:
                    px += gx
                    py += gy
        vx += 1.2 * px
        vy += 1.2 * py
        norm = math.sqrt(vx * vx + vy * vy)
        if norm > max_speed[i]:
            vx, vy = vx / max(norm, 1e-9) * max_speed[i], vy / max(norm, 1e-9) * max_speed[i]
        # Keep-out circle (see behaviours._respect_circle).
        ox, oy = pos[i, 0] - centre[i, 0], pos[i, 1] - centre[i, 1]
        d = math.sqrt(ox * ox + oy * oy)
        cx, cy = ox / max(d, 1e-9), oy / max(d, 1e-9)
        margin = d - keep_radius
        inward = min(vx * cx + vy * cy, 0.0)
        if margin < 0.6:
            vx -= inward * cx
            vy -= inward * cy
        v_in = max(-(actual[i, 0] * cx + actual[i, 1] * cy), 0.0)
        stop = v_in * v_in / (2 * accel) + 0.1
        if margin < stop or margin < 0:
            vx += 0.35 * cx
            vy += 0.35 * cy
        c, s = math.cos(yaw[i]), math.sin(yaw[i])
        out[i, 0] = c * vx + s * vy
        out[i, 1] = -s * vx + c * vy
        out[i, 2] = turn_command(face[i], yaw[i], turn_accel, w_max)


@numba.njit(cache=True, nogil=True)
def turn_command(face, yaw, turn_accel, w_max):
    """bMove's normalised angular command (`behaviours._robot_frame` without the ball): turn
    from ``yaw`` towards ``face`` (rad) at most ``w_max`` rad/s, braking in time at
    ``turn_accel`` rad/s^2."""
    err = (face - yaw + math.pi) % (2 * math.pi) - math.pi
    rate = min(min(6.0 * abs(err), 0.8 * math.sqrt(2 * turn_accel * abs(err))), w_max)
    return math.copysign(rate, err) / w_max if err != 0 else 0.0


@numba.njit(cache=True, nogil=True)
def avoid_push(ax, ay, ux, uy, radius):
    """bMove's push away from one obstacle (`behaviours._move`): offset (ax, ay) m from the
    obstacle to the robot, unit heading (ux, uy) to the target, avoidance ``radius`` m.
    Returns (pushes, x, y): False (and zeros) when the obstacle is out of reach or behind."""
    d = math.sqrt(ax * ax + ay * ay)
    if d <= 1e-6 or d >= radius:
        return False, 0.0, 0.0
    if -(ax * ux + ay * uy) <= -0.2:
        return False, 0.0, 0.0
    st = (radius - d) / radius
    bx, by = ax / d, ay / d
    sx, sy = -by, bx
    if sx * ux + sy * uy + 1e-9 < 0:
        sx, sy = -sx, -sy
    return True, (bx + sx) * st, (by + sy) * st


SEARCH_STEP, SEARCH_GROWTH = 0.04, 0.15
"""The earliest-meeting search of `time_to_ball_rows` steps t by SEARCH_STEP + SEARCH_GROWTH * t, s."""


@numba.njit(cache=True, nogil=True)
def _time_needed(px, py, yaw, vx, vy, bx, by, dx, dy, speed_b, stop, t, v_max, accel, w_max, reach, ball_decel,
                 turn_weight):
    """Seconds a robot needs to reach where the ball will be after ``t`` s (one row)."""
    tt = min(t, stop)
    travel = speed_b * tt - 0.5 * ball_decel * tt * tt
    rx = bx + dx * travel - px
    ry = by + dy * travel - py
    dist = math.sqrt(rx * rx + ry * ry)
    d = max(dist - reach, 0.0)
    ux, uy = rx / max(dist, 1e-9), ry / max(dist, 1e-9)
    v0 = min(max(vx * ux + vy * uy, -v_max), v_max)
    t_acc = (v_max - v0) / accel
    d_acc = (v_max * v_max - v0 * v0) / (2 * accel)
    if d > d_acc:
        t_run = t_acc + (d - d_acc) / v_max
    else:
        t_run = (-v0 + math.sqrt(max(v0 * v0 + 2 * accel * d, 0.0))) / accel
    err = (math.atan2(ry, rx) - yaw + math.pi) % (2 * math.pi) - math.pi
    return t_run + turn_weight * abs(err) / w_max


@numba.njit(cache=True, nogil=True)
def time_to_ball_rows(pos, yaw, vel, ball, ball_vel, v_max, accel, w_max, reach, iterations, ball_decel,
                      turn_weight, horizon, out):
    """Analytic time to the ball for M rows: pos, vel, ball, ball_vel (M, 2), yaw (M,); writes
    out (M,) seconds (see `prediction.AnalyticTimeToBall`; ``horizon`` <= 0 skips the search
    for the earliest meeting)."""
    for i in range(pos.shape[0]):
        bvx, bvy = ball_vel[i, 0], ball_vel[i, 1]
        speed_b = math.sqrt(bvx * bvx + bvy * bvy)
        dx, dy = bvx / max(speed_b, 1e-9), bvy / max(speed_b, 1e-9)
        stop = speed_b / ball_decel
        px, py, yw, vx, vy, bx, by = pos[i, 0], pos[i, 1], yaw[i], vel[i, 0], vel[i, 1], ball[i, 0], ball[i, 1]
        found = False
        if horizon > 0 and speed_b > 0:
            # The earliest meeting: march t until the robot can be where the ball is by then.
            t = 0.0
            f = _time_needed(px, py, yw, vx, vy, bx, by, dx, dy, speed_b, stop, 0.0, v_max, accel, w_max, reach,
                             ball_decel, turn_weight)
            if f <= 0.0:
                out[i] = 0.0
                found = True
            while not found and t < horizon:
                h = SEARCH_STEP + SEARCH_GROWTH * t
                g = _time_needed(px, py, yw, vx, vy, bx, by, dx, dy, speed_b, stop, t + h, v_max, accel, w_max,
                                 reach, ball_decel, turn_weight) - (t + h)
                if g <= 0.0:
                    out[i] = t + h * f / (f - g)
                    found = True
                t, f = t + h, g
        if not found:
            t = 0.0
            for _ in range(iterations):
                t = _time_needed(px, py, yw, vx, vy, bx, by, dx, dy, speed_b, stop, t, v_max, accel, w_max, reach,
                                 ball_decel, turn_weight)
            out[i] = t


@numba.njit(cache=True, nogil=True)
def approach_rows(pos, yaw, ball, ball_vel, aim, behind, obstacles, ok, mask, obstacle_radius, v_max, w_max,
                  turn_accel, accel, out_vel, out_dribble):
    """`behaviours._approach_and_catch` for M robots: pos, ball, ball_vel, aim (M, 2), yaw,
    behind (M,), obstacles (M, K, 2), ok (M, K) bool, mask (M,) bool (robots to move; the
    others get zero velocity); writes out_vel (M, 3) and out_dribble (M,) bool."""
    M, K = ok.shape
    rows = 0
    for i in range(M):
        if mask[i]:
            rows += 1
    p2 = np.empty((rows, 2))
    y1 = np.empty(rows)
    spot = np.empty((rows, 2))
    face = np.empty(rows)
    obs = np.empty((rows, K + 1, 2))
    okk = np.empty((rows, K + 1), np.bool_)
    rad = np.full((rows, K + 1), obstacle_radius)
    cap = np.ones(rows)
    centre = np.full((rows, 2), 1e9)
    actual = np.zeros((rows, 2))
    fight = np.zeros(M, np.bool_)
    j = 0
    for i in range(M):
        bx, by = ball[i, 0], ball[i, 1]
        gx, gy = bx - pos[i, 0], by - pos[i, 1]
        g = min(max(math.sqrt(gx * gx + gy * gy) / v_max, 0.0), 1.0)
        lx, ly = bx + ball_vel[i, 0] * g, by + ball_vel[i, 1] * g
        ax, ay = aim[i, 0] - lx, aim[i, 1] - ly
        an = max(math.sqrt(ax * ax + ay * ay), 1e-9)
        ax, ay = ax / an, ay / an
        rx, ry = lx - pos[i, 0], ly - pos[i, 1]
        dist = math.sqrt(rx * rx + ry * ry)
        out_dribble[i] = dist < 1.2
        out_vel[i, 0] = 0.0
        out_vel[i, 1] = 0.0
        out_vel[i, 2] = 0.0
        if not mask[i]:
            continue
        behind_ok = (rx * ax + ry * ay > 0.7 * dist) or (behind[i] <= 0)
        p2[j, 0], p2[j, 1], y1[j] = pos[i, 0], pos[i, 1], yaw[i]
        if behind_ok or dist < 0.45:
            spot[j, 0], spot[j, 1] = lx, ly
        else:
            spot[j, 0], spot[j, 1] = lx - behind[i] * ax, ly - behind[i] * ay
        if dist < 1.0:
            face[j] = math.atan2(aim[i, 1] - pos[i, 1], aim[i, 0] - pos[i, 0])
        else:
            face[j] = math.atan2(ly - pos[i, 1], lx - pos[i, 0])
        contested = False
        for k in range(K):
            ox, oy = obstacles[i, k, 0], obstacles[i, k, 1]
            near = math.sqrt((ox - bx) ** 2 + (oy - by) ** 2) < 0.9
            obs[j, k, 0], obs[j, k, 1] = ox, oy
            okk[j, k] = ok[i, k] and not near
            if near and ok[i, k]:
                contested = True
        if behind_ok or dist < 0.6:
            obs[j, K, 0], obs[j, K, 1] = 1e6, 1e6
        else:
            obs[j, K, 0], obs[j, K, 1] = bx, by
        okk[j, K] = True
        rad[j, K] = 0.45
        fight[i] = contested and dist < 1.0
        j += 1
    res = np.empty((rows, 3))
    move_rows(p2, y1, spot, face, obs, okk, rad, cap, 6.0, centre, 0.0, actual, v_max, w_max, turn_accel,
              accel, res)
    j = 0
    for i in range(M):
        if not mask[i]:
            continue
        vx, vy = res[j, 0], res[j, 1]
        n = math.sqrt(vx * vx + vy * vy)
        if fight[i] and n > 1e-6:  # a contested ball is fought for at full push
            vx, vy = vx / n, vy / n
        out_vel[i, 0], out_vel[i, 1], out_vel[i, 2] = vx, vy, res[j, 2]
        j += 1


_jit = numba.njit(cache=True, nogil=True, fastmath=False)
"""The compile options of the kernels below (no fastmath: they repeat the numpy reference's
float operations in the same order, so results agree bit for bit)."""


@_jit
def respect_box_row(px, py, vx, vy, lox, loy, hix, hiy, ax, ay, approach, v_max, accel):
    """`behaviours.respect_box` for one robot (same float operations, same order): centre
    (px, py) m, normalised world velocity (vx, vy), box [lo, hi] m, actual velocity (ax, ay)
    m/s; returns the filtered (vx, vy)."""
    qx = min(max(px, lox), hix)
    qy = min(max(py, loy), hiy)
    ox, oy = px - qx, py - qy
    d = math.hypot(ox, oy)
    f0, f1, f2, f3 = px - lox, hix - px, py - loy, hiy - py
    if d < 1e-9:  # inside: out through the nearest side (the first of equals, as argmin)
        fmin, ux, uy = f0, -1.0, 0.0
        if f1 < fmin:
            fmin, ux, uy = f1, 1.0, 0.0
        if f2 < fmin:
            fmin, ux, uy = f2, 0.0, -1.0
        if f3 < fmin:
            fmin, ux, uy = f3, 0.0, 1.0
        margin = -fmin
    else:
        dd = max(d, 1e-9)
        ux, uy = ox / dd, oy / dd
        margin = d
    allow = math.sqrt(2 * approach * max(margin - 0.05, 0.0)) / v_max
    excess = max(-(vx * ux + vy * uy) - allow, 0.0)
    vx, vy = vx + excess * ux, vy + excess * uy
    v_in = max(-(ax * ux + ay * uy), 0.0)
    stop = v_in * v_in / (2 * accel) + 0.05
    if margin < stop and v_in > 0:
        vx, vy = vx + ux * 0.35, vy + uy * 0.35
    if margin < 0:
        return ux, uy
    return vx, vy


@_jit
def _store_robot_frame(out, vel, b, i, wx, wy, c, s):
    """Write the team-frame velocity (wx, wy), capped at norm 1, into ``out[b, i]`` in the robot
    frame (heading cos c, sin s), keeping the angular command ``vel[b, i, 2]``."""
    norm = max(math.hypot(wx, wy), 1.0)
    wx, wy = wx / norm, wy / norm
    out[b, i, 0] = c * wx + s * wy
    out[b, i, 1] = -s * wx + c * wy
    out[b, i, 2] = vel[b, i, 2]


@_jit
def keep_out_boxes(pos, vel, cos_yaw, sin_yaw, actual, lo, hi, approach, v_max, accel, out):
    """`behaviours.in_world` with `behaviours.respect_box` for every box in turn, fused:
    pos (B, n, 2) m and actual (B, n, 2) m/s in the team frame, vel (B, n, 3) normalised
    robot-frame commands, cos_yaw / sin_yaw (B, n) of the headings, lo / hi (K, B, n, 2) the
    boxes, m (team frame); writes out (B, n, 3) (angular part kept)."""
    K = lo.shape[0]
    for b in range(vel.shape[0]):
        for i in range(vel.shape[1]):
            c, s = cos_yaw[b, i], sin_yaw[b, i]
            v0, v1 = vel[b, i, 0], vel[b, i, 1]
            wx, wy = c * v0 - s * v1, s * v0 + c * v1
            for k in range(K):
                wx, wy = respect_box_row(pos[b, i, 0], pos[b, i, 1], wx, wy, lo[k, b, i, 0], lo[k, b, i, 1],
                                         hi[k, b, i, 0], hi[k, b, i, 1], actual[b, i, 0], actual[b, i, 1],
                                         approach, v_max, accel)
            _store_robot_frame(out, vel, b, i, wx, wy, c, s)


@_jit
def obey_rules_rows(pos, vel, yaw, actual, role, toucher, kickoff, kickoff_line, taker_line, half_line, areas,
                    pa_clock, dt, pa_x, pa_y, keeper, team_ball, own_sp, stay, allowed, geometry, approach, v_max,
                    accel, circle, their_sp, centre, radius, out):
    """`CambadaTeam._obey_rules` fused, its boxes never stored: pos (B, n, 2) m and actual
    (B, n, 2) m/s in the team frame, vel (B, n, 3) normalised robot-frame commands, yaw
    (B, n) rad the headings, role (B, n) int and ``toucher`` the Toucher's role id.

    * ``kickoff`` (some field has a kickoff not in play): first the kickoff box, on the
      fields of ``kickoff_line`` (B,) bool [(x_line, -1e3), (1e4, 1e4)] with x_line
      ``taker_line`` for the Toucher and ``half_line`` for the rest, far away
      ([1e4, 1e4]) elsewhere (`team._kickoff_box`);
    * ``areas`` (``rules.area_rules``): advances ``pa_clock`` (B, n) s in place by ``dt``
      for robots whose centre is in a penalty area (|x| > ``pa_x``, |y| < ``pa_y``), the
      ``keeper`` in its own not counted (`CambadaTeam._area_clock`); then the four area boxes
      of `area_boxes` (geometry (4, 2, 2), ``allowed`` (2,)), for the field robots (not the
      keeper, not the Toucher of our set piece, ``own_sp`` (B,) bool) with ``pa_clock`` <
      ``stay`` as fresh.

    Every box in that order by `respect_box_row`, then `_store_robot_frame` into out
    (B, n, 3), as `keep_out_boxes`. With ``circle`` then, on the fields of ``their_sp`` (B,)
    bool (their set piece), the circle of ``radius`` m round ``centre`` (B, n, 2) as
    `keep_out_circles` does it to those commands (`setplays.respect_their_circle`); without
    any box the circle filters ``vel`` itself. Rows neither filter touches are ``vel``
    unchanged. Returns True (out then unfinished, ``pa_clock`` advanced) when `area_boxes`
    would report a tie in distance to the ball: the caller takes the numpy boxes."""
    B, n = pos.shape[0], pos.shape[1]
    d = np.empty(n)
    field = np.empty(n, np.bool_)
    fresh = np.empty(n, np.bool_)
    if areas:
        for b in range(B):
            for i in range(n):
                px, py = pos[b, i, 0], pos[b, i, 1]
                in_pa = abs(px) > pa_x and abs(py) < pa_y
                own_keeper = i == keeper and px < 0
                pa_clock[b, i] = pa_clock[b, i] + dt if in_pa and not own_keeper else 0.0
    for b in range(B):
        if areas:
            for i in range(n):
                field[i] = i != keeper and not (own_sp[b] and role[b, i] == toucher)
                fresh[i] = pa_clock[b, i] < stay
                if field[i] and fresh[i]:
                    d[i] = math.hypot(pos[b, i, 0] - team_ball[b, 0], pos[b, i, 1] - team_ball[b, 1])
                else:
                    d[i] = np.inf
            for i in range(n):
                for j in range(n):
                    if j != i and d[j] == d[i] and d[i] < np.inf:
                        return True
        for i in range(n):
            c, s = math.cos(yaw[b, i]), math.sin(yaw[b, i])
            v0, v1 = vel[b, i, 0], vel[b, i, 1]
            wx, wy = c * v0 - s * v1, s * v0 + c * v1
            px, py, ax, ay = pos[b, i, 0], pos[b, i, 1], actual[b, i, 0], actual[b, i, 1]
            if kickoff:
                if kickoff_line[b]:
                    lox = taker_line if role[b, i] == toucher else half_line
                    wx, wy = respect_box_row(px, py, wx, wy, lox, -1e3, 1e4, 1e4, ax, ay, approach, v_max, accel)
                else:
                    wx, wy = respect_box_row(px, py, wx, wy, 1e4, 1e4, 1e4, 1e4, ax, ay, approach, v_max, accel)
            if areas:
                rank = 0
                for j in range(n):
                    if d[j] < d[i] or (d[j] == d[i] and j < i):
                        rank += 1
                for side in range(2):
                    free = rank < allowed[side] and field[i] and fresh[i]
                    for kind in range(2):
                        k = 2 * side + kind
                        if field[i] and not (kind == 1 and free):
                            wx, wy = respect_box_row(px, py, wx, wy, geometry[k, 0, 0], geometry[k, 0, 1],
                                                     geometry[k, 1, 0], geometry[k, 1, 1], ax, ay, approach, v_max,
                                                     accel)
                        else:
                            wx, wy = respect_box_row(px, py, wx, wy, 1e4, 1e4, 1e4 + 1.0, 1e4 + 1.0, ax, ay,
                                                     approach, v_max, accel)
            if kickoff or areas:
                _store_robot_frame(out, vel, b, i, wx, wy, c, s)
            else:
                out[b, i, 0], out[b, i, 1], out[b, i, 2] = v0, v1, vel[b, i, 2]
            if circle and their_sp[b]:
                v0, v1 = out[b, i, 0], out[b, i, 1]
                wx, wy = c * v0 - s * v1, s * v0 + c * v1
                wx, wy = _circle_row(px, py, wx, wy, centre[b, i, 0], centre[b, i, 1], ax, ay, radius, accel)
                _store_robot_frame(out, out, b, i, wx, wy, c, s)
    return False


@_jit
def _circle_row(px, py, wx, wy, cx, cy, ax, ay, radius, accel):
    """`behaviours.respect_circle` for one robot: centre (px, py) m, world-frame normalised
    command (wx, wy), circle round (cx, cy) of ``radius`` m, actual velocity (ax, ay) m/s;
    returns the filtered (wx, wy)."""
    ox, oy = px - cx, py - cy
    d = math.hypot(ox, oy)
    dd = max(d, 1e-9)
    ux, uy = ox / dd, oy / dd
    margin = d - radius
    inward = min(wx * ux + wy * uy, 0.0)
    if margin < 0.6:
        wx, wy = wx - inward * ux, wy - inward * uy
    v_in = max(-(ax * ux + ay * uy), 0.0)
    stop = v_in * v_in / (2 * accel) + 0.1
    if margin < stop or margin < 0:
        wx, wy = wx + ux * 0.35, wy + uy * 0.35
    return wx, wy


@_jit
def area_boxes(pos, team_ball, field, fresh, allowed, geometry, lo, hi):
    """`CambadaTeam._area_boxes` into lo / hi (4, B, n, 2): pos (B, n, 2) m, team_ball (B, 2)
    m (team frame), field / fresh (B, n) bool (a field robot not exempt / in a penalty area
    less than `cycle.AREA_STAY` s), allowed (2,) robots allowed in our / their penalty area,
    geometry (4, 2, 2) the boxes' [lo, hi] corners in order (our goal area, our penalty area,
    their goal area, their penalty area). A robot may be in a penalty area if among the
    ``allowed`` field robots nearest the ball (stable rank); a box that does not apply to a
    robot lies far away ([1e4, 1e4 + 1]). Returns True when two candidates are exactly as
    far from the ball on some field: numpy's argsort orders such ties its own way (not
    stably), so the caller then takes the numpy reference instead."""
    B, n = field.shape
    d = np.empty(n)
    tie = False
    for b in range(B):
        for i in range(n):
            if field[b, i] and fresh[b, i]:
                d[i] = math.hypot(pos[b, i, 0] - team_ball[b, 0], pos[b, i, 1] - team_ball[b, 1])
            else:
                d[i] = np.inf
        for i in range(n):
            rank = 0
            for j in range(n):
                if d[j] < d[i] or (d[j] == d[i] and j < i):
                    rank += 1
                if j != i and d[j] == d[i] and d[i] < np.inf:
                    tie = True
            for side in range(2):
                free = rank < allowed[side] and field[b, i] and fresh[b, i]
                for kind in range(2):
                    k = 2 * side + kind
                    who = field[b, i] and not (kind == 1 and free)
                    for a in range(2):
                        lo[k, b, i, a] = geometry[k, 0, a] if who else 1e4
                        hi[k, b, i, a] = geometry[k, 1, a] if who else 1e4 + 1.0
    return tie


@_jit
def integrate_ball(inbox, age, staleness, goalie, sees_ball, seen_ball, seen_vel, fake_distance, col, ball, ball_vel,
                   known):
    """`WorldModel._integrate_numpy` (the ball belief from the robot's own sighting and the
    teammates' radio reports), same float operations in the same order (sums over senders
    sequential, as numpy's for fewer than 8 senders): inbox (B, recv, send, K) packets,
    age (B, recv, send) s, staleness s, goalie the goalkeeper's index (-1: none; its report
    is used only when no field player's is), sees_ball (B, n) bool, seen_ball / seen_vel
    (B, n, 2) the own sightings (team frame, m, m/s), fake_distance m, col (7,) the packet
    columns (x, y, ball_x, ball_y, ball_vx, ball_vy, sees_ball); updates ball / ball_vel
    (B, n, 2) and known (B, n) in place."""
    B, n, S = age.shape
    cx, cy, cbx, cby, cvx, cvy, csees = col[0], col[1], col[2], col[3], col[4], col[5], col[6]
    ok = np.empty(S, np.bool_)
    inl = np.empty(S, np.bool_)
    for b in range(B):
        for i in range(n):
            any_field = False
            for j in range(S):
                ok[j] = age[b, i, j] <= staleness and inbox[b, i, j, csees] > 0.5
                if ok[j] and j != goalie:
                    any_field = True
            if goalie >= 0 and n > 1 and any_field:
                ok[goalie] = False
            cnt = 0
            for j in range(S):
                if ok[j]:
                    cnt += 1
            den = float(max(cnt, 1))
            mx, my = 0.0, 0.0
            for j in range(S):
                w = 1.0 if ok[j] else 0.0
                if j == 0:
                    mx, my = inbox[b, i, j, cbx] * w, inbox[b, i, j, cby] * w
                else:
                    mx += inbox[b, i, j, cbx] * w
                    my += inbox[b, i, j, cby] * w
            mx, my = mx / den, my / den
            var = 0.0
            for j in range(S):
                dx, dy = inbox[b, i, j, cbx] - mx, inbox[b, i, j, cby] - my
                term = (dx * dx + dy * dy) * (1.0 if ok[j] else 0.0)
                var = term if j == 0 else var + term
            var = var / den
            tol = max(2 * math.sqrt(var), 0.5)
            best, dbest = 0, np.inf
            cnt_r = 0
            for j in range(S):
                dx, dy = inbox[b, i, j, cbx] - mx, inbox[b, i, j, cby] - my
                inl[j] = ok[j] and math.sqrt(dx * dx + dy * dy) <= tol
                if inl[j]:
                    sx, sy = inbox[b, i, j, cx] - inbox[b, i, j, cbx], inbox[b, i, j, cy] - inbox[b, i, j, cby]
                    d = math.sqrt(sx * sx + sy * sy)
                    if d < dbest:
                        best, dbest = j, d
                    if age[b, i, j] <= 0.25:
                        cnt_r += 1
            have = dbest < np.inf
            rx, ry = 0.0, 0.0
            den_r = float(max(cnt_r, 1))
            for j in range(S):
                w = 1.0 if (inl[j] and age[b, i, j] <= 0.25) else 0.0
                if j == 0:
                    rx, ry = inbox[b, i, j, cbx] * w, inbox[b, i, j, cby] * w
                else:
                    rx += inbox[b, i, j, cbx] * w
                    ry += inbox[b, i, j, cby] * w
            rx, ry = rx / den_r, ry / den_r
            own = sees_ball[b, i]
            if own and cnt_r >= 2:
                fx, fy = seen_ball[b, i, 0] - rx, seen_ball[b, i, 1] - ry
                if math.sqrt(fx * fx + fy * fy) > fake_distance:
                    own = False
            if own:
                ball[b, i, 0], ball[b, i, 1] = seen_ball[b, i, 0], seen_ball[b, i, 1]
                ball_vel[b, i, 0], ball_vel[b, i, 1] = seen_vel[b, i, 0], seen_vel[b, i, 1]
            elif have:
                ball[b, i, 0], ball[b, i, 1] = inbox[b, i, best, cbx], inbox[b, i, best, cby]
                ball_vel[b, i, 0], ball_vel[b, i, 1] = inbox[b, i, best, cvx], inbox[b, i, best, cvy]
            known[b, i] = own or have


@_jit
def greedy_assign(targets, robots, active, order, out):
    """`positioning.assign_numpy` (greedy assignment): targets (B, k, 2) m, robots (B, n, 2)
    m, active (B, n) bool, order (B, k) positioning indices in descending priority; writes
    out (B, n) each robot's positioning index (-1 none). In turn each positioning goes to
    the closest free robot (the first of equals), while one is free."""
    B, n = active.shape
    free = np.empty(n, np.bool_)
    for b in range(B):
        for i in range(n):
            free[i] = active[b, i]
            out[b, i] = -1
        for rank in range(order.shape[1]):
            p = order[b, rank]
            who, best = -1, np.inf
            for i in range(n):
                if free[i]:
                    d = math.hypot(robots[b, i, 0] - targets[b, p, 0], robots[b, i, 1] - targets[b, p, 1])
                    if d < best:
                        who, best = i, d
            if who >= 0:
                out[b, who] = p
                free[who] = False


@_jit
def np_argmin(v):
    """``np.argmin`` of the 1-D ``v``: the first minimum, or the first nan if there is one."""
    best, low = 0, v[0]
    if math.isnan(low):
        return 0
    for i in range(1, v.shape[0]):
        if math.isnan(v[i]):
            return i
        if v[i] < low:
            best, low = i, v[i]
    return best


@_jit
def np_min(v):
    """``np.min`` of the 1-D ``v`` (nan if there is one)."""
    low = v[0]
    for i in range(v.shape[0]):
        if math.isnan(v[i]):
            return v[i]
        if v[i] < low:
            low = v[i]
    return low


@_jit
def cycle_estimates(pos, sees_ball, seen_ball, seen_ball_vel, ball_age, has_ball_age, sees_opp, seen_opps, opp_age,
                    has_opp_age, wm_ball, wm_opps, wm_mates, mate_ok, far, goal_x, guard_radius, ball, opps,
                    opp_known, team_ball, team_ball_vel, team_opps, team_known, obstacles, obstacle_ok, goal_open,
                    goal_open_own, packet_age, staleness, phase, restart_ours, play, dropped_ball, fresh, own_sp,
                    opp_sp):
    """`cycle._estimates` and the obstacles and goal checks of `Cycle.build`, fused (same
    float operations, numpy's argmin and min): pos (B, n, 2) m; the perception's sees_ball
    (B, n), seen_ball / seen_ball_vel (B, n, 2), ball_age (B, n) s (read if has_ball_age,
    else 0 where seen, inf elsewhere), sees_opp (B, n, m), seen_opps (B, n, m, 2), opp_age
    (B, n, m) s (read if has_opp_age); the world model's wm_ball (B, n, 2), wm_opps
    (B, n, m, 2), wm_mates (B, n, n, 2), mate_ok (B, n, n); far m (where an unseen opponent
    stands), goal_x m (the attacked goal's centre (goal_x, 0)), guard_radius m. Writes the
    per-robot ball (B, n, 2), opps (B, n, m, 2), opp_known (B, n, m); the team's team_ball /
    team_ball_vel (B, 2), team_opps (B, m, 2), team_known (B, m); obstacles (B, n, n + m, 2)
    with obstacle_ok (B, n, n + m) (no robot its own obstacle); goal_open (B,) and
    goal_open_own (B, n) (no opponent estimate within guard_radius of the goal). All in the
    team frame. Also the rest of `Cycle.build`: fresh (B, n, n) packet_age <= staleness,
    own_sp / opp_sp (B,) a set piece (phase neither ``play`` nor ``dropped_ball``) of ours
    (restart_ours > 0) / theirs (< 0)."""
    B, n = sees_ball.shape
    for b in range(B):
        setpiece = phase[b] != play and phase[b] != dropped_ball
        own_sp[b] = setpiece and restart_ours[b] > 0
        opp_sp[b] = setpiece and restart_ours[b] < 0
        for i in range(n):
            for j in range(n):
                fresh[b, i, j] = packet_age[b, i, j] <= staleness
    m = sees_opp.shape[2]
    age = np.empty(n)
    dist = np.empty(n)
    oage = np.empty((n, m))
    col = np.empty(n)
    for b in range(B):
        # Per robot: its own ball sighting, else its belief; the opponents it has seen.
        for i in range(n):
            s = sees_ball[b, i]
            for a in range(2):
                ball[b, i, a] = seen_ball[b, i, a] if s else wm_ball[b, i, a]
            age[i] = ball_age[b, i] if has_ball_age else (0.0 if s else np.inf)
            open_own = True
            for k in range(m):
                oa = opp_age[b, i, k] if has_opp_age else (0.0 if sees_opp[b, i, k] else np.inf)
                oage[i, k] = oa
                known = math.isfinite(oa) or sees_opp[b, i, k]
                opp_known[b, i, k] = known
                for a in range(2):
                    opps[b, i, k, a] = wm_opps[b, i, k, a] if known else far
                if not math.hypot(opps[b, i, k, 0] - goal_x, opps[b, i, k, 1] - 0.0) > guard_radius:
                    open_own = False
            goal_open_own[b, i] = open_own
            for j in range(n):
                obstacle_ok[b, i, j] = mate_ok[b, i, j] and j != i
                obstacles[b, i, j, 0], obstacles[b, i, j, 1] = wm_mates[b, i, j, 0], wm_mates[b, i, j, 1]
            for k in range(m):
                obstacle_ok[b, i, n + k] = opp_known[b, i, k]
                obstacles[b, i, n + k, 0], obstacles[b, i, n + k, 1] = wm_opps[b, i, k, 0], wm_opps[b, i, k, 1]
        # The team's ball: the freshest own sighting, ties to the robot nearest to its ball.
        lowest = np_min(age)
        for i in range(n):
            if age[i] == lowest:
                dist[i] = math.hypot(seen_ball[b, i, 0] - pos[b, i, 0], seen_ball[b, i, 1] - pos[b, i, 1])
            else:
                dist[i] = np.inf
        best = np_argmin(dist)
        for a in range(2):
            team_ball[b, a] = seen_ball[b, best, a]
            team_ball_vel[b, a] = seen_ball_vel[b, best, a]
        # The team's opponents: per opponent the freshest sighting.
        open_team = True
        for k in range(m):
            any_known = False
            for i in range(n):
                col[i] = oage[i, k]
                if opp_known[b, i, k]:
                    any_known = True
            who = np_argmin(col)
            team_known[b, k] = any_known
            for a in range(2):
                team_opps[b, k, a] = seen_opps[b, who, k, a] if any_known else far
            if not math.hypot(team_opps[b, k, 0] - goal_x, team_opps[b, k, 1] - 0.0) > guard_radius:
                open_team = False
        goal_open[b] = open_team


@_jit
def _clamp(x, hi):
    """``np.minimum(np.maximum(x, -hi), hi)`` of a float (nan stays nan)."""
    lo = -hi
    x = lo if x < lo else x
    return hi if x > hi else x


@_jit
def _sign(x):
    """``np.sign`` of a float."""
    if x > 0:
        return 1.0
    if x < 0:
        return -1.0
    return x * 0.0  # 0 (and nan) as numpy


@_jit
def keep_away_rows(p, ball, distance, half_length, half_width, out):
    """`setplays.keep_away`: points p (B, K, 2) pushed out to ``distance`` m from ``ball``
    (B, 2), staying in the field (half_length, half_width m, 0.3 m inside); where clamping
    brings one back inside the circle, the point beside the ball towards the field's centre.
    Writes out (B, K, 2). Team frame, m."""
    hx, hy = half_length - 0.3, half_width - 0.3
    for b in range(p.shape[0]):
        bx, by = ball[b, 0], ball[b, 1]
        ix, iy = -_sign(bx) + 1e-9, -_sign(by) + 1e-9
        iz = math.hypot(ix, iy)
        ix, iy = ix / iz, iy / iz
        for k in range(p.shape[1]):
            dx, dy = p[b, k, 0] - bx, p[b, k, 1] - by
            n = math.hypot(dx, dy)
            if n > 1e-6:
                nn = max(n, 1e-6)
                ux, uy = dx / nn, dy / nn
            else:
                ux, uy = -1.0, 0.0
            if n < distance:
                ox, oy = bx + ux * distance, by + uy * distance
            else:
                ox, oy = p[b, k, 0], p[b, k, 1]
            ox, oy = _clamp(ox, hx), _clamp(oy, hy)
            if math.hypot(ox - bx, oy - by) < distance - 1e-6:
                ox, oy = _clamp(bx + ix * (distance + 0.1), hx), _clamp(by + iy * (distance + 0.1), hy)
            out[b, k, 0], out[b, k, 1] = ox, oy


@_jit
def barrier_spot_rows(ball, distance, half_length, half_width, penalty_area_depth, c45, s45, out):
    """`setplays.barrier_spots` before `keep_away_rows`: writes out (B, 5, 2) the spots for
    ``ball`` (B, 2) in priority order (rule 1, rule 3, rule 2 twice, rule 4), clamped 0.4 m
    inside the field. c45 / s45 the cosine and sine of 45 degrees (numpy's). Team frame, m."""
    hx, hy = half_length - 0.4, half_width - 0.4
    edge = -half_length + penalty_area_depth + 0.6
    for b in range(ball.shape[0]):
        bx, by = ball[b, 0], ball[b, 1]
        lx, ly = -half_length - bx, 0.0 - by
        L = max(math.hypot(lx, ly), 1e-9)
        ux, uy = lx / L, ly / L
        sign = -1.0 if by >= 0 else 1.0
        rx, ry = c45 * ux - sign * s45 * uy, sign * s45 * ux + c45 * uy
        near = 1.0 if by >= 0 else -1.0
        sx, sy = -1.0, 0.4 * near
        sn = math.hypot(sx, sy)
        sx, sy = sx / sn, sy / sn
        out[b, 0, 0], out[b, 0, 1] = bx + distance * ux, by + distance * uy
        out[b, 1, 0], out[b, 1, 1] = bx + distance * rx, by + distance * ry
        out[b, 2, 0], out[b, 2, 1] = edge, min(max(by * 0.3 + 1.0, -2.5), 2.5)
        out[b, 3, 0], out[b, 3, 1] = edge, min(max(by * 0.3 - 1.0, -2.5), 2.5)
        out[b, 4, 0], out[b, 4, 1] = bx + distance * sx, by + distance * sy
        for k in range(5):
            out[b, k, 0], out[b, k, 1] = _clamp(out[b, k, 0], hx), _clamp(out[b, k, 1], hy)


@_jit
def shot_aim_rows(opps, goal_x, goal_width, out):
    """`striker.shot_aim`: opps (B, n, m, 2) each robot's opponent estimates; writes out
    (B, n, 2) the aim 0.3 m behind the goal line at goal_x m, 60 % of the half goal width
    (goal_width m) away from the opponent nearest the goal's centre (numpy's argmin)."""
    B, n, m = opps.shape[0], opps.shape[1], opps.shape[2]
    d = np.empty(m)
    for b in range(B):
        for i in range(n):
            for k in range(m):
                d[k] = math.hypot(opps[b, i, k, 0] - goal_x, opps[b, i, k, 1] - 0.0)
            ky = opps[b, i, np_argmin(d), 1]
            out[b, i, 0] = goal_x + 0.3
            out[b, i, 1] = (-0.6 if ky > 0 else 0.6) * goal_width / 2


@_jit
def goalie_defend_rows(pos, cos_yaw, sin_yaw, yaw, face, ball, ball_vel, goal_x, y_low, y_high, v_max, turn_accel,
                       w_max, out):
    """`behaviours.goalie_defend` (bGoalieDefend): pos, ball, ball_vel (B, k, 2) m, m/s;
    yaw (B, k) rad with its cos_yaw / sin_yaw; face (B, k) the heading to the ball, rad
    (numpy's arctan2); goal_x the own goal's centre line x, m; y_low / y_high the goalie's
    range along its line, m; v_max m/s, turn_accel rad/s^2, w_max rad/s. Writes out (B, k, 3)
    normalised robot-frame velocity (as `behaviours._robot_frame`). Team frame."""
    for b in range(pos.shape[0]):
        for i in range(pos.shape[1]):
            bx, by = ball[b, i, 0], ball[b, i, 1]
            tx, ty = bx - goal_x, by - 0.0
            tn = max(math.hypot(tx, ty), 1e-9)
            ux, uy = tx / tn, ty / tn
            y = 0.0 + uy * (0.5 / max(ux, 0.25))
            vx = ball_vel[b, i, 0]
            t = (goal_x + 0.5 - bx) / min(vx, -1e-3)
            if vx < -0.5 and t > 0:
                y = by + ball_vel[b, i, 1] * t
            y = min(max(y, y_low), y_high)
            dx, dy = goal_x + 0.5 - pos[b, i, 0], y - pos[b, i, 1]
            d = math.hypot(dx, dy)
            scale = min(1.0, math.sqrt(2 * 6.0 * d) / v_max)
            dd = max(d, 1e-9)
            wx, wy = dx / dd * scale, dy / dd * scale
            c, s = cos_yaw[b, i], sin_yaw[b, i]
            out[b, i, 0] = c * wx + s * wy
            out[b, i, 1] = -s * wx + c * wy
            err = (face[b, i] - yaw[b, i] + math.pi) % (2 * math.pi) - math.pi
            a = abs(err)
            rate = min(min(6.0 * a, 0.8 * math.sqrt(2 * turn_accel * a)), w_max)
            sign = 1.0 if err > 0 else (-1.0 if err < 0 else err * 0.0)
            out[b, i, 2] = sign * rate / w_max


@_jit
def replacer_spot_rows(ball, corner, half_length, half_width, penalty_area_depth, distance, out):
    """`setplays.replacer_spot`: ball (B, 2) m, corner (B,) bool; writes out (B, 2) where
    the Replacer waits: ``distance`` m from the ball towards the attacked goal (half the
    lateral pull), back and aside in the own half at a kickoff, beside the near post's side
    of the penalty area at a corner kick; 0.4 m inside the field. Team frame, m."""
    hx, hy = half_length - 0.4, half_width - 0.4
    for b in range(ball.shape[0]):
        bx, by = ball[b, 0], ball[b, 1]
        if corner[b]:
            sx, sy = half_length - penalty_area_depth - 1.0, _sign(by) * 1.2
        elif math.hypot(bx, by) < 0.3:
            sx, sy = -0.3, 1.6
        else:
            tx, ty = half_length - bx, (0.0 - by) * 0.5
            tn = max(math.hypot(tx, ty), 1e-9)
            sx, sy = bx + distance * (tx / tn), by + distance * (ty / tn)
        out[b, 0], out[b, 1] = _clamp(sx, hx), _clamp(sy, hy)


@_jit
def keep_out_circles(pos, vel, cos_yaw, sin_yaw, actual, centre, radius, accel, out):
    """`setplays.respect_their_circle` (`behaviours.respect_circle` inside the world frame
    round trip), fused: pos (F, n, 2) m, vel (F, n, 3) normalised robot-frame commands,
    cos_yaw / sin_yaw (F, n), actual (F, n, 2) m/s, centre (F, n, 2) m the circle each robot
    keeps out of, radius m, accel m/s^2 the robots' limit; writes out (F, n, 3). Team frame."""
    for b in range(vel.shape[0]):
        for i in range(vel.shape[1]):
            c, s = cos_yaw[b, i], sin_yaw[b, i]
            v0, v1 = vel[b, i, 0], vel[b, i, 1]
            wx, wy = c * v0 - s * v1, s * v0 + c * v1
            wx, wy = _circle_row(pos[b, i, 0], pos[b, i, 1], wx, wy, centre[b, i, 0], centre[b, i, 1],
                                 actual[b, i, 0], actual[b, i, 1], radius, accel)
            _store_robot_frame(out, vel, b, i, wx, wy, c, s)


@_jit
def choose_receiver_rows(pos, mates, mate_ok, opps, opp_ok, eligible, ahead, min_distance, max_distance, clearance,
                         out):
    """`passing.PassProtocol.choose_receiver_numpy`: for each robot as a passer at pos
    (B, n, 2), the teammate (of ``mates`` (B, n, n, 2) as it believes them, ``mate_ok``
    (B, n, n), ``eligible`` (B, n)) at least ``ahead`` m further in x, between
    ``min_distance`` and ``max_distance`` m away, whose pass line passes its opponents
    ``opps`` (B, n, m, 2) (``opp_ok`` (B, n, m)) at ``clearance`` m or more beyond 0.3 m
    from the passer (`behaviours.path_clear`), the most forward one (the first of equals);
    writes out (B, n) its index, -1 none. Team frame, m."""
    B, n = eligible.shape
    m = opps.shape[2]
    for b in range(B):
        for i in range(n):
            ax, ay = pos[b, i, 0], pos[b, i, 1]
            best, score = -1, -np.inf
            for j in range(n):
                mx, my = mates[b, i, j, 0], mates[b, i, j, 1]
                d = math.hypot(mx - ax, my - ay)
                if not (mate_ok[b, i, j] and eligible[b, j] and mx > ax + ahead and d >= min_distance
                        and d <= max_distance and j != i):
                    continue
                abx, aby = mx - ax, my - ay
                L = max(math.hypot(abx, aby), 1e-9)
                ux, uy = abx / L, aby / L
                clear = True
                for k in range(m):
                    if not opp_ok[b, i, k]:
                        continue
                    ox, oy = opps[b, i, k, 0], opps[b, i, k, 1]
                    t = min(max((ox - ax) * ux + (oy - ay) * uy, 0.0), L)
                    cx, cy = ax + ux * t, ay + uy * t
                    if math.hypot(ox - cx, oy - cy) < clearance and t > 0.3:
                        clear = False
                        break
                if clear and mx > score:
                    best, score = j, mx
            out[b, i] = best


@_jit
def believed_fastest_rows(times, eligible, last_striker, hysteresis, out):
    """`roles.believed_fastest_numpy`: times (B, n, n) s robot i's predicted time to the
    ball for teammate j, eligible / last_striker (B, n, n) bool, hysteresis s (the last
    Striker's credit); writes out (B, n) the teammate robot i believes fastest (numpy's
    argmin), -1 when none is eligible."""
    B, n, k = times.shape
    eff = np.empty(k)
    for b in range(B):
        for i in range(n):
            for j in range(k):
                eff[j] = times[b, i, j] - hysteresis * (1.0 if last_striker[b, i, j] else 0.0) \
                    if eligible[b, i, j] else np.inf
            best = np_argmin(eff)
            out[b, i] = best if math.isfinite(eff[best]) else -1


@_jit
def double_touch_rows(was_toucher, went_live, pos, team_ball, team_opps, touch, timeout, dt, blocked, block_clock):
    """`setplay.SetPlay._double_touch_numpy` in place: was_toucher (B, n) bool last cycle's
    Toucher, went_live (B,) bool the ball went into play, pos (B, n, 2) m, team_ball (B, 2)
    m, team_opps (B, m, 2) m, touch m (the touch distance), timeout s, dt s. A Toucher whose
    set piece went live is ``blocked`` (B,) (-1 none), its ``block_clock`` (B,) s restarting;
    the block lifts after ``timeout`` or when anyone else comes within ``touch`` of the ball
    (the blocked robot's column, robot 0 with none, not counted, as the reference)."""
    B, n = was_toucher.shape
    for b in range(B):
        first, had = 0, False
        for i in range(n):
            if was_toucher[b, i]:
                first, had = i, True
                break
        if went_live[b] and had:
            blocked[b] = first
            block_clock[b] = 0.0
        else:
            block_clock[b] = block_clock[b] + dt
        lift_block(b, pos, team_ball, team_opps, touch, timeout, blocked, block_clock)


@_jit
def lift_block(b, pos, ball, opps, touch, timeout, blocked, block_clock):
    """The end of `double_touch_rows` on field ``b``: the block lifts (``blocked[b]`` = -1)
    after ``timeout`` s on ``block_clock`` or when anyone else comes within ``touch`` m of
    the ``ball`` (B, 2): a robot of ``pos`` (B, n, 2) other than the blocked one (robot 0
    with none, as the numpy reference), or an opponent of ``opps`` (B, m, 2)."""
    skip = max(blocked[b], 0)
    bx, by = ball[b, 0], ball[b, 1]
    other = False
    for i in range(pos.shape[1]):
        if i != skip and math.hypot(pos[b, i, 0] - bx, pos[b, i, 1] - by) < touch:
            other = True
    for k in range(opps.shape[1]):
        if math.hypot(opps[b, k, 0] - bx, opps[b, k, 1] - by) < touch:
            other = True
    if block_clock[b] > timeout or other:
        blocked[b] = -1


@_jit
def kick_rows(pos, cos_yaw, sin_yaw, yaw, face, holding, power, obstacles, obstacle_ok, tolerance, clear_length,
              turn_accel, w_max, max_turn_rate, vel, kick, dribble):
    """`behaviours.kick_at` after its aim (``face`` (B, n) rad, numpy's arctan2): pos
    (B, n, 2) m, yaw (B, n) rad with cos_yaw / sin_yaw, holding (B, n) bool, power (B, n),
    obstacles (B, n, K, 2) m with obstacle_ok (B, n, K), tolerance rad, clear_length m,
    turn_accel rad/s^2 and w_max rad/s the held-ball turn limits, max_turn_rate rad/s (the
    normalisation). Writes vel (B, n, 3) (turn on the spot towards ``face``), kick (B, n)
    (``power`` when aligned within ``tolerance`` and no obstacle in the corridor of
    ``clear_length`` ahead, -1 otherwise) and dribble (B, n) (on unless firing)."""
    B, n = yaw.shape
    K = obstacle_ok.shape[2]
    for b in range(B):
        for i in range(n):
            c, s = cos_yaw[b, i], sin_yaw[b, i]
            vel[b, i, 0] = c * 0.0 + s * 0.0
            vel[b, i, 1] = -s * 0.0 + c * 0.0
            err = (face[b, i] - yaw[b, i] + math.pi) % (2 * math.pi) - math.pi
            a = abs(err)
            rate = min(min(6.0 * a, 0.8 * math.sqrt(2 * turn_accel * a)), w_max)
            sign = 1.0 if err > 0 else (-1.0 if err < 0 else err * 0.0)
            vel[b, i, 2] = sign * rate / max_turn_rate
            clear = True
            for k in range(K):
                rx, ry = obstacles[b, i, k, 0] - pos[b, i, 0], obstacles[b, i, k, 1] - pos[b, i, 1]
                fwd = c * rx + s * ry
                lat = -s * rx + c * ry
                if obstacle_ok[b, i, k] and fwd > 0.1 and fwd < clear_length + 0.3 and abs(lat) < 0.35 + 0.25:
                    clear = False
            fire = holding[b, i] and abs(err) < tolerance and clear
            kick[b, i] = power[b, i] if fire else -1.0
            dribble[b, i] = not fire


@_jit
def finish_cycle(role, pass_flag, catching, volley_live, phase, holding, vel, kick, lob, dribble, striker, passer,
                 receiver, replacer, no_pass, play, approaching, under_way, in_flight, actions):
    """The end of `CambadaTeam.act` in one pass over (B, n): role / pass_flag (B, n) int,
    catching (B, n) bool (a Receiver catching a pass), volley_live (B,) bool, phase (B,) int,
    holding (B, n) bool; the role ids ``striker`` ... ``replacer``, ``no_pass`` (the pass
    flag NONE) and ``play`` (the phase PLAY). Writes ``approaching`` (the Striker, a Passer
    without a pass under way, a catching Receiver, the Replacer of a live volley),
    ``under_way`` (pass flag set), ``in_flight`` (catching, or that Replacer) and the
    motion ``actions`` (B, n, 6) of the Command (vel (B, n, 3), kick power, lob / dribble
    as +-1, `behaviours.Command.to_actions`). Returns (free-ball fields: in play with
    nobody holding the ball, those with exactly one robot approaching)."""
    B, n = role.shape
    free_fields, one_fields = 0, 0
    for b in range(B):
        count = 0
        held = False
        for i in range(n):
            r = role[b, i]
            volley = r == replacer and volley_live[b]
            app = (r == striker or (r == passer and pass_flag[b, i] == no_pass) or (r == receiver and catching[b, i])
                   or volley)
            approaching[b, i] = app
            count += app
            under_way[b, i] = pass_flag[b, i] != no_pass
            in_flight[b, i] = catching[b, i] or volley
            held = held or holding[b, i]
            actions[b, i, 0], actions[b, i, 1], actions[b, i, 2] = vel[b, i, 0], vel[b, i, 1], vel[b, i, 2]
            actions[b, i, 3] = kick[b, i]
            actions[b, i, 4] = 1.0 if lob[b, i] else -1.0
            actions[b, i, 5] = 1.0 if dribble[b, i] else -1.0
        if phase[b] == play and not held:
            free_fields += 1
            one_fields += count == 1
    return free_fields, one_fields


BEHAVE_MASKS = ("support", "barrier", "goalie", "striking", "passer", "receiving", "set_piece")
"""The masks `behave_masks` writes, in order (`CambadaTeam._behave`)."""


@_jit
def behave_masks(role, incoming, pass_flag, goalie, striker, supporter, passer, receiver, toucher, replacer, barrier,
                 no_pass, out, anyof):
    """The role masks of `CambadaTeam._behave` in one pass: role / incoming / pass_flag
    (B, n) int (``incoming`` < 0: a Receiver without a pass coming, which supports);
    writes out (7, B, n) bool in the order of `BEHAVE_MASKS` (Supporter or idle Receiver,
    Barrier, Goalie, Striker or a Passer without a pass under way, Passer, a Receiver with
    a pass coming, Toucher or Replacer) and anyof (8,) bool: whether each mask has a robot,
    and (last) whether any pass flag is set."""
    B, n = role.shape
    anyof[:] = False
    for b in range(B):
        for i in range(n):
            r = role[b, i]
            idle = r == receiver and incoming[b, i] < 0
            m = (r == supporter or idle, r == barrier, r == goalie,
                 r == striker or (r == passer and pass_flag[b, i] == no_pass), r == passer,
                 r == receiver and not idle, r == toucher or r == replacer)
            for k in range(7):
                out[k, b, i] = m[k]
                anyof[k] = anyof[k] or m[k]
            anyof[7] = anyof[7] or pass_flag[b, i] != no_pass
