"""Size: one declaration per vehicle-file key (about 110 keys over four loaders), a table rather
than code; splitting it by loader would scatter the one place a vehicle file's keys are listed.

The vehicle files' numeric keys, declared once with :mod:`flight_sim.settings`: name (the file
key, with its unit suffix where it has one), unit, the range the loader checks, the default of an
optional key and a one-line doc.  The loaders (:mod:`flight_sim.fixed_wing_file`,
:mod:`flight_sim.quadrotor_file`, :func:`flight_sim.aero.coefficient_model.load`,
:func:`flight_sim.propulsion.load`) read the keys through these groups, and ``docs/settings.md``
shows them (``tools/settings_doc.py``).

The groups hold no ROS parameters: a vehicle is chosen by file, not tuned by parameter.
"""

from __future__ import annotations

import math
from typing import Any

from flight_sim.config import ConfigReader
from flight_sim.constants import G0_MPS2, G0_SEED_MPS2, RHO0_SL_KGPM3
from flight_sim.settings import Setting, SettingGroup, markdown
from flight_sim.simulator_declarations import (
    TRIM_ALTITUDE_M,
    TRIM_GAMMA_RAD,
    TRIM_SOLVE_FOR,
    TRIM_THROTTLE,
)

_MISSING = object()


def read(setting: Setting, reader: ConfigReader, default: Any = _MISSING) -> Any:
    """The SI value of ``setting`` in a vehicle-file section: the declared default when the key is
    absent (``default`` overrides it; a setting without either is required).

    A missing degree key is reported with its radian alternative, as ``ConfigReader.angle`` does.
    """
    if default is _MISSING:
        default = setting.default if setting.default is not None else _MISSING
    if default is _MISSING and not setting.present(reader) and setting.scale != 1.0:
        raise reader.error(setting.key, f"missing required key ({setting.key} or {setting.name})")
    if default is _MISSING:
        return setting.read(reader)
    if default is None and reader.has(setting.key) and reader.raw(setting.key) is None:
        return None  # an explicit null of an optional key without default, as ConfigReader.number
    return setting.read(reader, default)


def read_group(group: SettingGroup, reader: ConfigReader) -> dict[str, Any]:
    """``{name: SI value}`` of every setting of ``group`` (:func:`read`), in declaration order."""
    return {s.name: read(s, reader) for s in group}


_RAD90 = math.radians(90.0)

# ----------------------------------------------------------------------------------- fixed wing
FIXED_WING = SettingGroup(
    "vehicle: fixed_wing",
    "Top-level numeric keys of a fixed-wing vehicle file (`type: fixed_wing`).",
    (
        Setting("mass_kg", "kg", "vehicle mass", min=0.0, min_exclusive=True),
        Setting(
            "g_mps2", "m/s^2", "gravitational acceleration", G0_MPS2, min=0.0, min_exclusive=True
        ),
    ),
)

FIXED_WING_INERTIA = SettingGroup(
    "vehicle: fixed_wing inertia",
    "The `inertia` section of a fixed-wing vehicle file (body FRD axes about the centre of "
    "mass; the tensor must be positive definite and the principal moments obey the triangle "
    "inequality).",
    (
        Setting("ixx_kgm2", "kg m^2", "roll moment of inertia", min=0.0, min_exclusive=True),
        Setting("iyy_kgm2", "kg m^2", "pitch moment of inertia", min=0.0, min_exclusive=True),
        Setting("izz_kgm2", "kg m^2", "yaw moment of inertia", min=0.0, min_exclusive=True),
        Setting("ixz_kgm2", "kg m^2", "product of inertia ∫xz dm (Etkin's sign)", 0.0),
        Setting("ixy_kgm2", "kg m^2", "product of inertia ∫xy dm", 0.0),
        Setting("iyz_kgm2", "kg m^2", "product of inertia ∫yz dm", 0.0),
    ),
)

#: Optional; absent means the standard atmosphere's density.
DENSITY_OVERRIDE_KGPM3 = Setting(
    "density_override_kgpm3",
    "kg/m^3",
    "air density used instead of the standard atmosphere's (optional)",
    min=0.0,
    min_exclusive=True,
)

