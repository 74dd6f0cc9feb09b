"""The Gymnasium environment: the glide UAV in JSBSim, eq. (2) states, eq. (3) fin actions."""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from glider_rl.common.units import FT_TO_M, KT_TO_FPS, RAD_TO_DEG, to_course_frame, wrap_pi
from glider_rl.envs.observations import POSITION, bounds, check_observation
from glider_rl.envs.reward import Flight, Reward, make_reward
from glider_rl.envs.sensors import Sensors
from glider_rl.sim import properties as prop
from glider_rl.sim.assets import AIRCRAFT_NAME, flightgear_directive
from glider_rl.sim.conditions import Conditions, get_conditions
from glider_rl.sim.envelope import Envelope
from glider_rl.sim.launch import LaunchCondition, check_launch, get_launch
from glider_rl.sim.simulator import SIM_RATE_HZ, GliderSim
from glider_rl.sim.uncertainty import Draw, Level, draw, get_level

__all__ = ["Dispersion", "EnvConfig", "Envelope", "GliderEnv"]

CONTROL_HZ = 10.0  # agent rate; the paper leaves it open
FLIGHTGEAR_HZ = 60.0  # FlightGear's native-fdm rate (its --native-fdm=socket,in,60,... option)
MAX_FLIGHT_TIME_S = 1500.0  # about twice the longest glide measured (LC1, 679 s)
ACTION_NAMES = ("RCF", "LCF")


@dataclass(frozen=True)
class Dispersion:
    """One-sigma Gaussian launch dispersions, drawn from the env's ``np_random``."""

    altitude_ft: float = 500.0
    mach: float = 0.02
    alpha_deg: float = 0.5
    heading_deg: float = 2.0


@dataclass(frozen=True)
class EnvConfig:
    """Everything that selects a scenario. ``gymnasium.make`` keywords override fields."""

    launch: str | LaunchCondition = "LC1"  # Sec. 3
    condition: str | Conditions = "calm"
    reward: str | Reward = "paper"  # eqs. (7)-(8)
    observation: str = "state"  # eq. (2); "extended" or "navigation" (observations.py)
    control_hz: float = CONTROL_HZ
    max_flight_time_s: float = MAX_FLIGHT_TIME_S
    dispersion: Dispersion | None = None
    envelope: Envelope = field(default_factory=Envelope)
    initial_fins: tuple[float, float] = (0.0, 0.0)  # Sec. 3: "all 3 rates initialized at zero"; fins neutral
    course_deg: float | None = None  # None: the launch heading
    exclude_position: bool = False  # drop P_N, P_E (obs 10-11), as Gymnasium's MuJoCo envs drop x, y
    root: str | None = None  # a JSBSim root with aircraft/<aircraft>/<aircraft>.xml; None: the bundled one
    aircraft: str = AIRCRAFT_NAME  # needs the fcs/rcf-cmd-norm and fcs/lcf-cmd-norm inputs (properties.py)
    flightgear_port: int | None = None  # stream JSBSim's FlightGear packets to UDP localhost:port (60 Hz)
    uncertainty: str | Level = "none"  # what the controller does not know (glider_rl.sim.uncertainty.LEVELS)
    action_change_weight: float = 0.0  # reward units per squared change of the normalised fins (Rewards); 0: none
    low_altitude: bool = False  # append a radar altimeter's reading, min(h above ground, 2,500 ft) (Observation Space)


