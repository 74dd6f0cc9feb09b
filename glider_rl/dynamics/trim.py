"""Steady-glide trim through JSBSim's own accelerations, for an aircraft without an engine.

JSBSim's ``FGTrim`` needs a throttle ("udot doesn't appear to be trimmable" on a glider), so
this solves the glide directly: at a given altitude, Mach and heading, find

    alpha, gamma and the symmetric (pitch) fin command

that zero ``[udot/g, wdot/g, qdot]`` evaluated by ``run_ic()`` with the actuators passing
commands straight through, wings level with zero sideslip and zero differential fin (the
airframe is mirror-symmetric). ``residual`` is the norm of those three; the lateral
accelerations ``[vdot/g, pdot, rdot]`` are reported as ``lateral_residual`` (about 4e-4 g:
the Coriolis acceleration of the sink rate on JSBSim's rotating Earth, which the paper's
flat non-rotating Earth does not have). A damped Newton iteration with a finite-difference
Jacobian converges in a few steps.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from glider_rl.common.units import G0_FT_S2
from glider_rl.sim import properties as prop
from glider_rl.sim.launch import LaunchCondition, get_launch
from glider_rl.sim.simulator import GliderSim, launch_ic

UNKNOWNS = ("alpha_rad", "gamma_rad", "pitch_cmd_norm")
_MAX_STEP = np.array([math.radians(3.0), math.radians(3.0), 0.1])
RESIDUALS = ("udot_g", "wdot_g", "qdot_rad_s2", "vdot_g", "pdot_rad_s2", "rdot_rad_s2")


class TrimError(RuntimeError):
    """No steady glide found: names the condition and the residual left."""


@dataclass(frozen=True)
class TrimResult:
    """A trimmed steady glide. Angles in degrees; fin commands normalised and in degrees."""

    launch: str
    altitude_ft: float
    mach: float
    alpha_deg: float
    theta_deg: float
    gamma_deg: float
    l_over_d: float
    pitch_cmd_norm: float
    rcf_cmd_norm: float
    lcf_cmd_norm: float
    rcf_deg: float
    lcf_deg: float
    residual: float
    lateral_residual: float
    iterations: int

    def as_dict(self) -> dict:
        return asdict(self)


def mix(pitch: float, yaw: float) -> tuple[float, float]:
    """The V-tail mixer of vtail_glider.xml: RCF = pitch + yaw, LCF = pitch - yaw."""
    return pitch + yaw, pitch - yaw


def _glide_ic(lc: LaunchCondition, x: np.ndarray) -> dict[str, float]:
    ic = launch_ic(lc)
    ic.update({prop.IC_GAMMA_RAD: x[1], prop.IC_ALPHA_RAD: x[0]})
    return ic


def residuals(sim: GliderSim, lc: LaunchCondition, x: np.ndarray) -> np.ndarray:
    """The six accelerations of a candidate glide ``x`` (see UNKNOWNS), scaled to be O(1)."""
    sim.initialise(_glide_ic(lc, x), mix(x[2], 0.0))
    return np.array([
        sim.get(prop.UDOT_FT_SEC2) / G0_FT_S2,
        sim.get(prop.WDOT_FT_SEC2) / G0_FT_S2,
        sim.get(prop.QDOT_RAD_SEC2),
        sim.get(prop.VDOT_FT_SEC2) / G0_FT_S2,
        sim.get(prop.PDOT_RAD_SEC2),
        sim.get(prop.RDOT_RAD_SEC2),
    ])


def trim_glide(sim: GliderSim, launch: str | LaunchCondition, *, tol: float = 1e-9,
               max_iter: int = 30, **overrides: float) -> TrimResult:
    """Trim a steady, wings-level straight glide at the launch condition's altitude and Mach.

    ``overrides`` replace LaunchCondition fields (``altitude_ft``, ``mach``) so that a trim
    can be taken anywhere along the glide. On success the simulation is left initialised
    at the trim; raises :class:`TrimError` if the residual norm stays above ``tol``.
    """
    lc = get_launch(launch)
    if overrides:
        lc = LaunchCondition(**{**asdict(lc), **overrides})
    x = np.array([math.radians(4.0), math.radians(-5.0), 0.0])
    step = 1e-7
    r = residuals(sim, lc, x)
    for iteration in range(1, max_iter + 1):
        jac = np.empty((3, 3))
        for j in range(3):
            dx = np.zeros(3)
            dx[j] = step
            jac[:, j] = (residuals(sim, lc, x + dx)[:3] - r[:3]) / step
        if not np.all(np.isfinite(jac)):
            break
        delta = np.linalg.solve(jac, -r[:3])
        # Damping keeps early steps inside the tables' range and the fins inside their travel.
        scale = min(1.0, float(np.min(_MAX_STEP / np.maximum(np.abs(delta), 1e-12))))
        x = x + scale * delta
        r = residuals(sim, lc, x)
        if not np.all(np.isfinite(r)):
            break
        if np.linalg.norm(r[:3]) < tol:
            return _result(sim, lc, x, r, iteration)
    raise TrimError(
        f"no steady glide at {lc.name} (h {lc.altitude_ft:.0f} ft, Mach {lc.mach:.3f}): "
        f"residual {np.linalg.norm(r[:3]):.3g} after {max_iter} iterations, alpha "
        f"{math.degrees(x[0]):.2f} deg, pitch command {x[2]:.3f}"
    )


def _result(sim: GliderSim, lc: LaunchCondition, x: np.ndarray, r: np.ndarray, iterations: int) -> TrimResult:
    rcf, lcf = mix(x[2], 0.0)
    lift, drag = sim.get(prop.LIFT_LBS), sim.get(prop.DRAG_LBS)
    return TrimResult(
        launch=lc.name, altitude_ft=lc.altitude_ft, mach=lc.mach,
        alpha_deg=math.degrees(x[0]), theta_deg=math.degrees(sim.get(prop.STATE[4].name)),
        gamma_deg=math.degrees(x[1]), l_over_d=lift / drag, pitch_cmd_norm=float(x[2]),
        rcf_cmd_norm=float(rcf), lcf_cmd_norm=float(lcf),
        rcf_deg=math.degrees(sim.get(prop.RCF_POS_RAD)), lcf_deg=math.degrees(sim.get(prop.LCF_POS_RAD)),
        residual=float(np.linalg.norm(r[:3])), lateral_residual=float(np.linalg.norm(r[3:])),
        iterations=iterations,
    )
