"""Optional MuJoCo 3D camera view. Needs an OpenGL backend (EGL or OSMesa).

`View3D` renders one field of a `SoccerVectorEnv` from a broadcast-like camera: a render-only
model (`soccer_env.render.decor.build_render_model`: sky, striped carpet, sun with shadows,
net and robot colours) posed from a copy of the physics ``qpos``, plus field lines and team
markers added to the scene each frame, and a score line drawn on the image. The physics
model is never modified, so rendering cannot change a trajectory.

Views: ``"follow"`` (default) looks at a point between the ball and the field centre,
smoothed over frames, from above the near touch line; ``"full"`` is a fixed view of the
whole field.

It fails soft: when no GL context can be made, `render_3d` warns once and returns None
(the caller falls back to the top-down view). Set ``MUJOCO_GL=egl`` or ``osmesa`` in your
shell before starting Python to choose the backend; this module never sets it.

MuJoCo's renderer frees its GL context in ``__del__``; at interpreter exit that can run
after the GL module is torn down and print a traceback. Every `View3D` is therefore closed
by an ``atexit`` hook registered after the first GL context exists (so it runs before the
GL backends' own exit hooks), whether or not the script calls ``env.close()``.
"""

from __future__ import annotations

import atexit
import math
import warnings
import weakref
from typing import Any

import numpy as np

VIEWS = ("follow", "full")

_FAILED = False
_LIVE: weakref.WeakSet[View3D] = weakref.WeakSet()
_HOOKED = False


def _close_all() -> None:
    for view in list(_LIVE):
        view.close()


class View3D:
    """MuJoCo camera view of field ``field`` of a vector env (``env.physics``, ``env.referee``).

    ``view`` is ``"follow"`` or ``"full"``; ``smoothing`` (0..1) is the share of the way the
    follow camera moves to its target per frame; ``overlay`` draws the score line. Raises
    when no GL context can be made (`render_3d` turns that into the top-down fallback).
    """

    def __init__(self, env: Any, width: int = 960, height: int = 540, view: str = "follow",
                 smoothing: float = 0.12, overlay: bool = True) -> None:
        import mujoco

        from soccer_env.render.decor import HIDDEN_GROUP, build_render_model, field_marks

        if view not in VIEWS:
            raise ValueError(f"view must be one of {VIEWS}, got {view!r}")
        if not 0.0 < smoothing <= 1.0:
            raise ValueError(f"smoothing must be in (0, 1], got {smoothing!r}")
        self.width, self.height, self.view = int(width), int(height), view
        self.smoothing, self.overlay = float(smoothing), overlay
        phys = env.physics
        self._field = phys.field
        self._robot = phys.robot
        self._n_blue = phys.n_blue
        self.model = build_render_model(phys, self.width, self.height)
        self.data = mujoco.MjData(self.model)
        self._marks = field_marks(self._field)
        self._renderer = mujoco.Renderer(self.model, self.height, self.width, max_geom=4000)
        global _HOOKED
        _LIVE.add(self)
        if not _HOOKED:
            # Registered after the GL backend's own atexit hook (made with the first context),
            # so it runs first: the contexts are freed while the backend still works.
            atexit.register(_close_all)
            _HOOKED = True
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._target: np.ndarray | None = None
        self._last_clock = math.inf
        self._option = mujoco.MjvOption()
        self._option.geomgroup[HIDDEN_GROUP] = 0

    # ------------------------------------------------------------------ camera
    def _aim(self, ball: np.ndarray, clock: float) -> None:
        f, cam = self._field, self._camera
        if self.view == "full":
            cam.lookat[:] = (0.0, -0.06 * f.width, 0.0)
            cam.distance = 0.88 * f.length + 0.4 * f.width
            cam.elevation = -52.0
            cam.azimuth = 90.0
            return
        # Between the ball and the centre, kept inside the field so the framing stays useful.
        target = np.array([0.7 * ball[0], 0.45 * ball[1], 0.0])
        target[0] = np.clip(target[0], -(f.half_length - 0.28 * f.length), f.half_length - 0.28 * f.length)
        target[1] = np.clip(target[1], -0.3 * f.half_width, 0.3 * f.half_width)
        if self._target is None or clock < self._last_clock:  # first frame or a new episode: cut
            self._target = target
        else:
            self._target = self._target + self.smoothing * (target - self._target)
        self._last_clock = clock
        cam.lookat[:] = self._target
        cam.distance = 0.4 * f.length + 0.5 * f.width
        cam.elevation = -30.0
        # Turn slightly towards the play side, as a broadcast camera on the halfway line does.
        cam.azimuth = 90.0 - 12.0 * float(self._target[0]) / max(f.half_length, 1e-6)

    # ------------------------------------------------------------------ frames
    def render(self, env: Any, field: int = 0) -> np.ndarray:
        """(height, width, 3) uint8 image of field ``field`` of ``env`` now."""
        import mujoco

        from soccer_env.render.decor import add_geom, ball_marks, robot_marks

        if self._renderer is None:
            raise RuntimeError("render() called after close()")
        phys, ref = env.physics, env.referee
        self.data.qpos[:] = phys.qpos[field]
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)
        ball = np.asarray(phys.ball_pos()[field], dtype=float)
        self._aim(ball, float(ref.clock[field]))
        r = self._renderer
        r.update_scene(self.data, camera=self._camera, scene_option=self._option)
        scene = r.scene
        for mark in self._marks:
            add_geom(scene, mark)
        pose = phys.robot_pose()[field]
        holding = phys.holding[field]
        for k in range(pose.shape[0]):
            team = 0 if k < self._n_blue else 1
            for mark in robot_marks(pose[k, :2], float(pose[k, 2]), team, self._robot.radius,
                                    self._robot.height, bool(holding[k])):
                add_geom(scene, mark)
        for mark in ball_marks(ball, float(phys.ball.radius)):
            add_geom(scene, mark)
        img = r.render()
        if self.overlay:
            img = _score_line(img, ref, field)
        return img

    def close(self) -> None:
        """Free the GL context (idempotent; also run at interpreter exit)."""
        renderer, self._renderer = getattr(self, "_renderer", None), None
        _LIVE.discard(self)
        if renderer is not None:
            renderer.close()


