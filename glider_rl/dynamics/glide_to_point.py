"""The glide to a ground point: the footprint's turning point mass, from any state to an aim point.

Model-predictive guidance (``controllers.guidance``) re-solves this problem from the sensed state
every few seconds. The model is the footprint's (:func:`~glider_rl.dynamics.footprint.turning_dynamics`:
heading, bank as a second control, the turn's load factor on the polar), in the launch's course
frame (x along the course, y right, psi off it), in a steady wind that is a parameter (the
guidance's estimate). From the state ``x0`` it minimises

    J = |p(t_f) - p_aim|^2 / miss_scale^2
        + (1/n) sum_k [ (mu_k / bank_scale)^2 + speed_weight ((V_k - V_bg(h_k)) / V_bg(h_k))^2
                 + alpha_weight (alpha_k - alpha_bg(h_k))^2 ]

subject to h(t_f) = ``reserve_ft``, the polar's alpha and Mach spans, |mu| <= ``max_bank_deg`` and a turn rate
of at most ``max_turn_rate_dps``. The miss is a cost, not a constraint, so an aim point out of
reach still gives a plan (the nearest touchdown) rather than an infeasible problem. The speed
term holds the plan near the speed for best glide ``V_bg(h)``, which the inner loop (``lqr-glide``)
flies: the surplus energy is burnt by turning, which the LQR's course hold can follow, rather than
by speed, which it does not command. Direct collocation (the limit's degree-3 Radau) on ``nodes``
intervals; each solve warm-starts from the previous plan shifted to the new start time.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from glider_rl.dynamics.footprint import STATE_SCALE, turning_dynamics
from glider_rl.dynamics.optimal import DEGREE, radau

if TYPE_CHECKING:
    from glider_rl.dynamics.polar import Polar

_PLAN_VARIABLES = ("X", "Xc", "U", "M", "tf")


@dataclass(frozen=True)
class PlannerConfig:
    """The problem's discretisation, weights and limits."""

    nodes: int = 40
    """Collocation intervals over the rest of the glide (fewer than the limit's 80: a plan lives a few seconds)."""
    miss_scale_ft: float = 30.0
    """A miss of this size costs as much as a whole glide at the bank scale."""
    bank_scale_deg: float = 30.0
    """The bank that costs 1 held over the whole glide."""
    speed_weight: float = 1000.0
    """The cost of flying 100 % off the best-glide speed (3 % off costs about a whole glide at the bank scale)."""
    alpha_weight: float = 10.0
    """The cost per deg^2 of alpha off the best glide's: the LQR holds its trim alpha, so the plan may not burn energy
    in a dive and a pull-up that the inner loop would not fly."""
    late_turn_weight: float = 9.0
    """A bank at the end of the plan costs ``1 + late_turn_weight`` times one at its start: the surplus is burnt
    early and the final approach is straight, where the model is surest and a re-plan can still correct it."""
    reserve_ft: float = 150.0
    """The plan arrives this high over the aim point: the margin that the flown glide spends where the point mass
    does not. The point mass pulls its path up out of the glide at the end, and turns coordinated; the LQR holds
    its trim alpha and speed to the ground and sinks faster in a turn. Chosen on three LC2 aim points (shares 0.3,
    0.6, 0.85 at bearings 120, 45, -60 deg), misses: 0 ft: 623 m at 0.6; 150 ft: 162, 59, 460 m; 200 ft: 146 m
    at 0.6."""
    max_bank_deg: float = 25.0
    """The largest planned bank: the LQR's course hold was designed straight."""
    max_turn_rate_dps: float = 1.0
    """The largest planned turn rate (about 23 deg of bank at 780 ft/s)."""
    tolerance: float = 1e-6
    """IPOPT's tol: a plan is flown for seconds and then replaced."""
    max_iterations: int = 300
    """IPOPT's iteration limit; a solve that stops there is reported as failed (the guidance keeps its last plan)."""


@dataclass(frozen=True)
class Plan:
    """A solved plan, unscaled: ``t_s`` from the plan's start and the state rows x, y, h ft, V ft/s, gamma, psi rad."""

    t_s: np.ndarray
    states: np.ndarray
    bank_rad: np.ndarray
    alpha_deg: np.ndarray
    solve_time_s: float
    iterations: int

    def at(self, t_s: float) -> np.ndarray:
        """The planned state ``t_s`` after the plan's start (held at the ends)."""
        return np.array([np.interp(t_s, self.t_s, row) for row in self.states])

    @property
    def touchdown_ft(self) -> tuple[float, float]:
        return float(self.states[0, -1]), float(self.states[1, -1])


