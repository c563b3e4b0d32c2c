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

from flight_control.analysis import modes as modes_lib
from flight_control.analysis import plots, stability, transfer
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
    try:
        return trim.trim(plant, airspeed_mps=v, altitude_m=h)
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
            model = flow_angle_outputs(model)

        model = replace(model, g_mps2=g, airspeed_mps=model.airspeed_mps or point.airspeed_mps)
    model = _reduce(model, getattr(args, "states", None))
    if getattr(args, "decouple", False):
        try:
            model = modes_lib.decoupled_longitudinal(model)
        except ValueError as exc:
            raise CliError(f"--decouple: {exc}") from None
    return model


def _reduce(model, states):
    """``model`` reduced to the comma-separated ``states`` (None: unchanged), keeping each output
    of the model that depends on the kept states only (the seed's Γz = −V(Z_α α + Z_δm δm) on the
    (α, q) block)."""
    from flight_control.analysis.linear_model import resolve_name  # numba: see the note at the top

    if not states:
        return model
    try:
        names = [resolve_name(s, model.x_names) for s in states.split(",") if s.strip()]
    except KeyError as exc:
        raise CliError(f"--states: {exc.args[0]}") from None
    if not names:
        raise CliError("--states: no state named")
    sub = model.submodel(names)
    if not model.n_outputs:
        return sub
    idx = [model.state_index(n) for n in names]
    rest = [i for i in range(model.n_states) if i not in idx]
    c, d = np.asarray(model.C), np.asarray(model.D)
    keep = [
        k
        for k, y in enumerate(model.y_names)
        if y not in sub.x_names and not np.any(c[k, rest]) and np.any(c[k, idx])
    ]
    if not keep:
        return sub
    y_units = model.y_units or ("",) * model.n_outputs
    return sub.with_outputs(
        np.vstack([np.eye(sub.n_states), c[np.ix_(keep, idx)]]),
        np.vstack([np.zeros((sub.n_states, sub.n_inputs)), d[keep, :]]),
        tuple(sub.x_names) + tuple(model.y_names[k] for k in keep),
        tuple(sub.x_units) + tuple(y_units[k] for k in keep),
    )


def flow_angle_outputs(model):
    """``model`` (body-axis u, w, θ among its states, e.g. ``--form etkin-lon`` or ``full``) with
    the outputs Δα and Δγ added after the states (C = I above them):

        Δα = (u0 Δw − w0 Δu) / (u0² + w0²)   (linearized α = atan(w/u))
        Δγ = Δθ − Δα                          (γ = θ − α, wings level, seed 000 "Kinematics")

    A model without those states is returned unchanged.
    """
    names = model.x_names
    if (
        not all(n in names for n in ("u_mps", "w_mps", "theta_rad"))
        or model.n_outputs
        and any(y in ("alpha_rad", "gamma_rad") for y in model.y_names)
    ):
        return model
    iu, iw, ith = (names.index(n) for n in ("u_mps", "w_mps", "theta_rad"))
    u0, w0 = float(model.x0[iu]), float(model.x0[iw])
    v2 = u0 * u0 + w0 * w0
    if v2 <= 0.0:
        return model
    alpha = np.zeros(model.n_states)
    alpha[iw], alpha[iu] = u0 / v2, -w0 / v2
    gamma = -alpha
    gamma[ith] += 1.0
    n, m = model.n_states, model.n_inputs
    return model.with_outputs(
        np.vstack([np.eye(n), alpha, gamma]),
        np.zeros((n + 2, m)),
        tuple(names) + ("alpha_rad", "gamma_rad"),
        tuple(model.x_units) + ("rad", "rad"),
    )


def plot_dir(path, option="--plot"):
    """``path`` created and checked writable before any analysis runs (a CliError naming
    ``option`` otherwise), so that a bad directory changes nothing and costs no computation."""
    import tempfile
    from pathlib import Path

    d = Path(path)
    try:
        d.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=d):
            pass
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
    point = _trim_point(plant, args)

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
    }
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    out.write(f"{plant.name}\n{point.summary()}\n")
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
        out.write(eigenvector_table(model, ms))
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


def eigenvector_table(model, ms) -> str:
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


def _unit_of(model, name):
    """Unit of output or state ``name`` of ``model`` ("" when not known)."""
    if model.n_outputs and name in model.y_names and model.y_units:
        return model.y_units[model.y_names.index(name)]
    return model.x_units[model.x_names.index(name)] if name in model.x_names else ""


