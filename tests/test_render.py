"""Rendering works without OpenGL; the 3D view fails soft; video writing."""

import numpy as np

import soccer_env
from soccer_env.render.video import write_video
from soccer_env.scenario import place


def test_topdown_rgb_array_shows_teams_and_ball():
    env = soccer_env.parallel_env(team_size=2, render_mode="rgb_array")
    env.reset(seed=0)
    place(env.vec, ball=(3.0, 2.0), robots={"blue_0": (-2.0, 0.0, 0.0), "yellow_0": (2.0, -3.0, np.pi)})
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    r = env.vec._renderer

    def colour_near(x, y, rgb):
        cx, cy = r.px(x, y)
        patch = img[int(cy) - 5:int(cy) + 6, int(cx) - 5:int(cx) + 6].reshape(-1, 3)
        return (patch == rgb).all(axis=1).sum()

    assert colour_near(-2.0, 0.0, (40, 90, 255)) > 20  # blue robot
    assert colour_near(2.0, -3.0, (250, 215, 30)) > 20  # yellow robot
    assert colour_near(3.0, 2.0, (255, 120, 0)) > 5  # ball
    assert colour_near(0.0, 5.0, (40, 90, 255)) == 0


def test_render_3d_falls_back_without_gl():
    env = soccer_env.parallel_env(team_size=1, render_mode="rgb_array_3d")
    env.reset(seed=0)
    img = env.render()  # a MuJoCo camera image if GL works, else the top-down view
    assert img.dtype == np.uint8 and img.ndim == 3


def test_render_without_mode_warns_and_returns_none():
    env = soccer_env.parallel_env(team_size=1)
    env.reset(seed=0)
    assert env.render() is None


def test_write_video(tmp_path):
    env = soccer_env.parallel_env(team_size=1, render_mode="rgb_array")
    env.reset(seed=0)
    frames = []
    for _ in range(10):
        env.step({a: env.action_space(a).sample() for a in env.agents})
        frames.append(env.render())
    path = write_video(tmp_path / "clip.mp4", frames, fps=25)
    assert path.exists() and path.stat().st_size > 1000
