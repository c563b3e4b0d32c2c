"""The hover linear model of a quadrotor for ``flight-analyze linearize`` / ``modes``
(:func:`flight_sim.quadrotor_linear.linearize_hover`, the seed's decoupled subsystems).

Forms: ``full`` (12 states x, y, z [m] NED, φ, θ, ψ [rad], u, v, w [m/s] FRD, p, q, r [rad/s];
inputs Z_c [N], L_c, M_c, N_c [N m]), ``longitudinal`` (x, u, θ, q / M_c), ``lateral``
(y, v, φ, p / L_c), ``vertical`` (z, w / Z_c), ``spin`` (ψ, r / N_c).
"""

from __future__ import annotations

HOVER_FORMS = ("full", "longitudinal", "lateral", "vertical", "spin")


def hover_model(plant, args):
    """The hover :class:`~flight_sim.linear_model.LinearModel` of ``--form`` (HOVER_FORMS)."""
    from flight_control.analysis.linear_model import as_linear_model
    from flight_sim import quadrotor_linear

    form = getattr(args, "form", "full") or "full"
    name = plant.params.name
    if form == "full":
        return as_linear_model(quadrotor_linear.linearize_hover(plant), name=f"{name} at hover")
    if form not in HOVER_FORMS:
        raise ValueError(
            f"--form {form}: a quadrotor's forms are {', '.join(HOVER_FORMS)} (about hover)"
        )
    sub = getattr(quadrotor_linear.hover_models(plant), form)
    return as_linear_model(sub, name=f"{name} at hover, {form}")