def _tf_one(model, output, input_, args):
    """(document, transfer function, step info or None) of one output/input pair."""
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
    doc = {
        "model": model.name,
        "output": output,
        "output_unit": _unit_of(model, output),
        "input": input_,
        "input_unit": model.u_units[model.u_names.index(input_)] if model.u_units else "",
        "num": num,
        "den": den,
        "static_gain": gain if math.isfinite(gain) else None,
        "poles": [[float(p.real), float(p.imag)] for p in poles],
        "zeros": [[float(z.real), float(z.imag)] for z in zeros],
        "seed_form": form.to_dict() if form else None,
        "step_info": info.to_dict() if info else None,
    }
    return doc, g, form, info


def _tf_text(doc, g, form, info, out):
    output, input_, gain = doc["output"], doc["input"], doc["static_gain"]
    gain = math.nan if gain is None else gain
    body = [
        ln
        for ln in str(g).splitlines()
        if ln.strip() and not ln.startswith(("<TransferFunction>", "Inputs", "Outputs"))
    ]
    unit = f" [{doc['output_unit']}/{doc['input_unit']}]" if doc["output_unit"] else ""
    out.write(f"{doc['model']}: {output}/{input_}{unit}\n" + "".join(f"  {ln}\n" for ln in body))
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


def cmd_tf(args, out):
    """One or more outputs (``--output alpha,q``) over one input: transfer function, seed form,
    static gain, step information; ``--plot`` one step plot with every output overlaid (±5 %
    bands, as the seed's ``stepalphaq`` figure) and a pole-zero map per output."""
    from flight_control.analysis.linear_model import resolve_name  # numba: see the note at the top

    directory = plot_dir(args.plot) if args.plot else None
    model = _linear(args)
    outputs = [o for o in args.output.split(",") if o.strip()]
    if not outputs:
        raise CliError("--output: no output named")
    pairs = []
    for name in outputs:
        try:
            output = resolve_name(
                name, model.y_names + tuple(n for n in model.x_names if n not in model.y_names)
            )
            input_ = resolve_name(args.input, model.u_names, "input")
            transfer.state_space(model, output, input_)  # KeyError for a pair it cannot form
        except KeyError as exc:
            opt = "--input" if "input" in str(exc.args[0]).split(" ")[:2] else "--output"
            raise CliError(f"{opt}: {exc.args[0]}") from None
        pairs.append((output, input_))
    results = [_tf_one(model, o, i, args) for o, i in pairs]
    if directory is not None:
        _plot_tf(model, results, directory, args, [o.strip() for o in outputs])
    if args.json:
        doc = (
            results[0][0]
            if len(results) == 1
            else {"model": model.name, "transfer_functions": [r[0] for r in results]}
        )
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    for r in results:
        _tf_text(*r, out)
    return 0


def _bare(name):
    """``alpha_rad`` -> ``alpha`` for labels that carry the unit in brackets."""
    for suffix in ("_radps", "_rad", "_mps2", "_mps", "_m"):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return name


def _plot_tf(model, results, directory, args, tags):
    curves = []
    for (doc, g, _, info), tag_out in zip(results, tags, strict=True):
        tag = (tag_out, args.input)
        poles = np.array([complex(*p) for p in doc["poles"]])
        zeros = np.array([complex(*z) for z in doc["zeros"]])
        plots.pole_zero_plot(
            poles,
            zeros,
            plots.file_name(directory, "pzmap", *tag),
            title=f"{doc['output']}/{doc['input']}: poles and zeros ({model.name})",
        )
        curves.append((doc, g, info))
    t_end = max((info.t_final_s if info else (args.t_final or 10.0)) for _, _, info in curves)
    series = []
    for doc, g, info in curves:
        if len(curves) > 2:  # one panel each (plots.step_overlay_plot): each its own span
            t_end = info.t_final_s if info else (args.t_final or 10.0)
        t, y = transfer.step_response(g, t_end, dt_s=max(1e-3, t_end / 20000))
        series.append(
            plots.StepSeries(
                f"{_bare(doc['output'])}/{doc['input']}",
                t,
                y,
                unit=f"{doc['output_unit']}/{doc['input_unit']}" if doc["output_unit"] else "",
                info=info,
            )
        )
    plots.step_overlay_plot(
        series,
        plots.file_name(directory, "step", "_".join(tags), args.input),
        title=f"Unit step responses, {model.name}",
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
    "tf": cmd_tf,
    "stability": cmd_stability,
}

#: The vehicle-or-model linear model of a command's arguments, for the sibling modules.
linear = _linear
