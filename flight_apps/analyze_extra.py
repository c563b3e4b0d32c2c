"""The seed workflows of ``flight-analyze`` beside trim/linearize/modes/tf/stability: their
parsers (kept apart from :func:`flight_apps.analyze._parser` so that option changes there merge
cleanly) and commands.

* ``locus --loop NAME [--gain K]``: root locus of one autopilot loop with the design gain marked
  and the closed-loop poles listed (:mod:`flight_control.analysis.loops`);
* ``bode --loop NAME [--gain K]``: Bode plot of the loop broken at its actuator, gain and phase
  margins (python-control ``margin``);
* ``response (--vehicle ... | --model NAME) --mode NAME``: the free response from one mode's
  eigenvector (initial-condition modal response);
* ``design --vehicle QUAD --method pole-placement|lqr``: quadrotor hover gains and closed-loop
  poles (:mod:`flight_apps.analyze_quad`);
* ``atmosphere [--altitudes A:B:STEP]``: US76 table and plot;
* options of the existing commands: ``modes --eigenvectors``, ``stability --aspect-ratio AR
  --tail FILE``.

Each command prints a table, ``--json`` prints a document instead, ``--plot DIR`` writes PNGs.
"""

from __future__ import annotations

import json
import math

import numpy as np

from flight_apps.analyze_commands import AnalysisError, CliError, linear, plot_dir
from flight_control.analysis import plots

# ------------------------------------------------------------------------ options of old commands


def add_decouple_option(parser):
    """``--decouple``: the seed's decoupled longitudinal model (modes, tf, response)."""
    parser.add_argument(
        "--decouple",
        action="store_true",
        help="neglect the coupling between {V, gamma, theta, z} and {alpha, q} (seed 000's "
        "decoupled A_r: block-diagonal A)",
    )


def add_modes_options(parser):
    """``modes --eigenvectors --decouple``."""
    add_decouple_option(parser)
    parser.add_argument(
        "--eigenvectors",
        action="store_true",
        help="also print the eigenvector of each mode (unit 2-norm, largest component real, "
        "as Matlab's eig); --json always has them",
    )


def add_tf_options(parser):
    """``tf --decouple`` (``tf --output`` takes a comma-separated list: one figure)."""
    add_decouple_option(parser)


def add_stability_options(parser):
    """``stability --aspect-ratio AR`` (Helmbold's C_Lα) and ``--tail FILE`` (tail data)."""
    parser.add_argument(
        "--aspect-ratio",
        type=float,
        metavar="AR",
        help="wing aspect ratio: print Helmbold's lift-curve slope estimate "
        "pi AR / (1 + sqrt(1 + (AR/2)^2)) (seed 001)",
    )
    parser.add_argument(
        "--tail",
        metavar="FILE",
        help="YAML file with a static_stability section (tail data for the tail-volume neutral "
        "point) when the vehicle file has none",
    )


# ----------------------------------------------------------------------------------- new commands


def add_parsers(sub, common):
    """Add the new subcommands to ``sub``; ``common`` adds the vehicle/model options."""
    from flight_apps import analyze_loops, analyze_quad

    analyze_loops.add_parsers(sub)
    analyze_quad.add_parsers(sub, common)
    r = sub.add_parser("response", help="free response from one mode's eigenvector")
    common(r, model=True, form=True)
    r.add_argument("--mode", required=True, help="mode name as `modes` lists it (e.g. phugoid)")
    r.add_argument("--t-final", type=float, help="length [s] (default: 3 settling estimates)")
    r.add_argument("--plot", metavar="DIR", help="write the response PNG into DIR")
    add_decouple_option(r)
    a = sub.add_parser("atmosphere", help="US76 standard atmosphere table and plot")
    a.add_argument(
        "--altitudes",
        default="0:20000:1000",
        metavar="A:B:STEP",
        help="altitudes [m]: first:last:step (default 0:20000:1000) or a comma list",
    )
    a.add_argument("--json", action="store_true", help="print a JSON document instead")
    a.add_argument("--plot", metavar="DIR", help="write T, p, rho, a against altitude into DIR")


