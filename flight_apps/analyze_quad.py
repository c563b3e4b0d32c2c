"""Quadrotor hover analysis for ``flight-analyze``: the hover model behind ``linearize`` and
``modes --vehicle QUAD``, and the ``design`` command (pole placement or LQR,
:mod:`flight_control.quadrotor.design`).

Hover model (:func:`flight_sim.quadrotor_linear.linearize_hover`): 12 states x, y, z [m] (NED),
φ, θ, ψ [rad], u, v, w [m/s] (FRD), p, q, r [rad/s]; inputs the wrench Z_c [N], L_c, M_c, N_c
[N m].  ``--form`` picks the full model or one of the seed's four decoupled subsystems
(``longitudinal`` x, u, θ, q / M_c; ``lateral`` y, v, φ, p / L_c; ``vertical`` z, w / Z_c;
``spin`` ψ, r / N_c).

Pole placement (seed 001, quadrotor attitude): k1 = 2 ζ ω_n I, k2 = ω_n² I give the inner loop
λ² + (k1/I) λ + k2/I = 0; settling estimate 4.6/(ζ ω_n).
"""

from __future__ import annotations

import json
import math

import numpy as np

from flight_apps.analyze_commands import CliError, plot_dir
from flight_control.analysis import plots

METHODS = {"pole-placement": "pole_placement", "lqr": "lqr"}


def add_parsers(sub, common):
    """``design --vehicle QUAD --method pole-placement|lqr [--gains FILE]``."""
    d = sub.add_parser("design", help="quadrotor hover gains: pole placement or LQR")
    d.add_argument("--vehicle", required=True, help="quadrotor vehicle file stem or path")
    d.add_argument(
        "--method",
        choices=tuple(METHODS),
        help="design method (default: the gains file's)",
    )
    d.add_argument("--gains", help="gains file stem or path (default quad_<vehicle name>)")
    d.add_argument("--json", action="store_true", help="print a JSON document instead")
    d.add_argument("--plot", metavar="DIR", help="write the closed-loop pole map into DIR")
    d.set_defaults(density=None, mach=None, speed=None)
    del common


def _poles(ps):
    return [[float(p.real), float(p.imag)] for p in ps]


def cmd_design(args, out):
    """Gains of the four hover loops and the eigenvalues of A − BK on the hover models."""
    from flight_control.quadrotor.design import design
    from flight_control.quadrotor.gains_file import load_gains
    from flight_sim.vehicle import load_vehicle_file

    directory = plot_dir(args.plot) if args.plot else None
    vf = load_vehicle_file(args.vehicle)
    if vf.vehicle_type != "quadrotor":
        raise CliError(
            f"--vehicle {args.vehicle}: design works on quadrotors (fixed wing: flight-analyze "
            "locus / bode --loop ...)"
        )
    plant = vf.plant
    gf = load_gains(args.gains or f"quad_{plant.params.name}")
    method = METHODS[args.method] if args.method else gf.method
    spec = gf.pole_placement if method == "pole_placement" else gf.lqr
    rep = design(plant, method, spec)
    g = rep.gains
    doc = {
        "vehicle": plant.params.name,
        "gains_file": gf.file,
        "method": method,
        "gains": {"k_lon": g.k_lon, "k_lat": g.k_lat, "k_vert": g.k_vert, "k_spin": g.k_spin},
        "gain_states": {
            "k_lon": ["x_n_m", "u_mps", "theta_rad", "q_radps"],
            "k_lat": ["y_e_m", "v_mps", "phi_rad", "p_radps"],
            "k_vert": ["z_d_m", "w_mps"],
            "k_spin": ["psi_rad", "r_radps"],
        },
        "loops": [
            {
                "name": r.name,
                "designed_poles": _poles(r.designed_poles),
                "closed_loop_poles": _poles(r.closed_loop_poles),
            }
            for r in rep.loops
        ],
        "attitude_poles_roll": _poles(rep.attitude_poles_roll),
        "attitude_poles_pitch": _poles(rep.attitude_poles_pitch),
        "inner_settling_time_s": _fin(rep.inner_settling_time_s),
        "outer_settling_time_s": _fin(rep.outer_settling_time_s),
    }
    if directory is not None:
        poles = np.concatenate([r.closed_loop_poles for r in rep.loops])
        plots.pole_zero_plot(
            poles,
            [],
            plots.file_name(directory, "design", plant.params.name, method),
            title=f"{plant.params.name}: closed-loop hover poles ({method.replace('_', ' ')})",
        )
    if args.json:
        json.dump(doc, out, indent=2)
        out.write("\n")
        return 0
    out.write(f"{plant.params.name}: {method.replace('_', ' ')} ({gf.file})\n")
    for key, states in doc["gain_states"].items():
        vals = ", ".join(f"{s} {v:.5g}" for s, v in zip(states, doc["gains"][key], strict=True))
        out.write(f"  {key:7s} {vals}\n")
    out.write("  closed-loop poles of A - BK [1/s]:\n")
    for r in rep.loops:
        ps = ", ".join(_c(p) for p in r.closed_loop_poles)
        out.write(f"    {r.name:13s} {ps}\n")
    out.write(f"    {'roll (phi,p)':13s} {', '.join(_c(p) for p in rep.attitude_poles_roll)}\n")
    out.write(f"    {'pitch (th,q)':13s} {', '.join(_c(p) for p in rep.attitude_poles_pitch)}\n")
    if math.isfinite(rep.inner_settling_time_s):
        out.write(
            f"  settling estimates 4.6/(zeta wn): inner {rep.inner_settling_time_s:.3g} s, "
            f"outer {rep.outer_settling_time_s:.3g} s\n"
        )
    return 0


def _fin(v):
    return float(v) if math.isfinite(v) else None


def _c(p):
    p = complex(p)
    return f"{p.real:.4g}{p.imag:+.4g}i" if abs(p.imag) > 1e-9 else f"{p.real:.4g}"


COMMANDS = {"design": cmd_design}