#: Optional; absent with a density override means US76 a at the nominal altitude (a frozen
#: atmosphere: flight_sim.fixed_wing, "Air data"), absent without one means US76 a.
SOUND_SPEED_OVERRIDE_MPS = Setting(
    "sound_speed_override_mps",
    "m/s",
    "speed of sound used instead of the standard atmosphere's (optional; with a density "
    "override, default US76 a at the nominal altitude)",
    min=0.0,
    min_exclusive=True,
)

#: The atmosphere model of the plant: US76 (default) or the book's ADC of Stevens & Lewis
#: (flight_sim.atmosphere_stevens_lewis, the F-16's own).
ATMOSPHERE_MODEL = Setting(
    "model",
    "-",
    "atmosphere model: us76 or stevens_lewis (the F-16 book's ADC)",
    "us76",
    kind="str",
    choices=("us76", "stevens_lewis"),
)

ATMOSPHERE = SettingGroup(
    "vehicle: fixed_wing atmosphere",
    "The optional `atmosphere` section of a fixed-wing vehicle file.",
    (ATMOSPHERE_MODEL, DENSITY_OVERRIDE_KGPM3, SOUND_SPEED_OVERRIDE_MPS),
)

SD_AERO = SettingGroup(
    "vehicle: fixed_wing aero (stability_derivative)",
    "The `aero` section of a `model: stability_derivative` vehicle file (seed 001): geometry and "
    "nondimensional derivatives (per rad; rates made nondimensional with c̄ / (2 V) or "
    "b / (2 V); `*_mach` per unit Mach from `mach_ref`).  All required.",
    (
        Setting("s_ref_m2", "m^2", "wing reference area S", min=0.0, min_exclusive=True),
        Setting("cbar_m", "m", "mean aerodynamic chord c̄", min=0.0, min_exclusive=True),
        Setting("span_m", "m", "wing span b", min=0.0, min_exclusive=True),
        Setting(
            "mach_ref", "-", "reference Mach of the `*_mach` terms", min=0.0, min_exclusive=True
        ),
        Setting(
            "cl0",
            "-",
            "lift coefficient at zero alpha, reference Mach, zero elevator",
            file_key="CL0",
        ),
        Setting("cl_alpha", "1/rad", "lift-curve slope", file_key="CL_alpha"),
        Setting("cl_mach", "-", "lift change per unit Mach from mach_ref", file_key="CL_mach"),
        Setting("cl_q", "-", "lift per nondimensional pitch rate q c̄ / (2 V)", file_key="CL_q"),
        Setting(
            "cl_alphadot",
            "-",
            "lift per nondimensional alpha rate α̇ c̄ / (2 V)",
            file_key="CL_alphadot",
        ),
        Setting("cl_de", "1/rad", "lift per elevator deflection", file_key="CL_de"),
        Setting(
            "cd_min", "-", "minimum drag coefficient of the polar", file_key="CD_min", min=0.0
        ),
        Setting(
            "k_polar",
            "-",
            "induced-drag factor of the polar CD = CD_min + K (CL - CL_min)^2",
            file_key="K_polar",
            min=0.0,
        ),
        Setting("cl_min", "-", "lift coefficient of minimum drag", file_key="CL_min"),
        Setting("cd_mach", "-", "drag change per unit Mach from mach_ref", file_key="CD_mach"),
        Setting("cd_de", "1/rad", "drag per elevator deflection", file_key="CD_de"),
        Setting(
            "cm0",
            "-",
            "pitching-moment coefficient at zero alpha, reference Mach, zero elevator",
            file_key="Cm0",
        ),
        Setting(
            "cm_alpha",
            "1/rad",
            "pitching moment per alpha (static stability)",
            file_key="Cm_alpha",
        ),
        Setting(
            "cm_mach",
            "-",
            "pitching-moment change per unit Mach from mach_ref",
            file_key="Cm_mach",
        ),
        Setting(
            "cm_q",
            "-",
            "pitching moment per nondimensional pitch rate (pitch damping)",
            file_key="Cm_q",
        ),
        Setting(
            "cm_alphadot",
            "-",
            "pitching moment per nondimensional alpha rate",
            file_key="Cm_alphadot",
        ),
        Setting(
            "cm_de",
            "1/rad",
            "pitching moment per elevator deflection (elevator power)",
            file_key="Cm_de",
        ),
        Setting("cy_beta", "1/rad", "side force per sideslip", file_key="CY_beta"),
        Setting(
            "cy_p", "-", "side force per nondimensional roll rate p b / (2 V)", file_key="CY_p"
        ),
        Setting(
            "cy_r", "-", "side force per nondimensional yaw rate r b / (2 V)", file_key="CY_r"
        ),
        Setting("cy_da", "1/rad", "side force per aileron deflection", file_key="CY_da"),
        Setting("cy_dr", "1/rad", "side force per rudder deflection", file_key="CY_dr"),
        Setting(
            "cl_beta", "1/rad", "rolling moment per sideslip (dihedral effect)", file_key="Cl_beta"
        ),
        Setting(
            "cl_p",
            "-",
            "rolling moment per nondimensional roll rate (roll damping)",
            file_key="Cl_p",
        ),
        Setting("cl_r", "-", "rolling moment per nondimensional yaw rate", file_key="Cl_r"),
        Setting(
            "cl_da",
            "1/rad",
            "rolling moment per aileron deflection (aileron power)",
            file_key="Cl_da",
        ),
        Setting("cl_dr", "1/rad", "rolling moment per rudder deflection", file_key="Cl_dr"),
        Setting(
            "cn_beta",
            "1/rad",
            "yawing moment per sideslip (weathercock stability)",
            file_key="Cn_beta",
        ),
        Setting("cn_p", "-", "yawing moment per nondimensional roll rate", file_key="Cn_p"),
        Setting(
            "cn_r", "-", "yawing moment per nondimensional yaw rate (yaw damping)", file_key="Cn_r"
        ),
        Setting(
            "cn_da",
            "1/rad",
            "yawing moment per aileron deflection (adverse yaw)",
            file_key="Cn_da",
        ),
        Setting(
            "cn_dr",
            "1/rad",
            "yawing moment per rudder deflection (rudder power)",
            file_key="Cn_dr",
        ),
    ),
)

