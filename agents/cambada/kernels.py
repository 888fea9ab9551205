"""Compiled (numba) kernels of the CAMBADA team's hottest numpy code.

`move_rows` computes, row by row, exactly what `behaviours._move` computes with numpy, and
`time_to_ball_rows` what `prediction.AnalyticTimeToBall.predict_numpy` computes (tests
check that they agree): at several calls per cycle over (robots x obstacles) or (observer x
teammate) arrays, numpy's per-operation overhead dominated the CAMBADA team's time.
"""

from __future__ import annotations

import math

import numba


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
                ax, ay = pos[i, 0] - obstacles[i, k, 0], pos[i, 1] - obstacles[i, k, 1]
                d = math.sqrt(ax * ax + ay * ay)
                if d <= 1e-6 or d >= radius[i, k]:
                    continue
                if -(ax * ux + ay * uy) <= -0.2:
                    continue
                st = (radius[i, k] - d) / radius[i, k]
                bx, by = ax / d, ay / d
                sx, sy = -by, bx
                if sx * ux + sy * uy + 1e-9 < 0:
                    sx, sy = -sx, -sy
                px += (bx + sx) * st
                py += (by + sy) * st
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
        err = (face[i] - yaw[i] + math.pi) % (2 * math.pi) - math.pi
        rate = min(min(6.0 * abs(err), 0.8 * math.sqrt(2 * turn_accel * abs(err))), w_max)
        out[i, 2] = math.copysign(rate, err) / w_max if err != 0 else 0.0


@numba.njit(cache=True, nogil=True)
def time_to_ball_rows(pos, yaw, vel, ball, ball_vel, v_max, accel, w_max, reach, iterations, ball_decel,
                      turn_weight, out):
    """Analytic time to the ball for M rows: pos, vel, ball, ball_vel (M, 2), yaw (M,); writes
    out (M,) seconds (see `prediction.AnalyticTimeToBall`)."""
    for i in range(pos.shape[0]):
        bvx, bvy = ball_vel[i, 0], ball_vel[i, 1]
        speed_b = math.sqrt(bvx * bvx + bvy * bvy)
        dx, dy = bvx / max(speed_b, 1e-9), bvy / max(speed_b, 1e-9)
        stop = speed_b / ball_decel
        t = 0.0
        for _ in range(iterations):
            tt = min(t, stop)
            travel = speed_b * tt - 0.5 * ball_decel * tt * tt
            rx = ball[i, 0] + dx * travel - pos[i, 0]
            ry = ball[i, 1] + dy * travel - pos[i, 1]
            dist = math.sqrt(rx * rx + ry * ry)
            d = max(dist - reach, 0.0)
            ux, uy = rx / max(dist, 1e-9), ry / max(dist, 1e-9)
            v0 = min(max(vel[i, 0] * ux + vel[i, 1] * uy, -v_max), v_max)
            t_acc = (v_max - v0) / accel
            d_acc = (v_max * v_max - v0 * v0) / (2 * accel)
            if d > d_acc:
                t_run = t_acc + (d - d_acc) / v_max
            else:
                t_run = (-v0 + math.sqrt(max(v0 * v0 + 2 * accel * d, 0.0))) / accel
            err = (math.atan2(ry, rx) - yaw[i] + math.pi) % (2 * math.pi) - math.pi
            t = t_run + turn_weight * abs(err) / w_max
        out[i] = t
