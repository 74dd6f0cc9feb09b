"""The baseline controllers' names, light enough for a command's --help: the LQR and LQG variants and set points.

``controllers.lqr`` designs the LQRs (``make_lqr``, ``variant_config``) and ``controllers.lqg`` the LQGs
(``make_controller`` builds either); this module only names them, so that listing them does not import
python-control, SciPy or CasADi.
"""

from __future__ import annotations

LQR_VARIANTS = ("lqr", "lqr-decoupled", "lqr-integral", "lqr-glide", "lqr-optimal")
LQG_VARIANTS = ("lqg-glide", "lqg-optimal")  # the LQR of that name behind a Kalman filter (controllers.lqg)
# Knows what no controller is told (the true dispersed launch, the true steady wind and the drawn aircraft): for
# analysis and as a privileged teacher, not a baseline (controllers.lqr.oracle_tracker)
ORACLE = "lqr-optimal-oracle"
ORACLES = (ORACLE,)
BASELINES = (*LQR_VARIANTS, *LQG_VARIANTS)  # the default --controllers
VARIANTS = (*BASELINES, *ORACLES)
SET_POINTS = ("launch", "best-glide", "optimal")
GUIDANCE = ("energy", "energy-lqg", "mpc", "mpc-lqg")  # the target task's guidance laws (controllers.guidance)
# the target task's default --controllers: the model-predictive laws fly two calibration glides per worker and re-plan
# in IPOPT through every glide (slower than the energy law), so they are flown when named
GUIDANCE_BASELINES = ("energy", "energy-lqg")
# a guidance law flown through the commanding interface (controllers.commanded), its targets as the actions: what a
# learned commanding policy that cloned it perfectly would fly (the interface's ceiling)
COMMANDED_GUIDANCE = ("energy-commanded", "mpc-commanded")
TARGET_GUIDANCE = (*GUIDANCE, *COMMANDED_GUIDANCE)
