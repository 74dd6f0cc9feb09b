"""The JSBSim wrapper: one FGFDMExec flying the glider, stepped at 120 Hz, read as eq. (2)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import jsbsim
import numpy as np

from glider_rl.common.units import ft_per_rad
from glider_rl.sim import properties as prop
from glider_rl.sim.assets import AIRCRAFT_NAME, AircraftNotFoundError, aircraft_xml, jsbsim_root, stock_scripts
from glider_rl.sim.launch import LaunchCondition, get_launch
from glider_rl.sim.uncertainty import ModelError

SIM_RATE_HZ = 120.0  # Sec. 2.1 leaves it open; JSBSim's customary rate
NEAR_GROUND_FT = 30.0  # below this, contacts are watched every frame (wing tips are within 1 ft of the cg)
# below this, JSBSim's Milspec turbulence is held off: its roll gust filter, xi_p = (1 - T/tau_p) xi_p + ... (Yeager
# 1998 eq. 33, FGWinds::Turbulence), diverges once tau_p = sqrt(L_w b)/(2.6 V) falls under half a frame T/2, and
# with L_w = max(h, 10 ft) that is below 11 ft at 620 ft/s and below 29 ft at 1,000 ft/s: the roll rate then
# runs away in the last frames before touchdown (1,941 deg/s at 2.5 ft in one severe glide)
TURBULENCE_FLOOR_FT = NEAR_GROUND_FT
MAX_DESCENT_FPS = 3_500.0  # over any speed inside the observation bounds: U, V, W within 2,000 ft/s, 2000 sqrt(3)


class SimulationError(RuntimeError):
    """JSBSim refused the aircraft or an initial condition."""


class GliderSim:
    """Owns one ``jsbsim.FGFDMExec`` loaded with the glider.

    The 12-state vector of eq. (2) is ``[U, V, W, phi, theta, psi, P, Q, R, h, P_N, P_E]`` in
    ft/s, rad, rad/s and ft; P_N and P_E are ft north and east of the launch point. Fin
    commands are the normalised ``fcs/rcf-cmd-norm`` and ``fcs/lcf-cmd-norm`` in [-1, 1].
    Per-step reads and writes go through property nodes, not string look-ups. ``model`` is the
    aircraft it flies (``glider_rl.sim.uncertainty``; default the nominal one), set again after
    every load of the models.
    """

    def __init__(self, root: str | Path | None = None, aircraft: str = AIRCRAFT_NAME,
                 rate_hz: float = SIM_RATE_HZ, output_directive: str | Path | None = None,
                 model: ModelError | None = None) -> None:
        root_path = Path(root) if root is not None else jsbsim_root()
        aircraft_xml(root_path, aircraft)  # raises AircraftNotFoundError naming the path
        jsbsim.FGJSBBase().debug_lvl = 0
        self.rate_hz = rate_hz
        self.root, self.aircraft = root_path, aircraft
        self.output_directive = output_directive  # a JSBSim <output> file (FlightGear, sockets), kept over reloads
        self.model = model or ModelError()
        self._load()
        self._origin = (0.0, 0.0)
        self._ft_per_rad = (1.0, 1.0)
        self.launch: LaunchCondition | None = None

    def _load(self) -> None:
        """A fresh ``FGFDMExec`` with the aircraft loaded, and the property nodes read every step."""
        self.fdm = jsbsim.FGFDMExec(str(self.root), None)
        self.fdm.set_debug_level(0)
        try:
            loaded = self.fdm.load_model(self.aircraft)
        except Exception as error:  # jsbsim's LogExceptionError and friends: a malformed XML file
            reason = " ".join(str(error).split())
            raise SimulationError(f"JSBSim could not load aircraft {self.aircraft!r} from {self.root}: {reason}"
                                  ) from None
        if not loaded:
            raise SimulationError(f"JSBSim could not load aircraft {self.aircraft!r} from {self.root}")
        self.fdm.set_dt(1.0 / self.rate_hz)
        if self.output_directive is not None and not self.fdm.set_output_directive(str(self.output_directive)):
            raise SimulationError(f"JSBSim refused the output directive {self.output_directive}")
        manager = self.fdm.get_property_manager()
        self._node = manager.get_node
        missing = [name for name in prop.REQUIRED_INPUTS if self._node(name) is None]
        if missing:
            raise SimulationError(f"aircraft {self.aircraft!r} has no {', '.join(missing)} property: glider-rl flies "
                                  "an aircraft through the fin inputs fcs/rcf-cmd-norm and fcs/lcf-cmd-norm")
        self._state_nodes = [self._node(p.name) for p in prop.STATE[:10]]
        self._lat = self._node(prop.LAT_GEOD_RAD)
        self._lon = self._node(prop.LONG_GC_RAD)
        self._rcf = self._node(prop.RCF_CMD_NORM)
        self._lcf = self._node(prop.LCF_CMD_NORM)
        self._h_agl = self._node(prop.H_AGL_FT)
        self._severity = self._node(prop.TURB_SEVERITY)
        self._held_severity: float | None = None  # the turbulence's severity while held off near the ground
        units = int(self.get(prop.CONTACT_UNITS))
        self._wow = [self._node(prop.CONTACT_WOW_FMT.format(i)) for i in range(units)]
        self.model.apply(self)

    # ----------------------------------------------------------------- properties
    def get(self, name: str) -> float:
        """Any JSBSim property by name (slow path, for occasional reads)."""
        return self.fdm.get_property_value(name)

    def set(self, name: str, value: float) -> None:
        """Set any JSBSim property by name."""
        self.fdm.set_property_value(name, float(value))

    def node(self, name: str) -> jsbsim.FGPropertyNode:
        """A property node, for fast repeated reads (``get_double_value``)."""
        return self._node(name)

    # ----------------------------------------------------------------- initialisation
    def reset_models(self, seed: int, model: ModelError | None = None) -> None:
        """Rebuild every JSBSim model from the aircraft files and seed JSBSim's random generator.

        ``reset_to_initial_conditions`` is not enough: a reused ``FGFDMExec`` keeps some memory
        of its previous flights (the same launch flown 5 s after another differs by 1e-10 ft),
        so a seed would not replay bit for bit. A rebuild costs about 7 ms. Property nodes
        taken with :meth:`node` before the reset belong to the old models: take them again.
        ``model`` (if given) is the aircraft flown from now on.
        """
        if model is not None:
            self.model = model
        self._load()
        self.set(prop.RANDOM_SEED, seed)

    def initialise(self, ic: Mapping[str, float], fins: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
        """Apply initial-condition properties and fin commands, run JSBSim's ``run_ic``.

        The actuators pass the commands straight through at initialisation (trim status),
        so the state starts with the fins already at the commanded position. A turbulence held off near the
        ground by the last flight is on again: a flight does not depend on the one before it.
        """
        self._release_turbulence()
        for name, value in ic.items():
            self.set(name, value)
        self.set_fins(*fins)
        self.fdm.set_trim_status(True)
        ok = self.fdm.run_ic()
        self.fdm.set_trim_status(False)
        if not ok:
            raise SimulationError(f"JSBSim run_ic failed for initial conditions {dict(ic)}")
        self._set_origin()
        return self.state()

    def apply_launch(self, launch: str | LaunchCondition, fins: tuple[float, float] = (0.0, 0.0),
                     **overrides: float) -> np.ndarray:
        """Start a glide at a launch condition; ``overrides`` replace its fields (e.g. alpha_deg)."""
        lc = get_launch(launch)
        if overrides:
            lc = LaunchCondition(**{**lc.__dict__, **overrides})
        self.launch = lc
        return self.initialise(launch_ic(lc), fins)

    def _set_origin(self) -> None:
        lat = self._lat.get_double_value()
        self._origin = (lat, self._lon.get_double_value())
        self._ft_per_rad = ft_per_rad(lat)

    # ----------------------------------------------------------------- stepping
    def set_fins(self, rcf: float, lcf: float) -> None:
        """Normalised fin commands; the FCS clips them to [-1, 1]."""
        self._rcf.set_double_value(rcf)
        self._lcf.set_double_value(lcf)

    def step(self, substeps: int = 1) -> bool:
        """Advance up to ``substeps`` JSBSim frames; False (and stop) once the vehicle touches the ground.

        Touching is h above ground <= 0 or any contact point on the ground: the airframe
        meets the ground before its cg does, and the contact forces would spin it up.
        """
        run, h_agl = self.fdm.run, self._h_agl.get_double_value
        if h_agl() > NEAR_GROUND_FT + MAX_DESCENT_FPS * substeps / SIM_RATE_HZ:  # no frame of these can reach the
            for _ in range(substeps):                                         # ground: none is watched
                run()
            return True
        for _ in range(substeps):
            run()
            h = h_agl()
            if h < NEAR_GROUND_FT and self.on_ground():
                return False
            if h < TURBULENCE_FLOOR_FT:
                self._hold_turbulence()
            else:
                self._release_turbulence()
        return True

    def _hold_turbulence(self) -> None:
        """Turbulence off below :data:`TURBULENCE_FLOOR_FT`: severity 0 zeroes JSBSim's gusts and freezes its
        filters."""
        if self._held_severity is None:
            self._held_severity = self._severity.get_double_value()
            self._severity.set_double_value(0.0)

    def _release_turbulence(self) -> None:
        """Turbulence on again, as it was: back above the floor, or at the start of a new flight."""
        if self._held_severity is not None:
            self._severity.set_double_value(self._held_severity)
            self._held_severity = None

    def on_ground(self) -> bool:
        return self._h_agl.get_double_value() <= 0.0 or any(n.get_double_value() > 0.0 for n in self._wow)

    def state(self) -> np.ndarray:
        """The 12-state vector of eq. (2) (float64)."""
        return np.array(self.state_values())

    def state_values(self) -> list[float]:
        """The 12-state vector of eq. (2) as Python floats (the cheapest read)."""
        x = [node.get_double_value() for node in self._state_nodes]
        x.append((self._lat.get_double_value() - self._origin[0]) * self._ft_per_rad[0])
        x.append((self._lon.get_double_value() - self._origin[1]) * self._ft_per_rad[1])
        return x

    def geodetic(self) -> tuple[float, float]:
        """The vehicle's geodetic latitude and longitude (rad), as JSBSim has them."""
        return self._lat.get_double_value(), self._lon.get_double_value()

    def geodetic_of(self, north_ft: float, east_ft: float) -> tuple[float, float]:
        """The latitude and longitude (rad) of a point at P_N, P_E: the inverse of :meth:`state_values`' map."""
        return self._origin[0] + north_ft / self._ft_per_rad[0], self._origin[1] + east_ft / self._ft_per_rad[1]

    @property
    def h_agl_ft(self) -> float:
        return self._h_agl.get_double_value()

    @property
    def time_s(self) -> float:
        return self.get(prop.SIM_TIME_SEC)


