"""Rewards: the paper's eqs. (7)-(8) exactly as printed, its calibration step, a range reward and its shaped form.

A reward is any callable ``reward(prev, now, action, termination) -> (value, terms)`` taking
two :class:`Flight` snapshots (before and after the agent step), the action applied, and the
termination reason (``None`` while flying); ``terms`` is a dict of the named parts, which the
env puts in ``info``. Rewards are chosen by name with :func:`make_reward`.

The paper's reward (Sec. 2.4) and the reading chosen where it is ambiguous:

    pen = w1|P| + w2|Q| + w3|R| + w4 dP + w5 dQ + w6 dR + w7 deltaP + w8 deltaQ + w9 deltaR + w10 ydis   (7)
    r   = 1e-3 * xcurr**2 + (36000 - zcurr)                                                                (8)
    rew = r - pen

- P, Q, R: body rates in deg/s (the paper's figures plot deg/s).
- dP, dQ, dR ("the change in these instantaneous rates"): |rate now - rate one agent step
  earlier|, deg/s, taken absolute so that it penalises, as the word *pen* requires.
- deltaP, deltaQ, deltaR: |rate - ideal rate|, deg/s; the ideal rates are config (default 0,
  where they repeat w1..w3; the paper does not print its targets).
- ydis ("distance covered in East direction"): |cross-range| from the course in ft (the
  course is north in the paper, so this is |east|).
- xcurr ("the incremental current x value or covered gliding distance"): the distance covered
  along the course since launch, in ft, read as cumulative (an increment per step would make
  the 1e-3 x**2 term negligible). zcurr: altitude above sea level in ft (36000 is just above
  the launch altitudes, so the term grows as the glider descends).
- Weights w1..w10: the paper gives none ("dynamic weights ... formulated from initial data").
  Defaults are 1 (per deg/s, per ft); :func:`calibrate_paper_weights` sets them from data.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import NamedTuple, Protocol

import numpy as np

from glider_rl.common.units import FT_TO_M, RAD_TO_DEG, energy_height_ft
from glider_rl.sim.envelope import Envelope

_ENVELOPE = Envelope()  # the env's default limits, which the margins lead up to

PAPER_PENALTY_TERMS = ("w1_P", "w2_Q", "w3_R", "w4_dP", "w5_dQ", "w6_dR", "w7_deltaP", "w8_deltaQ",
                       "w9_deltaR", "w10_ydis")


class UnknownRewardError(ValueError):
    """A reward name that is not registered."""


class Flight(NamedTuple):
    """What a reward may look at after an agent step. Rates rad/s, distances ft, angles rad."""

    p: float
    q: float
    r: float
    h_ft: float
    downrange_ft: float
    crossrange_ft: float  # positive to the right of the course
    course_error_rad: float  # track angle minus course, wrapped to [-pi, pi]
    vt_fps: float
    alpha_rad: float
    beta_rad: float
    mach: float

    @property
    def energy_height_ft(self) -> float:
        """Specific energy h + V^2 / 2g: what the glider can still turn into distance."""
        return energy_height_ft(self.h_ft, self.vt_fps)


def left_envelope(termination: str | None) -> bool:
    """The episode ended outside the envelope (alpha, beta, Mach, the state bounds, NaN): not on the ground."""
    return termination not in (None, "ground")


class Reward(Protocol):
    def __call__(self, prev: Flight, now: Flight, action: Sequence[float],
                 termination: str | None) -> tuple[float, dict[str, float]]: ...


@dataclass(frozen=True)
class PaperRewardConfig:
    """Weights and ideal rates of eqs. (7)-(8); units as in the module docstring."""

    weights: tuple[float, ...] = (1.0,) * 10  # w1..w10, eq. (7); the paper prints no values
    ideal_rates_dps: tuple[float, float, float] = (0.0, 0.0, 0.0)  # "ideal targeted" P, Q, R, eq. (7)
    x_coefficient: float = 1e-3  # eq. (8), per ft
    z_reference_ft: float = 36_000.0  # eq. (8)

    def __post_init__(self) -> None:
        if len(self.weights) != len(PAPER_PENALTY_TERMS):
            raise ValueError(f"the paper reward takes {len(PAPER_PENALTY_TERMS)} weights (w1..w10 of eq. (7)), "
                             f"got {len(self.weights)}")


@dataclass(frozen=True)
class PaperReward:
    """The paper's reward, eqs. (7)-(8)."""

    config: PaperRewardConfig = field(default_factory=PaperRewardConfig)

    def raw_terms(self, prev: Flight, now: Flight) -> tuple[float, ...]:
        """The ten unweighted penalty quantities of eq. (7) (deg/s and ft)."""
        p, q, r = now.p * RAD_TO_DEG, now.q * RAD_TO_DEG, now.r * RAD_TO_DEG
        p_ideal, q_ideal, r_ideal = self.config.ideal_rates_dps
        return (abs(p), abs(q), abs(r),
                abs(p - prev.p * RAD_TO_DEG), abs(q - prev.q * RAD_TO_DEG), abs(r - prev.r * RAD_TO_DEG),
                abs(p - p_ideal), abs(q - q_ideal), abs(r - r_ideal), abs(now.crossrange_ft))

    def __call__(self, prev: Flight, now: Flight, action: Sequence[float],
                 termination: str | None) -> tuple[float, dict[str, float]]:
        cfg = self.config
        weighted = [w * x for w, x in zip(cfg.weights, self.raw_terms(prev, now), strict=True)]
        pen = sum(weighted)
        terms = dict(zip(PAPER_PENALTY_TERMS, weighted, strict=True))
        r = cfg.x_coefficient * now.downrange_ft ** 2 + (cfg.z_reference_ft - now.h_ft)
        terms["pen"], terms["r"] = pen, r
        return r - pen, terms


