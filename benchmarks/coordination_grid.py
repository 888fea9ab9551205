"""The seed's communication x field-of-view grid in real play, for every team (docs/experiments.md).

    python -m benchmarks.coordination_grid [--teams T ...] [--learned PATH ...] [--quick] [--fields 32]
        [--duration 120] [--opponent SPEC] [--opponent-degraded] [--out out/coordination]
    python -m benchmarks.coordination_grid --ray [ADDRESS] [--store DIR]   (one Ray task per team, docs/cluster.md)
    soccer-env bench coordination_grid ...

**Teams** (``--teams``, default the three CAMBADA strategies): an entrant is ``label=spec``
or a spec. A spec is one of CAMBADA's coordination strategies (`agents.cambada.coordination`;
``explicit``, ``implicit``, ``implicit+belief``, or ``cambada:explicit`` ...), built as
``CambadaTeam(CambadaParams.from_dict({"strategy": s}))``, or any team name of
`soccer_env.teams.make_team` (``learned:path.zip``, ``shipped:role_5v5_vs_chase``,
``schema``, ``cambada``, ...). ``--learned PATH ...`` adds ``learned:PATH`` teams. A learned
policy trained without the sections plays under them on the observation columns it was
trained on (`TrainedLayout`).

**Matches.** Every team plays the same **reference opponent** (``--opponent``, default
CAMBADA with its default strategy) 5v5 in every cell of a grid of radio quality
(``--qualities``, default 0, 0.25, 0.5, 0.75, 1) x field of view (``--fovs``, default 60,
120, 180, 270, 360 degrees). Only the measured team plays under the cell's sections
(docs/sensing.md): position noise std ``0.05 + 0.02 d`` m (``--noise-base``,
``--noise-per-m``), no occlusion (the grid's axes are the field of view and the radio
alone), unlimited range, packets arriving with the cell's quality. The opponent plays with
full information and a lossless radio, so the yardstick of the goal difference does not
change across cells (``--opponent-degraded``: the opponent plays under the cell's sections
too). Per cell ``--fields`` matches of ``--duration`` s, the team blue in ceil(n / 2) of
them and yellow in the rest; all cells of a team on one side are one batch (the cell's
quality and field of view are per-field values), the blue batch with seed ``--seed``, the
yellow one with ``--seed + 1``, the same for every team (common random numbers).

**Coordination success** of a team in a cell: the role-level figure of
`soccer_env.evaluation` (`MatchRecorder`, `approaching`, `split_counts`), the same rule for
every team that says which role each robot plays (``roles_now()``, `team_roles`: CAMBADA,
role-level learned teams): over the team's free-ball cycles (in play, no robot of the team
holding the ball, judged on the true state after each step), the share with exactly one
robot in a ball-approaching role (the Striker, a Passer without a pass under way, a
Receiver or a volley Replacer catching a pass), and the failures split into "two or more
go" and "none goes" (`SPLIT`). A team without roles has none (n/a; its kinematic figure,
`RankedGoingForBall`, is in grid.json only: it does not compare with the role level).

Per cell and team: W-D-L, the mean goal difference with its 95 % interval
(`soccer_env.evaluation.interval95`), coordination success and split, and the free-ball
cycles counted (``decisions``). Writes to ``--out``: ``grid.csv`` (`COLUMNS`), ``grid.json``
(everything), ``grid.png`` (per team a success heat map, radio quality rows x FOV columns,
and below it a goal-difference panel) and, with learned teams, ``grid_diff.png`` (learned
minus the best of CAMBADA's strategies per cell, `diff_table`), and prints the degraded
cells (`DEGRADED`). With the three strategies in the grid it prints the figure-2 shape
(`shape_figures`, `check_shape`): explicit should track quality, implicit the field of view,
and implicit+belief be at least the better of the two.
"""

from __future__ import annotations

import argparse
import csv
import functools
import json
import pathlib
import time
import warnings
from typing import Any

import numpy as np

from benchmarks.coordination import independence_failures, independence_figures
from soccer_env.plan import RAY_HELP
from soccer_env.teams import TRUE_STATE, VIEW_FIELDS, TeamView, make_team, team_roles

