"""Vehicle-file loader of the fixed-wing plant (YAML ``type: fixed_wing``): :func:`load` reads the
aerodynamic model (``aero.model``: the coefficient model of seed 000 or the stability-derivative
model of seed 001), propulsion, actuators, validity range and nominal condition, range-checks every
key, refuses unknown keys and builds a :class:`flight_sim.fixed_wing.FixedWingPlant`."""

from __future__ import annotations

import math

import numpy as np

from flight_sim import (
    propulsion as propulsion_module,
)
from flight_sim import (
    rigid_body,
)
from flight_sim.aero import coefficient_model
from flight_sim.aero import stability_derivative_model as sdm
from flight_sim.aero.base import (
    CONTROL_NAMES,
    CONTROL_UNITS,
    AeroModel,
)
from flight_sim.config import ConfigError, ConfigReader
from flight_sim.constants import G0_MPS2
from flight_sim.fixed_wing import FixedWingPlant
from flight_sim.fixed_wing_data import ActuatorLimits, NominalCondition, ValidityRange
from flight_sim.simulator_declarations import TRIM_ALTITUDE_M

AERO_MODELS = ("coefficient", "stability_derivative")

#: YAML keys of ``aero`` (model: stability_derivative): key -> (field, min, max).
_SD_KEYS = (
    ("s_ref_m2", "s_ref_m2", 0.0, None),
    ("cbar_m", "cbar_m", 0.0, None),
    ("span_m", "span_m", 0.0, None),
    ("mach_ref", "mach_ref", 0.0, None),
    ("CL0", "cl0", None, None),
    ("CL_alpha", "cl_alpha", None, None),
    ("CL_mach", "cl_mach", None, None),
    ("CL_q", "cl_q", None, None),
    ("CL_alphadot", "cl_alphadot", None, None),
    ("CL_de", "cl_de", None, None),
    ("CD_min", "cd_min", -1.0, None),
    ("K_polar", "k_polar", -1.0, None),
    ("CL_min", "cl_min", None, None),
    ("CD_mach", "cd_mach", None, None),
    ("CD_de", "cd_de", None, None),
    ("Cm0", "cm0", None, None),
    ("Cm_alpha", "cm_alpha", None, None),
    ("Cm_mach", "cm_mach", None, None),
    ("Cm_q", "cm_q", None, None),
    ("Cm_alphadot", "cm_alphadot", None, None),
    ("Cm_de", "cm_de", None, None),
    ("CY_beta", "cy_beta", None, None),
    ("CY_p", "cy_p", None, None),
    ("CY_r", "cy_r", None, None),
    ("CY_da", "cy_da", None, None),
    ("CY_dr", "cy_dr", None, None),
    ("Cl_beta", "cl_beta", None, None),
    ("Cl_p", "cl_p", None, None),
    ("Cl_r", "cl_r", None, None),
    ("Cl_da", "cl_da", None, None),
    ("Cl_dr", "cl_dr", None, None),
    ("Cn_beta", "cn_beta", None, None),
    ("Cn_p", "cn_p", None, None),
    ("Cn_r", "cn_r", None, None),
    ("Cn_da", "cn_da", None, None),
    ("Cn_dr", "cn_dr", None, None),
)


def _load_sd_aero(r: ConfigReader) -> sdm.StabilityDerivativeModel:
    r.string("model", choices=("stability_derivative",))
    kw = {}
    for key, field, lo, _hi in _SD_KEYS:
        if lo == 0.0:
            kw[field] = r.number(key, min=0.0, min_exclusive=True)
        elif lo == -1.0:
            kw[field] = r.number(key, min=0.0)
        else:
            kw[field] = r.number(key)
    r.finish()
    return sdm.StabilityDerivativeModel(**kw)


def _load_actuators(r: ConfigReader) -> ActuatorLimits:
    lower, upper, rate = [], [], []
    for ch, unit in zip(CONTROL_NAMES, CONTROL_UNITS, strict=True):
        c = r.section(ch)
        if unit == "rad":
            lo = c.angle("min", min_deg=-90.0, max_deg=90.0)
            hi = c.angle("max", min_deg=-90.0, max_deg=90.0)
            rt = math.radians(c.number("rate_deg_s", min=0.0, min_exclusive=True))
        else:
            lo = c.number("min", min=0.0, max=1.0)
            hi = c.number("max", min=0.0, max=1.0)
            rt = c.number("rate_per_s", min=0.0, min_exclusive=True)
        c.finish()
        if not lo < hi:
            raise c.error("max" + ("_deg" if unit == "rad" else ""), "must be greater than min")
        lower.append(lo)
        upper.append(hi)
        rate.append(rt)
    r.finish()
    return ActuatorLimits(tuple(lower), tuple(upper), tuple(rate))


