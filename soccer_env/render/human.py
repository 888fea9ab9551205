"""``render_mode="human"``: the top-down frame in a matplotlib window, updated per render() call.

Where no window can be opened (Linux without ``DISPLAY`` / ``WAYLAND_DISPLAY``, or a
non-interactive matplotlib backend such as Agg) the window warns once and does nothing,
so a headless run (CI, a cluster node) with ``render_mode="human"`` keeps going; use
``render_mode="rgb_array"`` to get the frames there.
"""

from __future__ import annotations

import os
import sys
import time
import warnings

import numpy as np

_NON_INTERACTIVE = {"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"}


def display_available() -> bool:
    """Whether a GUI window can be opened: always on macOS and Windows, on other systems
    when ``DISPLAY`` or ``WAYLAND_DISPLAY`` is set."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class HumanWindow:
    """One matplotlib figure showing the frames given to `show`, at most ``fps`` per second."""

    def __init__(self, title: str, fps: float) -> None:
        self.title, self.period = title, 1.0 / max(fps, 1e-6)
        self._fig = self._image = None
        self._last = 0.0
        self._disabled = False

    def _open(self, frame: np.ndarray) -> bool:
        if not display_available():
            return self._disable("no display (DISPLAY / WAYLAND_DISPLAY unset)")
        import matplotlib.pyplot as plt

        backend = str(plt.get_backend()).lower()
        if backend in _NON_INTERACTIVE or backend.startswith("module://matplotlib_inline"):
            return self._disable(f"matplotlib backend {backend!r} cannot open a window")
        plt.ion()
        # A figure of its own (no shared ``num``): several envs, or a copy, each get a window.
        self._fig, ax = plt.subplots(figsize=(frame.shape[1] / 100, frame.shape[0] / 100))
        if self._fig.canvas.manager is not None:
            self._fig.canvas.manager.set_window_title(self.title)
        ax.set_axis_off()
        self._fig.subplots_adjust(0, 0, 1, 1)
        self._image = ax.imshow(frame)
        plt.show(block=False)
        return True

    def _disable(self, why: str) -> bool:
        self._disabled = True
        warnings.warn(f'render_mode="human": {why}; rendering is off (use render_mode="rgb_array" for frames)',
                      RuntimeWarning, stacklevel=4)
        return False

    def show(self, frame: np.ndarray) -> None:
        """Draw ``frame`` ((H, W, 3) uint8), waiting until a frame period has passed since the last."""
        if self._disabled:
            return
        if self._fig is None:
            if not self._open(frame):
                return
        else:
            import matplotlib.pyplot as plt

            if not plt.fignum_exists(self._fig.number):  # the user closed the window
                self._disabled = True
                return
            self._image.set_data(frame)
        wait = self.period - (time.perf_counter() - self._last)
        self._fig.canvas.draw_idle()
        self._fig.canvas.start_event_loop(max(wait, 1e-3))
        self._last = time.perf_counter()

    def close(self) -> None:
        if self._fig is not None:
            import matplotlib.pyplot as plt

            plt.close(self._fig)
            self._fig = self._image = None
