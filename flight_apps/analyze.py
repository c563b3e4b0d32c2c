"""``flight-analyze``: trim, linearization, modes, transfer functions and static stability from the
shell.

Usage::

    flight-analyze trim       --vehicle NAME_OR_PATH [--mach M --altitude H | --speed V]
                              [trim condition: --gamma-deg, --bank-deg, --turn-rate-degps,
                              --sideslip-deg, --load-factor, --throttle, --solve-for]
                              [--density RHO] [--method numerical|seed|linear] [--json]
    flight-analyze linearize  --vehicle ... [--form full|etkin-lon|etkin-lat|seed000] [--json]
    flight-analyze modes      (--vehicle ... [--form ...] | --model NAME) [--states a,b] [--json]
                              [--plot DIR]
    flight-analyze tf         (--vehicle ... | --model NAME) --output Y --input U [--states a,b]
                              [--json] [--plot DIR]
    flight-analyze stability  --vehicle ... [--json]
    flight-analyze bag ...    (dispatched to flight_control.analysis.bag_tools)

A vehicle is named by its file stem (``config/vehicles/<stem>.yaml``) or a path; ``--model`` names
a reference linear model (``config/models/<stem>.yaml``, e.g. ``seed000_printed``).  Speeds in m/s,
altitudes in m, density in kg/m³; angles are printed in degrees for humans, JSON is SI/radians
except keys ending in ``_deg``.  The trim-condition options (:mod:`flight_apps.analyze_trim`,
docs/trim.md) apply to every vehicle command.  Trim and linearization of a vehicle use
:mod:`flight_sim.trim` and :mod:`flight_sim.linearize`; ``--method seed`` uses the seed-000
successive approximation (:mod:`flight_sim.seed000`, coefficient-model vehicles), ``--method
linear`` the seed-001 linear estimate (:mod:`flight_sim.trim_linear`).  Exit status 0 on
success, 2 on any error (with a one-line reason on stderr).
"""

import argparse
import importlib
import sys

from flight_apps import analyze_trim
from flight_apps.analyze_commands import COMMANDS, CliError
from flight_sim.config import ConfigError
from flight_sim.simulator_declarations import INITIAL

FORMS = ("full", "etkin-lon", "etkin-lat", "seed000")


def _parser():
    p = argparse.ArgumentParser(
        prog="flight-analyze", description="Linear analysis of flight_stack vehicles."
    )
    sub = p.add_subparsers(dest="command", required=True)

    def common(sp, model=False, form=False):
        src = sp.add_mutually_exclusive_group(required=True)
        src.add_argument("--vehicle", help="vehicle file stem or path")
        if model:
            src.add_argument("--model", help="reference linear model stem or path (config/models)")
        cond = sp.add_mutually_exclusive_group()
        INITIAL["mach"].add_argument(cond, "--mach", help="Mach number (with --altitude)")
        INITIAL["airspeed_mps"].add_argument(cond, "--speed", help="airspeed")
        INITIAL["airspeed_mps"].add_argument(cond, "--airspeed", dest="speed", help="airspeed")
        INITIAL["altitude_m"].add_argument(
            sp, "--altitude", help="altitude (default: the vehicle's nominal)"
        )
        sp.add_argument(
            "--density",
            type=float,
            help="density override [kg/m^3] (default: the file's, else US76)",
        )
        sp.add_argument(
            "--json", action="store_true", help="print a JSON document instead of tables"
        )
        analyze_trim.add_trim_options(sp)
        if form:
            sp.add_argument(
                "--form", choices=FORMS, default="full", help="which linear model (default full)"
            )
            sp.add_argument(
                "--states", help="comma-separated states of a reduced model (e.g. alpha,q)"
            )

    t = sub.add_parser("trim", help="trim the vehicle")
    common(t)
    t.add_argument("--method", choices=("numerical", "seed", "linear"), default="numerical")
    lin = sub.add_parser("linearize", help="linear model at trim")
    common(lin, form=True)
    m = sub.add_parser("modes", help="modes, approximations, controllability")
    common(m, model=True, form=True)
    m.add_argument("--plot", metavar="DIR", help="write pole map and phasor PNGs into DIR")
    tf = sub.add_parser("tf", help="transfer function, seed form, static gain, step info")
    common(tf, model=True, form=True)
    tf.add_argument(
        "--output", required=True, help="output or state name (e.g. q, alpha, gamma_z)"
    )
    tf.add_argument("--input", default="elevator", help="input name (default elevator)")
    tf.add_argument(
        "--t-final",
        type=float,
        help="step-response length [s] (default: 10 slowest time constants)",
    )
    tf.add_argument(
        "--plot", metavar="DIR", help="write step-response and pole-zero PNGs into DIR"
    )
    st = sub.add_parser("stability", help="static stability")
    common(st)
    return p


def _bag(argv):
    # through importlib on dispatch: only `bag` loads bag_tools, and a test substitutes it in
    # sys.modules
    try:
        bag_tools = importlib.import_module("flight_control.analysis.bag_tools")
    except ImportError as exc:
        sys.stderr.write(f"flight-analyze bag: bag tools are not available ({exc})\n")
        return 2
    return bag_tools.main(argv)


def main(argv=None, out=None):
    """Entry point of the ``flight-analyze`` console script; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    out = out or sys.stdout
    if argv and argv[0] == "bag":
        return _bag(argv[1:])
    args = _parser().parse_args(argv)

    try:
        return COMMANDS[args.command](args, out)
    except (CliError, ConfigError, KeyError, ValueError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
        sys.stderr.write(f"flight-analyze {args.command}: error: {msg}\n")
        return 2


if __name__ == "__main__":
    sys.exit(main())
