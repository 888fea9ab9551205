"""Optional MuJoCo 3D camera view. Needs an OpenGL backend (EGL or OSMesa).

It fails soft: when no GL context can be made, `render_3d` warns once and returns None
(the caller falls back to the top-down view). Set ``MUJOCO_GL=egl`` or ``osmesa`` in your
shell before starting Python to choose the backend; this module never sets it.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

_FAILED = False


def render_3d(env: Any, width: int = 640, height: int = 400) -> np.ndarray | None:
    """(H, W, 3) uint8 view of field 0 from a camera above the side line, or None."""
    global _FAILED
    if _FAILED:
        return None
    try:
        import mujoco

        vec = env.vec
        renderer = getattr(env, "_viewer3d", None)
        if renderer is None:
            renderer = mujoco.Renderer(vec.physics.model, height, width)
            env._viewer3d = renderer
        model = vec.physics.model
        data = getattr(env, "_data3d", None) or mujoco.MjData(model)
        env._data3d = data
        data.qpos[:] = vec.physics.qpos[0]
        mujoco.mj_forward(model, data)
        cam = mujoco.MjvCamera()
        cam.lookat[:] = (0.0, 0.0, 0.0)
        cam.distance = 1.3 * vec.config.field.length
        cam.elevation = -50.0
        cam.azimuth = 90.0
        renderer.update_scene(data, camera=cam)
        return renderer.render()
    except Exception as exc:  # no GL context, missing library, ...
        _FAILED = True
        warnings.warn(f"3D rendering unavailable ({exc!s}); falling back to the top-down view", stacklevel=2)
        return None
