"""The glide to a ground point: the inner loop's own glide, turned, from any state to an aim point.

Model-predictive guidance (``controllers.guidance``) re-solves this problem from the sensed state
every few seconds. Its model is the glide that the guidance's inner loop (``lqr-glide``) really
flies, as tables flown once in JSBSim (:class:`GlideTables`): against the energy height
``E = h + V^2 / 2g`` (the LQR holds its speed schedule, so ``E`` fixes the speed), the horizontal
speed ``v(E)`` and the energy rate ``s(E)`` of its straight glide, and the factor ``c(E)`` by which
a turn raises that rate:

    dx/dt   = v(E) cos psi + w_x        along the launch course (ft)
    dy/dt   = v(E) sin psi + w_y        across it, positive right
    dE/dt   = -s(E) (1 + c(E) tan^2 mu),   tan mu = r v(E) / g
    dpsi/dt = r                         the turn rate, the control

(``psi`` the heading in the air mass off the course; ``w`` the steady wind). A coordinated point
mass at its best L/D has ``c = 1/2`` (the induced drag grows with the load factor squared). The
flown LQR's at LC2 (``controllers.guidance.flown_glide_tables``, 1.5 deg/s, 250 ft bands) is
0.60-0.67 up to 29,000 ft of energy height and rises to 1.6 around 35,000 ft, where the glide is
near Mach 0.8; in 10,000 ft bands at 0.5, 1.0 and 1.5 deg/s it changed little with the turn rate,
so the form holds. From the state ``x0`` it minimises

    J = |p(t_f) - p_aim|^2 / miss_scale^2 + (1/n) sum_k (1 + c_late (k/n)^2) (r_k / r_max)^2

subject to ``E(t_f)`` = the straight glide's touchdown energy plus ``reserve_ft`` and
``|r| <= max_turn_rate_dps``. The miss is a cost, not a constraint, so an aim point out of reach
still gives a plan (the nearest touchdown) rather than an infeasible problem; the late-turn weight
burns the surplus early and leaves a straight final approach, where a re-plan can still correct
the model. Direct collocation (the range limit's degree-3 Radau) on ``nodes`` intervals with the
turn rate constant over each; each solve warm-starts from the previous plan shifted to the new
start time.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from glider_rl.common.units import G0_FT_S2
from glider_rl.dynamics.optimal import DEGREE, radau

_SCALE = np.array([1.0e5, 1.0e5, 1.0e4, 1.0])  # x, y, E ft, psi rad: decision variables are O(1)
_PLAN_VARIABLES = ("X", "Xc", "U", "tf")


@dataclass(frozen=True)
class GlideTables:
    """The inner loop's glide, flown: against the energy height ``energy_ft`` (ascending), the horizontal speed
    ``speed_fps`` and the energy rate ``energy_rate_fps`` (positive: lost per second) of the straight glide, and the
    turn factor ``turn_factor`` (see the module docstring). ``touchdown_energy_ft`` is the straight glide's at
    the ground."""

    energy_ft: np.ndarray
    speed_fps: np.ndarray
    energy_rate_fps: np.ndarray
    turn_factor: np.ndarray
    touchdown_energy_ft: float


@dataclass(frozen=True)
class PlannerConfig:
    """The problem's discretisation, weights and limits."""

    nodes: int = 40
    """Collocation intervals over the rest of the glide (fewer than the limit's 80: a plan lives a few seconds)."""
    miss_scale_ft: float = 10.0
    """A miss of this size costs as much as a whole glide at the largest turn rate."""
    late_turn_weight: float = 9.0
    """A turn at the end of the plan costs ``1 + late_turn_weight`` times one at its start: the surplus is burnt
    early and the final approach is straight."""
    max_turn_rate_dps: float = 1.5
    """The largest planned turn rate (33 deg of bank at 780 ft/s; the turn factor is flown at it). Against 1.0 on
    20 calm tuning runs (seed 300): CEP50 48 and 55 m at LC1 and LC2 against 76 and 52 m; an aim point behind at
    79 % of the footprint missed by 55 m against 7.9 km (the wider turn back cannot reach it). In turbulence 1.0 did
    not keep the LQR inside the envelope either (50 and 83 % reached the ground on six tuning runs per launch)."""
    reserve_ft: float = 0.0
    """The plan touches down with this much energy height to spare."""
    tolerance: float = 1e-6
    """IPOPT's tol: a plan is flown for seconds and then replaced."""
    max_iterations: int = 300
    """IPOPT's iteration limit; a solve that stops there is reported as failed (the guidance keeps its last plan)."""


@dataclass(frozen=True)
class Plan:
    """A solved plan: ``t_s`` from the plan's start, the state rows x, y ft, E ft, psi rad, and the turn rate."""

    t_s: np.ndarray
    states: np.ndarray
    turn_rate_rad_s: np.ndarray
    solve_time_s: float
    iterations: int

    @property
    def touchdown_ft(self) -> tuple[float, float]:
        return float(self.states[0, -1]), float(self.states[1, -1])

    def heading_at(self, t_s: float) -> float:
        """The planned heading (rad off the course) ``t_s`` after the plan's start, held at the ends."""
        return float(np.interp(t_s, self.t_s, self.states[3]))


class PlanningError(RuntimeError):
    """IPOPT did not converge on a plan."""