def calibrate_paper_weights(raw_terms: np.ndarray, r_values: np.ndarray, shares: float | Sequence[float] = 0.01,
                            config: PaperRewardConfig | None = None) -> PaperRewardConfig:
    """Weights that give every penalty term a stated share of the reward's scale.

    The paper's "dynamic weights ... formulated from initial data collected in Replay
    Buffer" (Sec. 2.4): from transitions collected before learning (``raw_terms``: N x 10
    unweighted terms from :meth:`PaperReward.raw_terms`, ``r_values``: the N values of
    eq. (8)), set ``w_i = share_i * mean|r| / mean(raw_i)``, so that on that data each
    weighted term averages ``share_i`` of the mean reward. A term that never moved in the
    data (mean 0) keeps its weight.
    """
    raw = np.asarray(raw_terms, dtype=float)
    if raw.ndim != 2 or raw.shape[1] != len(PAPER_PENALTY_TERMS) or len(raw) == 0:
        raise ValueError(f"raw_terms must be N x {len(PAPER_PENALTY_TERMS)} with N > 0, got shape {raw.shape}")
    cfg = config or PaperRewardConfig()
    share = np.broadcast_to(np.asarray(shares, dtype=float), (raw.shape[1],))
    scale = float(np.mean(np.abs(r_values)))
    means = raw.mean(axis=0)
    weights = tuple(float(s * scale / m) if m > 0 else w for s, m, w in zip(share, means, cfg.weights, strict=True))
    return replace(cfg, weights=weights)


@dataclass(frozen=True)
class RangeRewardConfig:
    """Weights of the range reward; the paper has no counterpart (our design)."""

    glide_ratio_reference: float = 6.0  # below any usable glide (trimmed L/D 8.5-12, glider-trim)
    crossrange_weight: float = 0.02  # per km of |cross-range|, per step
    course_error_weight: float = 0.2  # per rad of |course error|, per step
    rate_weight: float = 0.1  # per (rad/s)^2 of P^2 + R^2, per step
    sideslip_weight: float = 0.5  # per rad of |beta|, per step
    envelope_penalty: float = 50.0  # leaving the envelope (not reaching the ground): about 100 steps of glide
    acceleration_weight: float = 0.3  # per ft/s of |change of airspeed| in the step
    margin_weight: float = 1.0  # per step, at the envelope edge; grows linearly over the margins below
    mach_margin: tuple[float, float] = (0.25, 0.90)  # inside env.Envelope's Mach 0.2..0.95
    alpha_margin_deg: tuple[float, float] = (-6.0, 15.0)  # inside env.Envelope's alpha -10..20 deg


