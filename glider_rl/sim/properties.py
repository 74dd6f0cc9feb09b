"""Every JSBSim property the package touches, as named constants with their units."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Prop:
    """A JSBSim property: its name, what it is, its unit, and finite bounds for spaces."""

    name: str
    description: str
    unit: str
    low: float = float("-inf")
    high: float = float("inf")


# Simulation control
SIM_TIME_SEC = "simulation/sim-time-sec"
RANDOM_SEED = "simulation/randomseed"

# Initial conditions (FGInitialCondition)
IC_H_SL_FT = "ic/h-sl-ft"
IC_TERRAIN_ELEVATION_FT = "ic/terrain-elevation-ft"
IC_LAT_GEOD_DEG = "ic/lat-geod-deg"
IC_LONG_GC_DEG = "ic/long-gc-deg"
IC_MACH = "ic/mach"
IC_ALPHA_RAD = "ic/alpha-rad"
IC_BETA_RAD = "ic/beta-rad"
IC_GAMMA_RAD = "ic/gamma-rad"
IC_PHI_RAD = "ic/phi-rad"
IC_THETA_RAD = "ic/theta-rad"
IC_PSI_TRUE_RAD = "ic/psi-true-rad"
IC_U_FPS = "ic/u-fps"
IC_V_FPS = "ic/v-fps"
IC_W_FPS = "ic/w-fps"
IC_P_RAD_SEC = "ic/p-rad_sec"
IC_Q_RAD_SEC = "ic/q-rad_sec"
IC_R_RAD_SEC = "ic/r-rad_sec"

# Fin commands and positions (vtail_glider.xml FCS)
RCF_CMD_NORM = "fcs/rcf-cmd-norm"
LCF_CMD_NORM = "fcs/lcf-cmd-norm"
REQUIRED_INPUTS = (RCF_CMD_NORM, LCF_CMD_NORM)  # what an aircraft must define for GliderSim to fly it
PITCH_CMD_NORM = "fcs/pitch-cmd-norm"
YAW_CMD_NORM = "fcs/yaw-cmd-norm"
RCF_POS_RAD = "fcs/rcf-pos-rad"
FIN_LAG_PER_SEC = "fcs/fin-lag-per-sec"  # the fin actuators' first-order lag, 1/s (1 / time constant)
FIN_RATE_LIMIT_RAD_SEC = "fcs/fin-rate-limit-rad_sec"
RCF_BIAS_RAD = "fcs/rcf-bias-rad"  # a fin's zero offset, added to its demand
LCF_BIAS_RAD = "fcs/lcf-bias-rad"
LCF_POS_RAD = "fcs/lcf-pos-rad"

# Aerodynamic and derived quantities
ALPHA_RAD = "aero/alpha-rad"
BETA_RAD = "aero/beta-rad"
MACH = "velocities/mach"
QBAR_PSF = "aero/qbar-psf"
VTRUE_FPS = "velocities/vt-fps"
H_AGL_FT = "position/h-agl-ft"
CONTACT_UNITS = "gear/num-units"
CONTACT_WOW_FMT = "contact/unit[{}]/WOW"  # a structure contact touching the ground
LAT_GEOD_RAD = "position/lat-geod-rad"
LONG_GC_RAD = "position/long-gc-rad"
V_NORTH_FPS = "velocities/v-north-fps"
V_EAST_FPS = "velocities/v-east-fps"
H_DOT_FPS = "velocities/h-dot-fps"
PHI_DOT_RAD_SEC = "velocities/phidot-rad_sec"
THETA_DOT_RAD_SEC = "velocities/thetadot-rad_sec"
PSI_DOT_RAD_SEC = "velocities/psidot-rad_sec"
LIFT_LBS = "forces/fwz-aero-lbs"  # wind axes, positive up from the flight path
DRAG_LBS = "forces/fwx-aero-lbs"  # wind axes, positive opposing the motion
PITCH_MOMENT_LBSFT = "moments/m-aero-lbsft"
ROLL_MOMENT_LBSFT = "moments/l-aero-lbsft"
YAW_MOMENT_LBSFT = "moments/n-aero-lbsft"
UDOT_FT_SEC2 = "accelerations/udot-ft_sec2"
VDOT_FT_SEC2 = "accelerations/vdot-ft_sec2"
WDOT_FT_SEC2 = "accelerations/wdot-ft_sec2"
PDOT_RAD_SEC2 = "accelerations/pdot-rad_sec2"
QDOT_RAD_SEC2 = "accelerations/qdot-rad_sec2"
RDOT_RAD_SEC2 = "accelerations/rdot-rad_sec2"

# Model error (Systems/vtail_glider_uncertainty.xml): factors on the generated aerodynamics, 1 nominal
CL_SCALE = "uncertainty/cl-scale"
CD_SCALE = "uncertainty/cd-scale"
CM_SCALE = "uncertainty/cm-scale"
DAMPING_SCALE = "uncertainty/damping-scale"
RCF_EFFECTIVENESS = "uncertainty/rcf-effectiveness"
LCF_EFFECTIVENESS = "uncertainty/lcf-effectiveness"
POINTMASS_WEIGHT_FMT = "inertia/pointmass-weight-lbs[{}]"  # vtail_glider.xml's seven, weight 0 nominal
EMPTY_WEIGHT_LBS = "inertia/empty-weight-lbs"

# Mass properties (read back to check the aircraft file against Table 1)
MASS_SLUGS = "inertia/mass-slugs"
WEIGHT_LBS = "inertia/weight-lbs"
IXX_SLUGS_FT2 = "inertia/ixx-slugs_ft2"
IYY_SLUGS_FT2 = "inertia/iyy-slugs_ft2"
IZZ_SLUGS_FT2 = "inertia/izz-slugs_ft2"
CG_X_IN = "inertia/cg-x-in"
CG_Z_IN = "inertia/cg-z-in"
WING_AREA_SQFT = "metrics/Sw-sqft"
WING_SPAN_FT = "metrics/bw-ft"
WING_CHORD_FT = "metrics/cbarw-ft"

# The 12-state vector of eq. (2): U, V, W, phi, theta, psi, P, Q, R, h, P_N, P_E.
# P_N and P_E are computed by the wrapper from geodetic position (ft from the launch point).
STATE: tuple[Prop, ...] = (
    Prop("velocities/u-fps", "body-axis forward velocity U", "ft/s", -2000.0, 2000.0),
    Prop("velocities/v-fps", "body-axis lateral velocity V", "ft/s", -2000.0, 2000.0),
    Prop("velocities/w-fps", "body-axis vertical velocity W", "ft/s", -2000.0, 2000.0),
    Prop("attitude/phi-rad", "roll angle phi", "rad", -3.1416, 3.1416),
    Prop("attitude/theta-rad", "pitch angle theta", "rad", -1.5708, 1.5708),
    Prop("attitude/psi-rad", "heading psi", "rad", 0.0, 6.2832),
    Prop("velocities/p-rad_sec", "body roll rate P", "rad/s", -20.0, 20.0),
    Prop("velocities/q-rad_sec", "body pitch rate Q", "rad/s", -20.0, 20.0),
    Prop("velocities/r-rad_sec", "body yaw rate R", "rad/s", -20.0, 20.0),
    Prop("position/h-sl-ft", "altitude above sea level h", "ft", -1000.0, 60000.0),
    Prop("", "north position P_N from launch", "ft", -1.0e6, 1.0e6),
    Prop("", "east position P_E from launch", "ft", -1.0e6, 1.0e6),
)
STATE_NAMES: tuple[str, ...] = ("U", "V", "W", "phi", "theta", "psi", "P", "Q", "R", "h", "P_N", "P_E")

# Atmosphere disturbances (FGWinds): steady wind, Milspec turbulence, cosine gust.
# run_ic overwrites atmosphere/wind-* from the (zero) ic/vw-*, so they are set after it.
WIND_NORTH_FPS = "atmosphere/wind-north-fps"  # velocity of the air mass, toward north
WIND_EAST_FPS = "atmosphere/wind-east-fps"
TURB_TYPE = "atmosphere/turb-type"  # 0 none, 3 Milspec (Dryden), 4 Tustin (Dryden)
TURB_W20_FPS = "atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"
TURB_SEVERITY = "atmosphere/turbulence/milspec/severity"  # probability-of-exceedance index 0..7
GUST_STARTUP_SEC = "atmosphere/cosine-gust/startup-duration-sec"
GUST_STEADY_SEC = "atmosphere/cosine-gust/steady-duration-sec"
GUST_END_SEC = "atmosphere/cosine-gust/end-duration-sec"
GUST_MAGNITUDE_FPS = "atmosphere/cosine-gust/magnitude-ft_sec"
GUST_FRAME = "atmosphere/cosine-gust/frame"  # 1 body, 2 wind, 3 local NED
GUST_X_FPS = "atmosphere/cosine-gust/X-velocity-ft_sec"  # direction vector, normalised by JSBSim
GUST_Y_FPS = "atmosphere/cosine-gust/Y-velocity-ft_sec"
GUST_Z_FPS = "atmosphere/cosine-gust/Z-velocity-ft_sec"
GUST_START = "atmosphere/cosine-gust/start"
TOTAL_WIND_EAST_FPS = "atmosphere/total-wind-east-fps"
STATIC_PRESSURE_PSF = "atmosphere/P-psf"  # JSBSim's standard atmosphere
DENSITY_SLUGS_FT3 = "atmosphere/rho-slugs_ft3"
SOUND_SPEED_FPS = "atmosphere/a-fps"
GRAVITY_FT_SEC2 = "accelerations/gravity-ft_sec2"  # gravitation at the vehicle (without the Earth's rotation)
