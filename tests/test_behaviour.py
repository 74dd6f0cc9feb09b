"""Behaviour pinned across refactors: the LQR gains and a tiny training run are the ones recorded in tests/golden/.

Recorded on the development machine before issue 23's re-layout (and unchanged by it, bit for bit there).
Another CPU rounds differently, so numbers are compared to a relative tolerance far below any change of
behaviour (a changed design or training step moves them by whole percents) and far above rounding.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from glider_rl.controllers.lqr import design, variant_config
from glider_rl.controllers.variants import LQR_VARIANTS
from glider_rl.training.config import TrainConfig
from glider_rl.training.trainer import Trainer

GOLDEN = Path(__file__).resolve().parent / "golden"
GAIN_RTOL = 1e-6  # trim, linearisation and the Riccati solution: well-conditioned, a CPU's rounding is ~1e-12
RETURN_RTOL = 1e-4  # a few torch updates, then short glides: rounding grows, but stays far below 1e-4


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_the_lqr_gains_are_the_recorded_ones(launch: str) -> None:
    recorded = json.loads((GOLDEN / "lqr_gains.json").read_text())[launch]
    assert sorted(recorded) == sorted(LQR_VARIANTS)
    for name in LQR_VARIANTS:
        gains = [point.K for point in design(launch, variant_config(name))]
        assert len(gains) == len(recorded[name]), name
        for i, (now, then) in enumerate(zip(gains, recorded[name], strict=True)):
            np.testing.assert_allclose(now, np.array(then), rtol=GAIN_RTOL, atol=1e-12, err_msg=f"{name} point {i}")


def test_a_tiny_training_run_writes_the_recorded_progress(tmp_path: Path) -> None:
    """Six episodes of the paper's reward: exploration, calibration, learning and three evaluations."""
    config = TrainConfig.from_dict(json.loads((GOLDEN / "tiny_train_config.json").read_text()))
    Trainer(config, tmp_path).run(progress=False)
    now = pd.read_csv(tmp_path / "progress.csv").drop(columns="wall_s")
    then = pd.read_csv(GOLDEN / "tiny_progress.csv")
    assert now.miss_m.isna().all()  # the target task's column, empty in a glide run (and not in the golden file)
    now = now[then.columns]
    exact = ["kind", "episode", "env_steps", "termination", "successes", "best"]
    pd.testing.assert_frame_equal(now[exact], then[exact])
    pd.testing.assert_frame_equal(now.drop(columns=exact), then.drop(columns=exact), check_exact=False,
                                  rtol=RETURN_RTOL, atol=1e-9)
    evals = now[now.kind == "eval"]["return"].to_numpy()
    assert len(evals) == 3 and evals[-1] != pytest.approx(evals[0], rel=1e-2)  # the agent learned in between
