"""The NESC F-16 as a plant: aerodynamics, engine and mass properties read from its DAVE-ML files.

The files (``config/models/nesc_f16/F16_aero.dml``, ``F16_prop.dml``, ``F16_inertia.dml``; verbatim
copies of the NESC's ``F16_S119_source`` package, see that directory's README.md) are the model
the participants of the NESC check cases 11-16 exchanged (NASA/TM-2015-218675, Appendix B):
Stevens & Lewis's F-16 (*Aircraft Control and Simulation*, 2nd ed., after NASA TP-1538), i.e. the
coefficient tables over α, β and the surface deflections (no Mach axis) and a static engine,
thrust from idle / military / maximum tables over Mach and altitude (no power lag).  They are
evaluated by :mod:`flight_sim.aero.daveml` (Python; the compiled table path is not used).

Conventions of the files, mapped to :mod:`flight_sim.aero.base`: inputs V_T [ft/s], α, β [deg],
p, q, r [rad/s], δe (+ trailing edge down), δa (+ left roll, i.e. right aileron down), δr
(+ trailing edge left) [deg] -- the signs of :data:`~flight_sim.aero.base.CONTROL_NAMES`;
outputs body-axis coefficients C_X, C_Y, C_Z, C_l, C_m, C_n about the moment reference centre at
35 % MAC, forces q̄ S C, moments q̄ S (b, c̄, b) C.  The CG lies ``DXCG = (35 − CG_PCT_MAC) c̄ / 100``
forward of it (``F16_inertia.dml``), so the moment about the CG is M_mrc + r × F with
r = (−DXCG, 0, 0), the MRC's position from the CG.  Engine: ``PWR`` = 100 × throttle (the control
law's own ``PWR = 100 totThrottle``, ``F16_control.dml``), thrust F_EX [lbf] along body x at the
altitude above sea level and Mach of the air data.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from flight_sim.aero import daveml
from flight_sim.aero.base import AILERON, ELEVATOR, RUDDER, AirData
from flight_sim.fixed_wing_data import ActuatorLimits, ValidityRange
from flight_sim.rigid_body import MassProperties

FT_M = 0.3048
SLUG_KG = 14.593902937
LBF_N = 4.4482216152605
SLUGFT2_KGM2 = SLUG_KG * FT_M**2
#: the DAVE-ML files, verbatim (README.md there names the source)
MODEL_DIR = Path(__file__).resolve().parents[2] / "config" / "models" / "nesc_f16"
_F64 = npt.NDArray[np.float64]


def model_file(name: str) -> Path:
    """Path of ``F16_<name>.dml`` (aero, prop, inertia, control, gnc) in :data:`MODEL_DIR`."""
    return MODEL_DIR / f"F16_{name}.dml"


class DaveMLF16Aero:
    """:class:`~flight_sim.aero.base.AeroModel` of ``F16_aero.dml`` with the CG ``dxcg_m`` [m]
    forward of the moment reference centre (module docstring)."""

    INPUTS = ("vt", "alpha", "beta", "p", "q", "r", "el", "ail", "rdr")
    OUTPUTS = ("cx", "cy", "cz", "cl", "cm", "cn", "sref", "bspan", "cbar")

    def __init__(self, model: daveml.DaveModel, dxcg_m: float = 0.0) -> None:
        self.model = model
        self.dxcg_m = float(dxcg_m)
        self._eval = model.evaluator(self.INPUTS, self.OUTPUTS)
        ref = self._eval([500.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        self.s_m2 = ref[6] * FT_M**2
        self.b_m = ref[7] * FT_M
        self.cbar_m = ref[8] * FT_M
        fa = next(f for f in model.functions.values() if f.inputs[-1].var_id == "alpha")
        ab = fa.breakpoints[-1]
        #: the tables' range (outside it the file holds the end values)
        self.validity = ValidityRange(
            np.radians(ab[0]), np.radians(ab[-1]), np.radians(-30.0), np.radians(30.0), 0.0, 1.0
        )

    def coefficients(self, air: AirData, omega_frd_radps: _F64, controls: _F64) -> list[float]:
        """(C_X, C_Y, C_Z, C_l, C_m, C_n) about the moment reference centre."""
        p, q, r = omega_frd_radps
        return self._eval(
            [
                air.airspeed_mps / FT_M,
                np.degrees(air.alpha_rad),
                np.degrees(air.beta_rad),
                float(p),
                float(q),
                float(r),
                np.degrees(controls[ELEVATOR]),
                np.degrees(controls[AILERON]),
                np.degrees(controls[RUDDER]),
            ]
        )[:6]

    def forces_moments_frd(
        self, air: AirData, omega_frd_radps: _F64, controls: _F64
    ) -> tuple[_F64, _F64]:
        """Force [N] and moment about the CG [N m], FRD (:class:`AeroModel`)."""
        cx, cy, cz, cl, cm, cn = self.coefficients(air, omega_frd_radps, controls)
        qs = air.qbar_pa * self.s_m2
        force = np.array([qs * cx, qs * cy, qs * cz])
        # moment about the CG: M_mrc + r × F, r = (−dxcg, 0, 0) the MRC seen from the CG
        moment = np.array(
            [
                qs * self.b_m * cl,
                qs * self.cbar_m * cm + self.dxcg_m * force[2],
                qs * self.b_m * cn - self.dxcg_m * force[1],
            ]
        )
        return force, moment


class DaveMLF16Engine:
    """:class:`~flight_sim.aero.base.PropulsionModel` of ``F16_prop.dml``: thrust along body x
    at ``PWR`` = 100 × throttle, the air data's altitude [ft] and Mach."""

    def __init__(self, model: daveml.DaveModel) -> None:
        self.model = model
        self._eval = model.evaluator(("PWR", "ALT", "RMACH"), ("FEX", "FEY", "FEZ"))

    def thrust_lbf(self, throttle: float, altitude_ft: float, mach: float) -> float:
        """F_EX [lbf] of the file."""
        return self._eval([100.0 * throttle, altitude_ft, mach])[0]

    def forces_moments_frd(self, air: AirData, throttle: float) -> tuple[_F64, _F64]:
        """Thrust [N] along +x_FRD and no moment (the file's TEL, TEM, TEN are 0)."""
        fx, fy, fz = self._eval([100.0 * float(throttle), air.altitude_m / FT_M, air.mach])
        return np.array([fx, fy, fz]) * LBF_N, np.zeros(3)


