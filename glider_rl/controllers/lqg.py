"""LQG: the scheduled LQR of ``controllers.lqr`` behind a Kalman filter designed on the sensor model.

At each design point the LQR's continuous model ``dz' = A dz + B du`` is held over the control
step (zero-order hold, ``dt`` = 0.1 s), and ``control.dlqe`` gives the steady-state Kalman filter of

    dz_{k+1} = Ad dz_k + Bd du_k + w_k,    m_k = dz_k + v_k,    w ~ N(0, Qn),  v ~ N(0, Rn),

with every regulated state measured (the observation holds them all). ``Rn`` is the sensor
class's noise (``glider_rl.envs.sensors.SENSOR_CLASS``, the ``moderate`` level: the design point
a classical engineer would take from the data sheets), ``Qn`` a fraction of each state's Bryson
limit per step (what turbulence and model error move it by). Biases and lags are not modelled,
as a first design would not. The law is the LQR's on the filtered estimate,

    dz^-_k = Ad dz_{k-1} + Bd du_{k-1},   dz_k = dz^-_k + M (m_k - dz^-_k),   u_k = u0 - K dz_k,

with ``M = P (P + Rn)^-1`` the current-estimate gain from the filter's prior covariance ``P``.
``K``, ``M``, ``Ad``, ``Bd``, ``z0`` and ``u0`` are interpolated in the LQR's schedule variable.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np
from scipy.linalg import expm

from glider_rl.controllers.lqr import LQRController, make_lqr
from glider_rl.envs.sensors import SENSOR_CLASS

LQG_OF = {"lqg-glide": "lqr-glide", "lqg-optimal": "lqr-optimal"}  # each LQG and the LQR it filters for
_CHANNEL = {"y": "P_E", "y_int": "P_E"}  # the cross-range is read from the GNSS position; the rest by name


@dataclass(frozen=True)
class KalmanDesign:
    """The filter's weights: process noise per step as a fraction of each state's Bryson limit."""

    process_fraction: float = 0.05
    dt_s: float = 0.1  # the env's 10 Hz control rate


def _discrete(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    n, m = B.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = A, B
    held = expm(block * dt)
    return held[:n, :n], held[:n, n:]


def _measurement_noise(states: Sequence[str], dt: float) -> np.ndarray:
    sd = np.array([SENSOR_CLASS[_CHANNEL.get(s, s)].noise_sd for s in states])
    if "y_int" in states:  # the controller's own integral of the measured cross-range
        sd[list(states).index("y_int")] *= dt
    return np.diag(sd**2)


class LQGController:
    """A :class:`~glider_rl.controllers.lqr.LQRController` whose law acts on a Kalman estimate (a ``Policy``)."""

    def __init__(self, lqr: LQRController, design: KalmanDesign | None = None) -> None:
        self.lqr, self.design = lqr, design or KalmanDesign()
        dt = self.design.dt_s
        limits = lqr.points[0].Q.diagonal() ** -0.5  # Bryson's limits, the LQR's own
        Qn = np.diag((self.design.process_fraction * limits) ** 2)
        Rn = _measurement_noise(lqr.states, dt)
        Ad, Bd, M = [], [], []
        for point in lqr.points:
            a, b = _discrete(point.A, point.B, dt)
            _, P, _ = control.dlqe(a, np.eye(len(a)), np.eye(len(a)), Qn, Rn)
            Ad.append(a)
            Bd.append(b)
            M.append(P @ np.linalg.inv(P + Rn))
        self._tables = [np.stack(t) for t in (Ad, Bd, M)]
        self._deltas = [np.diff(t, axis=0, append=t[-1:]) for t in self._tables]
        self.reset()

    def reset(self) -> None:
        self.lqr.reset()
        self._estimate: np.ndarray | None = None
        self._du = np.zeros(2)

    def steer(self, course_rad: float, through_ft: tuple[float, float] | None = None) -> None:
        """:meth:`LQRController.steer` of the LQR inside; the filter sees the new course error as a measurement."""
        self.lqr.steer(course_rad, through_ft)

    def hold_path(self, gamma_rad: float | None, alpha_offset_rad: float = 0.0) -> None:
        """:meth:`LQRController.hold_path` of the LQR inside (the filter estimates about the moved reference)."""
        self.lqr.hold_path(gamma_rad, alpha_offset_rad)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        z, value = self.lqr.regulated(obs)
        i, f = self.lqr.segment(value)  # the LQR's own interpolation of its schedule, for its gains and the filter's
        K, z0, u0 = self.lqr.gains_at(i, f)
        Ad, Bd, M = (t[i] + f * d[i] for t, d in zip(self._tables, self._deltas, strict=True))
        measured = np.array(z) - z0
        if self._estimate is None:
            self._estimate = measured
        else:
            prior = Ad @ self._estimate + Bd @ self._du
            self._estimate = prior + M @ (measured - prior)
        u = np.clip(u0 - K @ self._estimate, -1.0, 1.0)
        self._du = u - u0
        return u.astype(np.float32)


def make_controller(name: str, launch, sim=None, course_deg: float | None = None, wind=None,
                    design: KalmanDesign | None = None) -> LQRController | LQGController:
    """A baseline by name: an LQR variant (``controllers.lqr.make_lqr``), or an LQG (``LQG_OF``) over its LQR."""
    if name in LQG_OF:
        return LQGController(make_lqr(LQG_OF[name], launch, sim=sim, course_deg=course_deg, wind=wind), design)
    return make_lqr(name, launch, sim=sim, course_deg=course_deg, wind=wind)
