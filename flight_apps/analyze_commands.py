"""The commands of ``flight-analyze`` (trim, linearize, modes, stability; the parser and the
``bag`` dispatch are in :mod:`flight_apps.analyze`, ``tf`` in :mod:`flight_apps.analyze_tf`, the
other seed workflows in :mod:`flight_apps.analyze_extra`): each ``cmd_<name>(args, out)`` writes
tables or a JSON document to ``out`` and returns the exit status; a user error raises
:class:`CliError` (exit 2), an analysis that fails on valid input :class:`AnalysisError` (exit 1).
Size: four sibling commands on the one set of plant/trim/linear-model helpers (``_plant``,
``_trim_point``, ``_linear``) that every other analyze module uses.
"""

import json
import math
from dataclasses import replace

import numpy as np

from flight_apps import analyze_trim
from flight_control.analysis import modes as modes_lib
from flight_control.analysis import plots, stability
from flight_sim.aero.base import CONTROL_NAMES, CONTROL_UNITS
from flight_sim.simulator_declarations import INITIAL

# The physics (flight_sim.vehicle, trim, linearize, seed000, flight_control.analysis.linear_model)
# is imported in the subcommand that needs it, not here: it loads the numba kernels (0.5 s, ~120 MB
# RSS), which `flight-analyze bag ...` (bag_tools, loaded on dispatch) and `--help` do not need.


class CliError(Exception):
    """A user error with its reason (exit status 2)."""


class AnalysisError(Exception):
    """The analysis failed on valid input (trim did not converge, ...): exit status 1."""


# ----------------------------------------------------------------------------------------- helpers
#: Commands that also take a quadrotor (about hover, :mod:`flight_apps.analyze_quad`).
QUADROTOR_COMMANDS = ("linearize", "modes", "design")


def _plant(args):
    from flight_sim.vehicle import load_vehicle_file  # numba: see the note at the top

    vehicle = load_vehicle_file(args.vehicle)
    plant = vehicle.plant
    if vehicle.vehicle_type == "quadrotor" and args.command in QUADROTOR_COMMANDS:
        if args.density is not None or args.mach is not None or args.speed is not None:
            raise CliError(
                f"{args.vehicle} is a quadrotor: --mach/--speed/--density do not apply (the "
                "model is about hover)"
            )
        return plant
    if (
        vehicle.vehicle_type != "fixed_wing"
    ):  # the commands trim/linearize/modes/tf/stability are fixed-wing tools
        raise CliError(
            f"{args.vehicle} is a {type(plant).__name__}: flight-analyze {args.command} works on "
            "fixed-wing vehicles (for a quadrotor: flight-analyze linearize, modes or design "
            f"--vehicle {args.vehicle})"
        )
    if args.density is not None:
        if not (math.isfinite(args.density) and args.density > 0):
            raise CliError(f"--density must be > 0 kg/m^3, got {args.density}")
        plant = plant.with_density_override(args.density)
    return plant


def _condition(plant, args):
    """(airspeed [m/s], altitude [m], mach or None) from the arguments or the vehicle's nominal."""
    nominal = plant.nominal
    alt = INITIAL["altitude_m"].option_value(args.altitude, "--altitude")  # the declared limits
    mach = INITIAL["mach"].option_value(args.mach, "--mach")
    speed = INITIAL["airspeed_mps"].option_value(args.speed, "--speed")
    alt = alt if alt is not None else (nominal.altitude_m if nominal else None)
    if alt is None:
        raise CliError("no altitude: give --altitude (the vehicle file has no nominal condition)")
    if mach is not None:
        return mach * plant.atmosphere(alt)[1], alt, mach
    if speed is not None:
        return speed, alt, None
    if nominal is None:
        raise CliError(
            "no flight condition: give --mach/--speed (the vehicle file has no nominal condition)"
        )
    return nominal.airspeed_mps, alt, None


def _trim_point(plant, args):
    from flight_sim import trim  # numba: see the note at the top

    v, h, _ = _condition(plant, args)
    try:  # the trim condition of the options (flight_apps.analyze_trim)
        return analyze_trim.trim_point(plant, args, v, h)
    except trim.TrimError as exc:
        raise AnalysisError(f"trim failed: {exc}") from None


