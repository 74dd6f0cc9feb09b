"""The replay buffer: a preallocated numpy ring, oldest out first (Sec. 2.3), n-step returns, and the feeder
that moves env steps into the buffer in chunks (Sec. 2.3: "data ... fed to the neural nets in chunks").

Every transition carries, beside the action taken, an ``advice``: the action the cloning term of
TD3+BC regresses. It is the action itself unless a demonstrator labels the state (its own,
noise-free action there: the demonstrations of the exploration phase, or every state the agent
visits with ``demonstrator_labels``, as in DAgger).
"""

from __future__ import annotations

from collections import deque
from typing import Any, NamedTuple

import numpy as np
import torch


class Batch(NamedTuple):
    """A sampled minibatch; ``discount`` is gamma^k, or 0 where the episode terminated."""

    obs: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor
    next_obs: torch.Tensor
    discount: torch.Tensor
    advice: torch.Tensor  # what the cloning term regresses (the action, or a demonstrator's at obs)


class Transition(NamedTuple):
    obs: np.ndarray
    action: np.ndarray
    reward: float
    next_obs: np.ndarray
    discount: float
    advice: np.ndarray | None = None  # None: the action itself


class Step(NamedTuple):
    """One env step as the trainer sees it, before n-step returns and chunking."""

    obs: np.ndarray
    action: np.ndarray
    reward: float
    next_obs: np.ndarray
    terminated: bool
    truncated: bool
    advice: np.ndarray


class ReplayBuffer:
    """Fixed-capacity ring of transitions; when full, each new one overwrites the oldest."""

    _COLUMNS = Batch._fields  # obs, action, reward, next_obs, discount, advice

    @staticmethod
    def bytes_per_transition(obs_dim: int, act_dim: int) -> int:
        """The memory one slot takes (float32 columns): for a size check before allocating."""
        return 4 * (2 * obs_dim + 2 * act_dim + 2)

    def __init__(self, capacity: int, obs_dim: int, act_dim: int) -> None:
        if capacity < 1:
            raise ValueError(f"buffer capacity must be positive, got {capacity}")
        self.capacity = capacity
        self.obs = np.zeros((capacity, obs_dim), dtype=np.float32)
        self.action = np.zeros((capacity, act_dim), dtype=np.float32)
        self.reward = np.zeros((capacity, 1), dtype=np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), dtype=np.float32)
        self.discount = np.zeros((capacity, 1), dtype=np.float32)
        self.advice = np.zeros((capacity, act_dim), dtype=np.float32)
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
            for name, value in zip(self._COLUMNS, row, strict=True):
                getattr(self, name)[i] = value
        (self.position, self.size), self._undo = self._mark, {}

    def add_many(self, transitions: list[Transition]) -> None:
        """Append a chunk (the paper's "data fed in chunks"), wrapping around."""
        for t in transitions:
            i = self.position
            if self._mark is not None and i < self.size and i not in self._undo:
                self._undo[i] = tuple(getattr(self, name)[i].copy() for name in self._COLUMNS)
            self.obs[i], self.action[i], self.reward[i, 0] = t.obs, t.action, t.reward
            self.next_obs[i], self.discount[i, 0] = t.next_obs, t.discount
            self.advice[i] = t.action if t.advice is None else t.advice
            self.position = (i + 1) % self.capacity
            self.size = min(self.size + 1, self.capacity)

    def sample(self, batch_size: int, rng: np.random.Generator) -> Batch:
        """A uniform minibatch from the filled slots only."""
        if self.size == 0:
            raise ValueError("cannot sample from an empty replay buffer")
        idx = rng.integers(0, self.size, size=batch_size)
        return Batch(*(torch.from_numpy(getattr(self, name)[idx]) for name in self._COLUMNS))

    def state_dict(self) -> dict[str, np.ndarray | int]:
        n = self.size
        return {**{name: getattr(self, name)[:n] for name in self._COLUMNS}, "position": self.position, "size": n}

    def load_state_dict(self, state: dict) -> None:
        n = int(state["size"])
        if n > self.capacity:
            raise ValueError(f"saved buffer holds {n} transitions, more than the capacity {self.capacity}")
        for key in self._COLUMNS:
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
        self._window: deque[tuple[np.ndarray, np.ndarray, float, np.ndarray]] = deque()

    def state_dict(self) -> list[tuple[np.ndarray, np.ndarray, float, np.ndarray]]:
        """The open window (obs, action, reward, advice of the steps waiting for their n-step return)."""
        return [(o.copy(), a.copy(), float(r), v.copy()) for o, a, r, v in self._window]

    def load_state_dict(self, window: list[tuple[np.ndarray, np.ndarray, float, np.ndarray]]) -> None:
        self._window = deque((np.asarray(o), np.asarray(a), float(r), np.asarray(v)) for o, a, r, v in window)

    def push(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray,
             terminated: bool, truncated: bool, advice: np.ndarray | None = None) -> list[Transition]:
        self._window.append((obs, action, reward, action if advice is None else advice))
        out = []
        if len(self._window) == self.n or terminated or truncated:
            while self._window and (len(self._window) == self.n or terminated or truncated):
                out.append(self._emit(next_obs, terminated))
        return out

    def _emit(self, next_obs: np.ndarray, terminated: bool) -> Transition:
        obs, action, _, advice = self._window[0]
        ret = sum(self.gamma**i * r for i, (_, _, r, _) in enumerate(self._window))
        discount = 0.0 if terminated else self.gamma ** len(self._window)
        self._window.popleft()
        return Transition(obs, action, ret, next_obs, discount, advice)