class GliderEnv(gym.Env):
    """An unpowered inverted-V-tail glide UAV flown by its two fins in JSBSim.

    Din et al. (2022), *Processes* 10:1307, Secs. 2.2-2.4 and 3: from a high, fast launch
    the agent commands the right and left control fins (ruddervators) and is rewarded for
    gliding far along the course without lateral drift. The dynamics are JSBSim's 6-DOF
    model of ``aircraft/vtail_glider`` at 120 Hz; the agent acts every
    ``120 / control_hz`` frames.

    ## Action Space

    ``Box(-1, 1, (2,), float32)``: normalised fin commands (eq. 3); 1 is 20 deg of
    trailing edge down. Values outside [-1, 1] are clipped; NaN or inf raises
    ``ValueError`` and leaves the env untouched.

    | Num | Action | Min | Max | JSBSim property |
    |-----|--------|-----|-----|-----------------|
    | 0 | right control fin RCF | -1 | 1 | `fcs/rcf-cmd-norm` |
    | 1 | left control fin LCF | -1 | 1 | `fcs/lcf-cmd-norm` |

    ## Observation Space

    ``Box(low, high, (12,), float32)``, the state vector of eq. (2) in JSBSim units,
    clipped into the bounds (leaving them ends the episode, see below):

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | 0-2 | body velocities U, V, W | ft/s | -2000 | 2000 |
    | 3 | roll phi | rad | -pi | pi |
    | 4 | pitch theta | rad | -pi/2 | pi/2 |
    | 5 | heading psi | rad | 0 | 2 pi |
    | 6-8 | body rates P, Q, R | rad/s | -20 | 20 |
    | 9 | altitude h above sea level | ft | -1000 | 60000 |
    | 10-11 | north P_N, east P_E of the launch point | ft | -1e6 | 1e6 |

    ``observation="extended"`` appends (19 in all):

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | 12 | angle of attack alpha | rad | -pi/2 | pi/2 |
    | 13 | sideslip beta | rad | -pi/2 | pi/2 |
    | 14 | Mach | - | 0 | 3 |
    | 15 | cross-range from the course, positive right | ft | -1e6 | 1e6 |
    | 16 | course error (ground track minus course) | rad | -pi | pi |
    | 17-18 | previous action RCF, LCF | - | -1 | 1 |

    ``observation="navigation"`` appends to those (20 in all):

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | 19 | cross-range integral, the sum of obs 15 times the step over the steps before this one | ft s | -1e10 | 1e10 |

    It is the one state ``lqr-integral``'s law keeps (``LQRController`` sums the same way), so a
    memoryless policy that observes it can hold a course against a steady crosswind as that law
    does; an INS-aided autopilot has it. It is zero at reset.

    ``low_altitude=True`` appends one channel after those of the mode (13, 20 or 21 in all):

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | last | height above the ground, clipped: a radar altimeter's reading | ft | 0 | 2500 |

    The optimal glide's final float (a nearly level run below 300 ft that bleeds the speed: 13 km
    of LC1's 154) lies in the last 0.5 % of h's range, which a normalised h cannot resolve; over
    this channel it spans the input. With the sensor model it is the sensed altitude over the
    ground (the barometric channel's error applies).

    ``exclude_position=True`` drops P_N and P_E (obs 10-11; 10, 17 or 18 in all), as Gymnasium's
    MuJoCo envs drop x and y: a policy then cannot depend on where the launch was.

    ## Rewards

    Chosen by name (``reward=``), see ``glider_rl.envs.reward``:

    | name | reward |
    |------|--------|
    | `paper` | eqs. (7)-(8): ``1e-3 xcurr^2 + (36000 - zcurr) - pen`` (default) |
    | `range` | distance along the course per unit energy, minus course, rate and envelope penalties |
    | `glide` | distance along the course less cross-range, shaped by a range potential of the energy height (km) |

    Every term of the step is in ``info["reward_terms"]``. Scale: the paper's reward grows
    with the square of the distance flown (1e-3 ft^-1 x^2), so a step late in a glide is worth
    about 2e8 and an episode's return is near 1e11 (an LQR glide: 4.8e11 from LC1, 1.9e11 from
    LC2); normalise it (or calibrate its weights, ``reward.calibrate_paper_weights``) before
    learning on it. ``range`` steps are O(0.1-1), returns O(1e3). ``glide`` steps are
    O(0.01) km, about 0 on the optimal glide, with one step of O(1-100) km at the end.

    ``action_change_weight=w`` subtracts ``w * ((RCF - RCF_prev)^2 + (LCF - LCF_prev)^2)`` of the
    normalised fins from any reward (``info["reward_terms"]["action_change"]``): the temporal
    smoothness term of CAPS (Mysore et al. 2021) put in the reward, so a learner that chatters
    its fins pays for it where a steady glide pays nothing. In the reward's units (km for ``glide``).

    ## Starting State

    Launch condition ``LC1`` (35,500 ft, Mach 0.85, alpha 0) or ``LC2`` (35,000 ft, Mach
    0.7, alpha 2 deg), level flight, wings level, rates zero, fins at ``initial_fins``;
    or a user's ``LaunchCondition`` (or a dict of its fields) through ``launch=`` or
    ``reset(options={"launch": ...})``. With ``dispersion=Dispersion()`` the altitude,
    Mach, alpha and heading are drawn around it. The course is the launch heading (before
    dispersion) unless ``course_deg`` is given; downrange and cross-range are measured
    along and across it.

    ## Episode End

    Terminated (``info["termination"]`` names why, ``info["termination_value"]`` the value):

    | termination | when |
    |-------------|------|
    | `ground` | h above ground <= 0 or the airframe touches the ground: the paper's terminal state |
    | `alpha` | alpha outside ``envelope.alpha_deg`` (default -10..20 deg) |
    | `beta` | abs(beta) > ``envelope.beta_deg`` (default 20 deg) |
    | `mach` | Mach outside ``envelope.mach`` (default 0.2..0.95) |
    | `state_bounds` | a state left the observation bounds |
    | `nonfinite` | the simulation produced NaN or inf |

    Truncated when the flight time reaches ``max_flight_time_s`` (default 1500 s). After either,
    ``step`` raises ``RuntimeError`` until ``reset``. A ``nonfinite`` end's observation keeps the
    previous step's value wherever JSBSim produced NaN. The reward and ``info``'s flight values
    (downrange, cross-range, alpha, ...) of a ``nonfinite`` or ``state_bounds`` end are the last
    flight state inside the bounds (with the termination's penalty), so neither a NaN nor a
    runaway state (a diverged step that jumped kilometres) reaches a replay buffer or a range.
    ``info`` also carries ``time_s``, ``state`` (eq. 2 as JSBSim has it, unclipped, 12 floats),
    ``downrange_m``, ``crossrange_m``, ``h_ft``, ``alpha_deg``, ``beta_deg``, ``mach`` and the
    fin positions ``rcf_deg``, ``lcf_deg``.

    ## Uncertainty

    ``uncertainty=`` (or ``reset(options={"uncertainty": ...})``) names a level of
    ``glider_rl.sim.uncertainty.LEVELS``: ``none`` (default: the nominal aircraft, the true state),
    ``light``, ``moderate`` or ``severe``. Each episode then flies an aircraft drawn from its seed
    (aerodynamic scale factors, mass, inertia, cg, slower actuators, fin biases; at ``severe`` one
    fin loses part of its effectiveness mid-glide), and the observation passes through the
    sensor model of ``glider_rl.envs.sensors`` (bias, lag, noise, quantum per channel; the
    derived channels, cross-range and course error, from the sensed position and ground
    velocity). Rewards, terminations and ``info``'s flight values stay the truth. ``reset``'s
    info adds ``uncertainty`` (the level and the drawn factors) and ``sensed_launch`` (the launch's
    altitude and Mach as the sensors read them: what a planner may know).

    ## Rendering

    ``render_mode="rgb_array"``: ``render()`` returns a 360 x 960 RGB frame (``glider_rl.envs.render``):
    the attitude seen from behind with the fin deflections, the ground track and the altitude
    so far, and the time, Mach, alpha, beta and altitude; ``metadata["render_fps"]`` is the
    control rate, so ``gymnasium.wrappers.RecordVideo`` plays it in real time (it needs the
    ``video`` extra). A frame costs a few milliseconds (one blitted figure per env).

    ## Arguments

    ``gymnasium.make("glider_rl/VTailGlider-v0", **kwargs)`` or ``GliderEnv(config, **kwargs)``
    with the fields of :class:`EnvConfig`: ``launch`` ("LC1", "LC2" or a LaunchCondition),
    ``condition`` ("calm", "wind", "random-wind", "turbulence", "gusts", combined with "+", or a
    ``Conditions``), ``reward`` ("paper", "range" or a callable), ``observation``,
    ``control_hz`` (a divisor of 120), ``max_flight_time_s``, ``dispersion``,
    ``envelope``, ``initial_fins``, ``course_deg``, ``exclude_position``, ``low_altitude``, ``root`` and
    ``aircraft`` (a JSBSim root and aircraft name: your own airframe, with the two fin command
    inputs of ``properties.py``), ``flightgear_port`` (JSBSim streams FlightGear's native-fdm
    packets there; watch with ``fgfs --fdm=null --native-fdm=socket,in,60,,PORT,udp``).
    ``uncertainty`` (see above). ``reset(seed=...)`` also seeds JSBSim's turbulence, the drawn aircraft and the
    sensors, and rebuilds JSBSim's models, so a seed replays bit for bit whatever was flown before.

    ## Version History

    * v0: initial version.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": CONTROL_HZ}  # noqa: RUF012

    def __init__(self, config: EnvConfig | None = None, render_mode: str | None = None, **overrides: Any) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode {render_mode!r} is not supported; valid: None, 'rgb_array'")
        self.render_mode = render_mode
        self.config = cfg = replace(config or EnvConfig(), **overrides)
        self.launch = check_launch(as_launch(cfg.launch), cfg.envelope)
        if cfg.dispersion is not None and not isinstance(cfg.dispersion, Dispersion):
            raise ValueError(f"dispersion must be a Dispersion or None, got {cfg.dispersion!r}")
        if not (math.isfinite(cfg.max_flight_time_s) and cfg.max_flight_time_s > 0):
            raise ValueError(f"max_flight_time_s must be a positive number, got {cfg.max_flight_time_s}")
        for name in ("exclude_position", "low_altitude"):  # a truthy string would switch a channel silently
            if not isinstance(getattr(cfg, name), bool):
                raise ValueError(f"{name} must be true or false, got {getattr(cfg, name)!r}")
        self.conditions = get_conditions(cfg.condition)
        self.reward_fn = make_reward(cfg.reward)
        check_observation(cfg.observation)
        self.uncertainty = get_level(cfg.uncertainty)
        self.substeps = _substeps(cfg.control_hz)
        self.dt_s = self.substeps / SIM_RATE_HZ

        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        low, high = bounds(cfg.observation, cfg.low_altitude)
        self._state_low, self._state_high = low[:12].tolist(), high[:12].tolist()
        self._kept = [i for i in range(len(low)) if not (cfg.exclude_position and i in POSITION)]
        kept_low, kept_high = low[self._kept], high[self._kept]
        self._low, self._high = kept_low.astype(np.float32), kept_high.astype(np.float32)  # this class's channels
        self.observation_space = gym.spaces.Box(self._low, self._high, dtype=np.float32)
        self.metadata = {**self.metadata, "render_fps": cfg.control_hz}
        self._picture = None  # the renderer (matplotlib), built only for a render mode
        if render_mode is not None:
            from glider_rl.envs.render import FlightPicture, Snapshot

            self._picture, self._snapshot = FlightPicture(), Snapshot

        directive = None
        if cfg.flightgear_port is not None:
            self._output_dir = tempfile.TemporaryDirectory(prefix="glider-rl-fg-")
            directive = flightgear_directive(cfg.flightgear_port, FLIGHTGEAR_HZ, Path(self._output_dir.name))
        self.sim = GliderSim(cfg.root, cfg.aircraft, output_directive=directive)
        self._bind_nodes()
        self._obs = np.zeros(len(self._kept), dtype=np.float32)
        self._ended: str | None = None
        self._course = 0.0
        self._steps = 0
        self._flight: Flight | None = None
        self._action = (0.0, 0.0)
        self._crossrange_integral_ft_s = 0.0
        self._gust_pending = False
        self._failure_pending = False
        self._sensors = Sensors(self.dt_s)
        self._seen: Flight | None = None  # the flight as the sensors see it
        self.active_uncertainty: Draw | None = None

    # ----------------------------------------------------------------- Gymnasium API
    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        launch = check_launch(as_launch(options.pop("launch", self.launch)), self.config.envelope)
        conditions = get_conditions(options.pop("condition", self.conditions))
        level = get_level(options.pop("uncertainty", self.uncertainty))
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}; valid: launch, condition, uncertainty")
        course_deg = launch.heading_deg if self.config.course_deg is None else self.config.course_deg
        self._course = math.radians(course_deg)
        jsbsim_seed = int(self.np_random.integers(0, 2**31 - 1))
        if self.config.dispersion is not None:
            launch = self._disperse(launch, self.config.dispersion)
        conditions = conditions.drawn(self.np_random)  # after the draws above: other scenarios stay as they were
        self.active_launch, self.active_conditions = launch, conditions
        self.active_uncertainty = drawn = draw(level, jsbsim_seed)  # its own stream: the draws above stay as they were
        self.sim.reset_models(jsbsim_seed, drawn.model)
        self._bind_nodes()
        conditions.set_turbulence(self.sim)
        self.sim.apply_launch(launch, self.config.initial_fins)
        conditions.set_wind(self.sim, self._course)
        self._steps = 0
        self._action = tuple(float(a) for a in self.config.initial_fins)
        self._crossrange_integral_ft_s = 0.0
        self._gust_pending = conditions.gust is not None
        self._failure_pending = drawn.failure is not None
        x = self.sim.state_values()
        self._flight = self._read_flight(x)
        self._sensors.start(drawn.sensor_scale, drawn.sensor_seed)
        seen_x, self._seen = self._sense(x, self._flight)
        info = self._info(x, self._flight, None, 0.0, {})
        info["jsbsim_seed"] = jsbsim_seed
        info["uncertainty"] = {"level": drawn.level, **drawn.columns()}
        info["sensed_launch"] = {  # the launch plus each sensor's error: what a planner knows of it
            "altitude_ft": launch.altitude_ft + (seen_x[9] - x[9]),
            "mach": launch.mach + (self._seen.mach - self._flight.mach)}
        wind = conditions.wind
        info["wind_kt"], info["wind_from_deg"] = (wind.speed_fps / KT_TO_FPS, wind.from_deg) if wind else (0.0, 0.0)
        self._ended = None
        if self._picture is not None:
            self._picture.clear()
        self._remember(info, self._flight)
        return self._observe(seen_x, self._seen), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._flight is None:
            raise RuntimeError("call reset() before step()")
        if self._ended is not None:
            raise RuntimeError(f"the episode has ended ({self._ended}); call reset() before step()")
        rcf, lcf = _checked_action(action)
        self.sim.set_fins(rcf, lcf)
        airborne = self.sim.step(self.substeps)
        self._steps += 1
        time_s = self._steps * self.dt_s
        if self._gust_pending and time_s >= self.active_conditions.gust.start_s:
            self.active_conditions.start_gust(self.sim, self._course)
            self._gust_pending = False
        if self._failure_pending and time_s >= self.active_uncertainty.failure.time_s:
            self.active_uncertainty.failure.apply(self.sim, self.active_uncertainty.model)
            self._failure_pending = False
        x = self.sim.state_values()
        flight = self._read_flight(x)
        termination, value = self._termination(x, flight, airborne)
        previous, self._action = self._action, (rcf, lcf)
        if termination in ("nonfinite", "state_bounds"):  # no NaN or runaway state reaches a learner or a summary:
            flight = self._flight  # the last flight inside the bounds, and the end's penalty
        reward, terms = self.reward_fn(self._flight, flight, self._action, termination)
        if self.config.action_change_weight:
            reward, terms = self._smoothed(reward, terms, previous)
        self._crossrange_integral_ft_s += self._seen.crossrange_ft * self.dt_s  # over the steps before this one
        self._flight = flight
        seen_x, self._seen = self._sense(x, flight)
        truncated = termination is None and time_s >= self.config.max_flight_time_s
        if termination is not None or truncated:
            self._ended = termination or "truncated"
        info = self._info(x, flight, termination, value, terms)
        self._remember(info, flight)
        return self._observe(seen_x, self._seen), float(reward), termination is not None, truncated, info

    def render(self) -> np.ndarray | None:
        """``render_mode="rgb_array"``: the frame of ``glider_rl.envs.render`` (attitude and fins, ground track,
        altitude), ``render.FRAME_SHAPE`` uint8. ``None`` without a render mode, as Gymnasium expects."""
        if self.render_mode is None:
            return None
        return self._picture.frame()

    def close(self) -> None:
        self._flight = None
        if self._picture is not None:
            self._picture.clear()

    # ----------------------------------------------------------------- internals
    def _bind_nodes(self) -> None:
        """The property nodes read every step, taken again after each rebuild of the models."""
        node = self.sim.node
        self._alpha, self._beta, self._mach = node(prop.ALPHA_RAD), node(prop.BETA_RAD), node(prop.MACH)
        self._vt, self._v_north, self._v_east = node(prop.VTRUE_FPS), node(prop.V_NORTH_FPS), node(prop.V_EAST_FPS)
        self._rcf_pos, self._lcf_pos = node(prop.RCF_POS_RAD), node(prop.LCF_POS_RAD)
        self._h_dot = node(prop.H_DOT_FPS)  # the frame's flight-path angle

    def _read_flight(self, x: list[float]) -> Flight:
        return self._flight_of(x, self._v_north.get_double_value(), self._v_east.get_double_value(),
                               self._vt.get_double_value(), self._alpha.get_double_value(),
                               self._beta.get_double_value(), self._mach.get_double_value())

    def _flight_of(self, x: list[float], v_north_fps: float, v_east_fps: float, vt_fps: float, alpha_rad: float,
                   beta_rad: float, mach: float) -> Flight:
        """The flight of a state and its air data: the course frame from P_N, P_E, the course error from the track."""
        downrange_ft, crossrange_ft = to_course_frame(x[10], x[11], self._course)
        track = math.atan2(v_east_fps, v_north_fps)
        return Flight(  # positional: this runs every step
            x[6], x[7], x[8], x[9], downrange_ft, crossrange_ft, wrap_pi(track - self._course), vt_fps, alpha_rad,
            beta_rad, mach,
        )

    def _smoothed(self, reward: float, terms: dict[str, float],
                  previous: tuple[float, float]) -> tuple[float, dict[str, float]]:
        """The reward less ``action_change_weight`` times the squared change of the fins since the last step."""
        change = sum((now - before) ** 2 for now, before in zip(self._action, previous, strict=True))
        cost = self.config.action_change_weight * change
        return reward - cost, {**terms, "action_change": -cost}

    def _sense(self, x: list[float], flight: Flight) -> tuple[list[float], Flight]:
        """The state and flight as the sensors read them (``glider_rl.envs.sensors``); the truth with perfect ones."""
        if self._sensors.perfect:
            return x, flight
        truth = [*x, flight.alpha_rad, flight.beta_rad, flight.mach, self._v_north.get_double_value(),
                 self._v_east.get_double_value()]
        seen = self._sensors.read(np.array(truth)).tolist()
        seen_x = seen[:12]
        return seen_x, self._flight_of(seen_x, seen[15], seen[16], flight.vt_fps, *seen[12:15])

    def _observe(self, x: list[float], flight: Flight) -> np.ndarray:
        """Clipped into the bounds; a NaN (a ``nonfinite`` end) keeps the previous observation's value."""
        if self.config.observation != "state":
            x = [*x, flight.alpha_rad, flight.beta_rad, flight.mach,
                 flight.crossrange_ft, flight.course_error_rad, *self._action]
        if self.config.observation == "navigation":
            x.append(self._crossrange_integral_ft_s)
        if self.config.low_altitude:  # the sensed altitude over the ground below: the truth's plus the sensor's error
            x.append(self.sim.h_agl_ft + x[9] - self._flight.h_ft)
        if self.config.exclude_position:
            x = [x[i] for i in self._kept]
        # rounded to float32, then clipped to the float32 bounds: rounding is monotonic, so these are the floats
        # of clipping first; one array call beats a Python list per channel
        obs = np.array(x, dtype=np.float32).clip(self._low, self._high)
        if math.isnan(sum(x)):  # a NaN (or inf - inf, which the mask below leaves alone)
            nan = np.isnan(obs)
            obs[nan] = self._obs[nan]
        self._obs = obs
        return obs.copy()

    def _remember(self, info: Mapping[str, Any], flight: Flight) -> None:
        if self.render_mode is None:
            return
        x = info["state"]
        ground_speed = math.hypot(self._v_north.get_double_value(), self._v_east.get_double_value())
        gamma_deg = math.atan2(self._h_dot.get_double_value(), ground_speed) * RAD_TO_DEG
        snapshot = self._snapshot(info["time_s"], x[3], x[4], info["rcf_deg"], info["lcf_deg"], info["alpha_deg"],
                                  info["beta_deg"], info["mach"], info["h_ft"], info["downrange_m"],
                                  info["crossrange_m"], flight.vt_fps / KT_TO_FPS, gamma_deg,
                                  flight.course_error_rad * RAD_TO_DEG)
        self._picture.add(snapshot)

    def _termination(self, x: list[float], flight: Flight, airborne: bool) -> tuple[str | None, float]:
        env = self.config.envelope
        if not airborne:
            return "ground", self.sim.h_agl_ft
        for v, low, high in zip(x, self._state_low, self._state_high, strict=True):
            if not low <= v <= high:  # NaN fails every comparison
                return ("state_bounds", v) if math.isfinite(v) else ("nonfinite", v)
        for v in (flight.alpha_rad, flight.beta_rad, self._mach.get_double_value()):
            if not math.isfinite(v):
                return "nonfinite", v
        alpha_deg = flight.alpha_rad * RAD_TO_DEG
        if not env.alpha_deg[0] <= alpha_deg <= env.alpha_deg[1]:
            return "alpha", alpha_deg
        beta_deg = flight.beta_rad * RAD_TO_DEG
        if abs(beta_deg) > env.beta_deg:
            return "beta", beta_deg
        mach = self._mach.get_double_value()
        if not env.mach[0] <= mach <= env.mach[1]:
            return "mach", mach
        return None, 0.0

    def _info(self, x: list[float], flight: Flight, termination: str | None, value: float,
              terms: Mapping[str, float]) -> dict[str, Any]:
        return {
            "time_s": self._steps * self.dt_s,
            "state": x,
            "downrange_m": flight.downrange_ft * FT_TO_M,
            "crossrange_m": flight.crossrange_ft * FT_TO_M,
            "h_ft": flight.h_ft,
            "alpha_deg": flight.alpha_rad * RAD_TO_DEG,
            "beta_deg": flight.beta_rad * RAD_TO_DEG,
            "mach": self._mach.get_double_value(),
            "rcf_deg": self._rcf_pos.get_double_value() * RAD_TO_DEG,
            "lcf_deg": self._lcf_pos.get_double_value() * RAD_TO_DEG,
            "termination": termination,
            "termination_value": value,
            "reward_terms": terms,
        }

    def _disperse(self, lc: LaunchCondition, d: Dispersion) -> LaunchCondition:
        n = self.np_random.normal(size=4)
        return replace(lc, altitude_ft=lc.altitude_ft + d.altitude_ft * n[0], mach=lc.mach + d.mach * n[1],
                       alpha_deg=lc.alpha_deg + d.alpha_deg * n[2], heading_deg=lc.heading_deg + d.heading_deg * n[3])