QUALITIES = (0.0, 0.25, 0.5, 0.75, 1.0)
FOVS = (60.0, 120.0, 180.0, 270.0, 360.0)
STRATEGIES = ("explicit", "implicit", "implicit+belief")
"""CAMBADA's coordination strategies (`agents.cambada.coordination.STRATEGIES`), the default teams."""
OPPONENT = "cambada"
"""The reference opponent: CAMBADA with its default strategy, under full information."""
COLUMNS = ("team", "quality", "fov", "matches", "decisions", "success", "two_go", "none_go", "wins", "draws",
           "losses", "goal_diff", "gd_lo", "gd_hi")
"""The columns of ``grid.csv``, one row per team and cell."""
DEGRADED = {"quality_max": 0.5, "fov_max": 180.0}
"""The degraded cells of the learned-vs-CAMBADA comparison: quality <= 0.5 and FOV <= 180 degrees."""


# ---------------------------------------------------------------------- teams
class TrainedLayout:
    """A learned team (`agents.learned.LearnedTeam`) playing under sections it was not
    trained under. The sections' observation columns come after the env's own (docs/sensing.md,
    "Added observation columns"), and under sensing the env's own columns hold what each robot
    perceives; so a policy trained without the sections is given the columns it was trained
    on, now perceived, and not the age and radio columns it never saw. Everything else of the
    view (perception, the radio channels the role layer's CAMBADA uses) is the team's own under
    the sections. A policy whose layout is the one it plays under (trained under the
    sections), or whose trained columns are not a prefix of it, gets the view as it is (the
    latter then raises `LearnedTeam`'s layout error). Either way the policy's warning that it
    plays under other section parameters than trained is silenced: that is the experiment."""

    def __init__(self, team: Any) -> None:
        self.team = team
        self.meta = team.meta

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        self.team.reset(seed, team, sizes, num_fields)

    def act(self, view: TeamView) -> np.ndarray:
        trained = tuple(self.meta.obs_features)
        names = tuple(view.obs_features or ())
        k = len(trained)
        if len(names) > k and names[:k] == trained:
            view = trimmed_view(view, k)
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*under other .* parameters than trained")
            return self.team.act(view)

    def roles_now(self) -> Any:
        return team_roles(self.team)

    @property
    def sections_needed(self) -> Any:
        """The wrapped team's (`soccer_env.teams.fill_sections` reads it where it exists)."""
        return getattr(self.team, "sections_needed", None)


def trimmed_view(view: TeamView, k: int) -> TeamView:
    """``view`` with only its first ``k`` observation columns (``obs``, ``obs_features``);
    every other array read from ``view`` on use."""
    def source(name: str):
        if name == "obs":
            return lambda: view.obs[..., :k]
        if name in TRUE_STATE:
            return lambda: view.true(name)
        return lambda: getattr(view, name)

    return TeamView(view.team, view.num_fields, view.n, view.m, view.field, view.dt,
                    {name: source(name) for name in VIEW_FIELDS}, sensed=view.sensed,
                    obs_features=tuple(view.obs_features[:k]), sections=view.sections, rules=view.rules)


def make_grid_team(spec: str) -> Any:
    """The TeamPolicy of a grid spec: ``cambada:<strategy>`` (one of `STRATEGIES`) is
    ``CambadaTeam(CambadaParams.from_dict({"strategy": s}))``; anything else `make_team`
    (``cambada:key=value,...`` where the team registry takes it), a learned team wrapped in
    `TrainedLayout`."""
    name, colon, arg = spec.partition(":")
    if name == "cambada" and colon and "=" not in arg:
        from agents.cambada import CambadaParams, CambadaTeam

        if arg not in STRATEGIES:
            raise ValueError(f"unknown CAMBADA strategy {arg!r} in {spec!r}; the strategies: {list(STRATEGIES)}")
        return CambadaTeam(CambadaParams.from_dict({"strategy": arg}))
    team = make_team(spec)
    if getattr(getattr(team, "meta", None), "obs_features", None) is not None:
        return TrainedLayout(team)
    return team