def _altitudes(text):
    try:
        if ":" in text:
            parts = [float(v) for v in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            first, last, step = parts
            if not (step > 0 and last >= first):
                raise CliError(f"--altitudes {text!r}: want first <= last and step > 0")
            hs = np.arange(first, last + 0.5 * step, step)
        else:
            hs = np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise CliError(
            f"--altitudes {text!r}: not first:last:step or a comma list of numbers"
        ) from None
    if hs.size == 0 or hs.size > 10000 or not np.all(np.isfinite(hs)):
        raise CliError(f"--altitudes {text!r}: want 1 to 10000 finite altitudes")
    if np.any(hs < -5000.0) or np.any(hs > 86000.0):
        raise CliError(f"--altitudes {text!r}: US76 covers -5000 to 86000 m")
    return hs


def cmd_atmosphere(args, out):
    """US76 table: T [K], p [Pa], ρ [kg/m³], a [m/s] (:func:`flight_sim.atmosphere.us76`)."""
    from flight_sim.atmosphere import us76

    hs = _altitudes(args.altitudes)
    directory = plot_dir(args.plot) if args.plot else None
    res = us76(hs)
    t, p, rho, a = (np.asarray(getattr(res, k), dtype=float) for k in _US76_FIELDS)
    if directory is not None:
        plots.atmosphere_plot(hs, t, p, rho, a, plots.file_name(directory, "atmosphere_us76"))
    if args.json:
        json.dump(
            {
                "model": "US Standard Atmosphere 1976",
                "altitude_m": hs.tolist(),
                "temperature_k": t.tolist(),
                "pressure_pa": p.tolist(),
                "density_kgpm3": rho.tolist(),
                "speed_of_sound_mps": a.tolist(),
            },
            out,
            indent=2,
        )
        out.write("\n")
        return 0
    out.write("US Standard Atmosphere 1976 (geometric altitude)\n")
    out.write(
        f"  {'h [m]':>9s} {'T [K]':>9s} {'p [Pa]':>11s} {'rho [kg/m^3]':>13s} {'a [m/s]':>9s}\n"
    )
    for row in zip(hs, t, p, rho, a, strict=True):
        out.write(f"  {row[0]:9.0f} {row[1]:9.3f} {row[2]:11.5g} {row[3]:13.5g} {row[4]:9.3f}\n")
    return 0


_US76_FIELDS = ("T", "p", "rho", "a")  # flight_sim.atmosphere.AtmosphereState


def cmd_response(args, out):
    """Free response x(t) = Re(v e^{λt}) from x(0) = Re(v), v the mode's eigenvector
    (python-control ``initial_response``; for a complex pair Re(v) excites that pair only)."""
    import control

    from flight_control.analysis import modes as modes_lib

    directory = plot_dir(args.plot) if args.plot else None
    model = linear(args)
    ms = modes_lib.modes(model)
    try:
        mode = modes_lib.find_mode(ms, args.mode)
    except KeyError as exc:
        raise CliError(f"--mode: {exc.args[0]}") from None
    lam = mode.eigenvalue
    if lam.real >= 0 and args.t_final is None:
        raise AnalysisError(
            f"mode {mode.name!r} does not decay (Re λ = {lam.real:.4g}): give --t-final"
        )
    t_end = args.t_final or min(3.0 * mode.settling_estimate_s, 5000.0)
    if not (math.isfinite(t_end) and t_end > 0):
        raise CliError(f"--t-final must be > 0 s, got {args.t_final}")
    x0 = np.real(mode.eigenvector)
    if not np.any(x0):
        x0 = np.imag(mode.eigenvector)
    n = model.n_states
    t = np.linspace(0.0, t_end, 2001)
    sys = control.ss(model.A, np.zeros((n, 1)), np.eye(n), np.zeros((n, 1)))
    r = control.initial_response(sys, timepts=t, initial_state=x0)
    x = np.asarray(r.outputs).reshape(n, -1)
    half = mode.time_to_half_s
    if directory is not None:
        plots.response_plot(
            t,
            x,
            model.x_names,
            model.x_units,
            plots.file_name(directory, "response", mode.name),
            title=f"Free response from the {mode.name} eigenvector, λ = {lam.real:.4g} "
            f"{'± ' + format(lam.imag, '.4g') + 'i' if mode.oscillatory else ''} ({model.name})",
            t_half_s=half,
        )
    doc = {
        "model": model.name,
        "mode": mode.name,
        "eigenvalue": [lam.real, lam.imag],
        "initial_state": dict(zip(model.x_names, map(float, x0), strict=True)),
        "state_units": list(model.x_units),
        "time_to_half_s": half if math.isfinite(half) else None,
        "settling_estimate_s": (
            mode.settling_estimate_s if math.isfinite(mode.settling_estimate_s) else None
        ),
        "t_final_s": t_end,
        "peak_abs": dict(zip(model.x_names, map(float, np.max(np.abs(x), axis=1)), strict=True)),
        "final": dict(zip(model.x_names, map(float, x[:, -1]), strict=True)),
    }
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    pair = f" ± {lam.imag:.4g}i" if mode.oscillatory else ""
    out.write(
        f"{model.name}: free response from the {mode.name} eigenvector "
        f"(λ = {lam.real:.4g}{pair}), "
        f"{t_end:.4g} s\n"
    )
    out.write(f"  {'state':14s} {'x(0)':>11s} {'max |x|':>11s} {'x(end)':>11s}  unit\n")
    for i, (nm, u) in enumerate(zip(model.x_names, model.x_units, strict=True)):
        out.write(f"  {nm:14s} {x0[i]:11.4g} {np.max(np.abs(x[i])):11.4g} {x[i, -1]:11.4g}  {u}\n")
    if math.isfinite(half):
        out.write(f"  time to half amplitude ln2/(-Re lambda) = {half:.4g} s\n")
    if math.isfinite(mode.settling_estimate_s):
        out.write(f"  settling estimate ln(50)/(zeta wn) = {mode.settling_estimate_s:.4g} s\n")
    return 0


def commands():
    """The command table of this module and of the loop and quadrotor modules."""
    from flight_apps import analyze_loops, analyze_quad, analyze_tf

    return {
        **analyze_tf.COMMANDS,
        "response": cmd_response,
        "atmosphere": cmd_atmosphere,
        **analyze_loops.COMMANDS,
        **analyze_quad.COMMANDS,
    }
