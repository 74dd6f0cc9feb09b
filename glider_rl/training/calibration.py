"""The exploration phase's data, held back until it has calibrated the paper's reward weights (Sec. 2.4).

The paper's weights are "formulated from initial data collected in Replay Buffer": every step of
the exploration phase is held here with its unweighted reward terms. When the phase ends,
:meth:`Calibration.finish` sets the eq. (7) weights from them
(:func:`~glider_rl.envs.reward.calibrate_paper_weights`), recomputes the held steps' rewards with
those weights, and releases the steps to the buffer. With any other reward there is nothing to
calibrate and the steps are released as they are.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from glider_rl.envs.reward import PAPER_PENALTY_TERMS, PaperReward, Reward, calibrate_paper_weights
from glider_rl.rl.buffer import Step, stack_rows


class Calibration:
    """Exploration steps and their reward terms, from the first step until :meth:`finish`.

    ``share`` is each eq. (7) term's share of the mean reward after calibration. The held data is
    part of a checkpoint (:meth:`state_dict`, numpy arrays), so a run interrupted during exploration
    resumes to the same weights.
    """

    def __init__(self, share: float) -> None:
        self.share = share
        self._steps: list[Step] = []
        self._terms: list[dict[str, float]] = []

    def __len__(self) -> int:
        return len(self._steps)

    def hold(self, step: Step, reward_terms: dict[str, float]) -> None:
        self._steps.append(step)
        self._terms.append(reward_terms)

    def finish(self, reward_fn: Reward) -> tuple[list[float], list[Step]]:
        """The calibrated weights ([] for a reward without them) and the held steps with their final rewards;
        nothing is held afterwards."""
        steps, terms = self._steps, self._terms
        self._steps, self._terms = [], []
        if not isinstance(reward_fn, PaperReward) or not steps:
            return [], steps
        raw = np.array([[t[k] for k in PAPER_PENALTY_TERMS] for t in terms]) / np.asarray(reward_fn.config.weights)
        r = np.array([t["r"] for t in terms])
        weights = np.asarray(calibrate_paper_weights(raw, r, self.share, reward_fn.config).weights)
        rewarded = [step._replace(reward=float(r[i] - raw[i] @ weights)) for i, step in enumerate(steps)]
        return [float(w) for w in weights], rewarded

    def state_dict(self) -> dict[str, Any]:
        """The held steps as stacked arrays (their own dtypes, so a resumed run feeds the same bits) and the
        terms as floats; copies, not views."""
        return {"steps": {name: stack_rows([getattr(s, name) for s in self._steps]) for name in Step._fields},
                "terms": [{k: float(v) for k, v in t.items()} for t in self._terms]}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        s, terms = state["steps"], state["terms"]
        self._steps = [Step(s["obs"][i], s["action"][i], float(s["reward"][i]), s["next_obs"][i],
                            bool(s["terminated"][i]), bool(s["truncated"][i]), s["advice"][i])
                       for i in range(len(terms))]
        self._terms = [dict(t) for t in terms]