def _load_validity(r: ConfigReader) -> ValidityRange:
    a_lo = r.angle("alpha_min", min_deg=-90.0, max_deg=90.0)
    a_hi = r.angle("alpha_max", min_deg=-90.0, max_deg=90.0)
    b_lo = r.angle("beta_min", min_deg=-90.0, max_deg=90.0)
    b_hi = r.angle("beta_max", min_deg=-90.0, max_deg=90.0)
    m_lo = r.number("mach_min", min=0.0)
    m_hi = r.number("mach_max", min=0.0, min_exclusive=True)
    r.finish()
    if not a_lo < a_hi:
        raise r.error("alpha_max_deg", "must be greater than alpha_min_deg")
    if not b_lo < b_hi:
        raise r.error("beta_max_deg", "must be greater than beta_min_deg")
    if not m_lo < m_hi:
        raise r.error("mach_max", "must be greater than mach_min")
    return ValidityRange(a_lo, a_hi, b_lo, b_hi, m_lo, m_hi)


def load(reader: ConfigReader) -> FixedWingPlant:
    """Build a :class:`FixedWingPlant` from a whole vehicle file (``type: fixed_wing``).

    Keys (see ``config/vehicles/b747_cruise.yaml``): ``type``, ``name``, ``mass_kg``, ``inertia``
    {``ixx_kgm2``, ``iyy_kgm2``, ``izz_kgm2``, ``ixz_kgm2`` (∫xz dm, Etkin's sign), optional
    ``ixy_kgm2``, ``iyz_kgm2``}, optional ``g_mps2``, optional ``atmosphere``
    {``density_override_kgpm3``}, ``aero`` {``model``: coefficient | stability_derivative, ...},
    ``propulsion`` (:func:`flight_sim.propulsion.load`), ``actuators`` {elevator/aileron/rudder:
    ``min_deg``, ``max_deg``, ``rate_deg_s``; throttle: ``min``, ``max``, ``rate_per_s``},
    ``validity`` (optional when the aero model carries its own) {``alpha_min_deg``,
    ``alpha_max_deg``, ``beta_min_deg``, ``beta_max_deg``, ``mach_min``, ``mach_max``}, optional
    ``nominal`` {``altitude_m``, ``airspeed_mps``}.

    Every problem raises one :class:`~flight_sim.config.ConfigError` naming file and key; the plant
    is built only after the whole file validated (nothing half-loaded).
    """
    reader.string("type", choices=("fixed_wing",))
    name = reader.string("name")
    mass = reader.number("mass_kg", min=0.0, min_exclusive=True)
    ir = reader.section("inertia")
    ixx = ir.number("ixx_kgm2", min=0.0, min_exclusive=True)
    iyy = ir.number("iyy_kgm2", min=0.0, min_exclusive=True)
    izz = ir.number("izz_kgm2", min=0.0, min_exclusive=True)
    ixz = ir.number("ixz_kgm2", 0.0)
    ixy = ir.number("ixy_kgm2", 0.0)
    iyz = ir.number("iyz_kgm2", 0.0)
    ir.finish()
    j = rigid_body.inertia_tensor(ixx, iyy, izz, ixz, ixy, iyz)
    eig = np.linalg.eigvalsh(j)
    if eig[0] <= 0.0:
        raise ir.error(
            None,
            "inertia tensor is not positive definite "
            f"(eigenvalues {', '.join(f'{e:.4g}' for e in eig)} kg m^2)",
        )
    if not (ixx + iyy >= izz and iyy + izz >= ixx and izz + ixx >= iyy):
        raise ir.error(
            None,
            "principal moments violate the triangle inequality (ixx + iyy >= izz etc.): "
            "not a physical body",
        )
    g = reader.number("g_mps2", G0_MPS2, min=0.0, min_exclusive=True)
    rho_override = None
    if reader.has("atmosphere"):
        ar = reader.section("atmosphere")
        rho_override = ar.number("density_override_kgpm3", None, min=0.0, min_exclusive=True)
        ar.finish()
    aero_r = reader.section("aero")
    kind = aero_r.string("model", choices=AERO_MODELS)
    aero: AeroModel
    if kind == "stability_derivative":
        aero = _load_sd_aero(aero_r)
    else:
        aero = coefficient_model.load(aero_r)
    prop = propulsion_module.load(reader.section("propulsion"))
    actuators = _load_actuators(reader.section("actuators"))
    validity = None
    if reader.has("validity") or getattr(aero, "validity", None) is None:
        validity = _load_validity(reader.section("validity"))
    nominal = None
    if reader.has("nominal"):
        nr = reader.section("nominal")
        nominal = NominalCondition(
            TRIM_ALTITUDE_M.read(nr), nr.number("airspeed_mps", min=0.0, min_exclusive=True)
        )
        nr.finish()
    # Optional tail data for the neutral point; validated by
    # flight_control.analysis.stability.load_tail_data.
    reader.raw("static_stability", None)
    reader.finish()
    try:
        mass_props = rigid_body.MassProperties(mass, j)
        return FixedWingPlant(
            name=name,
            mass_props=mass_props,
            aero=aero,
            propulsion=prop,
            actuators=actuators,
            validity=validity,
            g_mps2=g,
            density_override_kgpm3=rho_override,
            nominal=nominal,
            source=reader.file,
        )
    except ValueError as exc:
        raise ConfigError(reader.file, "aero", str(exc)) from None
