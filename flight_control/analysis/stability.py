"""Static stability (seed 001 "Longitudinal stability", seed 000 "Aerodynamic stability of the
aircraft").

Conventional aircraft (seed 001), CG and neutral point as fractions h of the mean chord c̄ from its
leading edge::

    V̄_H = (l_t / c̄)(S_t / S)                               tail volume ratio
    a   = a_wb [1 + (a_t S_t)/(a_wb S) (1 − ∂ε/∂α)]          total lift-curve slope C_Lα
    h_n = h_nwb + (a_t / a) V̄_H (1 − ∂ε/∂α) − (1/a) ∂C_mp/∂α  neutral point
    C_mα = C_Lα (h − h_n),   K_n = h_n − h > 0 for stability   static margin

(the seed's slide writes "a_+" for a_t: the "+" is a lost "t").  Without tail data the margin
follows from the derivatives alone, K_n = −C_mα / C_Lα.

Seed-000 coefficient model: the static margin is X/ℓ_ref [calibres] with X = x_F − x_G (lengths
positive forward), "stable if negative"; the aerodynamic centre (neutral point) is x_F = x_G + X
and the CG must stay ahead of it: x_G > x_F.  We also report K_n = −X/ℓ_ref so that, as for an
aircraft, positive means stable.

Sign checks (both seeds): C_mα < 0 (pitch), C_nβ > 0 (weathercock), C_lβ < 0 (dihedral effect),
C_mq < 0 (pitch damping), C_nr < 0 (yaw damping).  The verdict is about the first two (static
stability in pitch and yaw); the others are listed as checks.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from flight_sim import vehicle_declarations
from flight_sim.aero.coefficient_model import CoefficientAeroModel
from flight_sim.aero.stability_derivative_model import StabilityDerivativeModel
from flight_sim.config import ConfigReader

if TYPE_CHECKING:
    from flight_sim.fixed_wing import FixedWingPlant


@dataclass(frozen=True)
class TailData:
    """Wing-body and tail data of a conventional aircraft (seed 001 notation).

    h_cg, h_nwb : CG and wing-body neutral point, fractions of c̄ from its leading edge [-]
    a_wb, a_t : wing-body and tail lift-curve slopes [1/rad] (> 0)
    s_ref_m2, s_t_m2 : wing and tail areas [m²]; cbar_m : mean chord [m]; l_t_m : tail arm [m]
    deps_dalpha : downwash gradient ∂ε/∂α [-] (in [0, 1))
    dcmp_dalpha : propulsion ∂C_mp/∂α [1/rad]
    """

    h_cg: float
    h_nwb: float
    a_wb: float
    a_t: float
    s_ref_m2: float
    s_t_m2: float
    cbar_m: float
    l_t_m: float
    deps_dalpha: float = 0.0
    dcmp_dalpha: float = 0.0

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not math.isfinite(value)
            ):
                raise ValueError(f"TailData.{name} must be a finite number, got {value!r}")
        for name in ("a_wb", "a_t", "s_ref_m2", "s_t_m2", "cbar_m", "l_t_m"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"TailData.{name} must be > 0, got {getattr(self, name)!r}")
        if not 0.0 <= self.deps_dalpha < 1.0:
            raise ValueError(f"TailData.deps_dalpha must be in [0, 1), got {self.deps_dalpha!r}")

    @property
    def tail_volume(self) -> float:
        """V̄_H = l_t S_t / (c̄ S) [-]."""
        return self.l_t_m * self.s_t_m2 / (self.cbar_m * self.s_ref_m2)

    @property
    def cl_alpha(self) -> float:
        """Total lift-curve slope a = a_wb [1 + a_t S_t/(a_wb S)(1 − ∂ε/∂α)] [1/rad]."""
        return self.a_wb * (
            1.0 + self.a_t * self.s_t_m2 / (self.a_wb * self.s_ref_m2) * (1.0 - self.deps_dalpha)
        )

    @property
    def neutral_point(self) -> float:
        """h_n = h_nwb + (a_t/a) V̄_H (1 − ∂ε/∂α) − (1/a) ∂C_mp/∂α [fraction of c̄]."""
        a = self.cl_alpha
        return (
            self.h_nwb
            + self.a_t / a * self.tail_volume * (1.0 - self.deps_dalpha)
            - self.dcmp_dalpha / a
        )

    @property
    def cm_alpha(self) -> float:
        """C_mα = C_Lα (h − h_n) [1/rad]."""
        return self.cl_alpha * (self.h_cg - self.neutral_point)


def helmbold_cl_alpha(aspect_ratio: float) -> float:
    """Helmbold's lift-curve slope of a wing from its aspect ratio AR [-] (seed 001, "Stability
    derivatives, estimated from geometric data"):

        C_Lα ≈ π AR / (1 + √(1 + (AR/2)²))   [1/rad]

    It tends to 2π (thin-aerofoil theory) as AR → ∞ and to π AR / 2 (slender wing) as AR → 0.
    Raises ValueError unless AR is a finite number > 0.
    """
    ar = float(aspect_ratio)
    if not (math.isfinite(ar) and ar > 0.0):
        raise ValueError(f"aspect ratio must be a finite number > 0, got {aspect_ratio!r}")
    return math.pi * ar / (1.0 + math.sqrt(1.0 + (ar / 2.0) ** 2))


def load_tail_data(reader: ConfigReader) -> TailData:
    """:class:`TailData` from a ``static_stability`` section (ConfigReader; errors name file and
    key).

    Keys (declared in :data:`flight_sim.vehicle_declarations.STATIC_STABILITY`): ``h_cg``,
    ``h_nwb``, ``a_wb``, ``a_t`` [1/rad], ``s_ref_m2``, ``cbar_m``, ``s_t_m2``, ``l_t_m``, optional
    ``deps_dalpha``, ``dcmp_dalpha``.
    """
    kw = vehicle_declarations.read_group(vehicle_declarations.STATIC_STABILITY, reader)
    reader.string("source", "")
    reader.finish()
    return TailData(**kw)


@dataclass(frozen=True)
class SignCheck:
    """One derivative sign check: ``name`` (e.g. ``Cm_alpha``), value, the sign wanted, ``ok``."""

    name: str
    value: float
    wanted: str
    ok: bool
    meaning: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of the fields."""
        return {
            "name": self.name,
            "value": float(self.value),
            "wanted": self.wanted,
            "ok": self.ok,
            "meaning": self.meaning,
        }


