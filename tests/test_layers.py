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
    if module == "soccer_env.evaluation" and not (ROOT / "soccer_env" / "evaluation.py").exists():
        pytest.skip("no evaluation module")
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
