"""The scenarios of a comparison, and their seeds: common random numbers across controllers.

Every controller flies the same scenarios: one seed per (launch, condition, run), shared by
all controllers. The seed fixes the launch dispersions and JSBSim's turbulence, so differences
between rows are differences between controllers. ``SUMMARY_COLUMNS`` is ``summary.csv``'s
header, one row per scenario flown.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from glider_rl.controllers.variants import VARIANTS
from glider_rl.sim.conditions import get_conditions
from glider_rl.sim.launch import get_launch
from glider_rl.sim.uncertainty import ModelError, UncertaintyError, get_level

LEARNED = ("learned", "ddpg")  # names in --controllers for the --policy (rows use its label)
CONTROLLERS = (*LEARNED, *VARIANTS)
SUMMARY_COLUMNS = ("controller", "launch", "condition", "run", "seed", "range_km", "crosstrack_km", "flight_time_s",
                   "impact_north_km", "impact_east_km", "mean_alpha_deg", "max_abs_beta_deg", "rms_p_dps",
                   "rms_r_dps", "fin_effort", "launch_h_ft", "launch_mach", "wind_kt", "wind_from_deg", "limit_km",
                   "range_pct_of_limit", "termination", "uncertainty", *ModelError.__dataclass_fields__,
                   "failed_fin", "failed_fraction", "failure_time_s")
NUMERIC_COLUMNS = tuple(c for c in SUMMARY_COLUMNS[5:] if c not in ("termination", "uncertainty", "failed_fin"))
LIMITS = ("run", "nominal", "none")
MAX_RUNS = 10_000  # per launch and condition: the scenario list is built up front
NOMINAL_RUN = -1  # the undispersed calm glide each CEP is also measured about


class CompareError(ValueError):
    """Bad comparison input: unknown names, no policy for ddpg, a non-positive run count."""


@dataclass(frozen=True)
class Scenario:
    controller: str
    launch: str
    condition: str
    run: int
    seed: int
    uncertainty: str = "none"  # glider_rl.sim.uncertainty.LEVELS, or a level's part (LEVEL-PART)

    @property
    def name(self) -> str:
        """The trajectory file's stem: ``<controller>_<launch>_<condition>[_<uncertainty>]_<run>`` (run ``nominal``)."""
        return f"{self.controller}_{cell_name(self.launch, self.condition, self.run, self.uncertainty)}"


def cell_name(launch: str, condition: str, run: int, uncertainty: str = "none") -> str:
    """``<launch>_<condition>[_<uncertainty>]_<run>`` (run ``nominal``, ``+`` as ``-``, no level for ``none``):
    one run of a cell, every controller."""
    level = "" if uncertainty == "none" else f"_{uncertainty}"
    return f"{launch}_{condition.replace('+', '-')}{level}_{'nominal' if run == NOMINAL_RUN else run}"


def scenario_seed(seed: int, launch: str, condition: str, run: int) -> int:
    """The same for every controller: common random numbers across them."""
    key = [seed, *(ord(c) for c in f"{launch}|{condition}"), run + 1]
    return int(np.random.SeedSequence(key).generate_state(1)[0])


def grid(controllers: Sequence[str], launches: Sequence[str], conditions: Sequence[str], runs: int,
         seed: int, uncertainties: Sequence[str] = ("none",)) -> list[Scenario]:
    """Every controller x launch x condition x uncertainty x run, plus each controller's nominal calm glide.

    A run's seed does not depend on the uncertainty level: each level flies the same launches in the
    same air, and draws its errors from the same numbers (``glider_rl.sim.uncertainty.draw``).
    """
    out = []
    for launch in launches:
        for controller in controllers:
            nominal_seed = scenario_seed(seed, launch, "calm", NOMINAL_RUN)
            out.append(Scenario(controller, launch, "calm", NOMINAL_RUN, nominal_seed))
            for condition in conditions:
                out += [Scenario(controller, launch, condition, run, scenario_seed(seed, launch, condition, run),
                                 level) for level in uncertainties for run in range(runs)]
    return out


def _check_levels(uncertainties: Sequence[str]) -> None:
    for level in uncertainties:
        try:
            get_level(level)
        except UncertaintyError as error:
            raise CompareError(f"--uncertainty: {error}") from None


def check_inputs(controllers: Sequence[str], launches: Sequence[str], conditions: Sequence[str], runs: int,
                 policy: str | None, limit_mode: str = "run", uncertainties: Sequence[str] = ("none",),
                 valid: Sequence[str] = CONTROLLERS) -> None:
    """Raise CompareError (or the name's own error) before any glide is flown; the policy is checked by
    :func:`learned_controller`."""
    if limit_mode not in LIMITS:
        raise CompareError(f"unknown --limit {limit_mode!r}; valid: {', '.join(LIMITS)}")
    for option, values in (("--controllers", list(controllers)), ("--launch", [a.upper() for a in launches]),
                           ("--condition", list(conditions)), ("--uncertainty", list(uncertainties))):
        repeated = [v for i, v in enumerate(values) if v in values[:i]]
        if repeated:
            raise CompareError(f"{option} names {repeated[0]!r} twice; each value is one cell of the comparison "
                               "(more runs: --runs)")
    unknown = [c for c in controllers if c not in valid]
    if unknown:
        raise CompareError(f"unknown controller {unknown[0]!r}; valid: {', '.join(valid)}")
    _check_levels(uncertainties)
    if not 1 <= runs <= MAX_RUNS:
        raise CompareError(f"--runs must be between 1 and {MAX_RUNS}, got {runs}")
    for launch in launches:
        get_launch(launch)
    for condition in conditions:
        get_conditions(condition)
    if any(c in LEARNED for c in controllers) and policy is None:
        raise CompareError("controller 'learned' (or 'ddpg') needs --policy (a glider-train .pt, an SB3 .zip "
                           "or module:attr)")


def scenario_row(scenario: Scenario) -> dict[str, Any]:
    return {"controller": scenario.controller, "launch": scenario.launch, "condition": scenario.condition,
            "run": scenario.run, "seed": scenario.seed, "uncertainty": scenario.uncertainty}


def scenario_of(row: dict[str, Any]) -> Scenario:
    """The scenario a summary row belongs to."""
    return Scenario(row["controller"], row["launch"], row["condition"], int(row["run"]), int(row["seed"]),
                    str(row.get("uncertainty", "none")))


def error_row(scenario: Scenario, error: Exception | str) -> dict[str, Any]:
    """The summary row of a run that could not be flown: NaN numbers, the cause in ``termination``."""
    return {**scenario_row(scenario), **{c: math.nan for c in NUMERIC_COLUMNS}, "failed_fin": "",
            "termination": f"error: {error}"}
