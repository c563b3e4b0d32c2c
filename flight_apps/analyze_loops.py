"""``flight-analyze locus`` and ``bode``: root locus and Bode plot of one autopilot loop
(:mod:`flight_control.analysis.loops`), with the design gain marked, the closed-loop poles listed
and the gain and phase margins of the loop broken at its actuator (python-control ``margin``).
"""

from __future__ import annotations

import json
import math

import numpy as np

from flight_apps.analyze_commands import AnalysisError, CliError, plot_dir
from flight_control.analysis import plots


def add_parsers(sub):
    """``locus`` and ``bode``: ``--loop NAME [--gain G] [--vehicle QUAD] [--json] [--plot D]``."""
    from flight_control.analysis.loops import LOOPS

    for cmd, what in (
        ("locus", "root locus of one autopilot loop, design gain marked, closed-loop poles"),
        ("bode", "Bode plot of one autopilot loop broken at its actuator, gain/phase margins"),
    ):
        p = sub.add_parser(cmd, help=what)
        p.add_argument(
            "--loop",
            required=True,
            choices=LOOPS,
            metavar="LOOP",
            help=f"one of: {', '.join(LOOPS)}",
        )
        p.add_argument("--gain", type=float, help="gain to analyse (default: the design gain)")
        p.add_argument("--vehicle", help="quadrotor vehicle for the quad-* loops (e.g. x500)")
        p.add_argument("--gains", help="quadrotor gains file (default quad_<vehicle name>)")
        p.add_argument("--json", action="store_true", help="print a JSON document instead")
        p.add_argument("--plot", metavar="DIR", help="write the PNG into DIR")


def _loop(args):
    from flight_control.analysis.loops import loop

    try:
        lp = loop(args.loop, args.vehicle, args.gains)
    except (KeyError, ValueError) as exc:
        raise CliError(exc.args[0]) from None
    g = lp.design_gain if args.gain is None else args.gain
    if not math.isfinite(g):
        raise CliError(f"--gain must be finite, got {args.gain}")
    return lp, g


def _c(p):
    return [float(np.real(p)), float(np.imag(p))]


def _pole_rows(poles):
    from flight_control.analysis.modes import damping

    rows = []
    for p in poles:
        if p.imag < -1e-12:
            continue
        wn, zeta = damping(p)
        rows.append((complex(p), wn, zeta))
    return rows


def cmd_locus(args, out):
    directory = plot_dir(args.plot) if args.plot else None
    lp, g = _loop(args)
    from flight_control.analysis.transfer import poles_zeros

    lg = lp.gain_tf()
    ol_poles, zeros = poles_zeros(lg)
    cl = lp.closed_loop_poles(g)
    gains = np.union1d(lp.default_gains(), [g])
    branches = lp.locus(gains)
    if directory is not None:
        plots.root_locus_plot(
            branches,
            ol_poles,
            zeros,
            cl,
            plots.file_name(directory, "locus", lp.name),
            title=f"Root locus of {lp.name}: {lp.law}; ★ {lp.gain_name} = {g:.4g}",
        )
    doc = {
        "loop": lp.name,
        "law": lp.law,
        "model": lp.model,
        "gain_name": lp.gain_name,
        "gain": g,
        "design_gain": lp.design_gain,
        "states": list(lp.state_names),
        "open_loop_poles": [_c(p) for p in ol_poles],
        "zeros": [_c(z) for z in zeros],
        "closed_loop_poles": [{"pole": _c(p), "wn": wn, "zeta": z} for p, wn, z in _pole_rows(cl)],
        "stable": bool(np.all(cl.real < 0)),
    }
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    out.write(f"{lp.name}: {lp.law}\n  model: {lp.model}; states {', '.join(lp.state_names)}\n")
    out.write(f"  locus in {lp.gain_name} (design {lp.design_gain:.4g})\n")
    out.write(f"  open-loop poles: {', '.join(_fmt_c(p) for p in ol_poles)}\n")
    out.write(f"  zeros:           {', '.join(_fmt_c(z) for z in zeros) or '(none)'}\n")
    out.write(f"  closed-loop poles at {lp.gain_name} = {g:.4g}:\n")
    out.write(f"    {'pole [1/s]':>24s} {'wn [rad/s]':>11s} {'zeta':>8s}\n")
    for p, wn, z in _pole_rows(cl):
        out.write(f"    {_fmt_c(p, pm=True):>24s} {wn:11.4g} {z:8.3f}\n")
    out.write(f"  {'stable' if doc['stable'] else 'UNSTABLE'}\n")
    return 0


def _fmt_c(p, pm=False):
    p = complex(p)
    if abs(p.imag) < 1e-12:
        return f"{p.real:.4g}"
    sign = "±" if pm else ("+" if p.imag > 0 else "−")
    return f"{p.real:.4g} {sign} {abs(p.imag):.4g}i"


def cmd_bode(args, out):
    import control

    directory = plot_dir(args.plot) if args.plot else None
    lp, g = _loop(args)
    lt = lp.loop_tf(g)
    m = lp.margins(g)
    if not np.any(np.asarray(lt.num[0][0])):
        raise AnalysisError(f"loop {lp.name} at {lp.gain_name} = {g:.4g} has L(s) = 0")
    poles = np.asarray(control.poles(lt))
    zs = np.asarray(control.zeros(lt))
    pts = np.abs(np.concatenate([poles, zs]))
    pts = pts[pts > 0]
    lo = 10 ** math.floor(math.log10(max(pts.min() / 10, 1e-5))) if pts.size else 1e-3
    hi = 10 ** math.ceil(math.log10(max(pts.max() * 10, 1.0))) if pts.size else 1e2
    w = np.logspace(math.log10(lo), math.log10(hi), 1500)
    mag, phase, w = control.frequency_response(lt, w)
    mag, phase = np.asarray(mag).ravel(), np.unwrap(np.asarray(phase).ravel())
    if directory is not None:
        plots.bode_plot(
            w,
            mag,
            phase,
            m,
            plots.file_name(directory, "bode", lp.name),
            title=f"Bode of {lp.name} broken at the actuator ({lp.gain_name} = {g:.4g})",
        )

    def fin(v):
        return float(v) if math.isfinite(v) else None

    doc = {
        "loop": lp.name,
        "law": lp.law,
        "model": lp.model,
        "gain_name": lp.gain_name,
        "gain": g,
        "gain_margin": fin(m["gain_margin"]),
        "gain_margin_db": fin(m["gain_margin_db"]),
        "phase_margin_deg": fin(m["phase_margin_deg"]),
        "phase_crossover_radps": fin(m["phase_crossover_radps"]),
        "gain_crossover_radps": fin(m["gain_crossover_radps"]),
    }
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    out.write(f"{lp.name}: {lp.law}; loop broken at the actuator, {lp.gain_name} = {g:.4g}\n")
    out.write(
        f"  gain margin  {_num(m['gain_margin'])} ({_num(m['gain_margin_db'])} dB) at "
        f"{_num(m['phase_crossover_radps'])} rad/s\n"
    )
    out.write(
        f"  phase margin {_num(m['phase_margin_deg'])} deg at "
        f"{_num(m['gain_crossover_radps'])} rad/s\n"
    )
    out.write("  (python-control margin: the smallest over all crossings; inf = no crossing)\n")
    return 0


def _num(v):
    return "inf" if not math.isfinite(v) else f"{v:.4g}"


COMMANDS = {"locus": cmd_locus, "bode": cmd_bode}
