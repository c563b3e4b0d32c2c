"""The commands of ``flight-analyze`` (trim, linearize, modes, tf, stability; the parser and the
``bag`` dispatch are in :mod:`flight_apps.analyze`): each ``cmd_<name>(args, out)`` writes tables
or a JSON document to ``out`` and returns the exit status; a user error raises :class:`CliError`.
Size: five sibling commands on one set of plant/trim/linear-model helpers (``_plant``,
``_trim_point``, ``_linear``).
"""

import json
import math
from dataclasses import replace

import numpy as np

from flight_apps import analyze_trim
from flight_control.analysis import modes as modes_lib
from flight_control.analysis import plots, stability, transfer
from flight_sim.aero.base import CONTROL_NAMES, CONTROL_UNITS
from flight_sim.simulator_declarations import INITIAL

# The physics (flight_sim.vehicle, trim, linearize, seed000, flight_control.analysis.linear_model)
# is imported in the subcommand that needs it, not here: it loads the numba kernels (0.5 s, ~120 MB
# RSS), which `flight-analyze bag ...` (bag_tools, loaded on dispatch) and `--help` do not need.


class CliError(Exception):
    """A user error with its reason (exit status 2)."""


# ----------------------------------------------------------------------------------------- helpers
def _plant(args):
    from flight_sim.vehicle import load_vehicle_file  # numba: see the note at the top

    vehicle = load_vehicle_file(args.vehicle)
    plant = vehicle.plant
    if (
        vehicle.vehicle_type != "fixed_wing"
    ):  # the commands trim/linearize/modes/tf/stability are fixed-wing tools
        raise CliError(
            f"{args.vehicle} is a {type(plant).__name__}: flight-analyze {args.command} works on "
            "fixed-wing vehicles (quadrotor hover models: "
            "flight_sim.quadrotor_linear.hover_models, "
            "or the analysis node's ~/linearize service)"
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
        raise CliError(f"trim failed: {exc}") from None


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
    from flight_control.analysis.linear_model import (
        as_linear_model,
        load_model,
        resolve_name,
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
        point = _trim_point(plant, args)
        form = getattr(args, "form", "full")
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

        model = replace(model, g_mps2=g, airspeed_mps=model.airspeed_mps or point.airspeed_mps)
    states = getattr(args, "states", None)
    if states:
        try:
            names = [resolve_name(s, model.x_names) for s in states.split(",") if s.strip()]
        except KeyError as exc:
            raise CliError(exc.args[0]) from None
        model = model.submodel(names)
    return model


def _fmt(v, spec="10.5g"):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, spec)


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
        "density_source": "override" if point.density_override_kgpm3 is not None else "US76",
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
    model = _linear(args)
    ms = modes_lib.modes(model)
    approx = modes_lib.approximations(model)
    rank = modes_lib.controllability_rank(model)
    if args.plot:
        _plot_modes(model, ms, args.plot)
    if args.json:
        json.dump(
            {
                "model": model.name,
                "modes": [m.to_dict() for m in ms],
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
        f"{'t_half [s]':>11s} {'t_double [s]':>12s}\n"
    )
    for m in ms:
        lam = m.eigenvalue
        ev = f"{lam.real:.4g}" + (f" ± {lam.imag:.4g}i" if m.oscillatory else "")
        out.write(
            f"  {m.name:18s} {ev:>24s} {_fmt(m.wn_radps, '11.4g')} {_fmt(m.zeta, '8.4f')} "
            f"{_fmt(m.period_s, '11.4g')} {_fmt(m.time_to_half_s, '11.4g')} "
            f"{_fmt(m.time_to_double_s, '12.4g')}\n"
        )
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
    plots.pole_zero_plot(
        poles, [], plots.file_name(directory, "poles"), title=f"Poles: {model.name}"
    )
    for m in ms:
        if not m.oscillatory and m.name in (
            "heading",
            "altitude",
            "position",
            "pitch attitude",
            "integrator",
        ):
            continue
        try:
            names, vec = modes_lib.phasor(model, m)
        except ValueError:
            names, vec = model.x_names, m.eigenvector
        plots.phasor_plot(
            names,
            vec,
            plots.file_name(directory, "phasor", m.name),
            title=f"{m.name}: λ = {m.eigenvalue.real:.4g} + {m.eigenvalue.imag:.4g}i",
        )


def cmd_tf(args, out):

    from flight_control.analysis.linear_model import resolve_name  # numba: see the note at the top

    model = _linear(args)
    try:
        output = resolve_name(
            args.output, model.y_names + tuple(n for n in model.x_names if n not in model.y_names)
        )
        input_ = resolve_name(args.input, model.u_names, "input")
        transfer.state_space(model, output, input_)  # KeyError for a pair it cannot form
    except KeyError as exc:
        raise CliError(exc.args[0]) from None
    g = transfer.transfer_function(model, output, input_, minimal=True)
    num, den = (np.atleast_1d(np.squeeze(c)).tolist() for c in (g.num[0][0], g.den[0][0]))
    gain = transfer.static_gain(g)
    try:
        form = transfer.seed_form(g)
    except ValueError:
        form = None
    poles, zeros = transfer.poles_zeros(
        g
    )  # of the minimal realization (pole-zero pairs at s = 0 cancelled)
    info = None
    if np.all(poles.real < 0) and gain != 0.0:
        t_end = args.t_final or transfer.default_t_final(g)
        # 1 ms grid (settling times need it), coarser only for very slow responses (>= 200 000
        # points)
        info = transfer.step_info(g, t_final_s=t_end, dt_s=max(1e-3, t_end / 2e5))
    if args.plot:
        tag = (args.output, args.input)
        plots.pole_zero_plot(
            poles,
            zeros,
            plots.file_name(args.plot, "pzmap", *tag),
            title=f"{args.output}/{args.input}: poles and zeros",
        )
        t_end = info.t_final_s if info else (args.t_final or 10.0)
        t, y = transfer.step_response(g, t_end, dt_s=max(1e-3, t_end / 20000))
        plots.step_plot(
            t,
            y,
            plots.file_name(args.plot, "step", *tag),
            title=f"Step response {args.output}/{args.input}",
            ylabel=args.output,
            info=info,
        )
    doc = {
        "model": model.name,
        "output": output,
        "input": input_,
        "num": num,
        "den": den,
        "static_gain": gain if math.isfinite(gain) else None,
        "poles": [[float(p.real), float(p.imag)] for p in poles],
        "zeros": [[float(z.real), float(z.imag)] for z in zeros],
        "seed_form": form.to_dict() if form else None,
        "step_info": info.to_dict() if info else None,
    }
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    body = [
        ln
        for ln in str(g).splitlines()
        if ln.strip() and not ln.startswith(("<TransferFunction>", "Inputs", "Outputs"))
    ]
    out.write(f"{model.name}: {output}/{input_}\n" + "".join(f"  {ln}\n" for ln in body))
    out.write(f"  static gain {_fmt(gain)}\n")
    if form:
        out.write(
            f"  seed form: K = {form.gain:.5g}, wn = {_fmt(form.wn_radps, '.5g')} rad/s, "
            f"zeta = {_fmt(form.zeta, '.4g')}"
        )
        if math.isfinite(form.time_constant_s):
            out.write(f", T = {form.time_constant_s:.5g} s")
        if math.isfinite(form.tau_z_s):
            out.write(
                f", tau_z = {form.tau_z_s:.4g} s, omega_z = {_fmt(form.omega_z_radps, '.5g')} "
                "rad/s"
            )
        out.write("\n")
    if info:
        out.write(
            f"  step: overshoot {info.overshoot_pct:.1f} %, rise (10-90 %) {info.rise_time_s:.3f} "
            "s, "
            f"settling 5 % {info.settling_5pct_s:.3f} s, 2 % {info.settling_2pct_s:.3f} s "
            f"(grid {1000 * info.dt_s:g} ms)\n"
        )
    elif gain == 0.0:
        out.write("  step info: not defined (zero static gain: the response returns to 0)\n")
    else:
        out.write("  step info: not defined (unstable or marginally stable poles)\n")
    return 0


def cmd_stability(args, out):
    from flight_sim.vehicle import vehicle_path  # numba: see the note at the top

    plant = _plant(args)
    tail = stability.tail_data_from_file(vehicle_path(args.vehicle))
    alpha = deltam = None
    try:
        point = _trim_point(plant, args)
        alpha, deltam = point.alpha_rad, float(point.controls[0])
    except CliError:
        point = None
    r = stability.analyze_plant(plant, alpha_rad=alpha, deltam_rad=deltam, tail=tail)
    if args.json:
        json.dump(r.to_dict(), out, indent=2)
        out.write("\n")
        return 0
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
    "tf": cmd_tf,
    "stability": cmd_stability,
}
