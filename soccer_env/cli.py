"""The ``soccer-env`` command: ``demo``, ``bench`` and ``train``."""

from __future__ import annotations

import argparse
import json
import pathlib
import sys


def _demo(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.progress import Progress
    from rich.table import Table

    from soccer_env.match import play_match
    from soccer_env.render.video import write_video

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    frames = []
    steps = int(round(args.duration / 0.04))
    views: dict = {}

    def frame(env):
        if args.three_d and views.get("3d", True) is not None:
            try:  # the follow camera; without an OpenGL backend, the top-down view (one warning)
                from soccer_env.render.camera import View3D

                if "3d" not in views:
                    views["3d"] = View3D(env)
                return views["3d"].render(env, 0)
            except Exception as exc:
                import warnings

                warnings.warn(f"3D rendering unavailable ({exc!s}); recording the top-down view", stacklevel=2)
                views["3d"] = None
        return env.render(0)

    with Progress(transient=True) as progress:
        task = progress.add_task(f"{args.blue} vs {args.yellow}, {args.team_size}v{args.team_size}", total=steps)

        def grab(env) -> None:
            progress.advance(task)
            if len(frames) < steps and progress.tasks[0].completed % args.frame_every == 0:
                frames.append(frame(env))

        result = play_match(args.blue, args.yellow, team_size=args.team_size, duration=args.duration,
                            seed=args.seed, fields=1, on_step=grab)
    if views.get("3d") is not None:
        views["3d"].close()
    video = write_video(out / "demo.mp4", frames, fps=25.0 / args.frame_every)
    summary = result.summary()
    (out / "result.json").write_text(json.dumps(summary, indent=2))
    console = Console()
    table = Table(title=f"{args.blue} (blue) vs {args.yellow} (yellow), {args.duration:.0f} s")
    table.add_column("event")
    table.add_column("blue", justify="right")
    table.add_column("yellow", justify="right")
    for name, (b, y) in summary["events"].items():
        table.add_row(name, str(b), str(y))
    console.print(table)
    console.print(f"[bold]score: blue {result.goals[0, 0]} - {result.goals[0, 1]} yellow[/bold]")
    console.print(f"video: {video}  result: {out / 'result.json'}")
    return 0


BENCHMARKS = ("speed", "cambada", "coordination", "coordination_figure", "tournament", "league", "fingerprint",
              "results")
"""``soccer-env bench NAME ...`` runs ``benchmarks.NAME.main(...)`` (imported on use)."""


def _bench(args: argparse.Namespace) -> int:
    import importlib

    return importlib.import_module(f"benchmarks.{args.which}").main(args.rest)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="soccer-env", description="RoboCup MSL soccer environment")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="play a match, write a video and a result table")
    demo.add_argument("--blue", default="cambada")
    demo.add_argument("--yellow", default="chase")
    demo.add_argument("--team-size", type=int, default=5)
    demo.add_argument("--duration", type=float, default=60.0, help="simulated seconds")
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--frame-every", type=int, default=2, help="record every k-th control step")
    demo.add_argument("--out", default="out")
    demo.add_argument("--3d", dest="three_d", action="store_true",
                      help="record the MuJoCo 3D follow camera (needs MUJOCO_GL=egl or osmesa; "
                           "falls back to the top-down view)")
    bench = sub.add_parser("bench", help="run a benchmark")
    bench.add_argument("which", choices=BENCHMARKS)
    bench.add_argument("rest", nargs=argparse.REMAINDER)
    sub.add_parser("train", add_help=False, help="train a policy (PPO / MaskablePPO); train --help for options")
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["train"]:  # all further arguments are training.train's own
        from training import train

        return train.main(argv[1:])
    args = parser.parse_args(argv)
    return {"demo": _demo, "bench": _bench}[args.command](args)


if __name__ == "__main__":
    raise SystemExit(main())
