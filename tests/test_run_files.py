"""The files of a training run: atomic checkpoints, a resumable last.pt, progress.csv's columns."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import torch

from glider_rl.rl.ddpg import CheckpointError
from glider_rl.training.run_files import PROGRESS_COLUMNS, RunFiles


def test_last_pt_round_trips_and_leaves_no_temp_file(tmp_path: Path) -> None:
    files = RunFiles(tmp_path)
    state = {"agent": {"w": torch.arange(3.0)}, "rows": [], "calibration": {"terms": []}}
    files.save(files.last, state)
    assert files.has_checkpoint() and sorted(p.name for p in tmp_path.iterdir()) == ["last.pt"]
    assert torch.equal(files.load_last()["agent"]["w"], torch.arange(3.0))


@pytest.mark.parametrize("missing", ["rows", "calibration"])
def test_a_last_pt_from_an_older_trainer_is_refused(tmp_path: Path, missing: str) -> None:
    files = RunFiles(tmp_path)
    state = {"agent": {}, "rows": [], "calibration": {}}
    del state[missing]
    files.save(files.last, state)
    with pytest.raises(CheckpointError, match=r"last\.pt is from an older glider-train; it cannot be resumed"):
        files.load_last()


def test_progress_has_its_columns_in_order_whatever_the_rows_hold(tmp_path: Path) -> None:
    files = RunFiles(tmp_path)
    files.write_progress([{"episode": 1, "kind": "train", "range_km": 12.5}])
    progress = pd.read_csv(files.progress)
    assert tuple(progress.columns) == PROGRESS_COLUMNS
    assert progress.range_km.tolist() == [12.5] and progress.wall_s.isna().all()