def launch_ic(lc: LaunchCondition) -> dict[str, float]:
    """JSBSim initial-condition properties for a launch condition.

    Insertion order matters: FGInitialCondition derives the attitude from the velocity
    vector, so the speed is set before the angles (beta set at zero speed zeroes psi). A
    sideslip (an upset's) is set last, after alpha and gamma, which would otherwise re-derive
    it; the wings-level launches keep the order their results were flown with.
    """
    ic = {
        prop.IC_TERRAIN_ELEVATION_FT: 0.0,
        prop.IC_LAT_GEOD_DEG: lc.latitude_deg,
        prop.IC_LONG_GC_DEG: lc.longitude_deg,
        prop.IC_H_SL_FT: lc.altitude_ft,
        prop.IC_MACH: lc.mach,
        prop.IC_BETA_RAD: 0.0,
        prop.IC_PHI_RAD: math.radians(lc.roll_deg),
        prop.IC_PSI_TRUE_RAD: math.radians(lc.heading_deg),
        prop.IC_P_RAD_SEC: math.radians(lc.p_dps),
        prop.IC_Q_RAD_SEC: math.radians(lc.q_dps),
        prop.IC_R_RAD_SEC: math.radians(lc.r_dps),
        prop.IC_GAMMA_RAD: math.radians(lc.gamma_deg),
        prop.IC_ALPHA_RAD: math.radians(lc.alpha_deg),
    }
    if lc.beta_deg != 0.0:
        del ic[prop.IC_BETA_RAD]
        ic[prop.IC_BETA_RAD] = math.radians(lc.beta_deg)
    return ic


