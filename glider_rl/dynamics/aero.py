"""Aerodynamic model generator: Table 1 geometry -> AeroSandbox AeroBuildup -> JSBSim XML tables.

The paper gives geometry, mass and inertia but no aerodynamic coefficients. This module
builds the airframe from Table 1 plus the documented assumptions of :class:`Geometry`,
evaluates AeroSandbox's AeroBuildup (NeuralFoil section polars) on an alpha x Mach grid,
adds a Korn-equation drag rise, and writes the ``<aerodynamics>`` section of
``aircraft/vtail_glider/vtail_glider.xml`` between two marker comments.

Run it as ``glider-aero`` (``glider_rl.cli.aero``; needs the ``aero`` extra). ``aircraft/vtail_glider/AERO.md``
explains every assumption and the resulting derivatives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from glider_rl.common.units import FT_TO_M

BEGIN_MARKER = "<!-- BEGIN GENERATED AERODYNAMICS (glider-aero) -->"
END_MARKER = "<!-- END GENERATED AERODYNAMICS (glider-aero) -->"

ALPHA_DEG = (-10.0, -6.0, -4.0, -2.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 15.0, 20.0)
MACH = (0.2, 0.3, 0.4, 0.5, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95)
FIN_STEP_DEG = 2.0  # central-difference step for the fin derivatives
BETA_STEP_DEG = 4.0  # step for the (even) drag-due-to-sideslip term


@dataclass(frozen=True)
class Geometry:
    """Airframe geometry: Table 1 values plus the assumptions the paper leaves open (ft, deg)."""

    s_ref_ft2: float = 9.312  # Table 1, wing area (reference area)
    b_ref_ft: float = 4.101  # Table 1, "wing span" (reference span for Cl, Cn)
    c_ref_ft: float = 0.8783  # Table 1, mean aerodynamic chord (reference chord for Cm)
    x_cg_ft: float = 3.78  # Table 1, cg location aft of the nose
    z_cg_ft: float = 2.4  # Table 1, vertical cg above the reference plane
    wing_incidence_deg: float = 6.0  # Table 1
    tail_incidence_deg: float = 0.0  # Table 1
    wing_airfoil: str = "naca65210"  # Table 1, NACA 65-210 (UIUC coordinates)
    # Assumption: Table 1's span and MAC cannot both belong to a 9.312 ft^2 wing (AERO.md). The
    # geometric span is sized so the glide matches the paper's ~85 km (L/D ~ 8-10): AR 2.7.
    wing_semi_span_ft: float = 2.5
    wing_taper: float = 0.5  # assumption: typical straight-tapered kit wing
    wing_sweep_c4_deg: float = 35.0  # assumption: keeps the drag rise above LC1's Mach 0.85
    wing_dihedral_deg: float = 7.0  # assumption: offsets the inverted V-tail's Cl_beta > 0
    wing_x_le_ft: float = 2.45  # assumption: root LE placing the neutral point aft of the cg
    wing_z_ft: float = 0.35  # assumption: shoulder wing, above the body axis
    fuselage_length_ft: float = 9.0  # assumption: 600 kg store, fineness 10
    fuselage_diameter_ft: float = 0.9  # assumption
    # Inverted V tail, sized by tail volume (AERO.md): V_h ~ 0.9, V_v ~ 0.05.
    tail_area_ft2: float = 3.6  # both panels together, true (not projected) area
    tail_anhedral_deg: float = 45.0  # panels point down and out
    tail_panel_aspect: float = 1.6  # (panel span)^2 / panel area
    tail_taper: float = 0.6
    tail_sweep_le_deg: float = 35.0
    tail_x_le_ft: float = 7.6  # root LE, at the boat tail
    tail_thickness: float = 0.07  # Table 1, NACA 65A007 (7 % thick symmetric section)

    @property
    def wing_root_chord_ft(self) -> float:
        return 2.0 * self.s_ref_ft2 / (2.0 * self.wing_semi_span_ft * (1.0 + self.wing_taper))

    @property
    def tail_panel_span_ft(self) -> float:
        return math.sqrt(self.tail_panel_aspect * self.tail_area_ft2 / 2.0)

    @property
    def tail_root_chord_ft(self) -> float:
        panel_area = self.tail_area_ft2 / 2.0
        return 2.0 * panel_area / (self.tail_panel_span_ft * (1.0 + self.tail_taper))


@dataclass(frozen=True)
class AeroTables:
    """Coefficient tables on the (alpha, Mach) grid; derivative units are 1/rad."""

    alpha_deg: tuple[float, ...]
    mach: tuple[float, ...]
    coefficients: dict[str, np.ndarray]


def _airfoils(geometry: Geometry):
    import aerosandbox as asb

    wing = asb.Airfoil(geometry.wing_airfoil)
    # NACA 65A007 is not in the UIUC set; the 64A010 scaled to 7 % is the nearest 6A-series shape.
    tail = asb.Airfoil("naca64a010").scale(1.0, geometry.tail_thickness / 0.10)
    return wing, tail


def build_airplane(geometry: Geometry, rcf_deg: float = 0.0, lcf_deg: float = 0.0):
    """The AeroSandbox airplane (SI units, geometry axes: x aft, y right, z up; origin at the nose)."""
    import aerosandbox as asb

    g = geometry
    ft = FT_TO_M
    wing_af, tail_af = _airfoils(g)
    cr = g.wing_root_chord_ft
    ct = cr * g.wing_taper
    s = g.wing_semi_span_ft
    x_tip = g.wing_x_le_ft + 0.25 * cr + s * math.tan(math.radians(g.wing_sweep_c4_deg)) - 0.25 * ct
    z_tip = g.wing_z_ft + s * math.tan(math.radians(g.wing_dihedral_deg))
    wing = asb.Wing(
        name="wing",
        symmetric=True,
        xsecs=[
            asb.WingXSec(xyz_le=[g.wing_x_le_ft * ft, 0, g.wing_z_ft * ft], chord=cr * ft,
                         twist=g.wing_incidence_deg, airfoil=wing_af),
            asb.WingXSec(xyz_le=[x_tip * ft, s * ft, z_tip * ft], chord=ct * ft,
                         twist=g.wing_incidence_deg, airfoil=wing_af),
        ],
    )
    fins = [_fin(g, side, deflection, tail_af) for side, deflection in ((1, rcf_deg), (-1, lcf_deg))]
    fuselage = _fuselage(g)
    return asb.Airplane(
        name="vtail_glider",
        xyz_ref=[g.x_cg_ft * ft, 0.0, 0.0],
        s_ref=g.s_ref_ft2 * ft**2,
        c_ref=g.c_ref_ft * ft,
        b_ref=g.b_ref_ft * ft,
        wings=[wing, *fins],
        fuselages=[fuselage],
    )


def _fin(g: Geometry, side: int, deflection_deg: float, airfoil):
    """One all-moving ruddervator panel; side +1 = right (RCF), -1 = left (LCF).

    Positive deflection is trailing edge down in the panel's own frame (leading edge towards
    the panel's upper normal), so equal positive deflections pitch the nose down.
    """
    import aerosandbox as asb

    ft = FT_TO_M
    span = g.tail_panel_span_ft
    cr = g.tail_root_chord_ft
    ct = cr * g.tail_taper
    gamma = math.radians(g.tail_anhedral_deg)
    x_tip_le = g.tail_x_le_ft + span * math.cos(gamma) * math.tan(math.radians(g.tail_sweep_le_deg))
    # AeroSandbox rotates a section about its leading edge; the 25 %-chord pivot of a real
    # all-moving fin shifts the section by < 0.3 % of the tail arm, a negligible difference.
    # Twist turns about the panel's span vector, which points the other way on the left panel.
    twist = side * (g.tail_incidence_deg + deflection_deg)
    xsecs = [
        asb.WingXSec(
            xyz_le=[x_le * ft, side * eta * span * math.cos(gamma) * ft, -eta * span * math.sin(gamma) * ft],
            chord=chord * ft, twist=twist, airfoil=airfoil,
        )
        for x_le, chord, eta in ((g.tail_x_le_ft, cr, 0.0), (x_tip_le, ct, 1.0))
    ]
    return asb.Wing(name="rcf" if side > 0 else "lcf", symmetric=False, xsecs=xsecs)


def _fuselage(g: Geometry):
    """Body of revolution: elliptic-ogive nose (2 diameters), cylinder, boat tail to 60 % diameter."""
    import aerosandbox as asb

    ft = FT_TO_M
    length, radius = g.fuselage_length_ft, g.fuselage_diameter_ft / 2.0
    nose, tail_start = 2.2 * g.fuselage_diameter_ft, 0.78 * length
    xsecs = []
    for x in np.linspace(0.0, length, 31):
        if x < nose:
            r = radius * math.sqrt(max(0.0, 1.0 - (1.0 - x / nose) ** 2))
        elif x <= tail_start:
            r = radius
        else:
            r = radius * (1.0 - 0.4 * (x - tail_start) / (length - tail_start))
        xsecs.append(asb.FuselageXSec(xyz_c=[x * ft, 0.0, 0.0], radius=r * ft))
    return asb.Fuselage(name="fuselage", xsecs=xsecs)


def reference_altitude_m(mach: np.ndarray) -> np.ndarray:
    """Altitude at which each Mach is flown on the nominal glide (sets Reynolds number).

    The glide starts near Mach 0.7-0.85 at 35,000 ft and ends near Mach 0.45 at sea level.
    """
    return np.interp(mach, [0.45, 0.75], [0.0, 10_668.0])


def _run(airplane, alpha_deg, mach, beta_deg=0.0, derivatives=False) -> dict:
    import aerosandbox as asb

    altitude = reference_altitude_m(mach)
    atmosphere = asb.Atmosphere(altitude=altitude)
    op = asb.OperatingPoint(atmosphere=atmosphere, velocity=mach * atmosphere.speed_of_sound(),
                            alpha=alpha_deg, beta=beta_deg * np.ones_like(alpha_deg))
    # Wave drag and section compressibility come from the Korn model below, not NeuralFoil:
    # NeuralFoil's transonic polars are non-monotonic in alpha near M_crit (AERO.md).
    buildup = asb.AeroBuildup(airplane, op, include_wave_drag=False)
    return buildup.run_with_stability_derivatives(alpha=False) if derivatives else buildup.run()


def korn_wave_drag(cl: np.ndarray, mach: np.ndarray, geometry: Geometry) -> np.ndarray:
    """Wing wave drag from the Korn equation with Lock's fourth-power law (Mason, Raymer).

    M_dd = kappa_A / cos(L) - (t/c) / cos^2(L) - CL / (10 cos^3(L)),  kappa_A = 0.87 (6-series),
    M_crit = M_dd - (0.1/80)^(1/3),  CD_wave = 20 (M - M_crit)^4 for M > M_crit.
    """
    cos_l = math.cos(math.radians(geometry.wing_sweep_c4_deg))
    thickness = 0.10  # NACA 65-210
    m_dd = 0.87 / cos_l - thickness / cos_l**2 - np.abs(cl) / (10.0 * cos_l**3)
    m_crit = m_dd - (0.1 / 80.0) ** (1.0 / 3.0)
    return 20.0 * np.clip(mach - m_crit, 0.0, None) ** 4


def section_compressibility(mach: np.ndarray, geometry: Geometry) -> np.ndarray:
    """Prandtl-Glauert factor of the sections at the sweep-normal Mach number.

    AeroBuildup's lifting-line factor expects compressible section data; with the section
    polars taken at Mach 0 (see ``_run``) this factor restores the section compressibility.
    """
    mach_normal = np.asarray(mach) * math.cos(math.radians(geometry.wing_sweep_c4_deg))
    return 1.0 / np.sqrt(1.0 - mach_normal**2)


def compute_tables(geometry: Geometry = Geometry()) -> AeroTables:
    """Evaluate every coefficient the JSBSim model needs on the alpha x Mach grid."""
    alpha_grid, mach_grid = np.meshgrid(np.array(ALPHA_DEG), np.array(MACH), indexing="ij")
    alpha, mach = alpha_grid.ravel(), mach_grid.ravel()
    shape = alpha_grid.shape
    clean = build_airplane(geometry)
    base = _run(clean, alpha, mach, derivatives=True)
    beta_pos = _run(clean, alpha, mach, beta_deg=BETA_STEP_DEG)
    # Lift and the moments it causes get the section compressibility, drag the Korn drag rise.
    pg = section_compressibility(mach, geometry)
    c: dict[str, np.ndarray] = {}
    c["CL"] = base["CL"] * pg
    c["Cm"] = base["Cm"] * pg
    c["CD"] = base["CD"] + korn_wave_drag(c["CL"], mach, geometry)
    c["CD_beta2"] = (beta_pos["CD"] - base["CD"]) / math.radians(BETA_STEP_DEG) ** 2
    for key in ("CYb", "Clb", "Cnb", "CYp", "Clp", "Cnp", "CLq", "Cmq", "CYr", "Clr", "Cnr"):
        c[key] = np.asarray(base[key]) * pg
    step = math.radians(FIN_STEP_DEG)
    for fin in ("rcf", "lcf"):
        deflected = {}
        for sign in (1, -1):
            kwargs = {f"{fin}_deg": sign * FIN_STEP_DEG}
            deflected[sign] = _run(build_airplane(geometry, **kwargs), alpha, mach)
        for coef in ("CL", "CY", "Cl", "Cm", "Cn"):
            c[f"{coef}_{fin}"] = (deflected[1][coef] - deflected[-1][coef]) / (2 * step) * pg
        c[f"CD_{fin}2"] = (deflected[1]["CD"] + deflected[-1]["CD"] - 2 * base["CD"]) / (2 * step**2)
    return AeroTables(ALPHA_DEG, MACH, {k: np.asarray(v, dtype=float).reshape(shape) for k, v in c.items()})


# (axis, coefficient key, description, multiplying properties beyond qbar*S [*b or *c])
_TERMS: tuple[tuple[str, str, str, tuple[str, ...]], ...] = (
    ("DRAG", "CD", "Drag at zero sideslip and neutral fins, incl. Korn drag rise", ()),
    ("DRAG", "CD_beta2", "Drag due to sideslip (per rad^2)", ("aero/beta-rad", "aero/beta-rad")),
    ("DRAG", "CD_rcf2", "Drag due to RCF deflection (per rad^2)", ("fcs/rcf-pos-rad", "fcs/rcf-pos-rad")),
    ("DRAG", "CD_lcf2", "Drag due to LCF deflection (per rad^2)", ("fcs/lcf-pos-rad", "fcs/lcf-pos-rad")),
    ("SIDE", "CYb", "Side force due to sideslip", ("aero/beta-rad",)),
    ("SIDE", "CYp", "Side force due to roll rate", ("aero/bi2vel", "velocities/p-aero-rad_sec")),
    ("SIDE", "CYr", "Side force due to yaw rate", ("aero/bi2vel", "velocities/r-aero-rad_sec")),
    ("SIDE", "CY_rcf", "Side force due to RCF", ("fcs/rcf-pos-rad",)),
    ("SIDE", "CY_lcf", "Side force due to LCF", ("fcs/lcf-pos-rad",)),
    ("LIFT", "CL", "Lift at neutral fins", ()),
    ("LIFT", "CLq", "Lift due to pitch rate", ("aero/ci2vel", "velocities/q-aero-rad_sec")),
    ("LIFT", "CL_rcf", "Lift due to RCF", ("fcs/rcf-pos-rad",)),
    ("LIFT", "CL_lcf", "Lift due to LCF", ("fcs/lcf-pos-rad",)),
    ("ROLL", "Clb", "Roll due to sideslip (dihedral effect)", ("aero/beta-rad",)),
    ("ROLL", "Clp", "Roll damping", ("aero/bi2vel", "velocities/p-aero-rad_sec")),
    ("ROLL", "Clr", "Roll due to yaw rate", ("aero/bi2vel", "velocities/r-aero-rad_sec")),
    ("ROLL", "Cl_rcf", "Roll due to RCF", ("fcs/rcf-pos-rad",)),
    ("ROLL", "Cl_lcf", "Roll due to LCF", ("fcs/lcf-pos-rad",)),
    ("PITCH", "Cm", "Pitching moment about the cg at neutral fins", ()),
    ("PITCH", "Cmq", "Pitch damping", ("aero/ci2vel", "velocities/q-aero-rad_sec")),
    ("PITCH", "Cm_rcf", "Pitch due to RCF", ("fcs/rcf-pos-rad",)),
    ("PITCH", "Cm_lcf", "Pitch due to LCF", ("fcs/lcf-pos-rad",)),
    ("YAW", "Cnb", "Yaw due to sideslip (weathercock)", ("aero/beta-rad",)),
    ("YAW", "Cnp", "Yaw due to roll rate", ("aero/bi2vel", "velocities/p-aero-rad_sec")),
    ("YAW", "Cnr", "Yaw damping", ("aero/bi2vel", "velocities/r-aero-rad_sec")),
    ("YAW", "Cn_rcf", "Yaw due to RCF", ("fcs/rcf-pos-rad",)),
    ("YAW", "Cn_lcf", "Yaw due to LCF", ("fcs/lcf-pos-rad",)),
)
_AXIS_LENGTH = {"ROLL": "metrics/bw-ft", "PITCH": "metrics/cbarw-ft", "YAW": "metrics/bw-ft"}
# Model-error scale factors (Systems/vtail_glider_uncertainty.xml declares them, 1 by default, and
# glider_rl.sim.uncertainty draws them): each term is multiplied by the one its key names.
_DAMPING = ("CYp", "CYr", "CLq", "Clp", "Clr", "Cmq", "Cnp", "Cnr")


def scale_property(key: str) -> str | None:
    """The model-error factor that multiplies a term: drag, lift, static pitch, damping or one fin's effectiveness.

    The lateral static terms (CYb, Clb, Cnb) have none. A fin's drag (CD_rcf2) scales with the drag.
    """
    if key.startswith("CD"):
        return "uncertainty/cd-scale"
    if key in _DAMPING:
        return "uncertainty/damping-scale"
    for fin in ("rcf", "lcf"):
        if key.endswith(f"_{fin}"):
            return f"uncertainty/{fin}-effectiveness"
    return {"CL": "uncertainty/cl-scale", "Cm": "uncertainty/cm-scale"}.get(key)


def _table_xml(values: np.ndarray, tables: AeroTables, indent: str) -> list[str]:
    header = indent + "      " + "".join(f"{m:>10.3f}" for m in tables.mach)
    rows = [
        indent + f"{math.radians(a):9.5f} " + "".join(f"{v:>10.5f}" for v in values[i])
        for i, a in enumerate(tables.alpha_deg)
    ]
    return [
        f"{indent}<table>",
        f'{indent}  <independentVar lookup="row">aero/alpha-rad</independentVar>',
        f'{indent}  <independentVar lookup="column">velocities/mach</independentVar>',
        f"{indent}  <tableData>",
        header,
        *[f"  {r}" for r in rows],
        f"{indent}  </tableData>",
        f"{indent}</table>",
    ]


def aerodynamics_xml(tables: AeroTables) -> str:
    """The ``<aerodynamics>`` element for the JSBSim aircraft, as text."""
    lines = [BEGIN_MARKER, "<aerodynamics>"]
    for axis in ("DRAG", "SIDE", "LIFT", "ROLL", "PITCH", "YAW"):
        unit = ' unit="LBSFT"' if axis in _AXIS_LENGTH else ""  # moment axes only
        lines.append(f'  <axis name="{axis}"{unit}>')
        for ax, key, description, props in _TERMS:
            if ax != axis:
                continue
            lines.append(f'    <function name="aero/coefficient/{key}">')
            lines.append(f"      <description>{description}</description>")
            lines.append("      <product>")
            lines.append("        <property>aero/qbar-area</property>")
            if axis in _AXIS_LENGTH:
                lines.append(f"        <property>{_AXIS_LENGTH[axis]}</property>")
            lines.extend(f"        <property>{p}</property>" for p in props)
            if (scale := scale_property(key)) is not None:
                lines.append(f"        <property>{scale}</property>")
            lines.extend(_table_xml(tables.coefficients[key], tables, "        "))
            lines.append("      </product>")
            lines.append("    </function>")
        lines.append("  </axis>")
    lines += ["</aerodynamics>", END_MARKER]
    return "\n".join(lines) + "\n"


def splice(xml_text: str, aero_text: str) -> str:
    """Replace the generated section of an aircraft file with ``aero_text``."""
    start, end = xml_text.find(BEGIN_MARKER), xml_text.find(END_MARKER)
    if start < 0 or end < start:
        raise ValueError(f"aircraft file lacks the markers {BEGIN_MARKER!r} ... {END_MARKER!r}")
    indent = xml_text[xml_text.rfind("\n", 0, start) + 1 : start]
    body = "\n".join(indent + line if line else line for line in aero_text.rstrip("\n").split("\n"))
    return xml_text[: start - len(indent)] + body + xml_text[end + len(END_MARKER) :]
