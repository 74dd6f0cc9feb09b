"""A policy that commands the LQR, not the fins: learned guidance over a classical inner loop.

A target-task policy trained with ``"action": "commands"`` (``glider-train``) acts in the guidance
laws' own terms. Its two actions in [-1, 1] are

    a0 = wrap(psi_c - sigma) / pi,    a1 = d_alpha / alpha_scale,

``psi_c`` the heading commanded, ``sigma`` the aim point's bearing (so 0 points at the aim point,
and +-1 away from it), and ``d_alpha`` the alpha offset from the schedule's trim.
:class:`CommandedFlight` flies them over ``lqr-glide`` as the guidance laws do
(``controllers.guidance``): heading mode through :meth:`LQRController.steer` (the heading error
clipped to 15 deg), and the alpha offset through :meth:`LQRController.hold_path`, on the schedule's
own path before the last leg and on the line of sight to the aim point on it (the gate of ``mpc``:
3 km, or below 250 m). The heading command turns toward ``sigma + pi a0`` at ``mpc``'s 3 deg/s
before the last leg and at the last leg's 15 deg/s on it, and the offset is bounded and
rate-limited as the last leg's is, so a noisy or untrained policy cannot step the fins (white fin
noise of 0.01-0.08 sent ``mpc`` out of the envelope in 13 of 14 windy glides).

Why these choices (two seeds each of ``configs/target-commands.json`` or its variants, evaluated in
wind and turbulence; the README's "Learned guidance over the LQR"):

- the heading is given against the aim point's bearing, which moves with the position only. Given
  against the heading flown (``a0`` the heading error over 15 deg, turned at 15 deg/s), the cloned
  output swung with the roll: on a turbulent LC1 glide the bank went from 3 to 63 deg in 1.5 s,
  into an alpha exit, and 2 of 4 and 2 of 3 evaluations left the envelope;
- the 3 deg/s before the last leg: at 15 deg/s all the way, an output that varied by 0.1 (18 deg)
  between steps dithered the command by 1.5 deg a step, and every evaluation left the envelope.

With both, the cloned heading output still destabilises the lateral loop, and the cloned alpha
output does not: no learned policy flies this interface to its aim points yet.

The labels are the law's own commands after its step (:meth:`CommandedFlight.label`), and
``mpc``'s commands pass through this interface unchanged.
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
    sight_elevation_rad,
    sight_rad,
    steer_heading,
)
from glider_rl.controllers.lqr import LQRController
from glider_rl.controllers.policy import Policy
from glider_rl.envs.observations import INDEX

_PSI = INDEX["psi"]


@dataclass(frozen=True)
class CommandConfig:
    """How a commanding policy's actions map to the LQR's commands (the guidance laws' own bounds)."""

    alpha_scale_deg: float = 12.0
    """The alpha offset at a1 = 1."""
    glide_heading_rate_dps: float = PredictiveGuidanceConfig().command_rate_dps
    """How fast the heading command turns before the last leg (``mpc``'s own rate: its commands pass unchanged)."""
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
        self.reset()

    def reset(self) -> None:
        self._inner.reset()
        self.commands.reset()
        self.final = False

    def fins(self, obs: np.ndarray, action: np.ndarray) -> np.ndarray:
        """The fin commands of ``action`` (a0, a1) at the target task's observation ``obs``."""
        x = obs.tolist()
        off_sight, alpha = (float(min(max(a, -1.0), 1.0)) * s for a, s in zip(action, self._scales, strict=True))
        self.final = self.final or final_leg_starts(self.config.final, x)
        heading = self.commands.turn_toward(sight_rad(x, self._course) + off_sight, x[_PSI],
                                            None if self.final else self._glide_turn)
        steer_heading(self._inner, x, heading, self.config.final.max_heading_error_deg)
        self._inner.hold_path(sight_elevation_rad(x) if self.final else None, self.commands.offset_toward(alpha))
        return self._inner(obs)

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
