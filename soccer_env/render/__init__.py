"""Rendering: top-down RGB (no OpenGL), optional MuJoCo 3D camera, video writing."""

from soccer_env.render.topdown import TopDownRenderer
from soccer_env.render.video import write_video

__all__ = ["TopDownRenderer", "write_video"]
