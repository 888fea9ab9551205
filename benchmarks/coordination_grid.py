"""The seed's communication x field-of-view grid in real play (docs/experiments.md).

    python -m benchmarks.coordination_grid [--quick] [--fields 32] [--duration 120] [--out out/coordination]
    python -m benchmarks.coordination_grid --ray [ADDRESS] [--store DIR]   (one Ray task per strategy, docs/cluster.md)
    soccer-env bench coordination_grid ...

CAMBADA (blue) plays CAMBADA (yellow, the default strategy) 5v5 under the env's own
partial-observability sections (docs/sensing.md), for every cell of a grid of radio
quality (``--qualities``, default 0, 0.5, 1) x field of view (``--fovs``, default 90, 180,
360 degrees) and for each of blue's three coordination strategies (explicit, implicit,
implicit+belief; `agents.cambada.coordination`). Both teams play under the cell's
sections: position noise std ``0.05 + 0.02 d`` m (``--noise-base``, ``--noise-per-m``),
no occlusion (the grid's axes are the field of view and the radio alone), unlimited range.
All cells of a strategy run as one batch: the cell's quality and field of view are
per-field values, ``--fields`` fields per cell, ``--duration`` s per match.

**Coordination success** of a cell: over blue's control cycles in play with the ball free
(nobody holding it, judged on the true state), the fraction with exactly one blue field
player going for the ball (`CambadaTeam.approaching`: the Striker, a Passer without a pass
under way, a Receiver catching a pass, the Replacer of a live volley). This is the seed's
figure-2 measure, now in real play rather than in static scenes.

Writes ``grid.csv`` (strategy, quality, fov, fields, decisions, success) and ``grid.png``
(three heat maps) to ``--out``, and prints the table and the shape figures
(`shape_figures`): explicit should track quality, implicit the field of view, and
implicit+belief be at least the better of the two.
"""

from __future__ import annotations

import argparse
import csv
import json
import pathlib
import time
from typing import Any

import numpy as np

from benchmarks.coordination import independence_failures, independence_figures
from soccer_env.plan import RAY_HELP

QUALITIES = (0.0, 0.5, 1.0)
FOVS = (90.0, 180.0, 360.0)


class FreeBallLog:
    """``on_step`` hook of `soccer_env.match.play_match`: per field, blue's free-ball
    decisions and those with exactly one field player approaching. A decision is blue's
    ``act`` on the state before a step; the hook runs after the step, so the state it
    judges belongs to the next act, whose ``approaching`` it reads one step later."""

    def __init__(self, team: Any, fields: int, advance=None) -> None:
        self.team, self.advance = team, advance
        self.decisions = np.zeros(fields, np.int64)
        self.one = np.zeros(fields, np.int64)
        self._free: np.ndarray | None = None

    def __call__(self, env: Any) -> None:
        from soccer_env.referee import PLAY

        if self._free is not None:
            going = self.team.approaching[:, self.team.field_player].sum(1)
            self.decisions += self._free
            self.one += self._free & (going == 1)
        self._free = (env.referee.phase == PLAY) & ~env.physics.holding.any(1)
        if self.advance is not None:
            self.advance()


def run_strategy(strategy: str, qualities, fovs, fields: int, duration: float, seed: int, noise_base: float,
                 noise_per_m: float, advance=None) -> dict:
    """One batch: every cell of the grid for blue's ``strategy``. Returns success (Q, F) and decisions (Q, F)."""
    from agents.cambada import CambadaParams, CambadaTeam
    from soccer_env.match import play_match

    Q, F = len(qualities), len(fovs)
    q = np.repeat(np.repeat(np.asarray(qualities, float), F), fields)
    f = np.repeat(np.tile(np.asarray(fovs, float), Q), fields)
    B = len(q)
    blue = CambadaTeam(CambadaParams.from_dict({"strategy": strategy}))
    log = FreeBallLog(blue, B, advance)
    play_match(blue, "cambada", team_size=5, duration=duration, seed=seed, fields=B, on_step=log,
               sensing={"fov": f, "noise_base": noise_base, "noise_per_m": noise_per_m}, radio={"quality": q})
    dec = log.decisions.reshape(Q, F, fields).sum(-1)
    one = log.one.reshape(Q, F, fields).sum(-1)
    return {"success": one / np.maximum(dec, 1), "decisions": dec}


