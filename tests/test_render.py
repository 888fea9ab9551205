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


# ---------------------------------------------------------------------- the 3D view
import ctypes.util  # noqa: E402
import os  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import textwrap  # noqa: E402

import pytest  # noqa: E402

from soccer_env.render.camera import configure_3d  # noqa: E402
from soccer_env.render.decor import build_render_model, field_marks  # noqa: E402

_PROBE = "import mujoco; r = mujoco.Renderer(mujoco.MjModel.from_xml_string('<mujoco/>'), 32, 32); r.close()"
_BACKEND: list = []


def _run(code: str, backend: str, timeout: float = 120) -> subprocess.CompletedProcess:
    env = dict(os.environ, MUJOCO_GL=backend, PYTHONPATH=os.pathsep.join(sys.path))
    env.pop("PYOPENGL_PLATFORM", None)
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=timeout)


def _gl_backend() -> str:
    """A MUJOCO_GL value that makes a context in a fresh interpreter, or skip the test."""
    if not _BACKEND:
        found = None
        for backend, lib in (("osmesa", "OSMesa"), ("egl", "EGL")):
            # MUJOCO_GL=osmesa without libOSMesa makes `import mujoco` itself fail.
            if ctypes.util.find_library(lib) and _run(_PROBE, backend, timeout=60).returncode == 0:
                found = backend
                break
        _BACKEND.append(found)
    if _BACKEND[0] is None:
        pytest.skip("no OpenGL backend (osmesa or egl) works here")
    return _BACKEND[0]


_SCRIPT = textwrap.dedent("""
    import soccer_env
    from soccer_env.render.camera import configure_3d
    env = soccer_env.parallel_env(team_size=2, render_mode="rgb_array_3d")
    env.reset(seed=0)
    configure_3d(env, width=320, height=180, view={view!r}, overlay=False)
    img = env.render()
    assert env._viewer3d is not None, "the 3D view fell back to the top-down one"
    assert img.shape == (180, 320, 3), img.shape
    sky, field = img[:8].reshape(-1, 3).mean(0), img[90:130, 100:220].reshape(-1, 3).mean(0)
    assert sky[2] > 150 and sky[2] > sky[1] > sky[0], sky  # light blue sky
    assert field[1] > field[0] + 30 and field[1] > field[2] + 30, field  # green carpet
    {tail}
    print("ok")
""")


@pytest.mark.parametrize("view", ["follow", "full"])
def test_render_3d_exits_cleanly_without_close(view):
    """The script never calls env.close(): no traceback from MuJoCo's renderer at exit."""
    backend = _gl_backend()
    out = _run(_SCRIPT.format(view=view, tail=""), backend)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
    assert out.stderr == ""


def test_render_3d_close_releases_the_renderer():
    backend = _gl_backend()
    tail = ("view = env._viewer3d; env.close(); "
            "assert env._viewer3d is None and view._renderer is None; env.close()")
    out = _run(_SCRIPT.format(view="follow", tail=tail), backend)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
    assert out.stderr == ""


def test_render_model_is_separate_and_matches_the_physics_layout():
    env = soccer_env.parallel_env(team_size=3)
    env.reset(seed=0)
    phys = env.vec.physics
    before = (phys.model.geom_rgba.copy(), phys.model.ngeom, phys.model.nlight)
    model = build_render_model(phys, 640, 360)
    assert model is not phys.model
    assert (model.nq, model.nbody, model.njnt) == (phys.model.nq, phys.model.nbody, phys.model.njnt)
    assert model.nlight >= 1 and model.ntex >= 2
    assert (phys.model.geom_rgba == before[0]).all() and (phys.model.ngeom, phys.model.nlight) == before[1:]


def test_field_marks_lie_inside_the_field():
    for field in (soccer_env.FieldSpec(), soccer_env.FieldSpec.legacy()):
        marks = field_marks(field)
        assert len(marks) > 100
        for m in marks:
            assert abs(m.pos[0]) < field.half_length and abs(m.pos[1]) < field.half_width
            assert 0 < m.pos[2] < 0.01 and m.rgba[3] == 1.0


def test_configure_3d_checks_the_view():
    env = soccer_env.parallel_env(team_size=1, render_mode="rgb_array_3d")
    with pytest.raises(ValueError, match="view"):
        configure_3d(env, view="blimp")
