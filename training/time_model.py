"""Learn CAMBADA's time-to-ball model from simulated approaches (docs/domain.md §4).

    python -m training.time_model [--episodes N] [--fields B] [--out PATH] [--seed S]

1. **Collect.** ``B`` fields of a 1v1 `SoccerVectorEnv` are stepped together through
   `Physics` directly (no referee: nothing restarts, the clock never runs out), on an
   enlarged floor (`FLOOR`: 64 x 50 m, goals and fence far away) so that no ball leaves
   play: the measured times are those of a ball that stays in play, whatever the lines. The
   yellow robot stands still in a corner of that floor, far from play; it is passed to the
   behaviour as an obstacle like any robot (it never comes near). Each *situation* is one ball
   state, uniform inside the lines of the real field (`FieldSpec()`, 0.5 m margin), at rest
   with probability 0.3, else 0.2-4 m/s (uniform) in a random direction, rolling; and a shot
   aim (half length + 0.3, +-0.3 m) of the real field (`CambadaTeam._shot_aim`, side drawn at
   random). It is played on ``group`` fields at once with independent blue robot starts:
   distance to the ball 0.6-10 m (uniform) in a random direction, inside the real lines,
   random heading, velocity 0-3 m/s (uniform; at rest with probability 0.15) in a random
   direction, angular velocity 0. Every 40 ms the blue robot runs the Striker's catch
   behaviour, `behaviours.approach_and_catch(..., behind=0.5)` (the uncontested case) with
   the true ball state, until `Physics.holding` says it holds the ball. Its time is the
   number of control periods until then, s. A situation ends when all its robots hold the
   ball or at the timeout (default 8 s): robots without the ball by then are *timeouts*,
   recorded but dropped from fitting and evaluation (their fraction is reported, ~3 %: robots
   behind a fast ball running away, and approach failures, see below). An approach whose ball reaches the
   floor's fence band or a goal would be *out* and is dropped the same way (not expected).
2. **Fit.** A small MLP (`prediction.LearnedTimeToBall`: three tanh hidden layers of 24,
   softplus output) on `prediction.time_features` of the start state, trained with torch
   (Adam, squared error, one thread) on the situations not held out (a random fifth of the
   situations, whole situations, is held out). Larger nets, a pairwise ranking loss, extra
   features (the behaviour's lead point and detour, the analytic time) and gradient boosting
   all landed within +-0.03 s of its held-out MAE: what is left is mostly the approach's own
   sensitivity (see below), not the model.
3. **Report.** On the held-out approaches: MAE and RMSE of the learned and of the analytic
   model (`AnalyticTimeToBall`), and the ordering accuracy: over all pairs of robots in the
   same held-out situation (same ball, two robots: the question implicit coordination asks),
   the fraction where the model says correctly which one is faster, for all pairs and for
   pairs whose true times differ by more than 0.5 s. Saved as JSON next to the model
   (same name, ``.json``) and printed.

What the runs show about the approach itself. Scanning a resting robot facing a resting ball
2 and 5 m away over the angle between robot -> ball and ball -> aim: the time is about
distance / 3 m/s + 0.3 s for most angles, but 1.5-3.5 s longer from about 90 degrees off that
line (85-105 degrees) and from exactly in front of the ball. Some approaches never catch the
ball (a robot close in front of it, turned towards the aim, pushes it backwards). Rerunning
128 random situations with starts moved by 1 cm / 0.01 rad changes the time by more than
0.5 s in ~10 % of them: that sensitivity bounds any model's accuracy.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import pathlib
import time
from typing import Any

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.prediction import DEFAULT_MODEL, FEATURES, AnalyticTimeToBall, LearnedTimeToBall, time_features
from soccer_env.actions import decode
from soccer_env.config import FieldSpec, RobotSpec
from soccer_env.vector import SoccerVectorEnv

FLOOR = FieldSpec(length=64.0, width=50.0)
"""The collection floor: the real field's area with room around it (see module doc)."""