def parse_team(text: str) -> tuple[str, str]:
    """(label, spec) of a ``--teams`` entrant: ``label=spec`` or a spec; a strategy name
    ``s`` is ``cambada:s`` (label ``s``). Raises ValueError with the reason for a spec that
    is no team (the team is built once to check it: a learned checkpoint is loaded)."""
    given, sep, rest = text.partition("=")
    label, spec = (given, rest) if sep and given and ":" not in given else (None, text)
    if not spec:
        raise ValueError(f"team {text!r}: empty spec")
    if spec in STRATEGIES:
        spec = f"cambada:{spec}"
    try:
        make_grid_team(spec)
    except (ValueError, TypeError, OSError, KeyError) as err:
        raise ValueError(f"team {text!r} is not a team: {err} (CAMBADA strategies: {', '.join(STRATEGIES)}, "
                         f"or cambada:<strategy>; any team name, e.g. learned:path.zip, shipped:role_5v5_vs_chase, "
                         f"schema)") from err
    if label is None:
        name, colon, arg = spec.partition(":")
        if colon and strategy_of(spec):
            label = strategy_of(spec)
        elif "/" in arg:
            label = f"{name}:{'/'.join(pathlib.PurePath(arg).parts[-2:])}"
        else:
            label = spec
    return label, spec


def strategy_of(spec: str) -> str | None:
    """The strategy when the grid spec is CAMBADA with defaults but for its coordination
    strategy (``cambada:explicit``; ``cambada``, the default one; ``cambada:strategy=explicit``
    where the team registry takes that form), else None: the teams of the shape figures and of `diff_table`'s best."""
    name, colon, arg = spec.partition(":")
    if name != "cambada":
        return None
    if arg in STRATEGIES:
        return arg
    from agents.cambada import CambadaParams

    params = getattr(make_grid_team(spec), "params", None)
    for s in STRATEGIES:
        if params == CambadaParams.from_dict({"strategy": s}):
            return s
    return None


def is_learned(spec: str) -> bool:
    """A learned team (``learned:...``, ``shipped``, ``shipped:...``)."""
    return spec.partition(":")[0] in ("learned", "shipped")