@dataclass(frozen=True)
class RangeReward:
    """Distance made good along the course per unit of energy spent, minus course penalties.

        progress = [dx + k (E_now - E_prev)] / ds        (E = h + V^2/2g, k = reference L/D)

    with ``dx`` the step's progress along the course and ``ds`` the ground distance flown
    in it. In a straight steady glide that is ``1 - k / (L/D)``: largest at the best glide
    ratio, whatever the speed, so the agent is paid for range per unit of energy, not for
    speed. Every usable glide beats ``k``, so a step flown is worth more than a crash,
    which also costs ``envelope_penalty``. The penalties hold the course (cross-range and
    track error), damp roll and yaw, and keep sideslip small.

    Trading height for speed at low lift reads as efficient flight for a while, so two more
    terms keep the agent out of dives. ``acceleration`` charges the change of airspeed
    (nearly zero in a steady glide). ``margin`` grows from 0 at the margins to
    ``margin_weight`` at the envelope's edge, so the agent hears about the Mach limit while
    it can still pull out. The forms that were tried and dropped are in the issue-5 note:
    a per-time progress (dived to the Mach limit), the unspent energy charged at a crash
    (a penalty thousands large that stopped learning), and the L/D flown (the fine-tuning
    collapsed).
    """

    config: RangeRewardConfig = field(default_factory=RangeRewardConfig)

    def __call__(self, prev: Flight, now: Flight, action: Sequence[float],
                 termination: str | None) -> tuple[float, dict[str, float]]:
        cfg = self.config
        gained = now.downrange_ft - prev.downrange_ft
        flown = math.hypot(gained, now.crossrange_ft - prev.crossrange_ft)
        spent = now.energy_height_ft - prev.energy_height_ft
        terms = {
            "progress": (gained + cfg.glide_ratio_reference * spent) / max(flown, 1.0),
            "crossrange": cfg.crossrange_weight * abs(now.crossrange_ft) * FT_TO_M / 1000.0,
            "course_error": cfg.course_error_weight * abs(now.course_error_rad),
            "rates": cfg.rate_weight * (now.p * now.p + now.r * now.r),
            "sideslip": cfg.sideslip_weight * abs(now.beta_rad),
            "acceleration": cfg.acceleration_weight * abs(now.vt_fps - prev.vt_fps),
            "margin": cfg.margin_weight * _margin(now, cfg),
            "termination": cfg.envelope_penalty if left_envelope(termination) else 0.0,
        }
        value = terms["progress"] - sum(v for k, v in terms.items() if k != "progress")
        return value, terms


def _margin(now: Flight, cfg: RangeRewardConfig) -> float:
    """0 inside the margins, 1 at the envelope edge (env.Envelope defaults), linear between."""
    mach_low, mach_high = cfg.mach_margin
    alpha_low, alpha_high = cfg.alpha_margin_deg
    alpha = now.alpha_rad * RAD_TO_DEG
    edge = _ENVELOPE
    over = max((now.mach - mach_high) / (edge.mach[1] - mach_high), (mach_low - now.mach) / (mach_low - edge.mach[0]),
               (alpha - alpha_high) / (edge.alpha_deg[1] - alpha_high),
               (alpha_low - alpha) / (alpha_low - edge.alpha_deg[0]), 0.0)
    return min(over, 1.0)


POTENTIALS = ("limit", "linear")


@dataclass(frozen=True)
class GlideRewardConfig:
    """The constants of the potential-shaped range reward (our design; the shaping is Ng, Harada and Russell 1999)."""

    potential: str = "limit"
    """The range potential of the energy height E. ``"limit"``: the distance that ``launch``'s range limit still
    flies from E (so its slope is the optimum's own glide ratio there: 12.2 between 29,000 and 21,000 ft on LC1's,
    11.3 between 10,000 and 2,000 ft); ``"linear"``: ``glide_ratio`` times E."""
    launch: str = "LC1"
    """Whose range limit (calm air, ``glider-optimal``) gives the ``"limit"`` potential: LC1's starts at the higher
    energy height (46,000 ft, LC2's 42,100), so it spans both launches; above its start the slope stays its first."""
    glide_ratio: float = 12.0
    """k of the ``"linear"`` potential: feet of range per foot of energy height."""
    crossrange_weight: float = 5.0
    """Feet of range that a foot of cross-range at the end is worth: the return is downrange minus this times
    |cross-range|, so the course is part of the objective, not a penalty beside it. At 2, PPO landed 1.3 km off
    the course, outside ``glider-compare``'s 1 km success."""