def _check(name: str, value: float, wanted: str, meaning: str) -> SignCheck:
    ok = value < 0.0 if wanted == "< 0" else value > 0.0
    return SignCheck(name, float(value), wanted, bool(ok), meaning)


@dataclass(frozen=True)
class StaticStability:
    """Static-stability report.

    static_margin : K_n (> 0 stable) in ``margin_unit``
        ("chord" = fraction of c̄, "cal" = calibres ℓ_ref)
    neutral_point, cg : positions in ``position_unit`` (fraction of c̄ aft of the leading edge, or
        metres from the nose tip positive forward); neutral_point is None when unknown
    cg_range : text of the CG positions with a positive margin
    checks : tuple of :class:`SignCheck`; verdict : text; notes : tuple of text
    """

    vehicle: str
    static_margin: float
    margin_unit: str
    neutral_point: float | None
    cg: float | None
    position_unit: str
    cg_range: str
    cm_alpha: float
    checks: tuple[SignCheck, ...]
    verdict: str
    notes: tuple[str, ...]

    @property
    def pitch_stable(self) -> bool:
        """C_mα < 0."""
        return self.cm_alpha < 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of the report."""
        return {
            "vehicle": self.vehicle,
            "static_margin": self.static_margin,
            "margin_unit": self.margin_unit,
            "neutral_point": self.neutral_point,
            "cg": self.cg,
            "position_unit": self.position_unit,
            "cg_range": self.cg_range,
            "cm_alpha": self.cm_alpha,
            "checks": [c.to_dict() for c in self.checks],
            "verdict": self.verdict,
            "notes": list(self.notes),
        }


def verdict(checks: Iterable[SignCheck]) -> str:
    """ "statically stable" or "statically unstable in pitch/yaw/pitch and yaw" from the C_mα, C_nβ
    checks."""
    by = {c.name: c for c in checks}
    bad = [
        axis
        for name, axis in (("Cm_alpha", "pitch"), ("Cn_beta", "yaw"))
        if name in by and not by[name].ok
    ]
    return "statically stable" if not bad else "statically unstable in " + " and ".join(bad)


def _common_checks(
    cm_alpha: float, cn_beta: float, cl_beta: float, cm_q: float, cn_r: float
) -> tuple[SignCheck, ...]:
    return (
        _check("Cm_alpha", cm_alpha, "< 0", "pitch stiffness (restoring)"),
        _check("Cn_beta", cn_beta, "> 0", "weathercock stability"),
        _check("Cl_beta", cl_beta, "< 0", "dihedral effect"),
        _check("Cm_q", cm_q, "< 0", "pitch damping"),
        _check("Cn_r", cn_r, "< 0", "yaw damping"),
    )


def analyze_tail(
    tail: TailData, *, cn_beta: float, cl_beta: float, cm_q: float, cn_r: float, vehicle: str = ""
) -> StaticStability:
    """Report for a conventional aircraft from its :class:`TailData` and lateral derivatives."""
    checks = _common_checks(tail.cm_alpha, cn_beta, cl_beta, cm_q, cn_r)
    h_n = tail.neutral_point
    return StaticStability(
        vehicle,
        h_n - tail.h_cg,
        "chord",
        h_n,
        tail.h_cg,
        "fraction of cbar",
        f"h < {h_n:.4f} (CG ahead of the neutral point)",
        tail.cm_alpha,
        checks,
        verdict(checks),
        ("neutral point from tail data: h_n = h_nwb + (a_t/a) V_H (1 - de/da) - (1/a) dCmp/da",),
    )


def analyze_derivatives(
    cl_alpha: float,
    cm_alpha: float,
    *,
    cn_beta: float,
    cl_beta: float,
    cm_q: float,
    cn_r: float,
    h_cg: float | None = None,
    vehicle: str = "",
) -> StaticStability:
    """Report from the derivatives only: K_n = −C_mα/C_Lα (from C_mα = C_Lα (h − h_n))."""
    if not cl_alpha > 0.0:
        raise ValueError(f"C_L_alpha must be > 0 for a static margin, got {cl_alpha!r}")
    kn = -cm_alpha / cl_alpha
    checks = _common_checks(cm_alpha, cn_beta, cl_beta, cm_q, cn_r)
    h_n = None if h_cg is None else h_cg + kn
    rng = (
        f"h < {h_n:.4f}"
        if h_n is not None
        else f"CG less than {kn:.4f} cbar aft of its present position"
    )
    return StaticStability(
        vehicle,
        kn,
        "chord",
        h_n,
        h_cg,
        "fraction of cbar",
        rng,
        cm_alpha,
        checks,
        verdict(checks),
        ("K_n = -Cm_alpha / CL_alpha (no tail data in the vehicle file)",),
    )


def analyze_coefficient_model(
    aero: CoefficientAeroModel, alpha_rad: float = 0.0, deltam_rad: float = 0.0, vehicle: str = ""
) -> StaticStability:
    """Report for the seed-000 coefficient model about its current CG (positions from the nose tip,
    positive forward).  C_mα is ∂C_m/∂α of the model at (α, δm) (central difference)."""
    p = aero.params
    h = 1e-6
    cm_alpha = (
        aero.longitudinal_coefficients(alpha_rad + h, deltam_rad)[5]
        - aero.longitudinal_coefficients(alpha_rad - h, deltam_rad)[5]
    ) / (2 * h)
    shift = (p.x_ref_m - p.x_cg) / p.l_ref_m
    cn_beta = p.cn_beta + shift * p.cy_beta
    x_eff = p.x_m + p.x_ref_m - p.x_cg
    x_f = p.x_cg + x_eff
    checks = _common_checks(cm_alpha, cn_beta, p.cl_beta, aero.cm_q_cg, aero.cn_r_cg)
    margin = -x_eff / p.l_ref_m
    return StaticStability(
        vehicle,
        margin,
        "cal",
        x_f,
        p.x_cg,
        "m from nose tip (positive forward)",
        f"x_G > {x_f:.3f} m (CG ahead of the aerodynamic centre)",
        cm_alpha,
        checks,
        verdict(checks),
        (f"seed static margin X/l_ref = {x_eff / p.l_ref_m:.3f} cal (stable if negative)",),
    )


def analyze_plant(
    plant: FixedWingPlant,
    *,
    alpha_rad: float | None = None,
    deltam_rad: float | None = None,
    tail: TailData | None = None,
) -> StaticStability:
    """Static-stability report of a :class:`flight_sim.fixed_wing.FixedWingPlant`.

    Coefficient model → :func:`analyze_coefficient_model`; stability-derivative model → with
    ``tail`` (:class:`TailData`) :func:`analyze_tail`, else :func:`analyze_derivatives`.
    """
    aero = plant.aero
    name = plant.name
    if isinstance(aero, CoefficientAeroModel):
        return analyze_coefficient_model(aero, alpha_rad or 0.0, deltam_rad or 0.0, vehicle=name)
    if not isinstance(aero, StabilityDerivativeModel):
        raise TypeError(f"{name}: no static-stability analysis for {type(aero).__name__}")
    lat = dict(cn_beta=aero.cn_beta, cl_beta=aero.cl_beta, cm_q=aero.cm_q, cn_r=aero.cn_r)
    if tail is not None:
        return analyze_tail(tail, vehicle=name, **lat)
    return analyze_derivatives(aero.cl_alpha, aero.cm_alpha, vehicle=name, **lat)


def tail_data_from_file(path: str | os.PathLike[str]) -> TailData | None:
    """:class:`TailData` from the ``static_stability`` section of a vehicle file, or None if
    absent."""
    r = ConfigReader.from_file(path)
    if not r.has("static_stability"):
        return None
    return load_tail_data(r.section("static_stability"))
