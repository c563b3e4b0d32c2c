"""The trim options of ``flight-analyze trim|linearize|modes|tf|stability`` (docs/trim.md): the
condition a vehicle is trimmed at beyond speed and altitude, and the seed's linear estimate.

Options (each angle in degrees or radians by its unit suffix, the project's convention; limits
from :data:`flight_sim.simulator_declarations.TRIM` and ``INITIAL``, checked before anything is
computed)::

    --gamma-deg G | --gamma-rad G             flight-path angle (climb > 0)
    --bank-deg P | --bank-rad P               coordinated turn at this bank ...
    --turn-rate-degps W | --turn-rate-radps W ... or at this turn rate
    --sideslip-deg B | --sideslip-rad B       steady straight sideslip
    --load-factor N                           wings-level pull-up
    --throttle T                              fixed throttle (0: a glide) ...
    --solve-for auto|throttle|gamma|airspeed  ... freeing gamma (default then) or the airspeed

``trim`` prints the linear estimate (seed 001, Cramer's rule, :mod:`flight_sim.trim_linear`)
beside the nonlinear trim; ``trim --method linear`` prints only the estimate.
"""

import dataclasses
import math

from flight_sim.simulator_declarations import INITIAL, TRIM

#: (dest stem, setting): each gets a ``--<key>`` option in its file unit and a radian twin.
_ANGLE_OPTIONS = (
    ("gamma", TRIM["gamma_rad"]),
    ("bank", INITIAL["bank_rad"]),
    ("turn_rate", TRIM["turn_rate_radps"]),
    ("sideslip", TRIM["sideslip_rad"]),
)


def _si_twin(setting):
    """The setting with its SI name as the option (``--gamma-rad`` beside ``--gamma-deg``)."""
    return dataclasses.replace(setting, file_key="")


def add_trim_options(parser):
    """Add the trim-condition options to an argparse (sub)parser."""
    grp = parser.add_argument_group("trim condition (docs/trim.md)")
    for stem, setting in _ANGLE_OPTIONS:
        pair = grp.add_mutually_exclusive_group()
        deg_flag = "--" + setting.key.replace("_", "-")
        rad = _si_twin(setting)
        setting.add_argument(pair, deg_flag, dest=f"{stem}_file_units")
        rad.add_argument(pair, "--" + rad.key.replace("_", "-"), dest=f"{stem}_si")
    TRIM["load_factor"].add_argument(grp, "--load-factor")
    TRIM["throttle"].add_argument(grp, "--throttle")
    TRIM["solve_for"].add_argument(grp, "--solve-for", default=None)


def trim_keywords(args, nominal=None):
    """The :class:`flight_sim.trim.TrimSpec` keywords of the parsed options (SI), checked against
    their declarations (a :class:`flight_sim.settings.SettingError` names the option).  Without
    any of --gamma-*, --throttle, --solve-for the flight-path group is the vehicle's ``nominal``
    one (a :class:`flight_sim.fixed_wing_data.NominalCondition`), when given."""
    kw = {}
    if nominal is not None:
        kw.update(nominal.flight_path_keywords())
    if any(
        getattr(args, k, None) is not None
        for k in ("gamma_file_units", "gamma_si", "throttle", "solve_for")
    ):
        kw = {}
    for stem, setting in _ANGLE_OPTIONS:
        deg = getattr(args, f"{stem}_file_units", None)
        rad = getattr(args, f"{stem}_si", None)
        if deg is not None:
            kw[setting.name] = setting.option_value(deg, "--" + setting.key.replace("_", "-"))
        elif rad is not None:
            twin = _si_twin(setting)
            kw[setting.name] = twin.option_value(rad, "--" + twin.key.replace("_", "-"))
    if kw.get("bank_rad") is not None and kw.get("turn_rate_radps") is not None:
        raise ValueError("give a bank or a turn rate, not both")
    n = TRIM["load_factor"].option_value(getattr(args, "load_factor", None), "--load-factor")
    if n is not None:
        kw["load_factor"] = n
    tau = TRIM["throttle"].option_value(getattr(args, "throttle", None), "--throttle")
    if tau is not None:
        kw["throttle"] = tau
    solve_for = getattr(args, "solve_for", None)
    if solve_for is not None:
        kw["solve_for"] = solve_for
    return kw


def trim_spec(args, airspeed_mps, altitude_m, nominal=None):
    """The :class:`flight_sim.trim.TrimSpec` of the options at the given speed [m/s] and altitude
    [m], the flight-path group defaulting to ``nominal``'s (ValueError naming what is wrong)."""
    from flight_sim.trim import TrimSpec  # numba: see analyze_commands

    return TrimSpec(
        airspeed_mps=airspeed_mps, altitude_m=altitude_m, **trim_keywords(args, nominal)
    )


def trim_point(plant, args, airspeed_mps, altitude_m):
    """The nonlinear trim of ``plant`` at the options' condition (raises
    :class:`flight_sim.trim.TrimError` with the reason)."""
    from flight_sim import trim  # numba: see analyze_commands

    return trim.trim(plant, trim_spec(args, airspeed_mps, altitude_m, plant.nominal))


def linear_estimate_doc(plant, spec):
    """The linear estimate of :mod:`flight_sim.trim_linear` as a JSON-ready dict (angles in
    degrees, keys ``*_deg``), or ``{"error": reason}`` when it has none."""
    from flight_sim.trim_linear import linear_trim  # numba: see analyze_commands

    try:
        est = linear_trim(plant, spec)
    except ValueError as exc:
        return {"error": str(exc)}
    return {
        "method": "seed 001 linear trim (Cramer's rule)",
        "alpha_deg": math.degrees(est.alpha_rad),
        "elevator_deg": math.degrees(est.elevator_rad),
        "theta_deg": math.degrees(est.theta_rad),
        "gamma_deg": math.degrees(est.gamma_rad),
        "throttle": est.throttle,
        "thrust_n": est.thrust_n,
        "load_factor": est.load_factor,
    }


def linear_estimate_text(doc):
    """One line for the table output of :func:`linear_estimate_doc`'s dict."""
    if "error" in doc:
        return f"  linear estimate: none ({doc['error']})\n"
    return (
        f"  linear estimate (seed 001, Cramer's rule): alpha {doc['alpha_deg']:.4f} deg, "
        f"elevator {doc['elevator_deg']:.4f} deg, theta {doc['theta_deg']:.4f} deg, gamma "
        f"{doc['gamma_deg']:.4f} deg, throttle {doc['throttle']:.5f}\n"
    )


def point_doc(point):
    """The trim condition of a :class:`flight_sim.trim.TrimPoint` for the JSON document."""
    spec = point.spec
    return {
        "kind": spec.kind,
        "solve_for": spec.solve_for,
        "phi_deg": math.degrees(point.phi_rad),
        "beta_deg": math.degrees(point.beta_rad),
        "turn_rate_degps": math.degrees(point.turn_rate_radps),
        "pitch_rate_degps": math.degrees(float(point.euler_state[10])),
        "atmosphere": point.atmosphere_note,
    }