@dataclasses.dataclass(frozen=True)
class Sampling:
    """Ranges of the random starts (see module doc); distances in m, speeds in m/s, s."""

    ball_margin: float = 0.5
    ball_rest: float = 0.3
    ball_speed: tuple[float, float] = (0.2, 4.0)
    robot_distance: tuple[float, float] = (0.6, 10.0)
    robot_rest: float = 0.15
    robot_speed: float = 3.0
    behind: float = 0.5


# ---------------------------------------------------------------------- sampling
def sample_situations(rng: np.random.Generator, count: int, group: int, field: FieldSpec,
                      sampling: Sampling = Sampling()) -> dict[str, np.ndarray]:
    """``count`` random situations of ``group`` robots each (team frame = world frame of blue).

    Returns ball (count, 2), ball_vel (count, 2), aim (count, 2), pos (count, group, 2),
    yaw (count, group), vel (count, group, 2).
    """
    hl, hw, sp = field.half_length, field.half_width, sampling
    ball = np.stack([rng.uniform(-hl + sp.ball_margin, hl - sp.ball_margin, count),
                     rng.uniform(-hw + sp.ball_margin, hw - sp.ball_margin, count)], -1)
    speed = np.where(rng.random(count) < sp.ball_rest, 0.0, rng.uniform(*sp.ball_speed, count))
    ang = rng.uniform(-np.pi, np.pi, count)
    ball_vel = speed[:, None] * np.stack([np.cos(ang), np.sin(ang)], -1)
    # Robots: at a random distance and direction from the ball, inside the lines.
    pos = np.empty((count, group, 2))
    todo = np.ones((count, group), bool)
    for _ in range(200):
        i, j = np.nonzero(todo)
        if not len(i):
            break
        d = rng.uniform(*sp.robot_distance, len(i))
        ang = rng.uniform(-np.pi, np.pi, len(i))
        p = ball[i] + d[:, None] * np.stack([np.cos(ang), np.sin(ang)], -1)
        ok = (np.abs(p[:, 0]) < hl - 0.3) & (np.abs(p[:, 1]) < hw - 0.3)
        pos[i[ok], j[ok]] = p[ok]
        todo[i[ok], j[ok]] = False
    if todo.any():  # practically never: fall back to 1 m from the ball towards the centre
        i, j = np.nonzero(todo)
        pos[i, j] = ball[i] - ball[i] / np.maximum(np.linalg.norm(ball[i], axis=-1, keepdims=True), 1e-9)
    yaw = rng.uniform(-np.pi, np.pi, (count, group))
    speed = np.where(rng.random((count, group)) < sp.robot_rest, 0.0, rng.uniform(0, sp.robot_speed, (count, group)))
    ang = rng.uniform(-np.pi, np.pi, (count, group))
    vel = speed[..., None] * np.stack([np.cos(ang), np.sin(ang)], -1)
    side = np.where(rng.random(count) < 0.5, -1.0, 1.0)
    aim = np.stack([np.full(count, hl + 0.3), side * 0.6 * field.goal_width / 2], -1)
    return dict(ball=ball, ball_vel=ball_vel, aim=aim, pos=pos, yaw=yaw, vel=vel)


# ---------------------------------------------------------------------- collection
HELD, TIMEOUT, OUT = 0, 1, 2
"""Outcome codes of an approach."""


