"""Modal analysis of a :class:`~flight_control.analysis.linear_model.LinearModel`.
Size: the seeds' low-order approximations are judged against the modes named here
(:func:`find_mode`, :func:`damping`); the two halves change together (with the decoupled model
and the eigenvector table that present the same modes).

Eigenvalues λ = σ ± iω_d give (seed 001 "Eigenvectors", seed 000 ``mdamp``):

* natural frequency ω_n = |λ| [rad/s], damping ratio ζ = −σ / |λ| [-]
* period T = 2π / ω_d [s] (oscillatory modes only)
* time to half amplitude t_½ = ln 2 / (−σ) for σ < 0, time to double t_2 = ln 2 / σ for σ > 0 [s]
* settling estimate t ≈ ln(50) / (ζ ω_n) = ln(50) / (−σ) [s] for σ < 0 (seed 000 "for ξ < 0.7, we
  have the settling time t_r2% ≈ ln(50)/(ω ξ)": the 2 % envelope time with √(1 − ξ²) ≈ 1)

Mode naming from the eigenvectors
---------------------------------
Raw eigenvector components mix units (m/s, rad, rad/s), so they cannot be compared directly.  The
names come from the **participation factors** p_ki = |w_ki v_ki| (v_i right, w_i left eigenvector,
w_i · v_i = 1), which are dimensionless and sum to 1 over the states of each mode.  Grouped by the
physical kind of each state (:func:`~flight_control.analysis.linear_model.state_kind`):

* oscillatory, mostly α/w and q → **short period**; mostly V/u, γ and θ → **phugoid**;
  mostly β/v and r (or p) → **dutch roll**
* real, mostly p → **roll subsidence**; mostly φ/ψ → **spiral**
* |λ| ≈ 0, mostly ψ → **heading**; altitude → **altitude**; x/y → **position**
* anything else (e.g. controller states of a closed loop) → ``oscillatory mode`` / ``real mode``

Phasors (seed 001 "For consistent phasor plots"): eigenvectors normalized so that Δθ = 1
(longitudinal) or Δφ = 1 (lateral), with u, w, v divided by u0 (û = Δu/u0, ŵ ≈ α, v̂ ≈ β).

Approximations with their error against the full model: short period 2×2, phugoid 2×2, Lanchester
phugoid T = π√2 u0/g, roll λ ≈ L_p, spiral (2×2 and −E/D), dutch roll 2×2 (seed 001 "Longitudinal /
Lateral mode approximations"; seed 000 "Study of incidence oscillations mode", "Phugoid
oscillation").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:  # not at run time: see _lm
    from flight_control.analysis.linear_model import LinearModel

_ZERO = 1e-9


def _lm(model):
    """The model as the analysis tools read it
    (:func:`~flight_control.analysis.linear_model.as_linear_model`: a
    :class:`~flight_sim.linear_model.LinearModel` without outputs gets C = I; duck-typed models are
    converted)."""
    # imported here, not at the top: linear_model loads flight_sim.linearize and the numba kernels
    # (0.5 s, ~120 MB RSS), which the recorder's ~/linearize report and `flight-analyze modes FILE`
    # do not need until a model arrives
    from flight_control.analysis.linear_model import as_linear_model

    return as_linear_model(model)


_GROUPS = {
    "short period": ("alpha", "q"),
    "phugoid": ("speed", "gamma", "theta"),
    "dutch roll": ("sideslip", "r"),
    "roll": ("p",),
    "spiral": ("phi", "psi"),
}


@dataclass(frozen=True)
class Mode:
    """One mode (a real eigenvalue or a complex-conjugate pair, listed once with ω_d ≥ 0).

    Attributes
    ----------
    name : str               automatic name (see module docstring)
    eigenvalue : complex     λ [1/s] (imaginary part ≥ 0)
    wn_radps : float         natural frequency |λ| [rad/s]
    zeta : float             damping ratio −Re λ / |λ| [-] (1 for a stable real mode, −1 unstable)
    period_s : float         2π / Im λ [s] (inf for a real mode)
    time_to_half_s : float   ln 2 / (−Re λ) [s] (inf when Re λ ≥ 0)
    time_to_double_s : float ln 2 / Re λ [s] (inf when Re λ ≤ 0)
    eigenvector : ndarray    right eigenvector (complex, unit 2-norm, largest component real and
                             positive: LAPACK's/Matlab's ``eig`` convention up to sign) in the
                             model's state units
    participation : ndarray  participation factors (n,), sum 1
    oscillatory : bool
    """

    name: str
    eigenvalue: complex
    wn_radps: float
    zeta: float
    period_s: float
    time_to_half_s: float
    time_to_double_s: float
    eigenvector: npt.NDArray[np.complex128]
    participation: npt.NDArray[np.float64]
    oscillatory: bool

    @property
    def settling_estimate_s(self) -> float:
        """Seed 000's settling estimate ln(50) / (ζ ω_n) = ln(50) / (−Re λ) [s] (inf when
        Re λ ≥ 0); the 2 % time of the envelope, good for ζ < 0.7."""
        sigma = self.eigenvalue.real
        return math.log(50.0) / -sigma if sigma < -_ZERO else math.inf

    def to_dict(self, state_names: Sequence[str] | None = None) -> dict[str, Any]:
        """JSON document ``{"name", "eigenvalue": [re, im], "wn", "zeta", "period", ...,
        "settling_estimate", "eigenvector": [[re, im], ...]}`` (with ``state_names`` also
        ``"eigenvector_states"``)."""

        def fin(v: float) -> float | None:
            return None if not math.isfinite(v) else float(v)

        doc: dict[str, Any] = {
            "name": self.name,
            "eigenvalue": [float(self.eigenvalue.real), float(self.eigenvalue.imag)],
            "wn": float(self.wn_radps),
            "zeta": float(self.zeta),
            "period": fin(self.period_s),
            "time_to_half": fin(self.time_to_half_s),
            "time_to_double": fin(self.time_to_double_s),
            "settling_estimate": fin(self.settling_estimate_s),
            "eigenvector": [[float(z.real), float(z.imag)] for z in self.eigenvector],
        }
        if state_names is not None:
            doc["eigenvector_states"] = list(state_names)
        return doc


def damping(eigenvalue: complex) -> tuple[float, float]:
    """(ω_n [rad/s], ζ [-]) of one eigenvalue (``damp``); ζ = ±1 for real ones, ζ = 1 at λ = 0."""
    lam = complex(eigenvalue)
    wn = abs(lam)
    if wn < _ZERO:
        return 0.0, 1.0
    return wn, -lam.real / wn + 0.0  # + 0.0: no negative zero for an undamped mode


#: Free integrators (|λ| ≈ 0) named by the kind of state they move most.
_ZERO_NAMES = {
    "psi": "heading",
    "altitude": "altitude",
    "position": "position",
    "theta": "pitch attitude",
    "phi": "bank angle",
    "speed": "velocity",
    "alpha": "velocity",
    "sideslip": "velocity",
    "p": "angular rate",
    "q": "angular rate",
    "r": "angular rate",
}


def _name(kinds, part, lam, oscillatory, zero_tol=_ZERO):
    score = {g: sum(part[i] for i, k in enumerate(kinds) if k in ks) for g, ks in _GROUPS.items()}
    known = sum(part[i] for i, k in enumerate(kinds) if k is not None)
    if abs(lam) < zero_tol:
        best: dict[str, float] = {}
        for i, k in enumerate(kinds):
            if k in _ZERO_NAMES:
                best[_ZERO_NAMES[k]] = best.get(_ZERO_NAMES[k], 0.0) + part[i]
        name = max(best, key=lambda n: best[n]) if best else ""
        return name if name and best[name] > 0.5 else "integrator"
    if known < 0.5:
        return "oscillatory mode" if oscillatory else "real mode"
    if oscillatory:
        lon = score["short period"] + score["phugoid"]
        lat = score["dutch roll"] + score["roll"] + score["spiral"]
        if lat > lon:
            return "dutch roll"
        return "short period" if score["short period"] >= score["phugoid"] else "phugoid"
    lat = score["dutch roll"] + score["roll"] + score["spiral"]
    lon = score["short period"] + score["phugoid"]
    if lat > lon:
        if score["roll"] >= score["spiral"] and score["roll"] >= score["dutch roll"]:
            return "roll subsidence"
        if score["spiral"] >= score["dutch roll"]:
            return "spiral"
        return "real lateral mode"
    if (
        any(k == "altitude" for k in kinds)
        and sum(part[i] for i, k in enumerate(kinds) if k == "altitude") > 0.5
    ):
        return "altitude"
    return "short period (real)" if score["short period"] >= score["phugoid"] else "phugoid (real)"


def _lapack_phase(vec: npt.NDArray[np.complex128]) -> npt.NDArray[np.complex128]:
    """``vec`` turned so that its largest component is real and positive (LAPACK ``geev``
    makes it real; Matlab's ``eig`` prints the same vectors, up to sign)."""
    k = int(np.argmax(np.abs(vec)))
    return vec * (abs(vec[k]) / vec[k]) if abs(vec[k]) > 0 else vec


def _clean(a: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """A with entries below 1e-10 of its largest set to zero: finite-difference Jacobians carry
    round-off (1e-12) where the model has exact zeros, and a chain of integrators (a hover
    quadrotor's x → u → θ → q) then splits its multiple eigenvalue 0 into a ring of radius
    (1e-12)^(1/4) ≈ 1e-3 that reads as slow aircraft modes."""
    a = np.asarray(a, dtype=float)
    return np.where(np.abs(a) < 1e-10 * max(float(np.max(np.abs(a), initial=0.0)), 1.0), 0.0, a)


def modes(model: LinearModel) -> list[Mode]:
    """All modes of ``model.A``, fastest first, each conjugate pair once (:class:`Mode` list)."""
    model = _lm(model)
    a = _clean(model.A)
    lam, v = np.linalg.eig(a)
    try:
        w = np.linalg.inv(v)
    except np.linalg.LinAlgError:
        w = np.linalg.pinv(v)
    kinds = model.kinds()
    # |λ| below 1e-6 of the matrix scale is a free integrator (a hover quadrotor's position,
    # velocity and attitude: finite-difference Jacobians leave 1e-8 there, which named them
    # "phugoid (real)" and "short period (real)")
    zero_tol = max(_ZERO, 1e-6 * max(1.0, float(np.max(np.abs(a), initial=0.0))))
    out: list[Mode] = []
    for i in range(lam.size):
        li = complex(lam[i])
        if abs(li) < zero_tol:
            li = 0j  # a free integrator: report λ = 0, not round-off (t_½ of 4e7 s)
        scale = max(1.0, float(np.max(np.abs(a))))
        if li.imag < -1e-12 * scale:
            continue  # the conjugate with Im > 0 represents the pair
        oscillatory = abs(li.imag) > 1e-12 * scale
        part = np.abs(w[i, :] * v[:, i])
        total = part.sum()
        part = part / total if total > 0 else part
        wn, zeta = damping(li)
        sigma = li.real
        vec = _lapack_phase(v[:, i] / np.linalg.norm(v[:, i]))
        out.append(
            Mode(
                name=_name(kinds, part, li, oscillatory, zero_tol),
                eigenvalue=complex(li.real, abs(li.imag)),
                wn_radps=wn,
                zeta=zeta,
                period_s=2.0 * math.pi / abs(li.imag) if oscillatory else math.inf,
                time_to_half_s=math.log(2.0) / -sigma if sigma < -_ZERO else math.inf,
                time_to_double_s=math.log(2.0) / sigma if sigma > _ZERO else math.inf,
                eigenvector=vec if li.imag >= 0 else np.conj(vec),
                participation=part,
                oscillatory=oscillatory,
            )
        )
    out.sort(key=lambda m: -m.wn_radps)
    return out


def find_mode(model_or_modes: LinearModel | Sequence[Mode], name: str) -> Mode:
    """The first mode called ``name`` (KeyError listing the names found)."""
    # a model (or a duck-typed one) has state names; a list of modes has not
    ms = (
        modes(cast("LinearModel", model_or_modes))
        if hasattr(model_or_modes, "x_names")
        else model_or_modes
    )
    for m in ms:
        if m.name == name:
            return m
    raise KeyError(f"no {name!r} mode (found: {', '.join(m.name for m in ms)})")


def phasor(
    model: LinearModel, mode: Mode, reference: str | None = None, airspeed_mps: float | None = None
) -> tuple[tuple[str, ...], npt.NDArray[np.complex128]]:
    """Eigenvector of ``mode`` normalized for a phasor plot (seed 001).

    Divides by the component of ``reference`` (default: θ if the model has it, else φ) so that it
    is 1, and velocity components in m/s (u, w, v) by u0 (``airspeed_mps`` or the model's) to give
    û, ŵ, v̂.  Returns ``(names, complex ndarray)``.
    """
    model = _lm(model)
    vec = np.array(mode.eigenvector, dtype=complex)
    if reference is None:
        # θ (longitudinal) or φ (lateral) as in the seed; a model with neither (the seed-000
        # (V, γ, α, q) reduction) is normalized by its largest angle component, else its
        # largest component
        refs = [r for r in ("theta", "phi") if model.has_state(r)]
        if refs:  # the larger of the two: θ for a longitudinal mode, φ for a lateral one
            reference = max(refs, key=lambda r: abs(vec[model.state_index(r)]))
    if reference is None:
        angles = [i for i, u in enumerate(model.x_units) if u == "rad"] or list(range(vec.size))
        k = max(angles, key=lambda i: abs(vec[i]))
    else:
        k = model.state_index(reference)
    if abs(vec[k]) < 1e-14:
        raise ValueError(f"mode {mode.name!r} has no {model.x_names[k]} component to normalize by")
    vec = vec / vec[k]
    u0 = airspeed_mps if airspeed_mps is not None else model.airspeed_mps
    names = list(model.x_names)
    for i, (n, unit) in enumerate(zip(model.x_names, model.x_units, strict=True)):
        if unit in ("m/s", "ft/s") and state_kind_is_velocity(model, i):
            if u0 is None:
                raise ValueError("nondimensional phasors need the trim airspeed (airspeed_mps)")
            vec[i] = vec[i] / u0
            # u/u0 is non-dimensional: no unit suffix
            names[i] = f"{n[:-4] if n.endswith('_mps') else n}_hat"
    return tuple(names), vec


def state_kind_is_velocity(model: LinearModel, i: int) -> bool:
    """True if state ``i`` is a velocity component (speed, α-like w or β-like v)."""
    return model.kinds()[i] in ("speed", "alpha", "sideslip")


def decoupled_longitudinal(model: LinearModel) -> LinearModel:
    """The seed's decoupled longitudinal model: the couplings between the slow states (speed,
    γ, θ, altitude kinds) and the fast ones (α or w, q) set to zero in A, so that A is block
    diagonal (seed 000 "Hypothesis: we neglect coupling between {V, γ} and {α, q}": its decoupled
    A_r keeps the (V, γ) and (α, q) blocks).  B, C, D are kept.  ValueError if the model has no
    fast or no slow longitudinal state, or a lateral one.
    """
    model = _lm(model)
    kinds = model.kinds()
    fast = [i for i, k in enumerate(kinds) if k in ("alpha", "q")]
    slow = [i for i, k in enumerate(kinds) if k in ("speed", "gamma", "theta", "altitude")]
    if not fast or not slow or len(fast) + len(slow) != model.n_states:
        raise ValueError(
            "decoupling needs a longitudinal model of speed/gamma/theta/altitude and alpha/q "
            f"states only (states: {', '.join(model.x_names)})"
        )
    a = np.array(model.A, dtype=float)
    a[np.ix_(fast, slow)] = 0.0
    a[np.ix_(slow, fast)] = 0.0
    from dataclasses import replace

    return replace(model, A=a, name=f"{model.name} decoupled")


def eigenvector_table(model: LinearModel, ms: Sequence[Mode]) -> str:
    """Text table: one column per mode (its eigenvalue on top), one row per state, each entry
    ``re ± im i`` (unit 2-norm, largest component real and positive) as seed 000 prints
    ``[vectorsp, valuesp] = eig(Ar)``."""
    width = 22
    lines = ["  eigenvectors (columns; unit 2-norm, largest component real):"]
    head = "".join(f"{(m.name[: width - 2])!s:>{width}s}" for m in ms)
    lines.append(f"  {'':18s}{head}")
    lam = "".join(
        f"{m.eigenvalue.real:>{width - 11}.4f}{m.eigenvalue.imag:+.4f}i  "
        if m.oscillatory
        else f"{m.eigenvalue.real:>{width}.4g}"
        for m in ms
    )
    lines.append(f"  {'lambda':18s}{lam}")
    for i, (n, u) in enumerate(zip(model.x_names, model.x_units, strict=True)):
        row = "".join(
            f"{m.eigenvector[i].real:>{width - 11}.4f}{m.eigenvector[i].imag:+.4f}i  " for m in ms
        )
        lines.append(f"  {(n + ' [' + u + ']')[:18]:18s}{row}")
    return "\n".join(lines) + "\n"


def controllability_rank(model: LinearModel, tol: float | None = None) -> int:
    """Rank of [B, AB, …, A^{n−1}B] (python-control ``ctrb``); equal to n for a controllable
    model."""
    model = _lm(model)
    import control

    return int(np.linalg.matrix_rank(control.ctrb(model.A, model.B), tol=tol))


# ---------------------------------------------------------------------------------- approximations


@dataclass(frozen=True)
class Approximation:
    """A seed mode approximation and its error against the matching mode of the full model.

    eigenvalues : tuple of complex  approximate eigenvalue(s) [1/s]
    full : Mode                     matching mode of the full model
    wn_radps, zeta : approximate ω_n [rad/s] and ζ
    wn_error, zeta_error, eigenvalue_error : relative errors (approx − full) / |full|
    period_s : approximate period [s] (inf when real); period_error relative
    """

    name: str
    eigenvalues: tuple[complex, ...]
    full: Mode
    wn_radps: float
    zeta: float
    wn_error: float
    zeta_error: float
    eigenvalue_error: float
    period_s: float
    period_error: float

    def to_dict(self) -> dict[str, Any]:
        """JSON document of the approximation and its errors (non-finite values as None)."""

        def fin(v: float) -> float | None:
            return None if not math.isfinite(v) else float(v)

        lam = self.eigenvalues[0]
        return {
            "name": self.name,
            "eigenvalue": [float(lam.real), float(abs(lam.imag))],
            "wn": float(self.wn_radps),
            "zeta": float(self.zeta),
            "period": fin(self.period_s),
            "full_mode": self.full.name,
            "wn_error": fin(self.wn_error),
            "zeta_error": fin(self.zeta_error),
            "eigenvalue_error": fin(self.eigenvalue_error),
            "period_error": fin(self.period_error),
        }


def _rel(a, b):
    return (a - b) / abs(b) if abs(b) > 0 else math.inf


def _approx(name, eig, full):
    eig = tuple(complex(e) for e in eig)
    lam = max(eig, key=lambda e: e.imag)
    wn, zeta = damping(lam)
    per = 2 * math.pi / abs(lam.imag) if abs(lam.imag) > 1e-12 else math.inf
    return Approximation(
        name,
        eig,
        full,
        wn,
        zeta,
        _rel(wn, full.wn_radps),
        _rel(zeta, full.zeta),
        abs(lam - full.eigenvalue) / abs(full.eigenvalue),
        per,
        _rel(per, full.period_s)
        if math.isfinite(per) and math.isfinite(full.period_s)
        else math.nan,
    )


def short_period_2x2(model: LinearModel) -> tuple[Approximation, LinearModel]:
    """Short-period approximation: the (α or w, q) block (seed 000 ``Ai = Ar[2:4, 2:4]``; seed 001
    A_sp with Z_ẇ ≪ m, Z_q ≪ m u0 — the same block of Etkin's A_lon)."""
    model = _lm(model)
    sub = model.submodel(["alpha", "q"])
    return _approx(
        "short period 2x2", np.linalg.eigvals(sub.A), find_mode(model, "short period")
    ), sub


def phugoid_2x2(model: LinearModel) -> tuple[Approximation, LinearModel]:
    """Phugoid approximation.  Seed-000 form (model with γ): the (V, γ) block, ω² = X_γ Z_V,
    2ζω = X_V.  Seed-001 form (u, w, q, θ): ``[[X_u/m, −g], [−Z_u/(m u0), 0]]`` built from A_lon
    (Z_u/m ≈ A[w, u] with Z_ẇ ≪ m; u0 from the model, else A[w, q]).  The seed-001 form assumes
    stability axes at trim (α0 = θ0 = 0); in body axes at a nonzero trim α it is poor (the
    missile's 12-state body-axes model: −48 % in ω_n) — use the seed-000 form there."""
    model = _lm(model)
    full = find_mode(model, "phugoid")
    if model.has_state("gamma"):
        sub = model.submodel(["speed", "gamma"])
        return _approx("phugoid 2x2", np.linalg.eigvals(sub.A), full), sub
    iu, iw, iq, ith = (model.state_index(s) for s in ("speed", "alpha", "q", "theta"))
    u0 = model.airspeed_mps or model.A[iw, iq]
    a = np.array([[model.A[iu, iu], model.A[iu, ith]], [-model.A[iw, iu] / u0, 0.0]])
    from flight_control.analysis.linear_model import LinearModel as _LinearModel  # heavy: see _lm

    sub = _LinearModel(
        a,
        np.zeros((2, 1)),
        None,
        None,
        (model.x_names[iu], model.x_names[ith]),
        (model.x_units[iu], model.x_units[ith]),
        ("none",),
        name=f"{model.name} phugoid 2x2",
    )
    return _approx("phugoid 2x2", np.linalg.eigvals(a), full), sub


def lanchester_phugoid(
    model: LinearModel, airspeed_mps: float | None = None, g_mps2: float | None = None
) -> Approximation:
    """Lanchester's phugoid (seed 001): period T = π √2 u0 / g, ω_n = √2 g / u0, no damping.

    Returns an :class:`Approximation` whose period error is against the full model's phugoid
    period.
    """
    model = _lm(model)
    u0 = airspeed_mps if airspeed_mps is not None else model.airspeed_mps
    g = g_mps2 if g_mps2 is not None else model.g_mps2
    if u0 is None:
        raise ValueError("Lanchester's phugoid needs the trim airspeed (airspeed_mps)")
    wn = math.sqrt(2.0) * g / u0
    return _approx(
        "Lanchester phugoid", (complex(0.0, wn), complex(0.0, -wn)), find_mode(model, "phugoid")
    )


def roll_1x1(model: LinearModel) -> Approximation:
    """Roll-subsidence approximation λ ≈ L_p = A[p, p] (seed 001 "Roll approximation")."""
    model = _lm(model)
    i = model.state_index("p")
    return _approx("roll L_p", (complex(model.A[i, i]),), find_mode(model, "roll subsidence"))


def spiral_2x2(model: LinearModel) -> Approximation:
    """Spiral approximation with p = ṗ = 0 and no side force: λ = (N_r L_v − N_v L_r) / L_v
    (seed 001 "2x2 spiral approximation"; L, N the rows of p and r, v the sideslip state)."""
    model = _lm(model)
    iv, ip, ir = (model.state_index(s) for s in ("sideslip", "p", "r"))
    a = model.A
    lv, lr, nv, nr = a[ip, iv], a[ip, ir], a[ir, iv], a[ir, ir]
    if lv == 0.0:  # no dihedral effect (a hover quadrotor): the approximation does not exist
        raise ValueError("spiral 2x2 needs L_v != 0")
    return _approx("spiral 2x2", (complex((nr * lv - nv * lr) / lv),), find_mode(model, "spiral"))


def spiral_char_eqn(model: LinearModel) -> Approximation:
    """Spiral approximation λ ≈ −E/D from the lateral characteristic polynomial
    A λ⁴ + B λ³ + C λ² + D λ + E of the (v, p, r, φ) block (seed 001)."""
    model = _lm(model)
    sub = model.submodel(["sideslip", "p", "r", "phi"])
    coeffs = np.poly(sub.A)  # [1, B, C, D, E]
    return _approx("spiral -E/D", (complex(-coeffs[4] / coeffs[3]),), find_mode(model, "spiral"))


def dutch_roll_2x2(model: LinearModel) -> tuple[Approximation, LinearModel]:
    """Dutch-roll approximation with φ = p = 0: the (v or β, r) block (seed 001)."""
    model = _lm(model)
    sub = model.submodel(["sideslip", "r"])
    return _approx("dutch roll 2x2", np.linalg.eigvals(sub.A), find_mode(model, "dutch roll")), sub


def approximations(model: LinearModel) -> list[Approximation]:
    """Every approximation that applies to the model's states (list of :class:`Approximation`)."""
    model = _lm(model)
    out: list[Approximation] = []
    trials = [
        lambda: short_period_2x2(model)[0],
        lambda: phugoid_2x2(model)[0],
        lambda: lanchester_phugoid(model),
        lambda: roll_1x1(model),
        lambda: spiral_2x2(model),
        lambda: spiral_char_eqn(model),
        lambda: dutch_roll_2x2(model)[0],
    ]
    for t in trials:
        try:
            out.append(t())
        except (KeyError, ValueError, ZeroDivisionError):
            continue
    return out
