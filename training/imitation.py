"""Behaviour cloning of CAMBADA's role choices: a plain-role policy that starts as CAMBADA.

A policy over the eight plain roles (no "auto") begins, under SB3, near-uniform: it must
rediscover the striker choice, the keeper and every set play before it can learn anything
about coordination. `imitate` gives it CAMBADA's coordination as a starting point instead:

1. **Collect.** The training env, but with ``role_auto`` and ``role_period = 1``: the
   learner's robots all play "auto" (CAMBADA's own choice, every control cycle) against the
   training opponent, under the training env's sensing and radio. After each cycle the
   layer's `RoleLayer.roles_now` says which role CAMBADA chose for each robot from the
   observation before the cycle: one sample (observation, role mask, CAMBADA's role, reward)
   per robot and cycle, every ``stride``-th cycle kept. A sample whose role the mask rules
   out (the mask is advisory) is dropped and counted.
2. **Fit.** The policy network (actor) by cross-entropy on CAMBADA's roles under the action
   masks, and the value network on the discounted return that followed each sample (per
   control cycle ``gamma ** (1 / role_period)``, so the horizon matches the training's per
   decision ``gamma``; returns are cut at each episode end).

3. **Anchor** (optional, `Anchor`): during PPO, a few cross-entropy minibatches on the same
   samples after every update keep the policy near CAMBADA where PPO's advantages are noise.

The observation does not depend on the action layer's options, so the cloned policy plays
in the training env (role period 5, plain roles) as it was fitted. It is not CAMBADA: it
holds a role for ``role_period`` cycles where CAMBADA re-decides every cycle, and it sees
the observation vector, not CAMBADA's world model. `imitate` returns the fitted accuracy
on held-out samples (docs/training.md, "Starting from CAMBADA").
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np


def collect(options: dict[str, Any], num_fields: int, samples: int, stride: int, seed: int, gamma_cycle: float,
            nthread: int = 0, progress: Any = None) -> dict[str, np.ndarray]:
    """``samples`` (about) CAMBADA role decisions in the env of ``options`` (see module doc).

    Returns arrays ``obs`` (N, D) float32, ``mask`` (N, 8) bool, ``role`` (N,) int64,
    ``ret`` (N,) float32 (the discounted return from the sample on, per cycle discount
    ``gamma_cycle``), and ``dropped`` (int: samples whose role the mask ruled out)."""
    from agents.cambada.role_layer import AUTO, ROLES
    from training.vec_env import SoccerSB3VecEnv

    opts = dict(options) | {"role_auto": True, "role_period": 1}
    venv = SoccerSB3VecEnv(num_fields=num_fields, nthread=nthread, **opts)
    layer = venv.venv.action_layers[venv.venv.controlled_teams[0]]
    A = venv.num_envs // num_fields
    venv.seed(seed)
    obs = venv.reset()
    K = len(ROLES)
    cycles = int(np.ceil(samples * stride / venv.num_envs))
    rows_obs, rows_mask, rows_role, rows_rew, rows_done, keep_t = [], [], [], [], [], []
    act = np.full(venv.num_envs, AUTO, dtype=np.int64)
    for t in range(cycles):
        mask = venv.action_masks()[:, :K]
        o = obs
        obs, rew, done, _ = venv.step(act)
        roles = layer.roles_now()
        if roles is None or tuple(roles.names[:K]) != tuple(ROLES):
            raise RuntimeError("the role layer did not report CAMBADA's roles")
        rows_rew.append(rew.astype(np.float32))
        rows_done.append(done.copy())
        if t % stride == 0:
            rows_obs.append(np.asarray(o, np.float32))
            rows_mask.append(mask)
            rows_role.append(np.asarray(roles.role, np.int64)[:, :A].reshape(-1))
            keep_t.append(t)
        if progress is not None:
            progress(t + 1, cycles)
    venv.close()
    # Discounted returns per slot, backwards, cut at episode ends.
    rew, done = np.stack(rows_rew), np.stack(rows_done)
    ret = np.zeros_like(rew)
    acc = np.zeros(rew.shape[1], np.float32)
    for t in range(len(rew) - 1, -1, -1):
        acc = rew[t] + gamma_cycle * acc * (~done[t])
        ret[t] = acc
    obs_a, mask_a, role_a = np.concatenate(rows_obs), np.concatenate(rows_mask), np.concatenate(rows_role)
    ret_a = ret[keep_t].reshape(-1)
    ok = mask_a[np.arange(len(role_a)), role_a]
    return {"obs": obs_a[ok], "mask": mask_a[ok], "role": role_a[ok], "ret": ret_a[ok],
            "dropped": int((~ok).sum())}


def fit(model: Any, data: dict[str, np.ndarray], epochs: int, batch_size: int = 2048, lr: float = 1e-3,
        holdout: float = 0.1, seed: int = 0) -> dict[str, float]:
    """Fit ``model.policy`` (a MaskablePPO policy over the plain roles) to ``data``: actor by
    masked cross-entropy, critic by squared error on ``ret``. Returns the held-out accuracy
    (argmax of the masked policy equals CAMBADA's role), the held-out cross-entropy, and the
    value error's standard deviation relative to the returns' (nan if the returns are constant)."""
    import torch

    policy = model.policy
    rng = np.random.default_rng(seed)
    n = len(data["role"])
    perm = rng.permutation(n)
    n_val = max(1, int(holdout * n))
    val, tr = perm[:n_val], perm[n_val:]
    obs = torch.as_tensor(data["obs"])
    mask = torch.as_tensor(data["mask"])
    role = torch.as_tensor(data["role"])
    ret = torch.as_tensor(data["ret"])
    opt = torch.optim.Adam(policy.parameters(), lr=lr)
    policy.set_training_mode(True)
    for _ in range(epochs):
        rng.shuffle(tr)
        for i in range(0, len(tr), batch_size):
            b = torch.as_tensor(tr[i:i + batch_size])
            values, logp, _ = policy.evaluate_actions(obs[b], role[b], action_masks=mask[b])
            loss = -logp.mean() + 0.5 * ((values.flatten() - ret[b]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(policy.parameters(), 0.5)
            opt.step()
    policy.set_training_mode(False)
    with torch.no_grad():
        b = torch.as_tensor(val)
        values, logp, _ = policy.evaluate_actions(obs[b], role[b], action_masks=mask[b])
        dist = policy.get_distribution(obs[b], action_masks=data["mask"][val])
        pred = dist.distribution.probs.argmax(-1)
        acc = float((pred == role[b]).float().mean())
        spread = float(ret[b].std())
        rel = float((values.flatten() - ret[b]).std()) / spread if spread > 1e-6 else float("nan")
    return {"accuracy": acc, "cross_entropy": float(-logp.mean()), "value_error_rel": rel,
            "train_samples": int(len(tr)), "holdout_samples": int(n_val)}


def imitate(model: Any, options: dict[str, Any], num_fields: int, samples: int, epochs: int, seed: int,
            gamma: float, role_period: int, stride: int = 5, nthread: int = 0, progress: Any = None) -> dict[str, Any]:
    """Collect ``samples`` CAMBADA role decisions and fit ``model`` to them (module doc).
    Returns (the figures of `fit` plus the sample counts and the seconds each part took,
    the samples of `collect`)."""
    t0 = time.perf_counter()
    data = collect(options, num_fields, samples, stride, seed, gamma ** (1.0 / role_period), nthread, progress)
    t1 = time.perf_counter()
    fig = fit(model, data, epochs, seed=seed)
    counts = np.bincount(data["role"], minlength=data["mask"].shape[1])
    return fig | {"samples": int(len(data["role"])), "dropped": data["dropped"],
                  "role_share": (counts / max(counts.sum(), 1)).round(4).tolist(),
                  "collect_s": round(t1 - t0, 1), "fit_s": round(time.perf_counter() - t1, 1)}, data


class Anchor:
    """Keeps a policy near the cloned CAMBADA during PPO: after every PPO update, ``steps``
    minibatches (``batch_size`` samples of ``data``) of masked cross-entropy on CAMBADA's
    roles, actor only, with an Adam of its own at step ``lr``. Where PPO's advantage for
    another role is consistent the policy still moves; elsewhere it is pulled back, so the
    start is not lost to the noise of the first updates (docs/training.md)."""

    def __init__(self, model: Any, data: dict[str, np.ndarray], steps: int, batch_size: int = 2048,
                 lr: float = 1e-4, seed: int = 0) -> None:
        import torch

        self.model, self.steps, self.batch_size = model, steps, batch_size
        self.obs = torch.as_tensor(data["obs"])
        self.mask = data["mask"]
        self.role = torch.as_tensor(data["role"])
        self.rng = np.random.default_rng(seed)
        policy = model.policy
        params = list(policy.mlp_extractor.policy_net.parameters()) + list(policy.action_net.parameters())
        self.params = params
        self.opt = torch.optim.Adam(params, lr=lr)
        self.last_loss = float("nan")

    def __call__(self) -> float:
        """One anchoring pass; returns its mean cross-entropy."""
        import torch

        policy = self.model.policy
        policy.set_training_mode(True)
        losses = []
        for _ in range(self.steps):
            idx = self.rng.integers(len(self.role), size=self.batch_size)
            dist = policy.get_distribution(self.obs[idx], action_masks=self.mask[idx])
            loss = -dist.log_prob(self.role[idx]).mean()
            self.opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(self.params, 0.5)
            self.opt.step()
            losses.append(float(loss))
        policy.set_training_mode(False)
        self.last_loss = float(np.mean(losses)) if losses else float("nan")
        return self.last_loss


__all__ = ["collect", "fit", "imitate", "Anchor", "save_samples", "load_samples"]


def save_samples(path: Any, data: dict[str, np.ndarray]) -> None:
    """The cloning samples to ``path`` (.npz), so a resumed run anchors on the same ones."""
    np.savez(path, **{k: v for k, v in data.items() if k != "dropped"}, dropped=np.int64(data["dropped"]))


def load_samples(path: Any) -> dict[str, np.ndarray]:
    """The samples `save_samples` wrote."""
    with np.load(path) as z:
        return {k: (int(z[k]) if k == "dropped" else z[k]) for k in z.files}