ACTUATOR_SURFACE = SettingGroup(
    "vehicle: fixed_wing actuators (elevator, aileron, rudder)",
    "Each control surface's section under `actuators` (`min` must be below `max`).",
    (
        Setting(
            "min_rad", "rad", "lower deflection limit", file_key="min_deg", min=-_RAD90, max=_RAD90
        ),
        Setting(
            "max_rad", "rad", "upper deflection limit", file_key="max_deg", min=-_RAD90, max=_RAD90
        ),
        # The file key reads deg_s, not degps, so Setting does not convert it: the loader does.
        Setting("rate_deg_s", "deg/s", "deflection rate limit", min=0.0, min_exclusive=True),
    ),
)

ACTUATOR_THROTTLE = SettingGroup(
    "vehicle: fixed_wing actuators (throttle)",
    "The `actuators.throttle` section (`min` must be below `max`).",
    (
        Setting("min", "-", "lower throttle limit", min=0.0, max=1.0),
        Setting("max", "-", "upper throttle limit", min=0.0, max=1.0),
        Setting("rate_per_s", "1/s", "throttle rate limit", min=0.0, min_exclusive=True),
    ),
)

VALIDITY = SettingGroup(
    "vehicle: fixed_wing validity",
    "The `validity` section: the flight envelope the aero data covers (each min below its max; "
    "optional when the aero model carries its own).",
    (
        Setting(
            "alpha_min_rad",
            "rad",
            "lowest angle of attack",
            file_key="alpha_min_deg",
            min=-_RAD90,
            max=_RAD90,
        ),
        Setting(
            "alpha_max_rad",
            "rad",
            "highest angle of attack",
            file_key="alpha_max_deg",
            min=-_RAD90,
            max=_RAD90,
        ),
        Setting(
            "beta_min_rad",
            "rad",
            "lowest sideslip",
            file_key="beta_min_deg",
            min=-_RAD90,
            max=_RAD90,
        ),
        Setting(
            "beta_max_rad",
            "rad",
            "highest sideslip",
            file_key="beta_max_deg",
            min=-_RAD90,
            max=_RAD90,
        ),
        Setting("mach_min", "-", "lowest Mach", min=0.0),
        Setting("mach_max", "-", "highest Mach", min=0.0, min_exclusive=True),
    ),
)