def _normalized_seed000(model):
    """C's seed-000 form has V in m/s; the seed's state is ΔV/V_eq (A and B rows/columns
    scaled)."""
    from flight_control.analysis.linear_model import LinearModel  # numba: see the note at the top

    v = float(model.x0[0])
    t = np.diag([1.0 / v, 1, 1, 1, 1, 1])
    ti = np.diag([v, 1, 1, 1, 1, 1])
    units = ("-",) + tuple(model.x_units[1:])
    names = ("V_rel",) + tuple(model.x_names[1:])
    return LinearModel(
        t @ model.A @ ti,
        t @ model.B,
        None,
        None,
        names,
        units,
        model.u_names,
        u_units=model.u_units,
        name=model.description,
        provenance=model.description,
        airspeed_mps=v,
    )


def _linear(args, plant=None):
    """The LinearModel the command works on (vehicle + form, or --model), reduced to --states."""
    from flight_control.analysis import model_tools  # numba: see the note at the top
    from flight_control.analysis.linear_model import (
        as_linear_model,
        load_model,
    )  # numba: see the note at the top

    if getattr(args, "model", None):
        if args.mach is not None or args.speed is not None or args.density is not None:
            raise CliError(
                "--mach/--speed/--density apply to --vehicle, not to a reference --model"
            )
        model = load_model(args.model)
    else:
        from flight_sim import linearize  # numba: see the note at the top

        plant = plant or _plant(args)
        if not hasattr(plant, "aero"):  # a quadrotor (only QUADROTOR_COMMANDS reach here)
            from flight_apps.analyze_hover import hover_model

            return _reduce(hover_model(plant, args), getattr(args, "states", None))
        form = getattr(args, "form", "full")
        if form in ("longitudinal", "lateral", "vertical", "spin"):
            raise CliError(
                f"--form {form} is a quadrotor hover subsystem (fixed wing: full, etkin-lon, "
                "etkin-lat, seed000)"
            )
        point = _trim_point(plant, args)
        g = plant.g_mps2
        if form == "seed000":
            model = _normalized_seed000(linearize.seed000_longitudinal(plant, point))
        else:
            full = linearize.linearize(plant, point)
            sub = {
                "full": full,
                "etkin-lon": linearize.etkin_longitudinal(full),
                "etkin-lat": linearize.etkin_lateral(full),
            }[form]
            model = as_linear_model(sub, airspeed_mps=point.airspeed_mps, g_mps2=g)
            model = model_tools.flow_angle_outputs(model)

        model = replace(model, g_mps2=g, airspeed_mps=model.airspeed_mps or point.airspeed_mps)
    model = _reduce(model, getattr(args, "states", None))
    if getattr(args, "decouple", False):
        try:
            model = modes_lib.decoupled_longitudinal(model)
        except ValueError as exc:
            raise CliError(f"--decouple: {exc}") from None
    return model


def _reduce(model, states):
    """``model`` reduced to the comma-separated ``--states`` (None: unchanged), outputs that
    depend on the kept states only kept (:func:`~flight_control.analysis.model_tools.reduce`)."""
    from flight_control.analysis import model_tools  # numba: see the note at the top

    if not states:
        return model
    try:
        return model_tools.reduce(model, [s for s in states.split(",") if s.strip()])
    except (KeyError, ValueError) as exc:
        raise CliError(f"--states: {exc.args[0]}") from None


def plot_dir(path, option="--plot"):
    """``path`` created and checked writable before any analysis runs (a CliError naming
    ``option`` otherwise), so that a bad directory changes nothing and costs no computation."""
    import tempfile
    from pathlib import Path

    d = Path(path)
    try:
        d.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=d).close()
    except OSError as exc:
        raise CliError(f"{option} {path}: cannot write there ({exc.strerror or exc})") from None
    return d


def _fmt(v, spec="10.5g"):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        width = "".join(c for c in spec.split(".")[0] if c.isdigit())
        return "-".rjust(int(width)) if width else "-"
    return format(v, spec)