def run_script(script: str, out: Path, root: Path | None = None, flightgear: bool = False) -> list[Path]:
    """Run a JSBSim script to its end with its output in ``out``; the files it wrote.

    ``script`` is a stock name (``vtail_glider_lc2``) or a script file. The output path is made
    absolute: JSBSim resolves a relative one against the root and silently writes nothing.
    """
    base = root or jsbsim_root()
    path = Path(script) if Path(script).is_file() else base / "scripts" / f"{Path(script).stem}.xml"
    if not path.is_file():
        raise AircraftNotFoundError(f"no script {script!r}: not a file, nor one of {', '.join(stock_scripts(base))}")
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    before = {p: p.stat().st_mtime_ns for p in out.iterdir()}
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(str(base), None)
    fdm.set_debug_level(0)
    fdm.set_output_path(str(out))
    if not fdm.load_script(str(path.resolve())):
        raise SimulationError(f"JSBSim could not load the script {path}")
    if flightgear and not fdm.set_output_directive(str(base / "data_output" / "flightgear.xml")):
        raise SimulationError(f"JSBSim refused {base / 'data_output' / 'flightgear.xml'}")
    fdm.run_ic()
    while fdm.run():
        pass
    del fdm  # flushes and closes the output files
    return sorted(p for p in out.iterdir() if p.is_file() and before.get(p) != p.stat().st_mtime_ns)