def as_launch(launch: str | LaunchCondition | Mapping[str, float]) -> LaunchCondition:
    """A launch by name, as a LaunchCondition, or as a dict of its fields (named "custom")."""
    if isinstance(launch, Mapping):
        return LaunchCondition(**{"name": "custom", **launch})
    return get_launch(launch)


def _substeps(control_hz: float) -> int:
    substeps = round(SIM_RATE_HZ / control_hz) if control_hz > 0 else 0
    if substeps < 1 or not math.isclose(substeps * control_hz, SIM_RATE_HZ):
        raise ValueError(f"control_hz={control_hz} must divide the {SIM_RATE_HZ:g} Hz sim rate (e.g. 10, 20, 40)")
    return substeps


def _checked_action(action: Any) -> tuple[float, float]:
    """Clip to [-1, 1]; refuse NaN/inf and wrong shapes before anything reaches JSBSim."""
    if type(action) is not np.ndarray or action.shape != (2,) or action.dtype.kind != "f":  # a policy's skips this
        action = np.asarray(action, dtype=np.float64)
        if action.shape != (2,):
            raise ValueError(f"action must have shape (2,) = [RCF, LCF], got shape {action.shape}")
    rcf, lcf = action.tolist()
    if not (math.isfinite(rcf) and math.isfinite(lcf)):
        name, v = (ACTION_NAMES[0], rcf) if not math.isfinite(rcf) else (ACTION_NAMES[1], lcf)
        raise ValueError(f"action component {name} is {v}; fin commands must be finite")
    return min(max(rcf, -1.0), 1.0), min(max(lcf, -1.0), 1.0)