# ---------------------------------------------------------------------------------------- commands
def cmd_trim(args, out):
    plant = _plant(args)
    if args.method == "seed":
        from flight_sim import seed000, seed000_trim  # numba: see the note at the top

        sv = seed000.Seed000Vehicle.from_plant(plant)
        v, h, mach = _condition(plant, args)
        mach = mach if mach is not None else v / seed000_trim.atmosphere_at(h)[2]
        t = sv.trim(mach, h)
        tau = seed000_trim.trim_throttle(t, plant.propulsion)
        doc = {
            "vehicle": plant.name,
            "method": "seed000 successive approximation",
            "mach": t.mach,
            "altitude_m": t.altitude_m,
            "airspeed_mps": t.airspeed_mps,
            "qbar_pa": t.qbar_pa,
            "rho_kgpm3": t.rho_kgpm3,
            "density_source": t.density_source,
            "cz": t.cz,
            "cx": t.cx,
            "alpha_deg": math.degrees(t.alpha_rad),
            "elevator_deg": math.degrees(t.deltam_rad),
            "thrust_n": t.thrust_n,
            "throttle": tau,
            "iterations": t.iterations,
        }
        if args.json:
            json.dump(doc, out, indent=2)
            out.write("\n")
            return 0
        out.write(
            f"{plant.name}: seed-000 equilibrium (successive approximation, {t.iterations} "
            "passes)\n"
        )
        rows = [
            ("Mach", t.mach, "-"),
            ("altitude", t.altitude_m, "m"),
            ("V_eq", t.airspeed_mps, "m/s"),
            ("Q", t.qbar_pa, "Pa"),
            ("rho", t.rho_kgpm3, f"kg/m^3 ({t.density_source})"),
            ("C_z,eq", t.cz, "-"),
            ("C_x,eq", t.cx, "-"),
            ("alpha_eq", math.degrees(t.alpha_rad), "deg"),
            ("delta_m,eq", math.degrees(t.deltam_rad), "deg"),
            ("F_eq", t.thrust_n, "N"),
            ("throttle", tau, "-"),
        ]
        for name, value, unit in rows:
            out.write(f"  {name:12s} {value:12.5g} {unit}\n")
        return 0
    if args.method == "linear":
        v, h, _ = _condition(plant, args)
        spec = analyze_trim.trim_spec(args, v, h, plant.nominal)
        est = analyze_trim.linear_estimate_doc(plant, spec)
        if "error" in est:
            raise CliError(est["error"])
        if args.json:
            json.dump({"vehicle": plant.name, **est}, out, indent=2)
            out.write("\n")
            return 0
        out.write(f"{plant.name}\n" + analyze_trim.linear_estimate_text(est))
        return 0
    point = _trim_point(plant, args)
    estimate = analyze_trim.linear_estimate_doc(plant, point.spec)

    doc = {
        "vehicle": plant.name,
        "method": "numerical (flight_sim.trim)",
        "airspeed_mps": point.airspeed_mps,
        "mach": point.mach,
        "altitude_m": -float(point.euler_state[2]),
        "qbar_pa": point.qbar_pa,
        "rho_kgpm3": point.rho_kgpm3,
        "density_source": (
            "override"
            if point.density_override_kgpm3 is not None
            else (point.atmosphere_note or "US76")
        ),
        "alpha_deg": math.degrees(point.alpha_rad),
        "theta_deg": math.degrees(point.theta_rad),
        "gamma_deg": math.degrees(point.gamma_rad),
        "load_factor": point.load_factor,
        "residual": point.residual,
        "controls": {
            n: (math.degrees(v) if u == "rad" else float(v))
            for n, u, v in zip(CONTROL_NAMES, CONTROL_UNITS, point.controls, strict=True)
        },
        "controls_units": {
            n: ("deg" if u == "rad" else u)
            for n, u in zip(CONTROL_NAMES, CONTROL_UNITS, strict=True)
        },
        **analyze_trim.point_doc(point),
        "linear_estimate": estimate,
    }
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    out.write(f"{plant.name}\n{point.summary()}\n" + analyze_trim.linear_estimate_text(estimate))
    return 0