class PlanningError(RuntimeError):
    """IPOPT did not converge on a plan."""


class GlideToPoint:
    """One collocation problem, re-solved from new states: the start, the aim point and the wind are parameters."""

    def __init__(self, polar: Polar, config: PlannerConfig | None = None) -> None:
        import casadi as ca

        self.cfg = cfg = config or PlannerConfig()
        n = cfg.nodes
        self.tau, C, D = radau()
        ode = turning_dynamics(polar)
        best, best_alpha = self._best_glide(polar)
        opti = self.opti = ca.Opti()
        X, Xc = opti.variable(6, n + 1), opti.variable(6, n * DEGREE)
        U, M, tf = opti.variable(1, n), opti.variable(1, n), opti.variable()
        self.x0, self.aim, self.wind = opti.parameter(6), opti.parameter(2), opti.parameter(2)
        dt = tf * 1000.0 / n
        rate = math.radians(cfg.max_turn_rate_dps)
        effort = 0
        for k in range(n):
            points = [X[:, k]] + [Xc[:, k * DEGREE + j] for j in range(DEGREE)]
            for j in range(1, DEGREE + 1):
                slope = sum(C[r, j] * points[r] for r in range(DEGREE + 1))
                rates, mach = ode(points[j], U[k], M[k], self.wind)
                opti.subject_to(slope == dt * rates)
                opti.subject_to(opti.bounded(polar.mach[0], mach, polar.mach[-1]))
                opti.subject_to(opti.bounded(-rate, rates[5], rate))
                opti.subject_to(points[j][2] >= 0.0)
            h, v = X[2, k] * STATE_SCALE[2], X[3, k] * STATE_SCALE[3]
            reference, alpha = best(h), best_alpha(h)
            speed = (v - reference) / reference
            late = 1.0 + cfg.late_turn_weight * (k / n) ** 2  # a turn costs more the later it is flown
            effort += (late * (M[k] / math.radians(cfg.bank_scale_deg)) ** 2 + cfg.speed_weight * speed**2
                       + cfg.alpha_weight * (U[k] - alpha) ** 2)
            opti.subject_to(X[:, k + 1] == sum(D[r] * points[r] for r in range(DEGREE + 1)))
        opti.subject_to(opti.bounded(polar.alpha_deg[0], U, polar.alpha_deg[-1]))
        bank = math.radians(cfg.max_bank_deg)
        opti.subject_to(opti.bounded(-bank, M, bank))
        opti.subject_to(X[:, 0] == self.x0 / STATE_SCALE)
        opti.subject_to(X[2, n] == cfg.reserve_ft / STATE_SCALE[2])
        opti.subject_to(opti.bounded(0.001, tf, 5.0))
        miss = ((X[0, n] * STATE_SCALE[0] - self.aim[0]) ** 2 + (X[1, n] * STATE_SCALE[1] - self.aim[1]) ** 2)
        opti.minimize(miss / cfg.miss_scale_ft**2 + effort / n)
        opti.solver("ipopt", {"print_time": False},
                    {"print_level": 0, "sb": "yes", "tol": cfg.tolerance, "max_iter": cfg.max_iterations})
        self.X, self.Xc, self.U, self.M, self.tf = X, Xc, U, M, tf
        self.best_glide_fps = best
        self._sound = (np.asarray(polar.altitude_ft), np.asarray(polar.sound_speed_fps))

    def sound_speed_fps(self, h_ft: float) -> float:
        """The polar's standard atmosphere: the speed of sound at an altitude (held beyond its table)."""
        return float(np.interp(h_ft, *self._sound))

    @staticmethod
    def _best_glide(polar: Polar):
        """The true airspeed (ft/s) and alpha (deg) of the best glide against altitude, linear CasADi interpolants."""
        import casadi as ca

        grid = np.linspace(polar.altitude_ft[0], polar.altitude_ft[-1], 25)
        points = [polar.best_glide(float(h)) for h in grid]
        speed = [p.mach * polar.atmosphere(float(h))[1] for p, h in zip(points, grid, strict=True)]
        tables = (ca.interpolant("best_glide_fps", "linear", [grid.tolist()], speed),
                  ca.interpolant("best_glide_alpha_deg", "linear", [grid.tolist()], [p.alpha_deg for p in points]))
        return tuple((lambda h, t=t: t(ca.fmin(ca.fmax(h, grid[0]), grid[-1]))) for t in tables)

    def solve(self, state: np.ndarray, aim_ft: tuple[float, float], wind_fps: tuple[float, float],
              previous: Plan | None = None, elapsed_s: float = 0.0) -> Plan:
        """The plan from ``state`` (x, y, h ft, V ft/s, gamma, psi rad, course frame) to ``aim_ft`` (x, y).

        Warm-started from ``previous`` shifted by ``elapsed_s``; with none, from a straight glide toward the aim.
        Raises :class:`PlanningError` when IPOPT does not converge.
        """
        self.opti.set_value(self.x0, state)
        self.opti.set_value(self.aim, aim_ft)
        self.opti.set_value(self.wind, wind_fps)
        guess = self._shifted(previous, elapsed_s) if previous is not None else self._straight(state, aim_ft)
        for name, value in guess.items():
            self.opti.set_initial(getattr(self, name), value)
        started = time.perf_counter()
        try:
            sol = self.opti.solve()
        except RuntimeError:
            stats = self.opti.stats()
            raise PlanningError(f"IPOPT found no plan ({stats.get('return_status', 'unknown status')} after "
                                f"{stats.get('iter_count', '?')} iterations)") from None
        elapsed = time.perf_counter() - started
        values = {name: np.atleast_1d(sol.value(getattr(self, name))) for name in _PLAN_VARIABLES}
        n, tf = self.cfg.nodes, float(values["tf"][0]) * 1000.0
        bank, alpha = (np.append(values[k], values[k][-1]) for k in ("M", "U"))  # per interval, held to its end
        return Plan(np.linspace(0.0, tf, n + 1), (values["X"].T * STATE_SCALE).T, bank, alpha, elapsed,
                    int(sol.stats()["iter_count"]))

    def _times(self, tf_s: float) -> tuple[np.ndarray, np.ndarray]:
        """The node and collocation times (s) of a plan of length ``tf_s``."""
        n = self.cfg.nodes
        nodes = np.linspace(0.0, tf_s, n + 1)
        colloc = np.concatenate([(k + self.tau[1:]) * tf_s / n for k in range(n)])
        return nodes, colloc

    def _shifted(self, plan: Plan, elapsed_s: float) -> dict[str, np.ndarray]:
        """The previous plan from ``elapsed_s`` on, resampled on the new mesh."""
        tf = max(plan.t_s[-1] - elapsed_s, 1.0)
        nodes, colloc = self._times(tf)

        def states(t: np.ndarray) -> np.ndarray:
            return np.vstack([np.interp(t + elapsed_s, plan.t_s, row) for row in plan.states]) / STATE_SCALE[:, None]

        mid = nodes[:-1] + 0.5 * tf / self.cfg.nodes + elapsed_s
        return {"X": states(nodes), "Xc": states(colloc), "U": np.interp(mid, plan.t_s, plan.alpha_deg),
                "M": np.interp(mid, plan.t_s, plan.bank_rad), "tf": tf / 1000.0}

    def _straight(self, state: np.ndarray, aim_ft: tuple[float, float]) -> dict[str, np.ndarray]:
        """A straight glide at constant speed and path angle from the state to the ground over the aim point."""
        x, y, h, v = (float(s) for s in state[:4])
        bearing = math.atan2(aim_ft[1] - y, aim_ft[0] - x)
        run = max(math.hypot(aim_ft[0] - x, aim_ft[1] - y), 1.0)
        gamma = -math.atan2(h, run)
        tf = math.hypot(run, h) / v
        nodes, colloc = self._times(tf)

        def states(t: np.ndarray) -> np.ndarray:
            s = t / tf
            rows = [x + s * run * math.cos(bearing), y + s * run * math.sin(bearing), h * (1.0 - s),
                    np.full_like(s, v), np.full_like(s, gamma), np.full_like(s, bearing)]
            return np.vstack(rows) / STATE_SCALE[:, None]

        return {"X": states(nodes), "Xc": states(colloc), "U": np.full(self.cfg.nodes, 2.0),
                "M": np.zeros(self.cfg.nodes), "tf": tf / 1000.0}
