"""Compiled (numba) bMove: the CAMBADA behaviour called most often.

`move_rows` computes, row by row, exactly what `behaviours._move` computes with numpy
(a test checks that they agree): at several calls per cycle over (robots x obstacles)
arrays, numpy's per-operation overhead dominated the CAMBADA team's time.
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