def _score_line(img: np.ndarray, ref: Any, field: int) -> np.ndarray:
    """The score, clock and game phase in a dark box in the top-left corner."""
    from PIL import Image, ImageDraw, ImageFont

    from soccer_env.render.topdown import score_text

    text = score_text(ref, field)
    pil = Image.fromarray(img)
    d = ImageDraw.Draw(pil)
    size = max(10, img.shape[0] // 36)
    try:
        font = ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: the small bitmap font
        font = ImageFont.load_default()
    box = d.textbbox((0, 0), text, font=font)
    pad = size // 2
    d.rectangle([pad, pad, 3 * pad + box[2], 3 * pad + box[3]], fill=(20, 24, 30))
    d.text((2 * pad, 2 * pad), text, fill=(255, 255, 255), font=font)
    return np.asarray(pil)


def configure_3d(env: Any, width: int = 960, height: int = 540, view: str = "follow",
                 smoothing: float = 0.12, overlay: bool = True) -> None:
    """Choose the 3D view of a ``parallel_env(render_mode="rgb_array_3d")``: image size,
    ``view`` ``"follow"`` or ``"full"``, camera ``smoothing`` and the score ``overlay``.
    Takes effect at the next ``env.render()``."""
    if view not in VIEWS:
        raise ValueError(f"view must be one of {VIEWS}, got {view!r}")
    old = getattr(env, "_viewer3d", None)
    if old is not None:
        old.close()
    env._viewer3d = None
    env._view3d_options = dict(width=width, height=height, view=view, smoothing=smoothing, overlay=overlay)


def render_3d(env: Any, width: int | None = None, height: int | None = None) -> np.ndarray | None:
    """(H, W, 3) uint8 3D view of the field of a `SoccerParallelEnv`, or None without GL."""
    global _FAILED
    if _FAILED:
        return None
    try:
        view = getattr(env, "_viewer3d", None)
        if view is None:
            options = dict(getattr(env, "_view3d_options", {}))
            if width is not None:
                options["width"] = width
            if height is not None:
                options["height"] = height
            view = View3D(env.vec, **options)
            env._viewer3d = view
        return view.render(env.vec, 0)
    except Exception as exc:  # no GL context, missing library, ...
        _FAILED = True
        warnings.warn(f"3D rendering unavailable ({exc!s}); falling back to the top-down view", stacklevel=2)
        return None
