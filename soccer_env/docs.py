"""Generated documentation tables (options, observation, state, events) for the README.

    python -m soccer_env.docs          # print the tables
    python -m soccer_env.docs --write  # rewrite the generated blocks of README.md

The tables come from the code (dataclass fields and their docstrings, the observation
feature lists), and a test checks that README.md holds the current ones.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
import pathlib
import re
import sys

from soccer_env.config import BallSpec, EnvConfig, RewardSpec, RobotSpec, RulesSpec
from soccer_env.field import FieldSpec
from soccer_env.observation import observation_features, state_features

EVENT_DOCS = {
    "goal": "a goal, counted for the scoring team",
    "kick": "the kicker fired",
    "shot": "a kick whose initial direction crosses the opponent goal line between the posts",
    "pass_completed": "a non-shot kick whose next touch was by a teammate (kicker's team)",
    "pass_intercepted": "a non-shot kick whose next touch was by an opponent (kicker's team)",
    "possession_change": "the team touching the ball changed (counted for the team that gained it)",
    "kickoff": "a kickoff was awarded (the opening one and after each goal)",
    "free_kick": "a free kick was awarded (double touch, pushing foul or scripted)",
    "goal_kick": "a goal kick was awarded",
    "throw_in": "a throw-in was awarded",
    "corner": "a corner kick was awarded",
    "dropped_ball": "the ball was dropped (stuck play, set piece not taken in time); counted for both teams",
    "setpiece_violation": "a robot entered the set-piece circle of an opponent set piece (it is stopped on the circle)",
    "double_touch": "the robot that put a set piece in play touched the ball again first",
    "ball_out": "the ball left the field (counted for the team that touched it last)",
    "foul": "a pushing foul (only with rules.pushing_fouls), counted for the pushing team",
}


def field_docs(cls: type) -> dict[str, str]:
    """Attribute docstrings of a dataclass (the string literal after each field)."""
    tree = ast.parse(inspect.getsource(cls))
    body = tree.body[0].body  # type: ignore[attr-defined]
    docs: dict[str, str] = {}
    for node, nxt in zip(body, body[1:]):
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            if isinstance(nxt, ast.Expr) and isinstance(nxt.value, ast.Constant) and isinstance(nxt.value.value, str):
                docs[node.target.id] = " ".join(nxt.value.value.split())
    return docs


def _default(f: dataclasses.Field) -> str:
    if f.default is not dataclasses.MISSING:
        value = f.default
        return f"`{value:.4g}`" if isinstance(value, float) else f"`{value!r}`"
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f"`{f.default_factory.__name__}()`"  # type: ignore[misc]
    return "required"


def options_table() -> str:
    """Markdown table of every option: env options, then each nested section."""
    rows = ["| option | default | meaning |", "|---|---|---|"]
    sections = [("", EnvConfig), ("field.", FieldSpec), ("robot.", RobotSpec), ("ball.", BallSpec),
                ("rules.", RulesSpec), ("reward.", RewardSpec)]
    for prefix, cls in sections:
        docs = field_docs(cls)
        for f in dataclasses.fields(cls):
            text = docs.get(f.name, "").replace("|", "\\|")
            rows.append(f"| `{prefix}{f.name}` | {_default(f)} | {text} |")
    return "\n".join(rows)


def observation_table() -> str:
    """Markdown table of the per-robot observation (n robots per team, m opponents)."""
    cfg = EnvConfig()
    feats = observation_features(cfg.field, cfg.rules, 2, 1)
    rows = ["| index | name | frame | unit | range | meaning |", "|---|---|---|---|---|---|"]
    index = 0
    for f in feats:
        name = re.sub(r"^mate0_", "mate{k}_", re.sub(r"^opp0_", "opp{k}_", f.name))
        desc = f.description.replace("teammate slot 0", "teammate slot k").replace("opponent 0", "opponent k")
        if f.name.startswith("mate0_"):
            where = f"19 + 7k + {index - 19}, k < n-1"
        elif f.name.startswith("opp0_"):
            where = f"19 + 7(n-1) + 7k + {index - 26}, k < m"
        elif index >= 33:
            where = f"19 + 7(n-1) + 7m + {index - 33}"
        else:
            where = str(index)
        rows.append(f"| {where} | `{name}` | {f.frame} | {f.unit} | [{_num(f.low)}, {_num(f.high)}] | {desc} |")
        index += 1
    return "\n".join(rows)


def state_table() -> str:
    cfg = EnvConfig()
    feats = state_features(cfg.field, cfg.rules, 1, 0)
    rows = ["| name | frame | unit | meaning |", "|---|---|---|---|"]
    for f in feats:
        name = f.name.replace("blue_0_", "{robot}_")
        rows.append(f"| `{name}` | {f.frame} | {f.unit} | {f.description} |")
    return "\n".join(rows)


def events_table() -> str:
    rows = ["| event | meaning |", "|---|---|"]
    rows += [f"| `{k}` | {v} |" for k, v in EVENT_DOCS.items()]
    return "\n".join(rows)


def _num(x: float) -> str:
    return f"{x:.4g}"


BLOCKS = {"options": options_table, "observation": observation_table, "state": state_table, "events": events_table}


def render_readme(text: str) -> str:
    """``text`` with every generated block replaced by its current content."""
    for name, fn in BLOCKS.items():
        pattern = re.compile(rf"(<!-- BEGIN {name} -->\n)(?:.*?\n)?(<!-- END {name} -->)", re.S)
        if not pattern.search(text):
            raise ValueError(f"README has no generated block {name!r}")
        text = pattern.sub(lambda m, fn=fn: m.group(1) + fn() + "\n" + m.group(2), text)
    return text


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    readme = pathlib.Path(__file__).resolve().parent.parent / "README.md"
    if "--write" in argv:
        readme.write_text(render_readme(readme.read_text()))
        print(f"updated {readme}")
    else:
        for name, fn in BLOCKS.items():
            print(f"## {name}\n\n{fn()}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