NOMINAL_AIRSPEED_MPS = Setting(
    "airspeed_mps", "m/s", "nominal true airspeed", min=0.0, min_exclusive=True
)

NOMINAL = SettingGroup(
    "vehicle: fixed_wing nominal",
    "The optional `nominal` section: the condition the vehicle is trimmed at by default "
    "(flight path, fixed throttle and what it frees as in docs/trim.md).",
    (TRIM_ALTITUDE_M, NOMINAL_AIRSPEED_MPS, TRIM_GAMMA_RAD, TRIM_THROTTLE, TRIM_SOLVE_FOR),
)

COEFFICIENT_AERO = SettingGroup(
    "vehicle: fixed_wing aero (coefficient)",
    "The `aero` section of a `model: coefficient` vehicle file (seed 000, tail-controlled "
    "missile): lift and polar in aerodynamic axes, moments about `x_ref_m`; rate terms multiply "
    "ℓ_ref q / V_a.  `y_m` must differ from `x_m`.",
    (
        Setting("s_ref_m2", "m^2", "reference area S", min=0.0, min_exclusive=True),
        Setting("l_ref_m", "m", "reference length ℓ_ref", min=0.0, min_exclusive=True),
        Setting("cz_alpha", "1/rad", "lift slope C_zα"),
        Setting("cz_deltam", "1/rad", "lift per pitch-fin deflection C_zδm"),
        Setting("cx0", "-", "zero-lift drag C_x0 of the polar C_x = C_x0 + k C_z²", min=0.0),
        Setting("k_polar", "-", "induced-drag factor k of the polar", min=0.0),
        Setting("x_m", "m", "X = x_F − x_G,ref: aerodynamic centre ahead of the reference CG"),
        Setting(
            "y_m", "m", "Y = x_Fδm − x_G,ref: fin centre of pressure ahead of the reference CG"
        ),
        Setting("cm_q", "-", "pitch damping C_mq"),
        Setting("x_ref_m", "m", "reference point of the moment data from the nose tip, forward"),
        Setting("cz_q", "-", "lift per pitch rate C_zq", 0.0),
        Setting("cm0", "-", "pitching moment at zero normal force about x_ref", 0.0),
        Setting("cy0", "-", "side force at zero sideslip", 0.0),
        Setting("cy_beta", "1/rad", "side force per sideslip", 0.0),
        Setting("cy_deltan", "1/rad", "side force per yaw-fin deflection", 0.0),
        Setting("cy_r", "-", "side force per yaw rate", 0.0),
        Setting("cl0", "-", "rolling moment at zero sideslip", 0.0),
        Setting("cl_beta", "1/rad", "rolling moment per sideslip", 0.0),
        Setting("cl_deltal", "1/rad", "rolling moment per roll-fin deflection", 0.0),
        Setting("cl_p", "-", "roll damping", 0.0),
        Setting("cn0", "-", "yawing moment at zero sideslip about x_ref", 0.0),
        Setting("cn_beta", "1/rad", "yawing moment per sideslip", 0.0),
        Setting("cn_deltan", "1/rad", "yawing moment per yaw-fin deflection", 0.0),
        Setting("cn_r", "-", "yaw damping", 0.0),
        Setting(
            "alpha0_rad",
            "rad",
            "incidence of zero lift at zero pitch-fin deflection",
            0.0,
            file_key="alpha0_deg",
            min=math.radians(-30.0),
            max=math.radians(30.0),
        ),
        Setting("x_cg_m", "m", "current CG from the nose tip, forward (absent: at x_ref_m)"),
    ),
)

