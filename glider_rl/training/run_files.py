"""The files of a ``glider-train`` run, in its directory.

- ``last.pt``: the whole run (agent, optimisers, RNGs, counters, rows, buffer, feeder, calibration),
  at episode boundaries (every ``checkpoint_interval``), at the end and on Ctrl-C;
- ``best.pt``: the actor of the best evaluation (what a Policy needs), when an evaluation beats it;
- ``progress.csv``: a row per training episode and per evaluation (``PROGRESS_COLUMNS``), after each ``last.pt``;
- ``config.json``: the TrainConfig, the features, the calibrated weights, seed, versions, git revision;
- ``learning_curve.png``: Fig. 8's analogue from ``progress.csv``, at the end or on Ctrl-C.

Every file is written atomically (``records.atomic_write``): a reader or a crash sees the old file
or the new one, never half of one, so ``last.pt`` is always one consistent unit.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import pandas as pd
import torch

from glider_rl.common.records import atomic_write, write_json, write_text
from glider_rl.rl.ddpg import CheckpointError, load_checkpoint
from glider_rl.viz.plots import plot_learning_curve

# successes: of the episode (0 or 1) or of the evaluation's episodes; best: the evaluation that wrote best.pt
PROGRESS_COLUMNS = ("kind", "episode", "env_steps", "return", "range_km", "crosstrack_km", "flight_time_s",
                    "termination", "successes", "best", "wall_s", "miss_m")  # miss_m: the target task's, else empty


class RunFiles:
    """Reads and writes the files of one training run in ``out``."""

    def __init__(self, out: str | Path) -> None:
        self.out = Path(out)
        self.last, self.best = self.out / "last.pt", self.out / "best.pt"
        self.progress, self.config = self.out / "progress.csv", self.out / "config.json"
        self.curve = self.out / "learning_curve.png"

    def has_checkpoint(self) -> bool:
        return self.last.is_file()

    def save(self, path: Path, state: dict[str, Any]) -> None:
        """A checkpoint (``last`` or ``best``), atomically.

        Serialised in memory first: torch's zip writer turns a full disk into ``unexpected pos``,
        where a plain write raises the ``OSError`` (``ENOSPC``) that names it.
        """
        buffer = io.BytesIO()
        torch.save(state, buffer)
        atomic_write(path, lambda f: f.write(buffer.getbuffer()))

    def load_last(self) -> dict[str, Any]:
        """``last.pt``, or CheckpointError if it is missing, damaged or from a glider-train that cannot resume it."""
        state = load_checkpoint(self.last)
        if "rows" not in state or "calibration" not in state:
            raise CheckpointError(f"{self.last} is from an older glider-train; it cannot be resumed")
        return state

    def write_progress(self, rows: list[dict[str, Any]]) -> None:
        write_text(self.progress, pd.DataFrame(rows, columns=PROGRESS_COLUMNS).to_csv(index=False))

    def write_config(self, record: dict[str, Any]) -> None:
        write_json(self.config, record)

    def plot_learning_curve(self) -> None:
        plot_learning_curve(self.progress, self.curve)
