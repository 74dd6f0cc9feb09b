"""What a controller observes: the true state through air data, an IMU and AHRS, GPS and a barometric altimeter.

Each channel is read at the control rate as

    y_k = q round((l_k + n_k) / q),   l_k = l_{k-1} + (1 - exp(-dt / tau)) (x_k + b - l_{k-1}),

with ``x`` the truth, ``b`` a bias drawn once per episode (N(0, bias_sd)), ``l`` a first-order
lag of time constant ``tau`` (started at ``x_0 + b``), ``n`` white Gaussian noise N(0, noise_sd)
and ``q`` the quantum. An uncertainty level (``glider_rl.sim.uncertainty``) multiplies all four
figures of every channel by its ``sensor_scale`` (0 at ``none``: the truth, bit for bit; 1 at
``moderate``: the sensor class below; 2 at ``severe``). Angles wrap (roll in (-pi, pi], heading
in [0, 2 pi)).

The class is a GNSS-aided MEMS navigation set with a five-hole air-data probe, as a small glide
vehicle carries (SENSORS in AERO.md gives the figures' sources). The model is Python, not
JSBSim's ``<sensor>`` components: those draw their noise from the generator that JSBSim's
Milspec turbulence draws from, so switching a sensor on changes the turbulence a seed flies
(measured: the same seed's V at 30 s, 11.3 ft/s without a noisy alpha sensor, -7.1 with one),
and their figures are constants of the XML, so a level would need a copy of the file. Here
the noise has its own seeded stream (``Draw.sensor_seed``): every controller of a run, at every
level, flies the same air.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

CHANNELS = ("U", "V", "W", "phi", "theta", "psi", "P", "Q", "R", "h", "P_N", "P_E", "alpha", "beta", "mach",
            "v_north", "v_east")
_PHI, _PSI = CHANNELS.index("phi"), CHANNELS.index("psi")


@dataclass(frozen=True)
class Channel:
    """One channel's errors at ``sensor_scale`` 1, in the observation's units (ft, ft/s, rad, rad/s)."""

    noise_sd: float
    bias_sd: float
    lag_s: float
    quantum: float


_DEG = math.pi / 180.0
# GNSS/INS velocity in body axes, attitude, gyro rates, baro altitude, GNSS position, vanes, Mach, GNSS velocity
SENSOR_CLASS: dict[str, Channel] = {
    "U": Channel(1.0, 0.5, 0.0, 0.01),
    "V": Channel(1.0, 0.5, 0.0, 0.01),
    "W": Channel(1.0, 0.5, 0.0, 0.01),
    "phi": Channel(0.1 * _DEG, 0.1 * _DEG, 0.0, 0.01 * _DEG),
    "theta": Channel(0.1 * _DEG, 0.1 * _DEG, 0.0, 0.01 * _DEG),
    "psi": Channel(0.3 * _DEG, 0.3 * _DEG, 0.0, 0.01 * _DEG),
    "P": Channel(0.13 * _DEG, 0.05 * _DEG, 0.0, 0.01 * _DEG),
    "Q": Channel(0.13 * _DEG, 0.05 * _DEG, 0.0, 0.01 * _DEG),
    "R": Channel(0.13 * _DEG, 0.05 * _DEG, 0.0, 0.01 * _DEG),
    "h": Channel(10.0, 30.0, 0.1, 1.0),
    "P_N": Channel(7.0, 3.0, 0.1, 0.03),
    "P_E": Channel(7.0, 3.0, 0.1, 0.03),
    "alpha": Channel(0.25 * _DEG, 0.5 * _DEG, 0.05, 0.09 * _DEG),
    "beta": Channel(0.25 * _DEG, 0.5 * _DEG, 0.05, 0.09 * _DEG),
    "mach": Channel(0.002, 0.005, 0.05, 0.0005),
    "v_north": Channel(0.3, 0.1, 0.1, 0.01),
    "v_east": Channel(0.3, 0.1, 0.1, 0.01),
}


class Sensors:
    """The sensor set of one episode: :meth:`start` draws its biases, :meth:`read` gives one sample of every channel.

    At ``scale`` 0 the sensors are perfect and are not read (:attr:`perfect`): the env observes the truth.
    """

    def __init__(self, dt_s: float, spec: dict[str, Channel] | None = None) -> None:
        spec = spec or SENSOR_CLASS
        self.dt_s = dt_s
        self._noise = np.array([spec[c].noise_sd for c in CHANNELS])
        self._bias_sd = np.array([spec[c].bias_sd for c in CHANNELS])
        self._lag = np.array([spec[c].lag_s for c in CHANNELS])
        self._quantum = np.array([spec[c].quantum for c in CHANNELS])
        self.scale = 0.0
        self._rng = np.random.default_rng(0)
        self._bias = np.zeros(len(CHANNELS))
        self._state: np.ndarray | None = None
        self._blend = np.ones(len(CHANNELS))

    @property
    def perfect(self) -> bool:
        return self.scale == 0.0

    def start(self, scale: float, seed: int) -> None:
        """A new episode with sensors ``scale`` times the class, their biases and noise drawn from ``seed``."""
        if not (math.isfinite(scale) and scale >= 0.0):
            raise ValueError(f"sensor scale must be a non-negative number, got {scale}")
        self.scale = float(scale)
        self._rng = np.random.default_rng(seed)
        self._bias = self.scale * self._bias_sd * self._rng.standard_normal(len(CHANNELS))
        tau = self.scale * self._lag
        self._blend = np.where(tau > 0, -np.expm1(-self.dt_s / np.where(tau > 0, tau, 1.0)), 1.0)
        self._state = None

    def read(self, truth: np.ndarray) -> np.ndarray:
        """One reading at the control rate of the truth ``truth`` (CHANNELS' order); the first starts the lags."""
        target = np.asarray(truth, dtype=float) + self._bias
        if self._state is None:
            self._state = target
        else:
            step = target - self._state
            for i in (_PHI, _PSI):  # the lag follows an angle across its wrap
                step[i] = math.remainder(step[i], 2.0 * math.pi)
            self._state = self._state + self._blend * step
        y = self._state + self.scale * self._noise * self._rng.standard_normal(len(CHANNELS))
        q = self.scale * self._quantum
        y = np.where(q > 0, np.round(y / np.where(q > 0, q, 1.0)) * q, y)
        y[_PHI] = math.remainder(y[_PHI], 2.0 * math.pi)
        y[_PSI] = y[_PSI] % (2.0 * math.pi)
        return y