class Feeder:
    """Env steps into the buffer: n-step returns, then whole chunks, and the updates each chunk earns.

    A chunk of ``chunk_size`` transitions lands in the buffer at once (Sec. 2.3: "data ... fed
    to the neural nets in chunks"); :meth:`earn` turns the transitions of a chunk into
    ``updates_per_step`` updates each, carrying the fraction to the next chunk. Between chunks
    the feeder holds the open n-step window, the partly filled chunk and that fraction: its
    :meth:`state_dict`, part of a checkpoint, so that a resumed run feeds the same bits.
    """

    def __init__(self, buffer: ReplayBuffer, nstep: NStep, chunk_size: int, updates_per_step: float) -> None:
        self.buffer, self.nstep = buffer, nstep
        self.chunk_size, self.updates_per_step = chunk_size, updates_per_step
        self._chunk: list[Transition] = []
        self._debt = 0.0

    def push(self, step: Step) -> list[Transition]:
        """Add one step; the chunk it completed (already in the buffer), or [] when none did."""
        self._chunk.extend(self.nstep.push(*step))
        if len(self._chunk) < self.chunk_size:
            return []
        chunk, self._chunk = self._chunk, []
        self.buffer.add_many(chunk)
        return chunk

    def earn(self, transitions: int) -> int:
        """The whole number of updates that ``transitions`` new transitions pay for now."""
        self._debt += transitions * self.updates_per_step
        n = int(self._debt)
        self._debt -= n
        return n

    def state_dict(self) -> dict[str, Any]:
        """numpy arrays (stacked with their own dtypes) and the fraction owed; copies, not views."""
        window = self.nstep.state_dict()
        return {"chunk": {name: stack_rows([getattr(t, name) for t in self._chunk]) for name in Transition._fields},
                "window": {name: stack_rows([w[i] for w in window])
                           for i, name in enumerate(("obs", "action", "reward", "advice"))},
                "debt": float(self._debt)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        c, w = state["chunk"], state["window"]
        self._chunk = [Transition(c["obs"][i], c["action"][i], float(c["reward"][i]), c["next_obs"][i],
                                  float(c["discount"][i]), c["advice"][i]) for i in range(len(c["obs"]))]
        self.nstep.load_state_dict([(w["obs"][i], w["action"][i], float(w["reward"][i]), w["advice"][i])
                                    for i in range(len(w["obs"]))])
        self._debt = float(state["debt"])


def stack_rows(values: list[Any]) -> np.ndarray:
    """Rows stacked with their own dtype (so a resumed run feeds the same bits), or an empty array."""
    return np.array(values) if values else np.zeros(0)
