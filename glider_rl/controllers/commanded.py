"""A policy that commands the LQR, not the fins: learned guidance over a classical inner loop.

A target-task policy trained with ``"action": "commands"`` (``glider-train``) acts in the guidance
laws' own terms. Its two actions in [-1, 1] are

    a0 = wrap(psi_c - sigma) / pi,    a1 = d_alpha / alpha_scale,

``psi_c`` the heading asked for, ``sigma`` the aim point's bearing (so 0 points at the aim point,
and +-1 away from it), and ``d_alpha`` the alpha offset from the schedule's trim. It reads the
guidance state only (``envs.observations.GUIDANCE_FEATURE_NAMES``: the aim point, the energy, the
velocity over the ground), no attitude or rates. :class:`CommandedFlight` flies the actions over
``lqr-glide`` as the guidance laws fly theirs (``controllers.guidance``):

- before the last leg, what they ask for passes a first-order filter (1 s). Then rate limits: the
  heading command turns toward it at 1.5 deg/s before the last leg (the fastest turn ``mpc`` plans)
  and at the last leg's 15 deg/s on it, and the offset is bounded and rate-limited as the last
  leg's is, so a noisy or untrained policy cannot step the fins (white fin noise of 0.01-0.08 sent
  ``mpc`` out of the envelope in 13 of 14 windy glides);
- heading mode through :meth:`LQRController.steer` (the heading error clipped to 15 deg), and the
  offset through :meth:`LQRController.hold_path`, on the schedule's own path before the last leg and
  on the line of sight to the aim point on it (``mpc``'s gate: 3 km, or below 250 m); over the last
  second the commands are held, as the laws hold theirs.

The labels are what the law moves its commands toward (its ``targets``, before its own rate
limits: ``mpc``'s plan heading, the energy law's heading, the last leg's aim), so a label does not
lag the law by its rate limit. :func:`commanded_guidance` flies a law's targets through the
interface (``glider-compare --task target --controllers mpc-commanded``): what a policy that cloned
its teacher perfectly would fly. On the 20 runs per cell of seed 100, ``mpc-commanded``'s CEP50 is
0.8 and 1.1 m in calm air (``mpc``'s own 1.1 and 1.2 m) and 10.3 and 16.3 m in wind and turbulence
(9.5 and 10.7 m), with the same exits.

Why these choices (two seeds each of ``configs/target-commands.json`` or its variants, evaluated in
wind and turbulence; the README's "Learned guidance over the LQR"):

- the heading is given against the aim point's bearing, which moves with the position only. Given
  against the heading flown (``a0`` the heading error over 15 deg, turned at 15 deg/s), the cloned
  output swung with the roll: on a turbulent LC1 glide the bank went from 3 to 63 deg in 1.5 s,
  into an alpha exit, and 2 of 4 and 2 of 3 evaluations left the envelope;
- no attitude in the inputs: with them, 2 of 5 and 7 of 7 evaluations of two seeds left the
  envelope, and with ``mpc``'s heading in place of the network's, four turbulent glides that had
  all left it reached the ground;
- 1.5 deg/s, not ``mpc``'s 3 deg/s catch-up rate: at 3 deg/s a cloned policy asked a sustained
  3 deg/s turn at LC2 (57-63 deg of bank) and a reversal diverged into a roll oscillation;
- the filter: a cloned heading output that dithered by 1 deg from step to step drove the fins into a
  growing 5 Hz oscillation and an alpha exit (LC1, calm, at 19,000 ft); filtered at 1 s, the same
  glide reached the ground 557 m from its aim point.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from glider_rl.common.units import wrap_pi
from glider_rl.controllers.guidance import (
    INNER_LOOPS,
    FinalApproachConfig,
    LimitedCommands,
    PredictiveGuidanceConfig,
    final_leg_starts,
    is_blind,
    sight_elevation_rad,
    sight_rad,
    steer_heading,
)
from glider_rl.controllers.lqr import LQRController
from glider_rl.controllers.policy import Policy
from glider_rl.dynamics.glide_to_point import PlannerConfig
from glider_rl.envs.observations import INDEX

_PSI = INDEX["psi"]


@dataclass(frozen=True)
class CommandConfig:
    """How a commanding policy's actions map to the LQR's commands (the guidance laws' own bounds)."""

    alpha_scale_deg: float = 12.0
    """The alpha offset at a1 = 1."""
    glide_heading_rate_dps: float = PlannerConfig().max_turn_rate_dps
    """How fast the heading command turns before the last leg: the fastest turn ``mpc`` plans (1.5 deg/s, about 33
    deg of bank), which the LQR holds. At ``mpc``'s 3 deg/s catch-up rate a cloned policy asked for a sustained 3
    deg/s turn at LC2 (48 deg of bank), the command ran 29 deg ahead of the heading, and a reversal diverged into
    a roll oscillation (seed 701 of stop 39's first run)."""
    filter_s: float = 1.0
    """The time constant of a first-order filter on what the actions ask for before the last leg (the heading as an
    angle, and the alpha offset), ahead of the rate limits; 0 for none. A cloned heading output that dithered by 1
    deg from step to step drove the LQR's fins into a growing 5 Hz oscillation and an alpha exit (LC1, calm, 19,000
    ft); filtered at 1 s, or with the heading output held, the same glide reached the ground, and with the alpha
    output zeroed it did not. On the last leg the lag costs precision: ``mpc-commanded``'s CEP50 on the 20
    turbulent LC2 runs of seed 100 was 50.3 m filtered throughout, and 16.3 m filtered before the last leg only."""
    final: FinalApproachConfig = field(default_factory=lambda: PredictiveGuidanceConfig().final)
    """The last leg: its gate (where the path becomes the line of sight), the heading's rate on it, the largest
    heading error handed to the LQR, the offset's bounds and rate."""


class CommandedFlight:
    """The inner loop of a commanding policy: its actions to fins, and a guidance law's commands to its actions.

    One per launch (the LQR's schedule is the launch's); :meth:`reset` before each glide.
    """

    def __init__(self, inner: LQRController, course_deg: float, config: CommandConfig | None = None,
                 control_dt_s: float = 0.1) -> None:
        self.config = config or CommandConfig()
        self._course = math.radians(course_deg)  # the launch course, from which the target channels' track is read
        self._inner = copy.deepcopy(inner)  # steered per glide: the memoised design is shared
        self.commands = LimitedCommands(self.config.final, control_dt_s)
        self._glide_turn = math.radians(self.config.glide_heading_rate_dps) * control_dt_s
        self._scales = (math.pi, math.radians(self.config.alpha_scale_deg))
        self._gain = control_dt_s / (self.config.filter_s + control_dt_s)  # 1 with no filter
        self.reset()

    def reset(self) -> None:
        self._inner.reset()
        self.commands.reset()
        self.final = False
        self._asked: tuple[float, float] | None = None  # the filtered heading (rad from north) and alpha offset

    def fins(self, obs: np.ndarray, action: np.ndarray) -> np.ndarray:
        """The fin commands of ``action`` (a0, a1) at the target task's observation ``obs``."""
        x = obs.tolist()
        off_sight, alpha = (float(min(max(a, -1.0), 1.0)) * s for a, s in zip(action, self._scales, strict=True))
        if not self.final and final_leg_starts(self.config.final, x):
            self.final = True
            self.commands.heading_rad = None  # the last leg turns from the heading flown, as the laws' does
        if self.final and is_blind(self.config.final, x):
            return self._inner(obs)  # the commands held over the last second, as the laws hold theirs
        wanted, offset = self._filtered(sight_rad(x, self._course) + off_sight, alpha)
        heading = self.commands.turn_toward(wanted, x[_PSI], None if self.final else self._glide_turn)
        steer_heading(self._inner, x, heading, self.config.final.max_heading_error_deg)
        self._inner.hold_path(sight_elevation_rad(x) if self.final else None, self.commands.offset_toward(offset))
        return self._inner(obs)

    @property
    def asked(self) -> tuple[float, float] | None:
        """The heading (rad from north) and alpha offset (rad) the actions ask for, filtered before the last leg; None
        before a step."""
        return self._asked

    def _filtered(self, heading_rad: float, offset_rad: float) -> tuple[float, float]:
        """The heading and offset asked for, through the first-order filter before the last leg (the heading's error
        wrapped), as they are on it."""
        if self._asked is None:
            self._asked = (heading_rad, offset_rad)
        k, (heading, offset) = 1.0 if self.final else self._gain, self._asked  # the last leg's aim is not lagged
        self._asked = (heading + k * wrap_pi(heading_rad - heading), offset + k * (offset_rad - offset))
        return self._asked

    def label(self, obs: np.ndarray, commands: tuple[float | None, float]) -> np.ndarray:
        """The action that flies a guidance law's ``commands`` (its heading, rad from north, and alpha offset) at
        ``obs``, clipped to [-1, 1]: the law's label for a commanding policy."""
        heading, offset = commands
        x = obs.tolist()
        off_sight = wrap_pi((x[_PSI] if heading is None else heading) - sight_rad(x, self._course))
        action = (off_sight / self._scales[0], offset / self._scales[1])
        return np.clip(np.array(action, dtype=np.float32), -1.0, 1.0)

    def follow(self, commands: tuple[float | None, float], final: bool) -> None:
        """Take over from a guidance law that has flown so far (a handover): its heading and alpha offset commands
        and its last-leg latch."""
        self.commands.heading_rad, self.commands.alpha_offset_rad = commands
        self._asked = None if commands[0] is None else commands
        self.final = final


def commanded_flight(launch: str, sim=None, config: CommandConfig | None = None) -> CommandedFlight:
    """:class:`CommandedFlight` over ``mpc``'s inner loop (``lqr-glide``) for a launch."""
    from glider_rl.controllers.lqg import make_controller
    from glider_rl.sim.launch import get_launch

    lc = get_launch(launch)
    return CommandedFlight(make_controller(INNER_LOOPS["mpc"], lc, sim=sim), lc.heading_deg, config)


class CommandedPolicy:
    """A commanding policy and its inner loop as one :class:`~glider_rl.controllers.policy.Policy` of fin commands."""

    def __init__(self, commander: Policy, flight: CommandedFlight) -> None:
        self.commander, self.flight = commander, flight

    def reset(self) -> None:
        self.commander.reset()
        self.flight.reset()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.flight.fins(obs, self.commander(obs))


class LawCommands:
    """A guidance law as a commanding policy: each step the law steps, and its ``targets`` are the actions
    (:meth:`CommandedFlight.label`): the labels a commanding policy is trained on, flown as one."""

    def __init__(self, law, flight: CommandedFlight) -> None:
        self.law, self.flight = law, flight

    def reset(self) -> None:
        self.law.reset()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        self.law(obs)  # its step moves its targets; its own fins are not flown
        return self.flight.label(obs, self.law.targets)


def commanded_guidance(name: str, launch: str, sim=None) -> CommandedPolicy:
    """``energy-commanded`` or ``mpc-commanded``: that guidance law's targets flown through the interface."""
    from glider_rl.controllers.guidance import make_guidance
    from glider_rl.controllers.variants import COMMANDED_GUIDANCE

    if name not in COMMANDED_GUIDANCE:
        raise ValueError(f"unknown commanded guidance {name!r}; valid: {', '.join(COMMANDED_GUIDANCE)}")
    flight = commanded_flight(launch, sim)
    return CommandedPolicy(LawCommands(make_guidance(name.removesuffix("-commanded"), launch, sim), flight), flight)