# ---------------------------------------------------------------------- playing
def cells_of(qualities, fovs, per_cell: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(cell index, quality, fov) per field of a batch of ``per_cell`` fields per cell,
    cells in row order (quality major)."""
    F = len(fovs)
    cell = np.repeat(np.arange(len(qualities) * F), per_cell)
    return cell, np.asarray(qualities, float)[cell // F], np.asarray(fovs, float)[cell % F]


def run_team(label: str, spec: str, qualities, fovs, fields: int, duration: float, seed: int = 0,
             noise_base: float = 0.05, noise_per_m: float = 0.02, opponent: str = OPPONENT,
             opponent_degraded: bool = False, team_size: int = 5, nthread: int = 0, advance=None) -> dict:
    """Every cell of the grid for one team against ``opponent``: two batches (team blue,
    team yellow; `soccer_env.evaluation.run_batch`), ``fields`` matches per cell in all.

    Returns per match (M = cells x ``fields``): ``cell`` (M,) index (quality major), ``a_blue``,
    ``goals`` (M, 2) (team, opponent), ``role_split`` (M, 3) the team's free-ball cycles by
    robots in a ball-approaching role (`SPLIT`; zeros without roles), ``kin_split`` (M, 3)
    the kinematic split, ``free`` (M,) free-ball cycles; ``has_roles``; ``own`` (successful,
    free-ball) cycles the team counted itself or None."""
    from soccer_env.evaluation import BatchSpec, Entrant, run_batch

    keys = ("cell", "a_blue", "goals", "role_split", "kin_split", "free")
    out: dict[str, Any] = {k: [] for k in keys}
    out["has_roles"], out["own"] = False, None
    me = Entrant(label, functools.partial(make_grid_team, spec))
    them = Entrant("opponent", functools.partial(make_grid_team, opponent))
    for j, (a_blue, per_cell) in enumerate(((True, (fields + 1) // 2), (False, fields // 2))):
        if per_cell == 0:
            continue
        cell, q, f = cells_of(qualities, fovs, per_cell)
        sensing = {"fov": f, "noise_base": noise_base, "noise_per_m": noise_per_m}
        radio = {"quality": q}
        options = {"sensing": {"a": sensing, "b": sensing if opponent_degraded else None},
                   "radio": {"a": radio, "b": radio if opponent_degraded else None}}
        part = run_batch(BatchSpec(me, them, a_blue, len(cell), seed + j, (team_size, team_size), duration, nthread,
                                   None, options), advance)
        for k, v in (("cell", cell), ("a_blue", part["a_blue"]), ("goals", part["goals"]),
                     ("role_split", part["role_split"][:, 0]), ("kin_split", part["kin_split"][:, 0]),
                     ("free", part["free"][:, 0])):
            out[k].append(v)
        out["has_roles"] |= bool(part["has_roles"][0])
        own = part["own"][0]
        if own is not None:
            out["own"] = list(own) if out["own"] is None else [out["own"][0] + own[0], out["own"][1] + own[1]]
    for k in keys:
        out[k] = np.concatenate(out[k])
    return out


def team_task(spec: dict) -> dict:
    """A task of the grid's plan: `run_team` for ``spec`` (its keyword arguments), timed."""
    return _timed(spec)


def _timed(spec: dict, advance=None) -> dict:
    start = time.perf_counter()
    res = run_team(**spec, advance=advance)
    return {**res, "seconds": time.perf_counter() - start}


def cell_rows(label: str, res: dict, qualities, fovs) -> list[dict]:
    """One row per cell (`COLUMNS`, plus ``kinematic`` and ``blue_matches``) of a team's
    `run_team` result; success and split None for a team without roles."""
    from soccer_env.evaluation import interval95

    rows = []
    F = len(fovs)
    for c in range(len(qualities) * F):
        sel = res["cell"] == c
        gd = res["goals"][sel, 0] - res["goals"][sel, 1]
        mean, lo, hi = interval95(gd)
        split = res["role_split"][sel].sum(0)
        kin = res["kin_split"][sel].sum(0)
        n = int(split.sum()) if res["has_roles"] else int(res["free"][sel].sum())
        share = (lambda i: float(split[i] / n) if n else None) if res["has_roles"] else (lambda i: None)
        rows.append({"team": label, "quality": float(qualities[c // F]), "fov": float(fovs[c % F]),
                     "matches": int(sel.sum()), "decisions": n, "success": share(0), "two_go": share(1),
                     "none_go": share(2), "wins": int((gd > 0).sum()), "draws": int((gd == 0).sum()),
                     "losses": int((gd < 0).sum()), "goal_diff": mean, "gd_lo": lo, "gd_hi": hi,
                     "kinematic": float(kin[0] / kin.sum()) if kin.sum() else None,
                     "blue_matches": int((sel & res["a_blue"]).sum())})
    return rows


def table(rows: list[dict], team: str, key: str, qualities, fovs) -> np.ndarray:
    """(Q, F) array of ``key`` for ``team`` from cell rows (NaN where None or missing)."""
    out = np.full((len(qualities), len(fovs)), np.nan)
    qi = {float(q): i for i, q in enumerate(qualities)}
    fi = {float(f): j for j, f in enumerate(fovs)}
    for r in rows:
        if r["team"] == team and r[key] is not None:
            out[qi[float(r["quality"])], fi[float(r["fov"])]] = r[key]
    return out


def diff_table(rows: list[dict], learned: str, references: list[str] | tuple[str, ...]) -> list[dict]:
    """Per cell, the learned team ``learned`` minus the best of the ``references`` (CAMBADA's
    strategies' labels), each figure on its own: ``goal_diff`` = learned's mean goal
    difference minus the largest of the references', ``success`` = learned's coordination
    success minus the largest of the references' (None when learned has none), with the
    reference that was best for each (``best_goal_diff``, ``best_success``) and ``degraded``
    (`DEGRADED`). Rows in the order of the learned team's cells."""
    if not references:
        raise ValueError("diff_table needs at least one reference team")
    by = {(r["team"], float(r["quality"]), float(r["fov"])): r for r in rows}
    out = []
    for r in rows:
        if r["team"] != learned:
            continue
        q, f = float(r["quality"]), float(r["fov"])
        refs = [by[(name, q, f)] for name in references]
        row = {"quality": q, "fov": f, "degraded": is_degraded(q, f)}
        for key in ("goal_diff", "success"):
            have = [(x[key], x["team"]) for x in refs if x[key] is not None]
            if r[key] is None or not have:
                row[key], row[f"best_{key}"] = None, None
                continue
            best, name = max(have)
            row[key], row[f"best_{key}"] = float(r[key] - best), name
        out.append(row)
    return out


def is_degraded(quality: float, fov: float) -> bool:
    """A degraded cell (`DEGRADED`)."""
    return quality <= DEGRADED["quality_max"] and fov <= DEGRADED["fov_max"]


def grid(teams=None, qualities=QUALITIES, fovs=FOVS, fields: int = 32, duration: float = 120.0, seed: int = 0,
         noise_base: float = 0.05, noise_per_m: float = 0.02, opponent: str = OPPONENT,
         opponent_degraded: bool = False, progress: bool = True, ray: str | None = None,
         store: str | pathlib.Path | None = None) -> dict:
    """The grid for ``teams`` ((label, spec) pairs or `parse_team` strings; default the three
    strategies) against ``opponent`` (a spec). Returns {"config", "teams", "rows" (`cell_rows`
    of every team), "seconds" (per team, the task's own time), "shape" (the three strategies'
    `shape_figures`, None without them), "diff" (learned label -> `diff_table`)}.

    One task per team (all its cells, two batches, `run_team`), run here one after the other,
    or with ``ray`` ("local" or a cluster address) as Ray tasks with the same figures
    (`soccer_env.plan.run_plan`; ``store`` keeps finished teams: a rerun resumes)."""
    from soccer_env.config import EnvConfig
    from soccer_env.plan import run_plan

    teams = [parse_team(t) if isinstance(t, str) else tuple(t) for t in (teams or STRATEGIES)]
    labels = [label for label, _ in teams]
    if len(set(labels)) != len(labels):
        raise ValueError(f"team labels must differ, got {labels} (name them label=spec)")
    _, opponent = parse_team(opponent)
    qualities, fovs = sorted(map(float, qualities)), sorted(map(float, fovs))
    if fields < 1:
        raise ValueError(f"fields (matches per cell) must be >= 1, got {fields}")
    specs = [{"label": label, "spec": spec, "qualities": tuple(qualities), "fovs": tuple(fovs), "fields": fields,
              "duration": duration, "seed": seed, "noise_base": noise_base, "noise_per_m": noise_per_m,
              "opponent": opponent, "opponent_degraded": opponent_degraded} for label, spec in teams]
    steps = int(round(duration / EnvConfig().control_period)) * (2 if fields > 1 else 1)
    bar = None
    if progress:
        from rich.progress import MofNCompleteColumn, Progress

        bar = Progress(*Progress.get_default_columns(), MofNCompleteColumn(), transient=True)
        bar.start()
    try:
        if ray is None:
            def fn(spec: dict) -> dict:
                task = bar.add_task(f"{spec['label']}: {len(qualities) * len(fovs) * fields} matches",
                                    total=steps) if bar else None
                return _timed(spec, (lambda n: bar.advance(task, n)) if bar else None)
            on_task = None
        else:
            fn = team_task
            task = bar.add_task(f"grid on Ray ({len(specs)} teams)", total=len(specs)) if bar else None
            on_task = (lambda done, total: bar.update(task, completed=done)) if bar else None
        parts = run_plan(specs, fn, ray=ray, store=store, progress=on_task)
    finally:
        if bar:
            bar.stop()
    rows: list[dict] = []
    out: dict[str, Any] = {
        "config": {"qualities": qualities, "fovs": fovs, "fields": fields, "duration": duration, "seed": seed,
                   "noise_base": noise_base, "noise_per_m": noise_per_m, "opponent": opponent,
                   "opponent_degraded": opponent_degraded, "team_size": 5},
        "teams": [{"label": label, "spec": spec, "has_roles": bool(res["has_roles"]),
                   "own_coordination": (res["own"][0] / res["own"][1]) if res["own"] and res["own"][1] else None}
                  for (label, spec), res in zip(teams, parts)],
        "seconds": {label: float(res["seconds"]) for (label, _), res in zip(teams, parts)}}
    for (label, _), res in zip(teams, parts):
        rows += cell_rows(label, res, qualities, fovs)
    out["rows"] = rows
    by_strategy = {strategy_of(spec): label for label, spec in teams if strategy_of(spec)}
    out["shape"] = None
    if set(by_strategy) == set(STRATEGIES):
        out["shape"] = shape_figures({s: table(rows, by_strategy[s], "success", qualities, fovs) for s in STRATEGIES},
                                     np.asarray(qualities), np.asarray(fovs))
    refs = [by_strategy[s] for s in STRATEGIES if s in by_strategy]
    out["diff"] = {label: diff_table(rows, label, refs) for label, spec in teams if is_learned(spec) and refs}
    return out


def shape_figures(rates: dict, qualities: np.ndarray, fovs: np.ndarray) -> dict:
    """The figure-2 shape as numbers (points, 0-100) from the three strategies' (Q, F)
    success tables, quality and FOV ascending: explicit's rise from the lowest to the highest
    quality (mean over FOV) and its largest spread over the field of view; implicit's rise from
    the narrowest to the widest field of view (mean over quality) and its largest spread over
    quality; implicit+belief's smallest margin over the better of the other two."""
    ex, im, be = (100 * np.asarray(rates[s]) for s in STRATEGIES)
    return {"explicit_rise_quality": float((ex[-1] - ex[0]).mean()),
            "implicit_rise_fov": float((im[:, -1] - im[:, 0]).mean()), **independence_figures(ex, im, be)}


def check_shape(shape: dict, rise_min: float = 5.0, spread_max: float = 10.0, margin_min: float = -5.0) -> list[str]:
    """The shape criteria not met (empty: the grid has the seed's shape)."""
    bad = []
    if shape["explicit_rise_quality"] < rise_min:
        bad.append(f"explicit rises with quality by {shape['explicit_rise_quality']:.1f} < {rise_min} points")
    if shape["implicit_rise_fov"] < rise_min:
        bad.append(f"implicit rises with FOV by {shape['implicit_rise_fov']:.1f} < {rise_min} points")
    return bad + independence_failures(shape, spread_max, margin_min)


# ---------------------------------------------------------------------- outputs
def _csv_value(v: Any) -> Any:
    if v is None:
        return ""
    return round(v, 4) if isinstance(v, float) else v


def write(result: dict, out: pathlib.Path) -> list[pathlib.Path]:
    """``grid.csv``, ``grid.json`` and (with matplotlib) ``grid.png`` and, with learned
    teams, ``grid_diff.png`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / "grid.csv"
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for r in result["rows"]:
            w.writerow([_csv_value(r[k]) for k in COLUMNS])
    js = out / "grid.json"
    js.write_text(json.dumps(result, indent=1))
    paths = [path, js]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return paths
    paths.append(_grid_png(result, out / "grid.png", plt))
    if result.get("diff"):
        paths.append(_diff_png(result, out / "grid_diff.png", plt))
    return paths


def _heat(ax, values: np.ndarray, q, f, fmt: str, cmap: str, vmin: float, vmax: float, title: str):
    im = ax.imshow(values, origin="lower", vmin=vmin, vmax=vmax, cmap=cmap)
    mid = (vmin + vmax) / 2
    for i in range(len(q)):
        for j in range(len(f)):
            v = values[i, j]
            text = "n/a" if np.isnan(v) else format(v, fmt)
            dark = cmap == "viridis" and not np.isnan(v) and v < 0.6 * vmax
            far = cmap != "viridis" and not np.isnan(v) and abs(v - mid) > 0.6 * (vmax - mid)
            ax.text(j, i, text, ha="center", va="center", fontsize=8, color="w" if dark or far else "k")
    ax.set_xticks(range(len(f)), [f"{x:.0f}" for x in f])
    ax.set_yticks(range(len(q)), [f"{100 * x:.0f}" for x in q])
    ax.set_title(title, fontsize=10)
    return im


def _grid_png(result: dict, png: pathlib.Path, plt) -> pathlib.Path:
    cfg = result["config"]
    q, f = cfg["qualities"], cfg["fovs"]
    labels = [t["label"] for t in result["teams"]]
    T = len(labels)
    gds = {t: table(result["rows"], t, "goal_diff", q, f) for t in labels}
    lim = max(0.5, float(np.nanmax([np.abs(g).max() for g in gds.values()])))
    fig, axes = plt.subplots(2, T, figsize=(3.3 * T + 1.5, 6.6), squeeze=False, constrained_layout=True)
    for k, t in enumerate(labels):
        s = _heat(axes[0, k], 100 * table(result["rows"], t, "success", q, f), q, f, ".0f", "viridis", 0, 100,
                  f"{t}: coordination %")
        g = _heat(axes[1, k], gds[t], q, f, "+.1f", "RdBu", -lim, lim, f"{t}: goal difference")
        axes[1, k].set_xlabel("field of view (deg)")
    for row in range(2):
        axes[row, 0].set_ylabel("radio quality (%)")
    fig.colorbar(s, ax=axes[0, :], label="exactly one goes (%)", shrink=0.9)
    fig.colorbar(g, ax=axes[1, :], label="goals per match", shrink=0.9)
    opp = cfg["opponent"] + (" (same sections)" if cfg["opponent_degraded"] else " (full information)")
    fig.suptitle(f"5v5 vs {opp}: {cfg['fields']} matches x {cfg['duration']:.0f} s per cell and team")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def _diff_png(result: dict, png: pathlib.Path, plt) -> pathlib.Path:
    cfg = result["config"]
    q, f = cfg["qualities"], cfg["fovs"]
    learned = list(result["diff"])
    fig, axes = plt.subplots(len(learned), 2, figsize=(9.5, 3.6 * len(learned)), squeeze=False,
                             constrained_layout=True)
    for k, name in enumerate(learned):
        rows = [dict(r, team=name) for r in result["diff"][name]]
        gd = table(rows, name, "goal_diff", q, f)
        su = 100 * table(rows, name, "success", q, f)
        for ax, values, fmt, what, unit in ((axes[k, 0], gd, "+.2f", "goal difference", "goals per match"),
                                            (axes[k, 1], su, "+.1f", "coordination success", "points")):
            lim = max(0.1, float(np.nanmax(np.abs(values)))) if np.isfinite(values).any() else 1.0
            im = _heat(ax, values, q, f, fmt, "RdBu", -lim, lim, f"{name}:\n{what} minus best CAMBADA")
            ax.set_xlabel("field of view (deg)")
            fig.colorbar(im, ax=ax, label=unit, shrink=0.85)
        axes[k, 0].set_ylabel("radio quality (%)")
    fig.suptitle("learned minus the best of CAMBADA's strategies per cell (diff_table)")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def _fmt(v: float | None, fmt: str, scale: float = 1.0) -> str:
    return "n/a" if v is None else format(scale * v, fmt)


def report_text(result: dict) -> str:
    """The printed tables: per team and cell success, split and goal difference; the shape;
    the degraded cells of every learned team."""
    cfg = result["config"]
    lines = []
    for t in result["teams"]:
        label = t["label"]
        lines.append(f"\n{label} ({t['spec']}; {result['seconds'][label]:.0f} s): per cell success % "
                     f"(two or more / none) goal difference [95 % CI], W-D-L")
        for r in result["rows"]:
            if r["team"] != label:
                continue
            lines.append(f"  q {100 * r['quality']:3.0f} %  fov {r['fov']:3.0f}  {_fmt(r['success'], '5.1f', 100)} "
                         f"({_fmt(r['two_go'], '.1f', 100)} / {_fmt(r['none_go'], '.1f', 100)})  "
                         f"{r['goal_diff']:+.2f} [{r['gd_lo']:+.2f}, {r['gd_hi']:+.2f}]  "
                         f"{r['wins']}-{r['draws']}-{r['losses']}  ({r['decisions']} cycles)")
    if result.get("shape"):
        lines.append("")
        lines += [f"{k:26s} {v:8.2f}" for k, v in result["shape"].items()]
    for name, rows in (result.get("diff") or {}).items():
        lines.append(f"\n{name} minus the best CAMBADA strategy, degraded cells (quality <= "
                     f"{DEGRADED['quality_max']}, FOV <= {DEGRADED['fov_max']:.0f}):")
        for r in rows:
            if r["degraded"]:
                lines.append(f"  q {100 * r['quality']:3.0f} %  fov {r['fov']:3.0f}  goal difference "
                             f"{_fmt(r['goal_diff'], '+.2f')} (best {r['best_goal_diff']})  success "
                             f"{_fmt(r['success'], '+.1f', 100)} points (best {r['best_success']})")
    lines.append(f"\nopponent: {cfg['opponent']} "
                 f"{'under the same sections' if cfg['opponent_degraded'] else 'under full information'}")
    return "\n".join(lines)


# ---------------------------------------------------------------------- command line
def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="benchmarks.coordination_grid", description=__doc__.split("\n\n")[0])
    p.add_argument("--teams", nargs="+", default=list(STRATEGIES), metavar="TEAM",
                   help="entrants, label=spec or spec: explicit, implicit, implicit+belief (CAMBADA's strategies, "
                        "also cambada:explicit ...), or any team name (learned:path.zip, shipped:NAME, schema, ...)")
    p.add_argument("--learned", nargs="+", default=[], metavar="PATH", help="add learned:PATH teams")
    p.add_argument("--opponent", default=OPPONENT, metavar="SPEC",
                   help="the reference opponent of every cell and team (default: CAMBADA, default strategy)")
    p.add_argument("--opponent-degraded", action="store_true",
                   help="the opponent plays under the cell's sections too (default: full information)")
    p.add_argument("--quick", action="store_true", help="2 matches x 10 s per cell (tests)")
    p.add_argument("--fields", type=int, default=32, help="matches per cell and team (half with the team blue)")
    p.add_argument("--duration", type=float, default=120.0, help="simulated seconds per match")
    p.add_argument("--qualities", type=float, nargs="+", default=list(QUALITIES))
    p.add_argument("--fovs", type=float, nargs="+", default=list(FOVS))
    p.add_argument("--noise-base", type=float, default=0.05)
    p.add_argument("--noise-per-m", type=float, default=0.02)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="out/coordination")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                   help=RAY_HELP + "; every team is a task")
    p.add_argument("--store", default=None, metavar="DIR",
                   help="keep finished teams in DIR; a rerun with the same DIR resumes")
    return p


def run(argv: list[str] | None = None) -> tuple[dict, list[str]]:
    """The grid the command line asks for: (report, shape criteria not met)."""
    args = _parser().parse_args(argv)
    fields, duration = (2, 10.0) if args.quick else (args.fields, args.duration)
    teams = list(args.teams) + [f"learned:{p}" for p in args.learned]
    res = grid(teams, args.qualities, args.fovs, fields, duration, args.seed, args.noise_base, args.noise_per_m,
               opponent=args.opponent, opponent_degraded=args.opponent_degraded, progress=not args.json,
               ray=args.ray, store=args.store)
    files = write(res, pathlib.Path(args.out))
    report = {**res, "files": [str(p) for p in files]}
    return report, check_shape(res["shape"]) if res["shape"] else []


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:  # a bad team or opponent spec: a clear message, no traceback
        for text in [*args.teams, *(f"learned:{p}" for p in args.learned), args.opponent]:
            parse_team(text)
    except ValueError as err:
        print(f"error: {err}")
        return 2
    report, failed = run(argv)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(report_text(report))
        print("written: " + ", ".join(report["files"]))
    for line in failed:
        print("SHAPE NOT MET:", line)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