def cmd_linearize(args, out):
    model = _linear(args)
    if args.json:
        json.dump(model.to_dict(), out, indent=2)
        out.write("\n")
        return 0
    out.write(f"{model.name}\n")
    w = 11
    out.write("A".ljust(16) + "".join(n[:w].rjust(w + 1) for n in model.x_names) + "\n")
    for i, n in enumerate(model.x_names):
        out.write(
            f"  d{n:<13s}"
            + "".join(f"{v:{w + 1}.4g}" for v in model.A[i])
            + f"   [{model.x_units[i]}]\n"
        )
    out.write("B".ljust(16) + "".join(n[:w].rjust(w + 1) for n in model.u_names) + "\n")
    for i, n in enumerate(model.x_names):
        out.write(f"  d{n:<13s}" + "".join(f"{v:{w + 1}.4g}" for v in model.B[i]) + "\n")
    return 0


def cmd_modes(args, out):
    directory = plot_dir(args.plot) if args.plot else None
    model = _linear(args)
    ms = modes_lib.modes(model)
    approx = modes_lib.approximations(model)
    rank = modes_lib.controllability_rank(model)
    if directory is not None:
        _plot_modes(model, ms, directory)
    if args.json:
        json.dump(
            {
                "model": model.name,
                "state_names": list(model.x_names),
                "state_units": list(model.x_units),
                "modes": [m.to_dict(model.x_names) for m in ms],
                "approximations": [a.to_dict() for a in approx],
                "controllability_rank": rank,
                "n_states": model.n_states,
            },
            out,
            indent=2,
        )
        out.write("\n")
        return 0
    out.write(f"{model.name}\n")
    out.write(
        f"  {'mode':18s} {'eigenvalue':>24s} {'wn [rad/s]':>11s} {'zeta':>8s} {'period [s]':>11s} "
        f"{'t_half [s]':>11s} {'t_double [s]':>12s} {'ln50/zwn [s]':>12s}\n"
    )
    for m in ms:
        lam = m.eigenvalue
        ev = f"{lam.real:.4g}" + (f" ± {lam.imag:.4g}i" if m.oscillatory else "")
        out.write(
            f"  {m.name:18s} {ev:>24s} {_fmt(m.wn_radps, '11.4g')} {_fmt(m.zeta, '8.4f')} "
            f"{_fmt(m.period_s, '11.4g')} {_fmt(m.time_to_half_s, '11.4g')} "
            f"{_fmt(m.time_to_double_s, '12.4g')} {_fmt(m.settling_estimate_s, '12.4g')}\n"
        )
    out.write("  (ln50/zwn: the seed's settling estimate ln(50)/(zeta wn), good for zeta < 0.7)\n")
    if getattr(args, "eigenvectors", False):
        out.write(modes_lib.eigenvector_table(model, ms))
    if approx:
        out.write("  approximations (error against the full model):\n")
        for a in approx:
            lam = a.eigenvalues[0]
            ev = f"{lam.real:.4g}" + (f" ± {abs(lam.imag):.4g}i" if abs(lam.imag) > 1e-12 else "")
            extra = (
                f", period {a.period_s:.4g} s ({100 * a.period_error:+.1f} %)"
                if math.isfinite(a.period_s) and math.isfinite(a.period_error)
                else ""
            )
            out.write(
                f"    {a.name:20s} {ev:>22s}  wn {a.wn_radps:.4g} ({100 * a.wn_error:+.1f} %), "
                f"zeta {a.zeta:.4g}, |dlambda|/|lambda| {100 * a.eigenvalue_error:.1f} %{extra}"
                f"  [vs {a.full.name}]\n"
            )
    out.write(f"  controllability rank {rank} of {model.n_states}\n")
    return 0