class GlideToPoint:
    """One collocation problem, re-solved from new states: the start, the aim point and the wind are parameters."""

    def __init__(self, tables: GlideTables, config: PlannerConfig | None = None) -> None:
        import casadi as ca

        self.cfg = cfg = config or PlannerConfig()
        self.tables = tables
        n = cfg.nodes
        self.tau, C, D = radau()
        ode = self._dynamics(tables)
        opti = self.opti = ca.Opti()
        X, Xc = opti.variable(4, n + 1), opti.variable(4, n * DEGREE)
        U, tf = opti.variable(1, n), opti.variable()
        self.x0, self.aim, self.wind = opti.parameter(4), opti.parameter(2), opti.parameter(2)
        rate = math.radians(cfg.max_turn_rate_dps)
        dt = tf * 1000.0 / n
        effort = 0
        for k in range(n):
            points = [X[:, k]] + [Xc[:, k * DEGREE + j] for j in range(DEGREE)]
            for j in range(1, DEGREE + 1):
                slope = sum(C[r, j] * points[r] for r in range(DEGREE + 1))
                opti.subject_to(slope == dt * ode(points[j], U[k], self.wind))
            opti.subject_to(X[:, k + 1] == sum(D[r] * points[r] for r in range(DEGREE + 1)))
            effort += (1.0 + cfg.late_turn_weight * (k / n) ** 2) * (U[k] / rate) ** 2
        opti.subject_to(opti.bounded(-rate, U, rate))
        opti.subject_to(X[:, 0] == self.x0 / _SCALE)
        opti.subject_to(X[2, n] == (tables.touchdown_energy_ft + cfg.reserve_ft) / _SCALE[2])
        opti.subject_to(opti.bounded(0.001, tf, 5.0))
        miss = (X[0, n] * _SCALE[0] - self.aim[0]) ** 2 + (X[1, n] * _SCALE[1] - self.aim[1]) ** 2
        opti.minimize(miss / cfg.miss_scale_ft**2 + effort / n)
        opti.solver("ipopt", {"print_time": False},
                    {"print_level": 0, "sb": "yes", "tol": cfg.tolerance, "max_iter": cfg.max_iterations})
        self.X, self.Xc, self.U, self.tf = X, Xc, U, tf

    @staticmethod
    def _dynamics(tables: GlideTables):
        """d(state/scale)/dt of (state/scale, turn rate, wind): the tables as linear interpolants in E."""
        import casadi as ca

        grid = [tables.energy_ft.tolist()]
        speed, loss, factor = (ca.interpolant(name, "linear", grid, values) for name, values in (
            ("speed_fps", tables.speed_fps), ("energy_rate_fps", tables.energy_rate_fps),
            ("turn_factor", tables.turn_factor)))
        xs, r, wind = ca.MX.sym("xs", 4), ca.MX.sym("r"), ca.MX.sym("wind", 2)
        energy = ca.fmin(ca.fmax(xs[2] * _SCALE[2], tables.energy_ft[0]), tables.energy_ft[-1])
        psi, v = xs[3] * _SCALE[3], speed(energy)
        rates = ca.vertcat(v * ca.cos(psi) + wind[0], v * ca.sin(psi) + wind[1],
                           -loss(energy) * (1.0 + factor(energy) * (r * v / G0_FT_S2) ** 2), r)
        return ca.Function("turned_glide", [xs, r, wind], [rates / _SCALE])

    def solve(self, state: np.ndarray, aim_ft: tuple[float, float], wind_fps: tuple[float, float],
              previous: Plan | None = None, elapsed_s: float = 0.0) -> Plan:
        """The plan from ``state`` (x, y ft, E ft, psi rad, in the course frame) to ``aim_ft`` (x, y).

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
        tf = float(values["tf"][0]) * 1000.0
        return Plan(np.linspace(0.0, tf, self.cfg.nodes + 1), (values["X"].T * _SCALE).T,
                    np.append(values["U"], values["U"][-1]), elapsed, int(sol.stats()["iter_count"]))

    def _times(self, tf_s: float) -> tuple[np.ndarray, np.ndarray]:
        """The node and collocation times (s) of a plan of length ``tf_s``."""
        n = self.cfg.nodes
        return np.linspace(0.0, tf_s, n + 1), np.concatenate([(k + self.tau[1:]) * tf_s / n for k in range(n)])

    def _shifted(self, plan: Plan, elapsed_s: float) -> dict[str, np.ndarray]:
        """The previous plan from ``elapsed_s`` on, resampled on the new mesh."""
        tf = max(plan.t_s[-1] - elapsed_s, 1.0)
        nodes, colloc = self._times(tf)

        def states(t: np.ndarray) -> np.ndarray:
            return np.vstack([np.interp(t + elapsed_s, plan.t_s, row) for row in plan.states]) / _SCALE[:, None]

        mid = nodes[:-1] + 0.5 * tf / self.cfg.nodes + elapsed_s
        return {"X": states(nodes), "Xc": states(colloc), "U": np.interp(mid, plan.t_s, plan.turn_rate_rad_s),
                "tf": tf / 1000.0}

    def _straight(self, state: np.ndarray, aim_ft: tuple[float, float]) -> dict[str, np.ndarray]:
        """A straight glide from the state toward the aim point, at the tables' mean speed, to touchdown energy."""
        x, y, energy = (float(s) for s in state[:3])
        t = self.tables
        bearing = math.atan2(aim_ft[1] - y, aim_ft[0] - x)
        mean_rate = float(np.mean(t.energy_rate_fps))
        tf = max(energy - t.touchdown_energy_ft, 1.0) / mean_rate
        run = float(np.mean(t.speed_fps)) * tf
        nodes, colloc = self._times(tf)

        def states(times: np.ndarray) -> np.ndarray:
            s = times / tf
            rows = [x + s * run * math.cos(bearing), y + s * run * math.sin(bearing),
                    energy + s * (t.touchdown_energy_ft - energy), np.full_like(s, bearing)]
            return np.vstack(rows) / _SCALE[:, None]

        return {"X": states(nodes), "Xc": states(colloc), "U": np.zeros(self.cfg.nodes), "tf": tf / 1000.0}
