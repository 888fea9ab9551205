"""Top-down view of a field drawn with Pillow: no OpenGL, works headless everywhere.

Image x grows with world x, image y with -world y (blue attacks to the right).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from PIL import Image, ImageDraw

from soccer_env.config import RobotSpec
from soccer_env.field import FieldSpec
from soccer_env.referee import PHASES

_GRASS = (34, 120, 50)
_LINE = (235, 235, 235)
_TEAM = ((40, 90, 255), (250, 215, 30))
_BALL = (255, 120, 0)


class TopDownRenderer:
    """Draws field lines, robots (team colour, heading tick, ring when holding), ball,
    score, clock and game phase. ``scale`` is pixels per metre."""

    def __init__(self, field: FieldSpec, robot: RobotSpec, ball_radius: float, sizes: tuple[int, int],
                 scale: float = 30.0) -> None:
        self.field, self.robot, self.ball_radius, self.sizes, self.scale = field, robot, ball_radius, sizes, scale
        self.width = int(round(2 * field.x_limit * scale))
        self.height = int(round(2 * field.y_limit * scale)) + 24
        self._background = self._draw_field()

    def px(self, x: float, y: float) -> tuple[float, float]:
        """Pixel coordinates of world point (x, y)."""
        return ((x + self.field.x_limit) * self.scale, 24 + (self.field.y_limit - y) * self.scale)

    def _rect(self, d: ImageDraw.ImageDraw, x0: float, y0: float, x1: float, y1: float, w: int) -> None:
        a, b = self.px(x0, y1), self.px(x1, y0)
        d.rectangle([a, b], outline=_LINE, width=w)

    def _draw_field(self) -> Image.Image:
        f, s = self.field, self.scale
        img = Image.new("RGB", (self.width, self.height), _GRASS)
        d = ImageDraw.Draw(img)
        d.rectangle([0, 0, self.width, 24], fill=(20, 20, 20))
        w = max(1, int(round(f.line_width * s)))
        hl, hw = f.half_length, f.half_width
        self._rect(d, -hl, -hw, hl, hw, w)
        d.line([self.px(0, -hw), self.px(0, hw)], fill=_LINE, width=w)
        r = f.centre_circle_radius
        d.ellipse([self.px(-r, r), self.px(r, -r)], outline=_LINE, width=w)
        for sx in (-1, 1):
            pa, ga = f.penalty_area_depth, f.goal_area_depth
            self._rect(d, min(sx * hl, sx * (hl - pa)), -f.penalty_area_width / 2,
                       max(sx * hl, sx * (hl - pa)), f.penalty_area_width / 2, w)
            self._rect(d, min(sx * hl, sx * (hl - ga)), -f.goal_area_width / 2,
                       max(sx * hl, sx * (hl - ga)), f.goal_area_width / 2, w)
            m = self.px(sx * (hl - f.penalty_mark), 0)
            d.ellipse([m[0] - 2, m[1] - 2, m[0] + 2, m[1] + 2], fill=_LINE)
            colour = _TEAM[0] if sx < 0 else _TEAM[1]
            a = self.px(min(sx * hl, sx * (hl + f.goal_depth)), f.goal_width / 2)
            b = self.px(max(sx * hl, sx * (hl + f.goal_depth)), -f.goal_width / 2)
            d.rectangle([a, b], outline=colour, width=max(2, w))
        return img

    def draw(self, env: Any, field_index: int = 0) -> np.ndarray:
        """(H, W, 3) uint8 image of field ``field_index`` of a `SoccerVectorEnv`."""
        phys, ref = env.physics, env.referee
        img = self._background.copy()
        d = ImageDraw.Draw(img)
        pose = phys.robot_pose()[field_index]
        rr = self.robot.radius * self.scale
        for k in range(pose.shape[0]):
            team = 0 if k < self.sizes[0] else 1
            cx, cy = self.px(pose[k, 0], pose[k, 1])
            holding = bool(phys.holding[field_index, k])
            d.ellipse([cx - rr, cy - rr, cx + rr, cy + rr], fill=_TEAM[team],
                      outline=(255, 255, 255) if holding else (0, 0, 0), width=2)
            yaw = pose[k, 2]
            d.line([cx, cy, cx + rr * np.cos(yaw), cy - rr * np.sin(yaw)], fill=(0, 0, 0), width=3)
            label = str(k if team == 0 else k - self.sizes[0])
            d.text((cx - 3, cy - 5), label, fill=(0, 0, 0))
        b = phys.ball_pos()[field_index]
        bx, by = self.px(b[0], b[1])
        br = max(3.0, self.ball_radius * self.scale * (1 + 0.3 * max(b[2] - self.ball_radius, 0)))
        d.ellipse([bx - br, by - br, bx + br, by + br], fill=_BALL, outline=(0, 0, 0))
        d.text((8, 6), score_text(ref, field_index, gap="    "), fill=(255, 255, 255))
        return np.asarray(img)


def score_text(ref: Any, field: int, gap: str = "   ") -> str:
    """``BLUE 1 : 0 YELLOW   mm:ss.s   phase [team]`` of one field (the team taking a set
    piece after its phase), for the top-down and the 3D views."""
    score, clock = ref.score[field], float(ref.clock[field])
    phase = PHASES[int(ref.phase[field])]
    team = int(ref.restart_team[field])
    who = "" if phase in ("play", "dropped_ball") or team < 0 else (" blue" if team == 0 else " yellow")
    return f"BLUE {score[0]} : {score[1]} YELLOW{gap}{int(clock // 60):02d}:{clock % 60:04.1f}{gap}{phase}{who}"
