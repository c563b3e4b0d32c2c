"""Coefficient aerodynamic model of seed 000 ("Control of aircraft", tail-controlled missile).

The model follows the seed's "Linearization of aerodynamic coefficients" and "Moments" pages:

Longitudinal coefficients are given in **aerodynamic axes** (lift C_z, drag C_x, seed notation)::

    C_z = C_zα (α − α0) + C_zδm δm + (ℓ_ref / V_a) C_zq q          [-]
    C_x = C_x0 + k C_z²                                              [-]   (polar)

and rotated into **aircraft (body) axes** by α (seed: "C_N = C_x sin α + C_z cos α")::

    C_N = C_x sin α + C_z cos α        (normal force, positive towards −z_FRD)
    C_A = C_x cos α − C_z sin α        (axial force, positive towards −x_FRD)

The pitching moment about the reference CG x_ref (seed: M_ay = M0 + F_z X + F_zm (Y − X))::

    C_m,ref = C_m0 + (X / ℓ_ref) C_N + ((Y − X) / ℓ_ref) C_Nδm δm + (ℓ_ref / V_a) C_mq q
    C_Nδm   = C_xδm sin α + C_zδm cos α,   C_xδm = 2 k C_z C_zδm

with X = x_F − x_G (aerodynamic centre minus CG) and Y = x_Fδm − x_G (control-surface centre of
pressure minus CG), lengths measured along the body x axis **positive forward** from the nose tip
(the seed's x_G = −4.10 m is 4.10 m behind the nose), so X < 0 (F behind G) is statically stable.

Lateral-directional coefficients are given in aircraft axes (seed)::

    C_Y = C_Y0 + C_Yβ β + C_Yδn δn + (ℓ_ref / V_a) C_Yr r
    C_l = C_l0 + C_lβ β + C_lδl δl + (ℓ_ref / V_a) C_lp p
    C_n,ref = C_n0 + C_nβ β + C_nδn δn + (ℓ_ref / V_a) C_nr r

Centre-of-gravity correction (seed): with the current CG at x_G(t),

    C_m(t) = C_m,ref + (x_ref − x_G(t)) / ℓ_ref · C_N
    C_n(t) = C_n,ref + (x_ref − x_G(t)) / ℓ_ref · C_Y
    C_mq(t) = C_mq,ref ((x_G(t) − x_Fδm) / (x_ref − x_Fδm))²   (likewise C_nr)

The seed writes the first two with C_N and C_Y; we derived the sign again: a force F_z = −Q S C_N
applied at a point d = x_ref − x_G ahead of the CG on the body x axis gives M_y = −d F_z = d Q S
C_N, so the correction is + d / ℓ_ref · C_N as printed.

Forces and moments (seed "Aerodynamic forces and moments in aircraft frame")::

    F_FRD = Q S_ref (−C_A, C_Y, −C_N),
    M_FRD = Q S_ref ℓ_ref (C_l, C_m, C_n)   about the current CG

Controls and sign conventions (those of :mod:`flight_sim.aero.base`): δm = ``elevator``
(positive trailing edge down: more normal force, nose-down moment, C_mδm = Y/ℓ_ref C_Nδm < 0 for a
tail-controlled vehicle), δl = ``aileron`` (positive gives a negative rolling moment, C_lδl < 0),
δn = ``rudder`` (positive trailing edge left: positive side force, negative yawing moment,
C_Yδn > 0, C_nδn < 0).  Positive β: air from the right, stable weathercock C_nβ > 0.

Simplification (stated): the longitudinal coefficients are rotated by α only (stability axes); at
the small sideslip angles of interest the cos β factors are dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np
import numpy.typing as npt

from flight_sim import vehicle_declarations
from flight_sim.aero.base import AILERON, ELEVATOR, RUDDER, AirData
from flight_sim.config import ConfigReader


@dataclass(frozen=True)
class CoefficientAeroParams:
    """Seed-000 coefficient set (all nondimensional unless a unit is given).

    Attributes
    ----------
    s_ref_m2, l_ref_m : reference area [m²] and length [m]
    cz_alpha, cz_deltam, cz_q : lift slopes [1/rad]; C_zq multiplies ℓ_ref q / V_a
    alpha0_rad : incidence of zero lift at δm = 0 [rad]
    cx0, k_polar : polar C_x = C_x0 + k C_z²
    cm0 : pitching moment at zero normal force about x_ref
    x_m, y_m : X = x_F − x_G,ref and Y = x_Fδm − x_G,ref [m], positive forward (seed table)
    cm_q : pitch damping, multiplies ℓ_ref q / V_a
    x_ref_m : reference point of the moment data from the nose tip, positive forward [m]
        (the seed's x_G = −4.10 m)
    x_cg_m : current CG from the nose tip [m]; ``None`` means at ``x_ref_m``
    cy0, cy_beta, cy_deltan, cy_r : side force (aircraft axes)
    cl0, cl_beta, cl_deltal, cl_p : rolling moment
    cn0, cn_beta, cn_deltan, cn_r : yawing moment about x_ref
    """

    s_ref_m2: float
    l_ref_m: float
    cz_alpha: float
    cz_deltam: float
    cx0: float
    k_polar: float
    x_m: float
    y_m: float
    cm_q: float
    x_ref_m: float
    alpha0_rad: float = 0.0
    cz_q: float = 0.0
    cm0: float = 0.0
    x_cg_m: float | None = None
    cy0: float = 0.0
    cy_beta: float = 0.0
    cy_deltan: float = 0.0
    cy_r: float = 0.0
    cl0: float = 0.0
    cl_beta: float = 0.0
    cl_deltal: float = 0.0
    cl_p: float = 0.0
    cn0: float = 0.0
    cn_beta: float = 0.0
    cn_deltan: float = 0.0
    cn_r: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if v is None and f.name == "x_cg_m":
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(
                    f"CoefficientAeroParams.{f.name} must be a finite number, got {v!r}"
                )
        if self.s_ref_m2 <= 0.0 or self.l_ref_m <= 0.0:
            raise ValueError("CoefficientAeroParams: s_ref_m2 and l_ref_m must be > 0")
        if self.k_polar < 0.0 or self.cx0 < 0.0:
            raise ValueError(
                "CoefficientAeroParams: cx0 and k_polar must be >= 0 (drag cannot be negative)"
            )
        if self.y_m == self.x_m:
            raise ValueError(
                "CoefficientAeroParams: y_m must differ from x_m (control arm Y − X = 0 gives no "
                "trim)"
            )

    @property
    def x_cg(self) -> float:
        """Current CG position from the nose tip [m] (x_ref when not set)."""
        return self.x_ref_m if self.x_cg_m is None else self.x_cg_m

    @property
    def static_margin_cal(self) -> float:
        """X / ℓ_ref about the *current* CG [calibres]; negative = statically stable (seed
        table)."""
        return (self.x_m + self.x_ref_m - self.x_cg) / self.l_ref_m


class CoefficientAeroModel:
    """Aerodynamic forces and moments of the seed-000 coefficient model (an :class:`AeroModel`).

    Parameters
    ----------
    params : CoefficientAeroParams

    The data's validity range (α, β, Mach) belongs to the vehicle file's top-level ``validity``
    section and is checked by the plant
    (:meth:`flight_sim.fixed_wing.FixedWingPlant.check_validity`).
    """

    validity = None

    def __init__(self, params: CoefficientAeroParams) -> None:
        self.params = params
        p = params
        d = p.x_ref_m - p.x_cg  # ref point ahead of the current CG [m]
        self._cg_shift = d / p.l_ref_m
        x_fdm = p.x_ref_m + p.y_m  # control centre of pressure from the nose tip
        ratio = ((p.x_cg - x_fdm) / (p.x_ref_m - x_fdm)) ** 2
        #: C_mq and C_nr at the current CG [1/rad] (module docstring, CG correction); read by the
        #: linearization and the static-stability checks
        self.cm_q_cg = p.cm_q * ratio
        self.cn_r_cg = p.cn_r * ratio

    def with_cg(self, x_cg_m: float) -> CoefficientAeroModel:
        """A copy of the model with the current CG at ``x_cg_m`` [m from the nose tip, positive
        forward]."""
        return CoefficientAeroModel(replace(self.params, x_cg_m=float(x_cg_m)))

    # --- coefficients -------------------------------------------------------------------------
    def longitudinal_coefficients(
        self, alpha_rad: float, deltam_rad: float, q_hat: float = 0.0
    ) -> tuple[float, float, float, float, float, float]:
        """(C_z, C_x, C_N, C_A, C_Nδm, C_m) at α, δm [rad] and q̂ = ℓ_ref q / V_a [-], about the
        current CG."""
        p = self.params
        cz = p.cz_alpha * (alpha_rad - p.alpha0_rad) + p.cz_deltam * deltam_rad + p.cz_q * q_hat
        cx = p.cx0 + p.k_polar * cz * cz
        sa, ca = math.sin(alpha_rad), math.cos(alpha_rad)
        cn = cx * sa + cz * ca
        ca_axial = cx * ca - cz * sa
        cx_dm = 2.0 * p.k_polar * cz * p.cz_deltam
        cn_dm = cx_dm * sa + p.cz_deltam * ca
        l_ref = p.l_ref_m
        cm = (
            p.cm0
            + p.x_m / l_ref * cn
            + (p.y_m - p.x_m) / l_ref * cn_dm * deltam_rad
            + self.cm_q_cg * q_hat
            + self._cg_shift * cn
        )
        return cz, cx, cn, ca_axial, cn_dm, cm

    def forces_moments_frd(
        self,
        air: AirData,
        omega_frd_radps: npt.NDArray[np.float64],
        controls: npt.NDArray[np.float64],
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Aerodynamic force [N] and moment about the current CG [N m], both FRD.

        Parameters
        ----------
        air : flight_sim.aero.base.AirData
        omega_frd_radps : array (3,) body rates (p, q, r) [rad/s]
        controls : array (4,) (elevator δm, aileron δl, rudder δn [rad], throttle [-])
        """
        p = self.params
        v = air.airspeed_mps
        qbar_s = air.qbar_pa * p.s_ref_m2
        l_ref = p.l_ref_m
        k = l_ref / v if v > 1e-6 else 0.0
        pr, qr, rr = (
            float(omega_frd_radps[0]),
            float(omega_frd_radps[1]),
            float(omega_frd_radps[2]),
        )
        dm, dl, dn = float(controls[ELEVATOR]), float(controls[AILERON]), float(controls[RUDDER])
        beta = air.beta_rad
        _, _, cn, ca_axial, _, cm = self.longitudinal_coefficients(air.alpha_rad, dm, k * qr)
        cy = p.cy0 + p.cy_beta * beta + p.cy_deltan * dn + p.cy_r * k * rr
        cl = p.cl0 + p.cl_beta * beta + p.cl_deltal * dl + p.cl_p * k * pr
        cnn = (
            p.cn0
            + p.cn_beta * beta
            + p.cn_deltan * dn
            + self.cn_r_cg * k * rr
            + self._cg_shift * cy
        )
        force = np.array([-qbar_s * ca_axial, qbar_s * cy, -qbar_s * cn])
        moment = np.array([qbar_s * l_ref * cl, qbar_s * l_ref * cm, qbar_s * l_ref * cnn])
        return force, moment


def load(reader: ConfigReader) -> CoefficientAeroModel:
    """Build a :class:`CoefficientAeroModel` from the ``aero`` section of a vehicle file.

    ``reader`` is a :class:`flight_sim.config.ConfigReader` of that section (``model: coefficient``
    is read here too, so the section can be finished).  Keys: see
    ``config/vehicles/missile_m08.yaml``; units, ranges and defaults are declared in
    :data:`flight_sim.vehicle_declarations.COEFFICIENT_AERO`.  Unknown keys are refused
    (``reader.finish()``); every error names the file and key.
    """
    reader.string("model", choices=("coefficient",))
    group = vehicle_declarations.COEFFICIENT_AERO
    values = {s.name: vehicle_declarations.read(s, reader) for s in group if s.name != "x_cg_m"}
    values["x_cg_m"] = vehicle_declarations.read(group["x_cg_m"], reader, None)
    if values["y_m"] == values["x_m"]:
        raise reader.error("y_m", "must differ from x_m (control arm Y − X = 0)")
    reader.finish()
    try:
        params = CoefficientAeroParams(**values)
    except ValueError as exc:
        raise reader.error(None, str(exc)) from None
    return CoefficientAeroModel(params)
