"""The baseline controllers' names, light enough for a command's --help: the LQR variants and their set points.

``controllers.lqr`` designs them (``make_lqr``, ``variant_config``); this module only names them, so that
listing them does not import python-control, SciPy or CasADi.
"""

from __future__ import annotations

VARIANTS = ("lqr", "lqr-decoupled", "lqr-integral", "lqr-glide", "lqr-optimal")
SET_POINTS = ("launch", "best-glide", "optimal")