STATIC_STABILITY = SettingGroup(
    "vehicle: fixed_wing static_stability",
    "The optional `static_stability` section: tail data for the neutral point (seed 001), read "
    "by `flight_control.analysis.stability.load_tail_data`; h values are fractions of c̄ from its "
    "leading edge.",
    (
        Setting("h_cg", "-", "CG position h", min=-2.0, max=3.0),
        Setting("h_nwb", "-", "neutral point of the wing-body h_nwb", min=-2.0, max=3.0),
        Setting("a_wb", "1/rad", "wing-body lift-curve slope", min=0.0, min_exclusive=True),
        Setting("a_t", "1/rad", "tail lift-curve slope", min=0.0, min_exclusive=True),
        Setting("s_ref_m2", "m^2", "wing reference area S", min=0.0, min_exclusive=True),
        Setting("s_t_m2", "m^2", "tail area S_t", min=0.0, min_exclusive=True),
        Setting("cbar_m", "m", "mean aerodynamic chord c̄", min=0.0, min_exclusive=True),
        Setting(
            "l_t_m",
            "m",
            "tail arm l_t (CG to tail aerodynamic centre)",
            min=0.0,
            min_exclusive=True,
        ),
        Setting("deps_dalpha", "-", "downwash gradient ∂ε/∂α", 0.0, min=0.0, max=0.999),
        Setting("dcmp_dalpha", "1/rad", "propulsive pitching-moment slope ∂C_mp/∂α", 0.0),
    ),
)

# ----------------------------------------------------------------------------------- propulsion
PROPULSION = SettingGroup(
    "vehicle: propulsion",
    "Keys of the `propulsion` section common to both models (`throttle_min` below "
    "`throttle_max`).",
    (
        Setting("offset_z_m", "m", "thrust line below the CG (> 0: nose-up moment)", 0.0),
        Setting("throttle_min", "-", "lower throttle limit", 0.0, min=0.0, max=1.0),
        Setting("throttle_max", "-", "upper throttle limit", 1.0, min=0.0, max=1.0),
    ),
)

PROPULSION_ROCKET = SettingGroup(
    "vehicle: propulsion (rocket)",
    "`model: rocket` (seed 000): thrust from ISP, propellant flow and nozzle exit "
    "(`mass_flow_max_kgps` above `mass_flow_min_kgps`).",
    (
        Setting("isp_s", "s", "vacuum specific impulse", min=0.0, min_exclusive=True),
        Setting("mass_flow_min_kgps", "kg/s", "propellant flow at zero throttle", min=0.0),
        Setting(
            "mass_flow_max_kgps",
            "kg/s",
            "propellant flow at full throttle",
            min=0.0,
            min_exclusive=True,
        ),
        Setting("exit_pressure_pa", "Pa", "nozzle exit pressure", min=0.0),
        Setting("exit_area_m2", "m^2", "nozzle exit area", min=0.0),
        Setting(
            "g0_mps2",
            "m/s^2",
            "gravity in the ISP definition (the seed's 9.81)",
            G0_SEED_MPS2,
            min=0.0,
            min_exclusive=True,
        ),
    ),
)

PROPULSION_THROTTLE = SettingGroup(
    "vehicle: propulsion (throttle)",
    "`model: throttle`: T = τ T_max (ρ / ρ_ref)^n.",
    (
        Setting(
            "max_thrust_n", "N", "thrust at full throttle and ρ_ref", min=0.0, min_exclusive=True
        ),
        Setting(
            "rho_ref_kgpm3",
            "kg/m^3",
            "density at which max_thrust_n is given",
            RHO0_SL_KGPM3,
            min=0.0,
            min_exclusive=True,
        ),
        Setting(
            "density_exponent",
            "-",
            "n (0: thrust independent of altitude; about 0.7 for jets)",
            0.0,
            min=0.0,
            max=2.0,
        ),
    ),
)

# ----------------------------------------------------------------------------------- quadrotor
QUADROTOR = SettingGroup(
    "vehicle: quadrotor",
    "Numeric keys of a quadrotor vehicle file (`type: quadrotor`, docs/quadrotor.md); "
    "`omega_max_radps` must exceed `omega_min_radps` and the hover rotor speed.",
    (
        Setting("mass_kg", "kg", "vehicle mass", min=0.0, min_exclusive=True),
        Setting("arm_m", "m", "rotor arm length of the X layout", min=0.0, min_exclusive=True),
        Setting(
            "k_f",
            "N/(rad/s)^2",
            "rotor thrust coefficient: T = k_f ω²",
            min=0.0,
            min_exclusive=True,
        ),
        Setting(
            "k_m_m", "m", "rotor torque-to-thrust ratio: Q = k_m T", min=0.0, min_exclusive=True
        ),
        Setting(
            "motor_time_constant_s",
            "s",
            "first-order motor time constant",
            min=0.0,
            min_exclusive=True,
        ),
        Setting("omega_min_radps", "rad/s", "lowest rotor speed", min=0.0),
        Setting("omega_max_radps", "rad/s", "highest rotor speed", min=0.0, min_exclusive=True),
        Setting("drag_nu_kgpm", "kg/m", "translational drag coefficient", 0.0, min=0.0),
        Setting("drag_mu_kgm2", "kg m^2", "rotational drag coefficient", 0.0, min=0.0),
    ),
)

