"""Plot an RLlib run (`training.rllib_ppo`) against an SB3 run (`soccer-env train`) of the same task.

    python -m training.compare_rllib_sb3 --rllib runs/rllib_approach --sb3 runs/sb3_approach \
        --baseline runs/rllib_untrained --out docs/img/rllib_vs_sb3.png

Left: mean episode return per robot against env steps (one field advanced one control
cycle; SB3's timesteps are robot steps, divided here by the controlled robots per field):
RLlib's ``ep_return_mean`` (curve.csv) and SB3's ``ep_rew_mean`` (train.csv), both the mean
over the last 100 finished episodes. Right: throughput in robot steps per second from the
two ``summary.json`` files. Prints the start and end values of both curves.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib
from typing import Any


def _rows(path: pathlib.Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def _finite(rows: list[tuple[float, float]]) -> list[tuple[float, float]]:
    return [(x, y) for x, y in rows if math.isfinite(y)]


def rllib_curve(run: pathlib.Path) -> tuple[list[tuple[float, float]], dict[str, Any]]:
    """(env steps, return per robot) points and the summary of a `training.rllib_ppo` run."""
    pts = [(float(r["env_steps"]), float(r["ep_return_mean"])) for r in _rows(run / "curve.csv")]
    return _finite(pts), json.loads((run / "summary.json").read_text())


def sb3_curve(run: pathlib.Path) -> tuple[list[tuple[float, float]], dict[str, Any]]:
    """The same for a `soccer-env train` run (train.csv; steps there are robot steps)."""
    import yaml

    cfg = yaml.safe_load((run / "config.yaml").read_text())
    robots = int(cfg["team_size"]) if cfg.get("controlled", "blue") != "both" else 2 * int(cfg["team_size"])
    pts = [(float(r["step"]) / robots, float(r["ep_rew_mean"])) for r in _rows(run / "train.csv")
           if r["ep_rew_mean"] not in ("", "nan")]
    summary = json.loads((run / "summary.json").read_text())
    summary["controlled_robots"] = robots
    return _finite(pts), summary


def _ends(pts: list[tuple[float, float]], k: int = 3) -> tuple[float, float]:
    """Mean of the first and of the last ``k`` curve values (the curves are already windowed)."""
    ys = [y for _, y in pts]
    return sum(ys[:k]) / len(ys[:k]), sum(ys[-k:]) / len(ys[-k:])


def compare(rllib_run: str | pathlib.Path, sb3_run: str | pathlib.Path, out: str | pathlib.Path,
            baseline: str | pathlib.Path | None = None) -> dict[str, Any]:
    """Write the figure ``out``; return the start/end values and the throughputs.

    ``baseline``: optionally a `training.rllib_ppo` run with ``--lr 0 --entropy 0`` (the
    untrained policy, whose first episodes both curves start from), drawn dotted."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r_pts, r_sum = rllib_curve(pathlib.Path(rllib_run))
    s_pts, s_sum = sb3_curve(pathlib.Path(sb3_run))
    speeds = {
        "RLlib overall": r_sum.get("robot_steps_per_s"),
        "RLlib steady": r_sum.get("steady_robot_steps_per_s"),
        "SB3 collection": s_sum.get("collect_robot_steps_per_s"),
        "SB3 overall": s_sum.get("overall_robot_steps_per_s"),
    }
    speeds = {k: float(v) for k, v in speeds.items() if v is not None}
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.2), gridspec_kw={"width_ratios": [2, 1]})
    r_lab = f"RLlib PPO ({r_sum.get('env_runners')} env runners x {r_sum.get('num_envs_per_runner')} fields)"
    s_lab = f"SB3 PPO ({s_sum.get('fields', '?')} fields, one process)"
    a.plot(*zip(*r_pts), label=r_lab) if r_pts else None
    a.plot(*zip(*s_pts), label=s_lab) if s_pts else None
    base = None
    if baseline is not None:
        b_pts, _ = rllib_curve(pathlib.Path(baseline))
        if b_pts:
            base = sum(y for _, y in b_pts) / len(b_pts)
            a.axhline(base, color="gray", ls=":", label=f"untrained policy ({base:+.2f})")
    a.set_xlabel("env steps (field control cycles)")
    a.set_ylabel("mean episode return per robot")
    a.set_title("same task, same PPO hyperparameters")
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    names = list(speeds)
    b.barh(names, [speeds[n] for n in names], color=["tab:blue", "tab:blue", "tab:orange", "tab:orange"][:len(names)])
    for i, n in enumerate(names):
        b.text(speeds[n], i, f" {speeds[n]:,.0f}", va="center", fontsize=8)
    b.set_xlabel("robot steps / s (2 cores)")
    b.set_title("throughput")
    b.set_xlim(0, max(speeds.values(), default=1) * 1.3)
    b.invert_yaxis()
    fig.tight_layout()
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    res: dict[str, Any] = {"figure": str(out), "robot_steps_per_s": speeds, "untrained": base}
    for name, pts in (("rllib", r_pts), ("sb3", s_pts)):
        if pts:
            start, end = _ends(pts)
            res[name] = {"env_steps": pts[-1][0], "start": round(start, 3), "end": round(end, 3), "points": len(pts)}
    return res


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(prog="python -m training.compare_rllib_sb3", description=__doc__.split("\n")[0])
    p.add_argument("--rllib", required=True, help="output directory of training.rllib_ppo")
    p.add_argument("--sb3", required=True, help="run directory of soccer-env train")
    p.add_argument("--baseline", default=None, help="optional rllib_ppo run with --lr 0 (the untrained policy)")
    p.add_argument("--out", default="curves.png", help="figure to write")
    args = p.parse_args(argv)
    res = compare(args.rllib, args.sb3, args.out, args.baseline)
    print(json.dumps(res, indent=1))
    return res


if __name__ == "__main__":
    main()
