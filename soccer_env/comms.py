"""A team radio between the robots of one team, batched over fields.

Every ``period`` seconds each robot broadcasts a message (a float vector of length K).
Each packet to each teammate arrives with probability ``quality`` after ``latency``
seconds, independently per link, from a seeded generator. A robot never receives its own
packets. Receivers keep the last message that arrived from each sender and its send time.
``quality`` and ``latency`` may be scalars or (B,) arrays, one value per field; `set_links`
changes them for some fields (a new episode drawing new values).

    radio = TeamRadio(num_fields=B, robots=n, size=K, period=0.1, quality=1.0, latency=0.0, seed=0)
    radio.send(now, messages)          # (B, n, K); sent only when the period has elapsed
    inbox, age = radio.receive(now)    # (B, n_recv, n_send, K), (B, n_recv, n_send) s (inf: never)

``quality=1, latency=0`` is lossless and immediate (CAMBADA's shared database as the
baseline assumes it). ``counts`` tallies packets per field: ``sent`` (one per sender,
receiver and send) and ``arrived``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

_EPS = 1e-9
_all, _any = np.logical_and.reduce, np.logical_or.reduce
"""``ready.all()`` / ``ready.any()`` of a (B,) bool array, without the methods' Python wrappers."""


class TeamRadio:
    """Per-link lossy, delayed broadcast radio (see module doc). Times in seconds."""

    def __init__(self, num_fields: int, robots: int, size: int, period: float = 0.1, quality: Any = 1.0,
                 latency: Any = 0.0, seed: int | np.random.SeedSequence | None = None) -> None:
        if period < 0:
            raise ValueError(f"period must be >= 0 s, got {period}")
        self.B, self.n, self.size = num_fields, robots, size
        self.period = period
        self.quality = np.zeros(num_fields)
        self.latency = np.zeros(num_fields)
        self.set_links(np.arange(num_fields), quality, latency)
        self._rng = np.random.default_rng(seed)
        self._others = ~np.eye(robots, dtype=bool)
        self._all_links = np.broadcast_to(self._others, (num_fields, robots, robots)).copy()
        self.counts = {"sent": np.zeros(num_fields, np.int64), "arrived": np.zeros(num_fields, np.int64)}
        self.reset()

    def set_links(self, fields: np.ndarray, quality: Any, latency: Any) -> None:
        """Packet arrival probability and delay (s) of ``fields`` (scalars or per-field arrays)."""
        q, lat = np.asarray(quality, dtype=float), np.asarray(latency, dtype=float)
        if not np.all((q >= 0.0) & (q <= 1.0)):
            raise ValueError(f"quality must be in [0, 1], got {quality}")
        if not np.all(lat >= 0.0):
            raise ValueError(f"latency must be >= 0 s, got {latency}")
        self.quality[fields] = q
        self.latency[fields] = lat
        self._lossy = bool((self.quality < 1.0).any())
        self._late = bool((self.latency > 0.0).any())

    def reset(self, fields: np.ndarray | None = None) -> None:
        """Forget everything (all fields, or the given ones)."""
        if fields is None:
            self.inbox = np.zeros((self.B, self.n, self.n, self.size))
            self.sent_at = np.full((self.B, self.n, self.n), -np.inf)
            self._next_send = -np.inf
            self._pending: list[tuple[np.ndarray, float, np.ndarray, np.ndarray]] = []
        else:
            self.inbox[fields] = 0.0
            self.sent_at[fields] = -np.inf
            for _, _, _, arrive in self._pending:
                arrive[fields] = False

    def due(self, now: float) -> bool:
        """A `send` at ``now`` would broadcast (a period has elapsed since the last send)."""
        return now + _EPS >= self._next_send

    def send(self, now: float, messages: np.ndarray) -> bool:
        """Broadcast ``messages`` (B, n, K) if a period has elapsed since the last send."""
        if now + _EPS < self._next_send:
            return False
        # The schedule advances by whole periods, so a 0.1 s period sends at 10 Hz on average
        # even when calls come every 40 ms (a send at 0.12 s is followed by one at 0.2 s).
        nxt = self._next_send + self.period
        self._next_send = nxt if np.isfinite(nxt) and nxt > now + _EPS else now + self.period
        arrive = self._all_links.copy()  # [sender, receiver]
        links = self.n * (self.n - 1)
        self.counts["sent"] += links
        if self._lossy:
            arrive &= self._rng.random((self.B, self.n, self.n)) < self.quality[:, None, None]
            self.counts["arrived"] += arrive.sum((1, 2))
        else:
            self.counts["arrived"] += links
        self._pending.append((now + self.latency, now, np.array(messages, dtype=float), arrive))
        return True

    def receive(self, now: float) -> tuple[np.ndarray, np.ndarray]:
        """Deliver due packets; return ``inbox`` (B, recv, send, K) and ``age`` (B, recv, send)."""
        keep = []
        for item in self._pending:
            due, sent, msg, arrive = item
            ready = due <= now + _EPS                                   # (B,)
            if _all(ready):
                got = arrive.transpose(0, 2, 1)                         # [receiver, sender]
            elif _any(ready):
                got = arrive.transpose(0, 2, 1) & ready[:, None, None]
                arrive[ready] = False
                keep.append(item)
            else:
                keep.append(item)
                continue
            newer = got & (sent >= self.sent_at)
            self.inbox = np.where(newer[..., None], msg[:, None, :, :], self.inbox)
            self.sent_at = np.where(newer, sent, self.sent_at)
        self._pending = keep
        return self.inbox, now - self.sent_at


__all__ = ["TeamRadio"]
