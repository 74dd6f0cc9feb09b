"""The baseline controllers' names, light enough for a command's --help: the LQR variants and their set points.

``controllers.lqr`` designs them (``make_lqr``, ``variant_config``); this module only names them, so that
listing them does not import python-control, SciPy or CasADi.
"""

from __future__ import annotations

VARIANTS = ("lqr", "lqr-decoupled", "lqr-integral", "lqr-glide", "lqr-optimal", "lqg-glide", "lqg-optimal",
            "lqr-optimal-oracle")  # lqg-*: the LQR of that name behind a Kalman filter (controllers.lqg)
# Knows what no controller is told (the true dispersed launch and the true steady wind): for analysis, not a baseline
ORACLES = ("lqr-optimal-oracle",)
SET_POINTS = ("launch", "best-glide", "optimal")
BASELINES = tuple(v for v in VARIANTS if v not in ORACLES)  # the default --controllers
