"""``flight-analyze tf``: transfer functions of one or more outputs over one input, the seeds'
normalized forms, static gains, step information, and the step/pole-zero plots.

Seed forms (:func:`flight_control.analysis.transfer.seed_form`): q/δm = K3(T_α s + 1)/(s²/ω² + 2ξ
s/ω + 1), Γz/δm = K1(−s²/ω_z² + τ_z s + 1)/(...) (seed 000).  Two outputs are drawn on one step
plot with their ±5 % bands (seed 000 ``stepalphaq``), more on one panel each.
"""

from __future__ import annotations

import json
import math

import numpy as np

from flight_apps.analyze_commands import CliError, fmt, linear, plot_dir
from flight_control.analysis import plots, transfer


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
    out.write(f"  static gain {fmt(gain)}\n")
    if form:
        out.write(
            f"  seed form: K = {form.gain:.5g}, wn = {fmt(form.wn_radps, '.5g')} rad/s, "
            f"zeta = {fmt(form.zeta, '.4g')}"
        )
        if math.isfinite(form.time_constant_s):
            out.write(f", T = {form.time_constant_s:.5g} s")
        if math.isfinite(form.tau_z_s):
            out.write(
                f", tau_z = {form.tau_z_s:.4g} s, omega_z = {fmt(form.omega_z_radps, '.5g')} rad/s"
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

    if args.t_final is not None and not (math.isfinite(args.t_final) and args.t_final > 0.0):
        raise CliError(f"--t-final must be a finite time > 0 s, got {args.t_final}")
    directory = plot_dir(args.plot) if args.plot else None
    model = linear(args)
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


COMMANDS = {"tf": cmd_tf}
