"""Writing frames to an mp4 (imageio + imageio-ffmpeg)."""

from __future__ import annotations

import pathlib
from typing import Iterable

import numpy as np


def write_video(path: str | pathlib.Path, frames: Iterable[np.ndarray], fps: float = 25.0) -> pathlib.Path:
    """Write RGB uint8 frames (H, W, 3) to ``path`` (mp4, H.264). Returns the path.

    Frame sizes are padded to even numbers as H.264 requires.
    """
    import imageio.v2 as imageio

    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with imageio.get_writer(path, fps=fps, codec="libx264", macro_block_size=2, quality=7) as w:
        for frame in frames:
            h, wd = frame.shape[:2]
            if h % 2 or wd % 2:
                frame = np.pad(frame, ((0, h % 2), (0, wd % 2), (0, 0)))
            w.append_data(frame)
    return path
