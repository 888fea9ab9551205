"""Small geometry helpers shared by the CAMBADA modules (planar vectors, last axis = (x, y))."""

from __future__ import annotations

import numpy as np


def norm2(v: np.ndarray) -> np.ndarray:
    """Length of planar vectors (..., 2); faster than ``np.linalg.norm`` for this case."""
    return np.hypot(v[..., 0], v[..., 1])
