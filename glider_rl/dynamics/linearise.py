"""Finite-difference linearisation of JSBSim's glider dynamics about a trim, and its modes.

``jsbsim.FGLinearization`` reads engine 0 and crashes on an engineless aircraft, so the
Jacobians are taken here by central differences of JSBSim's own state derivatives, each
evaluated by ``run_ic()`` at a perturbed state (actuators passed through: the fin inputs
are the normalised commands, without actuator lag).

    x = [U, V, W, phi, theta, psi, P, Q, R, h, P_N, P_E]   (eq. 2; ft/s, rad, rad/s, ft)
    u = [RCF, LCF]                                          (eq. 3; normalised, [-1, 1])
    dx/dt = A (x - x0) + B (u - u0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from glider_rl.dynamics.trim import TrimResult, trim_glide
from glider_rl.sim import properties as prop
from glider_rl.sim.launch import LaunchCondition, get_launch
from glider_rl.sim.properties import STATE_NAMES
from glider_rl.sim.simulator import GliderSim, launch_ic

INPUT_NAMES = ("RCF", "LCF")
LONGITUDINAL = ("U", "W", "Q", "theta")
LATERAL = ("V", "P", "R", "phi")
_STEPS = np.array([0.05, 0.05, 0.05, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1.0, 1.0, 1.0])
_INPUT_STEP = 1e-3


@dataclass(frozen=True)
class LinearModel:
    """A, B about (x0, u0) with named states and inputs."""

    A: np.ndarray
    B: np.ndarray
    x0: np.ndarray
    u0: np.ndarray
    state_names: tuple[str, ...] = STATE_NAMES
    input_names: tuple[str, ...] = INPUT_NAMES

    def sub(self, names: tuple[str, ...]) -> np.ndarray:
        """The square block of A for the named states."""
        idx = [self.state_names.index(n) for n in names]
        return self.A[np.ix_(idx, idx)]


@dataclass(frozen=True)
class Mode:
    """One dynamic mode: eigenvalue, damping ratio, natural frequency and period."""

    name: str
    real: float
    imag: float

    @property
    def wn(self) -> float:
        return math.hypot(self.real, self.imag)

    @property
    def damping(self) -> float:
        return -self.real / self.wn if self.wn > 0 else 1.0

    @property
    def period_s(self) -> float:
        return 2 * math.pi / abs(self.imag) if self.imag else math.inf

    @property
    def stable(self) -> bool:
        return self.real < 0

    def as_dict(self) -> dict:
        period = self.period_s if math.isfinite(self.period_s) else None
        return {"name": self.name, "real": self.real, "imag": self.imag, "damping": self.damping,
                "wn_rad_s": self.wn, "period_s": period, "stable": self.stable}


def derivatives(sim: GliderSim, lc_ic: dict[str, float], x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """JSBSim's dx/dt of the 12-state at state ``x`` and fin commands ``u``."""
    ic = dict(lc_ic)
    ic.update({
        prop.IC_H_SL_FT: x[9],
        prop.IC_PHI_RAD: x[3], prop.IC_THETA_RAD: x[4], prop.IC_PSI_TRUE_RAD: x[5],
        prop.IC_U_FPS: x[0], prop.IC_V_FPS: x[1], prop.IC_W_FPS: x[2],
        prop.IC_P_RAD_SEC: x[6], prop.IC_Q_RAD_SEC: x[7], prop.IC_R_RAD_SEC: x[8],
    })
    for key in (prop.IC_MACH, prop.IC_ALPHA_RAD, prop.IC_BETA_RAD, prop.IC_GAMMA_RAD):
        ic.pop(key)
    sim.initialise(ic, (float(u[0]), float(u[1])))
    return np.array([sim.get(name) for name in (
        prop.UDOT_FT_SEC2, prop.VDOT_FT_SEC2, prop.WDOT_FT_SEC2,
        prop.PHI_DOT_RAD_SEC, prop.THETA_DOT_RAD_SEC, prop.PSI_DOT_RAD_SEC,
        prop.PDOT_RAD_SEC2, prop.QDOT_RAD_SEC2, prop.RDOT_RAD_SEC2,
        prop.H_DOT_FPS, prop.V_NORTH_FPS, prop.V_EAST_FPS,
    )])


def linearise(sim: GliderSim, launch: str | LaunchCondition, **overrides: float) -> tuple[TrimResult, LinearModel]:
    """Trim at a launch condition (``overrides`` as for :func:`trim_glide`) and linearise there."""
    trim = trim_glide(sim, launch, **overrides)
    x0 = sim.state()
    u0 = np.array([trim.rcf_cmd_norm, trim.lcf_cmd_norm])
    return trim, linearise_at(sim, get_launch(launch), x0, u0)


def linearise_at(sim: GliderSim, launch: LaunchCondition, x0: np.ndarray, u0: np.ndarray) -> LinearModel:
    """A, B by central differences about any state and fin command (not only a trim: an affine term is left out).

    ``launch`` supplies what the 12-state does not fix (latitude, terrain); the sim is left at ``x0, u0``.
    """
    base_ic = launch_ic(launch)
    n, m = len(x0), len(u0)
    A, B = np.zeros((n, n)), np.zeros((n, m))
    for j in range(n):
        dx = np.zeros(n)
        dx[j] = _STEPS[j]
        A[:, j] = (derivatives(sim, base_ic, x0 + dx, u0) - derivatives(sim, base_ic, x0 - dx, u0)) / (2 * _STEPS[j])
    for j in range(m):
        du = np.zeros(m)
        du[j] = _INPUT_STEP
        B[:, j] = (derivatives(sim, base_ic, x0, u0 + du) - derivatives(sim, base_ic, x0, u0 - du)) / (2 * _INPUT_STEP)
    derivatives(sim, base_ic, x0, u0)  # leave the sim at the linearisation point
    return LinearModel(A=A, B=B, x0=np.asarray(x0, dtype=float).copy(), u0=np.asarray(u0, dtype=float).copy())


def modes(model: LinearModel) -> list[Mode]:
    """Short period, phugoid, roll, spiral and Dutch roll from the decoupled subsystems."""
    lon = sorted(np.linalg.eigvals(model.sub(LONGITUDINAL)), key=abs)
    lat = np.linalg.eigvals(model.sub(LATERAL))
    lon_complex = [e for e in lon if e.imag > 0]
    named: list[Mode] = []
    if len(lon_complex) == 2:
        named += [_mode("short period", lon_complex[1]), _mode("phugoid", lon_complex[0])]
    else:  # overdamped pairs: name by magnitude
        named += [_mode(f"longitudinal {i + 1}", e) for i, e in enumerate(lon) if e.imag >= 0]
    lat_complex = [e for e in lat if e.imag > 0]
    lat_real = sorted((e for e in lat if abs(e.imag) < 1e-12), key=lambda e: abs(e.real))
    if lat_complex:
        named.append(_mode("Dutch roll", lat_complex[0]))
    if len(lat_real) == 2:
        named += [_mode("roll", lat_real[1]), _mode("spiral", lat_real[0])]
    else:
        named += [_mode(f"lateral {i + 1}", e) for i, e in enumerate(lat_real)]
    return named


def _mode(name: str, eig: complex) -> Mode:
    return Mode(name, float(eig.real), float(abs(eig.imag)))