def collect(episodes: int, fields: int = 256, group: int = 4, seed: int = 0, timeout: float = 8.0,
            nthread: int = 1, sampling: Sampling = Sampling(), progress: bool = True,
            situations: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """Run about ``episodes`` approaches (rounded up to whole situations) on ``fields`` fields.

    ``situations`` replaces the random starts by given ones (`sample_situations` format;
    ``episodes`` is then ignored).

    Returns per approach (M = situations * group rows): the start state ``pos`` (M, 2),
    ``yaw`` (M,), ``vel`` (M, 2), ``ball`` (M, 2), ``ball_vel`` (M, 2), ``aim`` (M, 2) in the
    team frame (m, rad, m/s), the measured ``time`` (M,) s (the timeout for timeouts and
    outs), ``status`` (M,) `HELD` / `TIMEOUT` / `OUT`, and ``situation`` (M,) index.
    """
    if fields % group:
        raise ValueError(f"fields ({fields}) must be a multiple of group ({group})")
    rng = np.random.default_rng(seed)
    env = SoccerVectorEnv(num_fields=fields, team_size=1, controlled="both", autoreset=False, nthread=nthread,
                          field=FLOOR)
    env.reset(seed=seed)
    ph, fs, rb = env.physics, env.config.field, env.config.robot
    real = FieldSpec()
    dt = env.config.control_period
    max_steps = int(round(timeout / dt))
    slots = fields // group
    if situations is None:
        total = max(1, math.ceil(episodes / group))
        sit = sample_situations(rng, total, group, real, sampling)
    else:
        sit = {k: np.asarray(v, float) for k, v in situations.items()}
        total = len(sit["ball"])
        if sit["pos"].shape[1] != group:
            raise ValueError(f"situations have {sit['pos'].shape[1]} robots each, group is {group}")
    # The yellow robot waits in a corner of the floor, out of the way.
    corner = np.array([-(fs.half_length + fs.border - 0.3 - rb.radius), -(fs.half_width + fs.border - 0.3 - rb.radius)])
    pose, rvel = ph.robot_pose(), ph.robot_vel()
    ph.clear_motion(np.arange(fields))
    pose[:, 1] = (*corner, 0.0)
    out_time = np.full((total, group), timeout)
    status = np.full((total, group), TIMEOUT)
    slot_sit = np.full(slots, -1)      # situation index on each slot, -1: none
    slot_step = np.zeros(slots, int)   # control steps since the slot's start
    done = np.zeros(fields, bool)      # approach of this field finished
    next_sit = 0
    B = fields

    def start(sl: np.ndarray) -> None:
        nonlocal next_sit
        sl = sl[: max(0, total - next_sit)]
        k = next_sit + np.arange(len(sl))
        next_sit += len(sl)
        slot_sit[sl] = k
        slot_step[sl] = 0
        if not len(sl):
            return
        f = (sl[:, None] * group + np.arange(group)).ravel()
        ph.clear_motion(f)
        ph.clear_ball(f, np.repeat(sit["ball"][k], group, 0))
        bv = np.repeat(sit["ball_vel"][k], group, 0)
        r = env.config.ball.radius
        ph.qvel[f, ph.ball_dof:ph.ball_dof + 3] = np.c_[bv, np.zeros(len(f))]
        ph.qvel[f, ph.ball_dof + 3:ph.ball_dof + 6] = np.c_[-bv[:, 1] / r, bv[:, 0] / r, np.zeros(len(f))]  # rolling
        pose[f, 0, :2] = sit["pos"][k].reshape(-1, 2)
        pose[f, 0, 2] = sit["yaw"][k].ravel()
        pose[f, 1] = (*corner, 0.0)
        v = sit["vel"][k].reshape(-1, 2)
        rvel[f, 0, :2] = v
        rvel[f, 0, 2] = 0.0
        ph.target[f, 0, :2] = v  # the drive's acceleration limit starts from the current velocity
        done[f] = False

    start(np.arange(slots))
    actions = np.zeros((B, 2, 6))
    actions[:, 1, 3:] = -1.0  # yellow: no kick, no lob, dribbler off
    aim_f = np.zeros((B, 1, 2))
    obstacle_ok = np.ones((B, 1, 1), bool)
    bar = _progress(progress, total * group)
    finished = 0
    steps = 0
    with bar:
        task = bar.add_task("approaches", total=total * group) if bar is not None else None
        while (slot_sit >= 0).any():
            live = np.repeat(slot_sit >= 0, group)
            aim_f[:, 0] = np.repeat(sit["aim"][np.maximum(slot_sit, 0)], group, 0)
            pos = pose[:, :1, :2].copy()
            ball = ph.ball_pos()[:, None, :2].copy()
            ball_vel = ph.ball_vel()[:, None, :2].copy()
            obstacles = pose[:, None, 1:2, :2].copy()
            active = (live & ~done)[:, None]
            cmd = bh.approach_and_catch(pos, pose[:, :1, 2].copy(), ball, ball_vel, aim_f, obstacles, obstacle_ok,
                                        rb, behind=sampling.behind, mask=active)
            actions[:, :1] = cmd.to_actions()
            command, kick, lob, dribble = decode(actions, rb)
            ph.control(command, kick, lob, dribble)
            ph.step()
            steps += 1
            slot_step += 1
            # Outcomes of this step.
            b = ph.ball_pos()[:, :2]
            fence = (np.abs(b[:, 0]) > fs.half_length + fs.border - 0.2 - 0.11) | \
                    (np.abs(b[:, 1]) > fs.half_width + fs.border - 0.2 - 0.11)
            in_goal = (np.abs(b[:, 0]) > fs.half_length) & (np.abs(b[:, 1]) < fs.goal_width / 2 + 0.11)
            held = ph.holding[:, 0] & live & ~done
            lost = (fence | in_goal) & live & ~done & ~held
            fi = np.flatnonzero(held | lost)
            if len(fi):
                s, g = slot_sit[fi // group], fi % group
                status[s, g] = np.where(held[fi], HELD, OUT)
                out_time[s, g] = np.where(held[fi], slot_step[fi // group] * dt, timeout)
                done[fi] = True
            over = (slot_sit >= 0) & (done.reshape(slots, group).all(1) | (slot_step >= max_steps))
            if over.any():
                sl = np.flatnonzero(over)
                finished += len(sl) * group
                if bar is not None:
                    bar.update(task, completed=finished)
                slot_sit[sl] = -1
                start(sl)
    M = total * group
    return dict(pos=sit["pos"].reshape(M, 2), yaw=sit["yaw"].reshape(M), vel=sit["vel"].reshape(M, 2),
                ball=np.repeat(sit["ball"], group, 0), ball_vel=np.repeat(sit["ball_vel"], group, 0),
                aim=np.repeat(sit["aim"], group, 0), time=out_time.reshape(M), status=status.reshape(M),
                situation=np.repeat(np.arange(total), group), steps=np.array(steps))


def _progress(enabled: bool, total: int) -> Any:
    if not enabled:
        return _NoBar()
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, \
        TimeRemainingColumn

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                    TimeRemainingColumn())


class _NoBar:
    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *exc: Any) -> None:
        return None

    def add_task(self, *args: Any, **kwargs: Any) -> None:
        return None

    def update(self, *args: Any, **kwargs: Any) -> None:
        return None


# ---------------------------------------------------------------------- fitting
def goal_point(field: FieldSpec) -> np.ndarray:
    """The goal point of the features: centre of the shot aims, team frame, m."""
    return np.array([field.half_length + 0.3, 0.0])


def features_of(data: dict[str, np.ndarray], goal: np.ndarray) -> np.ndarray:
    """`time_features` of the start states of ``data`` (M, F)."""
    return time_features(data["pos"], data["yaw"], data["vel"], data["ball"], data["ball_vel"], goal)


def split(data: dict[str, np.ndarray], holdout: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Row indices (train, test) of the approaches that held the ball; whole situations
    (a fraction ``holdout`` of them) are held out."""
    rng = np.random.default_rng(seed + 1)
    sits = np.unique(data["situation"])
    test_sits = rng.permutation(sits)[: int(round(holdout * len(sits)))]
    ok = data["status"] == HELD
    test = np.isin(data["situation"], test_sits)
    return np.flatnonzero(ok & ~test), np.flatnonzero(ok & test)


def fit(x: np.ndarray, y: np.ndarray, hidden: tuple[int, ...] = (24, 24, 24), epochs: int = 300, batch: int = 256,
        lr: float = 3e-3, weight_decay: float = 1e-5, seed: int = 0) -> dict[str, np.ndarray]:
    """Train the MLP (inputs standardised) on features ``x`` (M, F) and times ``y`` (M,) s;
    returns the arrays that `LearnedTimeToBall` loads."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # tiny matrices: threads only add overhead (and contend on a shared machine)
    try:
        return _fit(torch, x, y, hidden, epochs, batch, lr, weight_decay, seed)
    finally:
        torch.set_num_threads(threads)


def _fit(torch: Any, x: np.ndarray, y: np.ndarray, hidden: tuple[int, ...], epochs: int, batch: int, lr: float,
         weight_decay: float, seed: int) -> dict[str, np.ndarray]:
    torch.manual_seed(seed)
    mean, std = x.mean(0), x.std(0) + 1e-6
    xt = torch.tensor((x - mean) / std, dtype=torch.float32)
    yt = torch.tensor(y, dtype=torch.float32)
    sizes = (x.shape[1], *hidden, 1)
    layers: list[torch.nn.Module] = []
    for i in range(len(sizes) - 1):
        layers.append(torch.nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2:
            layers.append(torch.nn.Tanh())
    net = torch.nn.Sequential(*layers)
    with torch.no_grad():  # start near the mean time
        net[-1].bias.fill_(float(np.log(np.expm1(max(y.mean(), 1e-3)))))
    opt = torch.optim.Adam(net.parameters(), lr=lr, weight_decay=weight_decay)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, epochs)
    n = len(xt)
    g = torch.Generator().manual_seed(seed)
    for _ in range(epochs):
        perm = torch.randperm(n, generator=g)
        for i in range(0, n, batch):
            idx = perm[i:i + batch]
            pred = torch.nn.functional.softplus(net(xt[idx])[:, 0])
            loss = torch.mean((pred - yt[idx]) ** 2)
            opt.zero_grad()
            loss.backward()
            opt.step()
        sched.step()
    lin = [m for m in net if isinstance(m, torch.nn.Linear)]
    out: dict[str, np.ndarray] = {"layers": np.array(len(lin)), "mean": mean, "std": std}
    for i, m in enumerate(lin):
        out[f"w{i}"] = m.weight.detach().numpy().T.astype(np.float64)
        out[f"b{i}"] = m.bias.detach().numpy().astype(np.float64)
    return out


def save(path: pathlib.Path, params: dict[str, np.ndarray], goal: np.ndarray, meta: dict[str, Any]) -> None:
    """Write the model file (`LearnedTimeToBall` format)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, goal=goal, meta=np.array(json.dumps(meta)), **params)


# ---------------------------------------------------------------------- evaluation
def predict(model: Any, data: dict[str, np.ndarray], rows: np.ndarray) -> np.ndarray:
    """A `TimeToBall` model's times for the start states ``rows`` of ``data``, s."""
    return model.predict(data["pos"][rows], data["yaw"][rows], data["vel"][rows], data["ball"][rows],
                         data["ball_vel"][rows])


def ordering(pred: np.ndarray, true: np.ndarray, situation: np.ndarray, margin: float = 0.0) -> tuple[float, int]:
    """Fraction of pairs of approaches of the same situation whose true times differ by more
    than ``margin`` s (and at all) that ``pred`` orders correctly, and the number of pairs."""
    i, j = np.triu_indices(len(true), 1)
    same = situation[i] == situation[j]
    i, j = i[same], j[same]
    dt = true[i] - true[j]
    keep = np.abs(dt) > max(margin, 1e-9)
    i, j, dt = i[keep], j[keep], dt[keep]
    if not len(i):
        return float("nan"), 0
    return float(np.mean(np.sign(pred[i] - pred[j]) == np.sign(dt))), int(len(i))


def evaluate(models: dict[str, Any], data: dict[str, np.ndarray], rows: np.ndarray) -> dict[str, dict[str, float]]:
    """MAE, RMSE, bias (s) and ordering accuracy of each model on ``rows`` (approaches that held)."""
    true = data["time"][rows]
    sits = data["situation"][rows]
    report = {}
    for name, model in models.items():
        p = predict(model, data, rows)
        err = p - true
        acc, pairs = ordering(p, true, sits)
        acc5, pairs5 = ordering(p, true, sits, margin=0.5)
        report[name] = dict(mae=float(np.abs(err).mean()), rmse=float(np.sqrt((err**2).mean())),
                            bias=float(err.mean()), order_acc=acc, order_acc_gap_0_5s=acc5,
                            pairs=pairs, pairs_gap_0_5s=pairs5)
    return report


def time_predict(model: Any, shape: tuple[int, ...] = (64, 5, 5), repeats: int = 200, seed: int = 0) -> float:
    """Mean wall time of one ``model.predict`` call on random inputs of ``shape``, s."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-8, 8, shape + (2,))
    yaw = rng.uniform(-np.pi, np.pi, shape)
    vel = rng.uniform(-2, 2, shape + (2,))
    ball = np.broadcast_to(rng.uniform(-8, 8, shape[:-1] + (1, 2)), shape + (2,))
    ball_vel = np.broadcast_to(rng.uniform(-2, 2, shape[:-1] + (1, 2)), shape + (2,))
    model.predict(pos, yaw, vel, ball, ball_vel)
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(repeats):
            model.predict(pos, yaw, vel, ball, ball_vel)
        best = min(best, (time.perf_counter() - t0) / repeats)
    return best


# ---------------------------------------------------------------------- main
def main(argv: list[str] | None = None) -> dict[str, Any]:
    ap = argparse.ArgumentParser(prog="python -m training.time_model", description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=16000, help="approaches to simulate (default 16000)")
    ap.add_argument("--fields", type=int, default=256, help="fields stepped together (multiple of --group)")
    ap.add_argument("--group", type=int, default=4, help="robots (fields) per ball situation")
    ap.add_argument("--out", type=pathlib.Path, default=DEFAULT_MODEL, help="model file (.npz)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--timeout", type=float, default=8.0, help="s")
    ap.add_argument("--holdout", type=float, default=0.2, help="fraction of situations held out")
    ap.add_argument("--epochs", type=int, default=300)
    ap.add_argument("--hidden", type=int, nargs="+", default=[24, 24, 24], help="hidden layer widths")
    ap.add_argument("--nthread", type=int, default=1, help="MuJoCo threads")
    ap.add_argument("--data", type=pathlib.Path, help="reuse (or, if missing, save) the collection here (.npz)")
    ap.add_argument("--timing-repeats", type=int, default=200, help="predict calls per timing (0: no timing)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    if a.data is not None and a.data.exists():
        with np.load(a.data) as z:
            data = {k: z[k] for k in z.files}
    else:
        data = collect(a.episodes, a.fields, a.group, a.seed, a.timeout, a.nthread, progress=not a.quiet)
        if a.data is not None:
            np.savez_compressed(a.data, **data)
    t_collect = time.perf_counter() - t0
    field = FieldSpec()
    goal = goal_point(field)
    x = features_of(data, goal)
    train, test = split(data, a.holdout, a.seed)
    if len(train) < 2:
        raise SystemExit(f"only {len(train)} usable approaches: collect more (--episodes)")
    t1 = time.perf_counter()
    params = fit(x[train], data["time"][train], tuple(a.hidden), a.epochs, seed=a.seed)
    t_fit = time.perf_counter() - t1
    status = data["status"]
    meta = dict(features=list(FEATURES), hidden=list(a.hidden), epochs=a.epochs, seed=a.seed, timeout=a.timeout,
                group=a.group, approaches=int(len(status)), held=int((status == HELD).sum()),
                timeouts=int((status == TIMEOUT).sum()), outs=int((status == OUT).sum()),
                train=int(len(train)), test=int(len(test)), sampling=dataclasses.asdict(Sampling()),
                behaviour="approach_and_catch(behind=0.5), aim (half_length + 0.3, +-0.3)")
    save(a.out, params, goal, meta)
    learned = LearnedTimeToBall(a.out)
    analytic = AnalyticTimeToBall(RobotSpec())
    report: dict[str, Any] = dict(meta)
    report["collect_s"], report["fit_s"] = round(t_collect, 1), round(t_fit, 1)
    if len(test):
        report["heldout"] = evaluate({"learned": learned, "analytic": analytic}, data, test)
        report["heldout"]["true_mean_s"] = float(data["time"][test].mean())
    if a.timing_repeats > 0:
        report["predict_s_64x5x5"] = {"learned": time_predict(learned, repeats=a.timing_repeats),
                                      "analytic": time_predict(analytic, repeats=a.timing_repeats)}
    a.out.with_suffix(".json").write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps(report, indent=2))
    return report


if __name__ == "__main__":
    main()