def strategy_task(spec: dict) -> dict:
    """A task of the grid's plan: `run_strategy` for ``spec`` (its keyword arguments)."""
    return run_strategy(**spec)


def grid(qualities=QUALITIES, fovs=FOVS, fields: int = 32, duration: float = 120.0, seed: int = 0,
         noise_base: float = 0.05, noise_per_m: float = 0.02, progress: bool = True, ray: str | None = None,
         store: str | pathlib.Path | None = None) -> dict:
    """The grid for the three strategies; {"success": {strategy: (Q, F)}, "decisions": ..., "shape": ...}.

    One task per strategy (all its cells one batch, `run_strategy`), run here one after the
    other, or with ``ray`` ("local" or a cluster address) as Ray tasks with the same figures
    (`soccer_env.plan.run_plan`; ``store`` keeps finished strategies). ``seconds`` per
    strategy is the task's own time."""
    from agents.cambada.coordination import STRATEGIES
    from soccer_env.config import EnvConfig
    from soccer_env.plan import run_plan

    out: dict = {"qualities": list(map(float, qualities)), "fovs": list(map(float, fovs)), "fields": fields,
                 "duration": duration, "success": {}, "decisions": {}, "seconds": {}}
    specs = [{"strategy": s, "qualities": tuple(map(float, qualities)), "fovs": tuple(map(float, fovs)),
              "fields": fields, "duration": duration, "seed": seed, "noise_base": noise_base,
              "noise_per_m": noise_per_m} for s in STRATEGIES]
    steps = int(round(duration / EnvConfig().control_period))
    bar = None
    if progress:
        from rich.progress import MofNCompleteColumn, Progress

        bar = Progress(*Progress.get_default_columns(), MofNCompleteColumn(), transient=True)
        bar.start()
    try:
        if ray is None:
            def fn(spec: dict) -> dict:
                task = bar.add_task(f"{spec['strategy']}: {len(qualities) * len(fovs) * fields} fields",
                                    total=steps) if bar else None
                return _timed(spec, (lambda: bar.advance(task)) if bar else None)
            on_task = None
        else:
            fn = _timed
            task = bar.add_task(f"grid on Ray ({len(specs)} strategies)", total=len(specs)) if bar else None
            on_task = (lambda done, total: bar.update(task, completed=done)) if bar else None
        parts = run_plan(specs, fn, ray=ray, store=store, progress=on_task)
    finally:
        if bar:
            bar.stop()
    for spec, res in zip(specs, parts):
        out["seconds"][spec["strategy"]] = res["seconds"]
        out["success"][spec["strategy"]] = res["success"]
        out["decisions"][spec["strategy"]] = res["decisions"]
    out["shape"] = shape_figures(out["success"], np.asarray(qualities, float), np.asarray(fovs, float))
    return out


def _timed(spec: dict, advance=None) -> dict:
    start = time.perf_counter()
    res = run_strategy(**spec, advance=advance)
    return {**res, "seconds": time.perf_counter() - start}


def shape_figures(rates: dict, qualities: np.ndarray, fovs: np.ndarray) -> dict:
    """The figure-2 shape as numbers (points, 0-100): explicit's rise with quality and its
    spread over the field of view; implicit's rise with the field of view and its spread
    over quality; implicit+belief's smallest margin over the better of the other two."""
    ex, im, be = (100 * np.asarray(rates[s]) for s in ("explicit", "implicit", "implicit+belief"))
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


