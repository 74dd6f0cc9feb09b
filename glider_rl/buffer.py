"""The replay buffer: a preallocated numpy ring, oldest out first (Sec. 2.3), and n-step returns."""

from __future__ import annotations

from collections import deque
from typing import NamedTuple

import numpy as np
import torch


class Batch(NamedTuple):
    """A sampled minibatch; ``discount`` is gamma^k, or 0 where the episode terminated."""

    obs: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor
    next_obs: torch.Tensor
    discount: torch.Tensor


class Transition(NamedTuple):
    obs: np.ndarray
    action: np.ndarray
    reward: float
    next_obs: np.ndarray
    discount: float


class ReplayBuffer:
    """Fixed-capacity ring of transitions; when full, each new one overwrites the oldest."""

    def __init__(self, capacity: int, obs_dim: int, act_dim: int) -> None:
        if capacity < 1:
            raise ValueError(f"buffer capacity must be positive, got {capacity}")
        self.capacity = capacity
        self.obs = np.zeros((capacity, obs_dim), dtype=np.float32)
        self.action = np.zeros((capacity, act_dim), dtype=np.float32)
        self.reward = np.zeros((capacity, 1), dtype=np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), dtype=np.float32)
        self.discount = np.zeros((capacity, 1), dtype=np.float32)
        self.position = 0  # next slot to write
        self.size = 0
        self._mark: tuple[int, int] | None = None
        self._undo: dict[int, tuple] = {}  # slot -> its row before it was overwritten since mark()

    def mark(self) -> None:
        """Remember this point: :meth:`rollback` returns the buffer to it exactly (overwritten rows included)."""
        self._mark, self._undo = (self.position, self.size), {}

    def rollback(self) -> None:
        """Undo every add since :meth:`mark` (an interrupted episode's transitions)."""
        if self._mark is None:
            return
        for i, row in self._undo.items():
            self.obs[i], self.action[i], self.reward[i], self.next_obs[i], self.discount[i] = row
        (self.position, self.size), self._undo = self._mark, {}

    def add_many(self, transitions: list[Transition]) -> None:
        """Append a chunk (the paper's "data fed in chunks"), wrapping around."""
        for t in transitions:
            i = self.position
            if self._mark is not None and i < self.size and i not in self._undo:
                self._undo[i] = (self.obs[i].copy(), self.action[i].copy(), self.reward[i].copy(),
                                 self.next_obs[i].copy(), self.discount[i].copy())
            self.obs[i], self.action[i], self.reward[i, 0] = t.obs, t.action, t.reward
            self.next_obs[i], self.discount[i, 0] = t.next_obs, t.discount
            self.position = (i + 1) % self.capacity
            self.size = min(self.size + 1, self.capacity)

    def sample(self, batch_size: int, rng: np.random.Generator) -> Batch:
        """A uniform minibatch from the filled slots only."""
        if self.size == 0:
            raise ValueError("cannot sample from an empty replay buffer")
        idx = rng.integers(0, self.size, size=batch_size)
        return Batch(*(torch.from_numpy(a[idx]) for a in (self.obs, self.action, self.reward, self.next_obs,
                                                          self.discount)))

    def state_dict(self) -> dict[str, np.ndarray | int]:
        n = self.size
        return {"obs": self.obs[:n], "action": self.action[:n], "reward": self.reward[:n],
                "next_obs": self.next_obs[:n], "discount": self.discount[:n],
                "position": self.position, "size": n}

    def load_state_dict(self, state: dict) -> None:
        n = int(state["size"])
        if n > self.capacity:
            raise ValueError(f"saved buffer holds {n} transitions, more than the capacity {self.capacity}")
        for key in ("obs", "action", "reward", "next_obs", "discount"):
            getattr(self, key)[:n] = state[key]
        self.size, self.position = n, int(state["position"]) % self.capacity


class NStep:
    """Turns one-step transitions into n-step ones: R = sum gamma^i r_i, bootstrapped from s_{t+n}.

    With ``n = 1`` each transition passes straight through with discount ``gamma`` (0 when
    terminated). A truncated episode is bootstrapped; a terminated one is not.
    """

    def __init__(self, n: int, gamma: float) -> None:
        if n < 1:
            raise ValueError(f"n-step must be >= 1, got {n}")
        self.n, self.gamma = n, gamma
        self._window: deque[tuple[np.ndarray, np.ndarray, float]] = deque()

    def state_dict(self) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """The open window (transitions waiting for their n-step return)."""
        return [(o.copy(), a.copy(), float(r)) for o, a, r in self._window]

    def load_state_dict(self, window: list[tuple[np.ndarray, np.ndarray, float]]) -> None:
        self._window = deque((np.asarray(o), np.asarray(a), float(r)) for o, a, r in window)

    def push(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray,
             terminated: bool, truncated: bool) -> list[Transition]:
        self._window.append((obs, action, reward))
        out = []
        if len(self._window) == self.n or terminated or truncated:
            while self._window and (len(self._window) == self.n or terminated or truncated):
                out.append(self._emit(next_obs, terminated))
        return out

    def _emit(self, next_obs: np.ndarray, terminated: bool) -> Transition:
        obs, action, _ = self._window[0]
        ret = sum(self.gamma**i * r for i, (_, _, r) in enumerate(self._window))
        discount = 0.0 if terminated else self.gamma ** len(self._window)
        self._window.popleft()
        return Transition(obs, action, ret, next_obs, discount)