@dataclass(frozen=True)
class GlideReward:
    """The distance gained along the course, shaped by a range potential of the energy height; km per step.

        r = dx - c d|y| + Phi(E_now) - Phi(E_prev)        while flying
        r = dx - c d|y| - Phi(E_prev)                     at the last step (any end: the potential of an end is 0)

    The objective is the downrange at the end less ``c`` times the cross-range, ``x - c|y|``:
    its increments sum to it. ``Phi`` is a potential (Ng, Harada and Russell 1999), so the
    shaping leaves the best policy as it is, and the return of any episode is
    ``x_end - c |y_end| - Phi(E_start)``: what the glide made of its energy. A step at glide
    ratio ``G`` earns ``dx (1 - Phi'(E)/G)``: about 0 where the glide is as good as the
    optimum's there, less off it, so the cost of a dive shows in the step that flies it, not
    100 s later when the range runs out. With a learner's discount below 1 a step's value is
    then the speed-to-fly trade of the next seconds, ``v - Phi'(E) w`` (w the sink rate): a
    potential whose slope is below the optimum's glide ratio pays for speed, above it for slow
    flight. Ending outside the envelope at altitude forfeits ``Phi(E)``, the range it had
    left (about 150 km from LC2); reaching the ground fast forfeits the float its speed was
    worth. Scale: about 0.02 km per step flown less what it wastes; one step of O(1-100) km
    at the end.
    """

    config: GlideRewardConfig = field(default_factory=GlideRewardConfig)

    def __post_init__(self) -> None:
        if self.config.potential not in POTENTIALS:
            raise ValueError(f"unknown potential {self.config.potential!r}; valid: {', '.join(POTENTIALS)}")

    @cached_property
    def _to_go(self) -> tuple[np.ndarray, np.ndarray, float]:
        """The limit's energy heights (ft, rising), the distance it still flies from each (ft), the top slope."""
        from glider_rl.dynamics.optimal import limit

        path = limit(self.config.launch).schedule.iloc[::-1]  # from the ground up
        energy = np.maximum.accumulate(energy_height_ft(path["h_ft"].to_numpy(), path["tas_fps"].to_numpy()))
        to_go = (path["downrange_m"].iloc[0] - path["downrange_m"].to_numpy()) / FT_TO_M
        return energy, to_go, float((to_go[-1] - to_go[-2]) / max(energy[-1] - energy[-2], 1e-9))

    def potential_ft(self, energy_ft: float) -> float:
        """Phi(E): the range (ft) that the potential credits to an energy height (ft)."""
        if self.config.potential == "linear":
            return self.config.glide_ratio * energy_ft
        energy, to_go, slope = self._to_go
        if energy_ft > energy[-1]:
            return float(to_go[-1] + slope * (energy_ft - energy[-1]))
        return float(np.interp(energy_ft, energy, to_go))

    def __call__(self, prev: Flight, now: Flight, action: Sequence[float],
                 termination: str | None) -> tuple[float, dict[str, float]]:
        cfg = self.config
        potential = 0.0 if termination is not None else self.potential_ft(now.energy_height_ft)
        terms = {
            "progress": (now.downrange_ft - prev.downrange_ft) * FT_TO_M / 1000.0,
            "crossrange": cfg.crossrange_weight * (abs(now.crossrange_ft) - abs(prev.crossrange_ft)) * FT_TO_M / 1000.0,
            "energy": (potential - self.potential_ft(prev.energy_height_ft)) * FT_TO_M / 1000.0,
        }
        return terms["progress"] - terms["crossrange"] + terms["energy"], terms


REWARDS: dict[str, Callable[[], Reward]] = {"paper": PaperReward, "range": RangeReward, "glide": GlideReward}


def make_reward(name: str | Reward, **config: float) -> Reward:
    """A registered reward by name (config fields as keywords), or the reward itself."""
    if not isinstance(name, str):
        if not callable(name):
            raise UnknownRewardError(f"reward must be a name ({', '.join(REWARDS)}) or a callable "
                                     f"reward(prev, now, action, termination), got {name!r}")
        return name
    if name not in REWARDS:
        raise UnknownRewardError(f"unknown reward {name!r}; valid: {', '.join(REWARDS)}")
    reward = REWARDS[name]()
    return replace(reward, config=replace(reward.config, **config)) if config else reward
