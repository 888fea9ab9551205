"""The package layers: dependencies point down only.

    soccer_env (the game)  <-  agents (teams)  <-  training, benchmarks

The env package imports nothing above it (its command-line entry point may dispatch to
`training` and `benchmarks` lazily, inside a function); `training` and `benchmarks` do not
import each other. Team names and action levels reach `agents` through the string tables of
`soccer_env.teams`, resolved on first use.
"""

from __future__ import annotations

import ast
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
LAYER = {"soccer_env": 0, "agents": 1, "training": 2, "benchmarks": 2}
LAZY_DISPATCH = {"soccer_env/cli.py"}
"""Files allowed to import upper layers inside a function (the console entry point)."""


def _imports(path: pathlib.Path) -> list[tuple[str, int, bool]]:
    """(top-level package, line, at module level) of every import in ``path``."""
    tree = ast.parse(path.read_text(), str(path))
    top_level = {id(node) for node in tree.body}
    # Imports under `if TYPE_CHECKING:` or try/except at module level count as module level.
    for node in tree.body:
        for sub in ast.walk(node):
            if isinstance(node, (ast.If, ast.Try)):
                top_level.add(id(sub))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        else:
            continue
        for name in names:
            out.append((name.split(".")[0], node.lineno, id(node) in top_level))
    return out


def _violations() -> list[str]:
    bad = []
    for package, level in LAYER.items():
        for path in sorted((ROOT / package).rglob("*.py")):
            rel = path.relative_to(ROOT).as_posix()
            for target, line, module_level in _imports(path):
                if target not in LAYER or target == package:
                    continue
                upward = LAYER[target] > level
                sideways = LAYER[target] == level
                if rel in LAZY_DISPATCH and not module_level:
                    continue
                if upward or sideways:
                    bad.append(f"{rel}:{line} imports {target} ({'upwards' if upward else 'sideways'})")
    return bad


def test_no_import_points_upwards_or_sideways():
    assert _violations() == []


def test_the_walker_finds_an_upward_import(tmp_path, monkeypatch):
    """The check itself can fail: an env module importing agents is reported."""
    (tmp_path / "soccer_env").mkdir()
    (tmp_path / "soccer_env" / "bad.py").write_text("def f():\n    from agents.cambada import CambadaTeam\n")
    for package in ("agents", "training", "benchmarks"):
        (tmp_path / package).mkdir()
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    assert _violations() == ["soccer_env/bad.py:2 imports agents (upwards)"]


@pytest.mark.parametrize("module", ["soccer_env", "soccer_env.evaluation", "soccer_env.single", "soccer_env.cli"])
def test_importing_the_env_loads_no_team_code(module):
    code = (f"import {module}, sys; print(sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('agents', 'training', 'benchmarks')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "[]"


def test_team_names_resolve_lazily_and_registered_names_work():
    import soccer_env.teams as teams

    assert {"cambada", "chase", "random", "static", "learned", "shipped", "mix"} <= set(teams.team_names())
    assert type(teams.make_team("chase")).__name__ == "ChaseTeam"
    assert teams.action_levels() == ["motion", "role"]
    with pytest.raises(ValueError, match="unknown team 'brazil'"):
        teams.make_team("brazil")
    with pytest.raises(ValueError, match="unknown action_level"):
        teams.make_action_layer("telepathy", None)
    with pytest.raises(ValueError, match="without ':'"):
        teams.register_team("a:b", lambda: None)


def test_domain_citations_point_into_the_repository():
    """Code cites the project's own docs/domain.md (never a file outside the repository), and
    every cited section exists there."""
    import re

    headings = set(re.findall(r"^#+ (§[\d.]+)", (ROOT / "docs" / "domain.md").read_text(), re.M))
    bad = []
    for package in LAYER:
        for path in sorted((ROOT / package).rglob("*.py")):
            text = path.read_text()
            rel = path.relative_to(ROOT).as_posix()
            if "DOMAIN.md" in text:
                bad.append(f"{rel} cites DOMAIN.md")
            bad += [f"{rel} cites {s}" for s in re.findall(r"docs/domain\.md (§[\d.]*\d)", text) if s not in headings]
    assert bad == []


class _Nudge:
    """A toy action layer: Discrete(2) per robot (0 stand still, 1 drive forward at half
    speed), decisions held 2 cycles, no masks. Counts its calls."""

    def __init__(self, config) -> None:
        import gymnasium

        self.action_space = gymnasium.spaces.Discrete(2)
        self.period = 2
        self.calls = {"reset": 0, "decide": 0, "act": 0}

    def reset(self, seed, team, sizes, num_fields) -> None:
        self.calls["reset"] += 1
        self.n, self.B = sizes[0], num_fields

    def check(self, actions, agents):
        import numpy as np

        a = np.asarray(actions)
        if not np.isin(a, (0, 1)).all():
            raise ValueError(f"nudge actions of {agents} must be 0 or 1")
        return a

    def decide(self, actions) -> None:
        self.calls["decide"] += 1
        self.actions = actions

    def act(self, view):
        import numpy as np

        self.calls["act"] += 1
        out = np.zeros((view.num_fields, view.n, 6))
        out[..., 0] = 0.5 * self.actions
        return out

    def action_mask(self, view):
        return None


def test_a_registered_action_layer_plugs_into_every_front_end(monkeypatch):
    """The env's action-layer hook is generic: a layer registered by name runs in the vector
    env (period, no masks), the PettingZoo env and the SB3 adapter, and a team registered by
    name plays."""
    import numpy as np

    import soccer_env
    import soccer_env.teams as teams
    from training.vec_env import SoccerSB3VecEnv

    monkeypatch.setattr(teams, "_LAYERS", dict(teams._LAYERS))
    monkeypatch.setattr(teams, "_TEAMS", dict(teams._TEAMS))
    made = []
    teams.register_action_layer("nudge", lambda cfg: made.append(_Nudge(cfg)) or made[-1])
    teams.register_team("statue", "agents.simple:StaticTeam")
    assert "nudge" in teams.action_levels() and "statue" in teams.team_names()

    vec = soccer_env.vector_env(num_fields=2, team_size=2, opponent="statue", action_level="nudge", duration=1.0)
    obs, info = vec.reset(seed=0)
    assert "action_mask" not in info and vec.action_masks() is None
    assert vec.step_period == 0.08 and vec.single_action_space.n == 2
    x0 = vec.team_view(0).pos[..., 0].copy()
    for _ in range(5):
        obs, rew, term, trunc, info = vec.step(np.ones((2, 2), dtype=int))
    layer = made[-1]
    assert layer.calls == {"reset": 1, "decide": 5, "act": 10}            # 2 cycles per decision
    assert np.allclose(info["clock"], 0.4) and "action_mask" not in info
    assert (vec.team_view(0).pos[..., 0] != x0).any()                     # the robots moved
    with pytest.raises(ValueError, match="nudge actions"):
        vec.step(np.full((2, 2), 3))

    env = soccer_env.parallel_env(team_size=1, opponent="static", action_level="nudge", duration=0.4)
    env.reset(seed=1)
    assert env.action_space("blue_0").n == 2 and env.metadata["render_fps"] == 12
    while env.agents:
        env.step({"blue_0": 1})

    venv = SoccerSB3VecEnv(num_fields=1, team_size=1, opponent="static", action_level="nudge", duration=0.4)
    venv.reset()
    with pytest.raises(AttributeError, match="no action masks"):
        venv.action_masks()