def write(result: dict, out: pathlib.Path) -> list[pathlib.Path]:
    """``grid.csv`` and (with matplotlib) ``grid.png`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / "grid.csv"
    q, f = result["qualities"], result["fovs"]
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["strategy", "quality", "fov_deg", "fields", "decisions", "success"])
        for s, rate in result["success"].items():
            for i, qi in enumerate(q):
                for j, fj in enumerate(f):
                    w.writerow([s, qi, fj, result["fields"], int(result["decisions"][s][i, j]),
                                round(float(rate[i, j]), 4)])
    paths = [path]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return paths
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True, constrained_layout=True)
    for ax, (s, rate) in zip(axes, result["success"].items()):
        im = ax.imshow(100 * np.asarray(rate), origin="lower", vmin=0, vmax=100, cmap="viridis")
        for i in range(len(q)):
            for j in range(len(f)):
                ax.text(j, i, f"{100 * rate[i, j]:.0f}", ha="center", va="center", fontsize=11,
                        color="k" if rate[i, j] > 0.6 else "w")
        ax.set_xticks(range(len(f)), [f"{x:.0f}" for x in f])
        ax.set_yticks(range(len(q)), [f"{100 * x:.0f}" for x in q])
        ax.set_title(s)
        ax.set_xlabel("field of view (deg)")
    axes[0].set_ylabel("radio quality (% packets arriving)")
    fig.colorbar(im, ax=axes, label="coordination success (%)")
    fig.suptitle(f"CAMBADA vs CAMBADA 5v5 in real play: {result['fields']} fields x {result['duration']:.0f} s per cell")
    png = out / "grid.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return paths + [png]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="benchmarks.coordination_grid", description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="2 fields x 10 s per cell (tests)")
    p.add_argument("--fields", type=int, default=32, help="matches per cell")
    p.add_argument("--duration", type=float, default=120.0, help="simulated seconds per match")
    p.add_argument("--qualities", type=float, nargs="+", default=list(QUALITIES))
    p.add_argument("--fovs", type=float, nargs="+", default=list(FOVS))
    p.add_argument("--noise-base", type=float, default=0.05)
    p.add_argument("--noise-per-m", type=float, default=0.02)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="out/coordination")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                   help=RAY_HELP + "; every strategy is a task")
    p.add_argument("--store", default=None, metavar="DIR",
                   help="keep finished strategies in DIR; a rerun with the same DIR resumes")
    return p


def run(argv: list[str] | None = None) -> tuple[dict, list[str]]:
    """The grid the command line asks for: (report, shape criteria not met)."""
    args = _parser().parse_args(argv)
    fields, duration = (2, 10.0) if args.quick else (args.fields, args.duration)
    res = grid(args.qualities, args.fovs, fields, duration, args.seed, args.noise_base, args.noise_per_m,
               progress=not args.json, ray=args.ray, store=args.store)
    files = write(res, pathlib.Path(args.out))
    report = {"fields": fields, "duration": duration, "qualities": res["qualities"], "fovs": res["fovs"],
              "success": {s: np.round(v, 4).tolist() for s, v in res["success"].items()},
              "decisions": {s: v.tolist() for s, v in res["decisions"].items()}, "seconds": res["seconds"],
              "shape": res["shape"], "files": [str(p) for p in files]}
    return report, check_shape(res["shape"])


def main(argv: list[str] | None = None) -> int:
    report, failed = run(argv)
    if _parser().parse_args(argv).json:
        print(json.dumps(report, indent=2))
    else:
        q, f = report["qualities"], report["fovs"]
        for s, rate in report["success"].items():
            print(f"\n{s} (coordination success %, rows: radio quality, columns: FOV deg; "
                  f"{report['seconds'][s]:.0f} s)")
            print("    q\\fov " + " ".join(f"{x:6.0f}" for x in f))
            for i, qi in enumerate(q):
                print(f"   {100 * qi:5.0f}  " + " ".join(f"{100 * v:6.1f}" for v in rate[i]))
        print()
        for k, v in report["shape"].items():
            print(f"{k:26s} {v:8.2f}")
    for line in failed:
        print("SHAPE NOT MET:", line)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