@dataclass(frozen=True)
class NescF16:
    """The three plant parts of the NESC F-16 at a CG position (``cg_pct_mac`` [% MAC])."""

    aero: DaveMLF16Aero
    engine: DaveMLF16Engine
    mass_props: MassProperties
    cg_pct_mac: float
    actuators: ActuatorLimits


def load_nesc_f16(cg_pct_mac: float = 25.0, model_dir: Path = MODEL_DIR) -> NescF16:
    """Read the NESC F-16 with its CG at ``cg_pct_mac`` (the check cases' 25 % MAC by default).

    Mass and inertia are ``F16_inertia.dml``'s (637.1595 slug; J_x, J_y, J_z, J_xz = 9496, 55814,
    63100, 982 slug ft², the product entering the tensor as −J_xz, Stevens & Lewis's sign).
    Actuator limits: the control law's own stick limits times its gearing (δe = −25 stick,
    δa = −21.5 stick, δr = −30 pedal [deg], ``F16_control.dml``), no rate limit.
    """
    aero_m = daveml.load(model_dir / "F16_aero.dml")
    inertia = daveml.load(model_dir / "F16_inertia.dml").evaluate({"CG_PCT_MAC": cg_pct_mac})
    j = np.array(
        [
            [inertia["XIXX"], -inertia["XIXY"], -inertia["XIZX"]],
            [-inertia["XIXY"], inertia["XIYY"], -inertia["XIYZ"]],
            [-inertia["XIZX"], -inertia["XIYZ"], inertia["XIZZ"]],
        ]
    )
    mass = MassProperties(inertia["XMASS"] * SLUG_KG, j * SLUGFT2_KGM2)
    lim = np.radians([25.0, 21.5, 30.0])
    actuators = ActuatorLimits(
        lower=(-lim[0], -lim[1], -lim[2], 0.0),
        upper=(lim[0], lim[1], lim[2], 1.0),
        rate=(float("inf"),) * 4,
    )
    return NescF16(
        DaveMLF16Aero(aero_m, inertia["DXCG"] * FT_M),
        DaveMLF16Engine(daveml.load(model_dir / "F16_prop.dml")),
        mass,
        float(cg_pct_mac),
        actuators,
    )