def _plot_modes(model, ms, directory):

    poles = np.linalg.eigvals(model.A)
    named = [(m.eigenvalue, m.name) for m in ms if abs(m.eigenvalue) > 0]
    plots.pole_zero_plot(
        poles,
        [],
        plots.file_name(directory, "poles"),
        title=f"Poles: {model.name}",
        labels=named,
    )
    free = ("heading", "altitude", "position", "pitch attitude", "integrator", "velocity")
    for m in ms:
        if not m.oscillatory and (m.name in free or m.name in ("bank angle", "angular rate")):
            continue
        try:
            names, vec = modes_lib.phasor(model, m)
        except (KeyError, ValueError):
            names, vec = model.x_names, m.eigenvector
        units = [
            "-" if n.endswith("_hat") else u for n, u in zip(names, model.x_units, strict=True)
        ]
        plots.phasor_plot(
            names,
            vec,
            plots.file_name(directory, "phasor", m.name),
            title=f"{m.name}: λ = {m.eigenvalue.real:.4g} + {m.eigenvalue.imag:.4g}i",
            units=units,
        )


def cmd_stability(args, out):
    from flight_sim.vehicle import vehicle_path  # numba: see the note at the top

    plant = _plant(args)
    tail_file = getattr(args, "tail", None)
    if tail_file:
        from pathlib import Path

        if not Path(tail_file).is_file():
            raise CliError(f"--tail {tail_file}: no such file")
        tail = stability.tail_data_from_file(tail_file)
        if tail is None:
            raise CliError(f"--tail {tail_file}: no static_stability section")
    else:
        tail = stability.tail_data_from_file(vehicle_path(args.vehicle))
    ar = getattr(args, "aspect_ratio", None)
    helmbold = None
    if ar is not None:
        try:
            helmbold = stability.helmbold_cl_alpha(ar)
        except ValueError as exc:
            raise CliError(f"--aspect-ratio: {exc}") from None
    alpha = deltam = None
    try:
        point = _trim_point(plant, args)
        alpha, deltam = point.alpha_rad, float(point.controls[0])
    except CliError:
        point = None
    r = stability.analyze_plant(plant, alpha_rad=alpha, deltam_rad=deltam, tail=tail)
    doc = r.to_dict()
    if tail is not None:
        doc["tail"] = {
            "tail_volume": tail.tail_volume,
            "cl_alpha": tail.cl_alpha,
            "neutral_point": tail.neutral_point,
            "h_cg": tail.h_cg,
        }
    if helmbold is not None:
        doc["helmbold"] = {"aspect_ratio": ar, "cl_alpha_per_rad": helmbold}
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    if tail is not None:
        out.write(
            f"  tail data: V_H = l_t S_t/(c S) = {tail.tail_volume:.4g}, C_L_alpha = "
            f"{tail.cl_alpha:.4g} /rad, neutral point h_n = {tail.neutral_point:.4f} c "
            f"(CG h = {tail.h_cg:.4f} c)\n"
        )
    if helmbold is not None:
        out.write(
            f"  Helmbold: C_L_alpha = pi AR/(1 + sqrt(1 + (AR/2)^2)) = {helmbold:.4g} /rad "
            f"(AR = {ar:g})\n"
        )
    out.write(f"{plant.name}: {r.verdict}\n")
    out.write(f"  static margin K_n = {r.static_margin:.4f} {r.margin_unit} (positive = stable)\n")
    if r.neutral_point is not None:
        out.write(
            f"  neutral point {r.neutral_point:.4f}, CG {_fmt(r.cg, '.4f')} ({r.position_unit})\n"
        )
    out.write(f"  CG range for a positive margin: {r.cg_range}\n")
    for c in r.checks:
        out.write(
            f"  {c.name:9s} {c.value:12.5g}  want {c.wanted}  {'ok' if c.ok else 'NOT OK'}  "
            f"({c.meaning})\n"
        )
    for n in r.notes:
        out.write(f"  note: {n}\n")
    if point is None:
        out.write("  note: C_m_alpha at alpha = 0 (no trim point)\n")
    return 0


COMMANDS = {
    "trim": cmd_trim,
    "linearize": cmd_linearize,
    "modes": cmd_modes,
    "stability": cmd_stability,
}

#: The vehicle-or-model linear model of a command's arguments, and the table number format, for
#: the sibling modules (analyze_tf, analyze_extra).
linear = _linear
fmt = _fmt