QUADROTOR_INERTIA = SettingGroup(
    "vehicle: quadrotor inertia_kgm2",
    "The `inertia_kgm2` section: principal moments in body FRD axes (triangle inequality "
    "checked).",
    (
        Setting("ixx", "kg m^2", "roll moment of inertia", min=0.0, min_exclusive=True),
        Setting("iyy", "kg m^2", "pitch moment of inertia", min=0.0, min_exclusive=True),
        Setting("izz", "kg m^2", "yaw moment of inertia", min=0.0, min_exclusive=True),
    ),
)

# ----------------------------------------------------------------------- table aero, power lag
TABLE_AERO = SettingGroup(
    "vehicle: aero (model: table)",
    "Scalar keys of the table-lookup aerodynamic model (flight_sim/aero/table_model.py, "
    "docs/f16.md); the tables and the coefficient build-up are lists, described there.",
    (
        Setting("s_ref_m2", "m^2", "reference (wing) area S", min=0.0, min_exclusive=True),
        Setting(
            "b_ref_m",
            "m",
            "reference span b (C_l, C_n, p and r terms)",
            min=0.0,
            min_exclusive=True,
        ),
        Setting(
            "c_ref_m", "m", "mean aerodynamic chord (C_m, q terms)", min=0.0, min_exclusive=True
        ),
        Setting("x_ref_m", "m", "moment reference point, body x, positive forward"),
        Setting("x_cg_m", "m", "current CG, body x, positive forward (default: x_ref_m)"),
        Setting(
            "out_of_range",
            "-",
            "beyond the breakpoints: extrapolate (the book's subroutines) or clamp",
            "extrapolate",
            kind="str",
            choices=("extrapolate", "clamp"),
        ),
    ),
)

POWER_LAG_ENGINE = SettingGroup(
    "vehicle: propulsion (model: power_lag)",
    "Scalar keys of the idle/military/maximum thrust-table engine with the Stevens & Lewis power "
    "lag (flight_sim/propulsion_power_lag.py, docs/f16.md); the thrust tables are lists.",
    (
        Setting(
            "throttle_break",
            "-",
            "throttle of the military-power detent (TGEAR)",
            min=0.0,
            max=1.0,
            min_exclusive=True,
            max_exclusive=True,
        ),
        Setting(
            "gear_low_pct",
            "%",
            "commanded power per unit throttle below the detent",
            min=0.0,
            min_exclusive=True,
        ),
        Setting(
            "gear_high_pct",
            "%",
            "commanded power per unit throttle above the detent",
            min=0.0,
            min_exclusive=True,
        ),
        Setting(
            "gear_high_offset_pct",
            "%",
            "offset of the gearing above the detent: P_c = gear_high * throttle - offset",
            min=0.0,
        ),
        Setting("throttle_min", "-", "lowest throttle", 0.0, min=0.0, max=1.0),
        Setting("throttle_max", "-", "highest throttle", 1.0, min=0.0, max=1.0),
        Setting(
            "angular_momentum_kgm2ps",
            "kg m^2/s",
            "engine rotor angular momentum along +x body (gyroscopic moment -omega x h)",
            0.0,
        ),
    ),
)

GROUPS = (
    FIXED_WING,
    FIXED_WING_INERTIA,
    ATMOSPHERE,
    SD_AERO,
    COEFFICIENT_AERO,
    PROPULSION,
    PROPULSION_ROCKET,
    PROPULSION_THROTTLE,
    ACTUATOR_SURFACE,
    ACTUATOR_THROTTLE,
    VALIDITY,
    NOMINAL,
    STATIC_STABILITY,
    QUADROTOR,
    QUADROTOR_INERTIA,
    TABLE_AERO,
    POWER_LAG_ENGINE,
)


if __name__ == "__main__":
    print(markdown(GROUPS, "Vehicle file settings"), end="")
