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
    flight-analyze stability  --vehicle ... [--aspect-ratio AR] [--tail FILE] [--json]
    flight-analyze locus      --loop NAME [--gain G] [--vehicle QUAD] [--json] [--plot DIR]
    flight-analyze bode       --loop NAME [--gain G] [--vehicle QUAD] [--json] [--plot DIR]
    flight-analyze response   (--vehicle ... | --model NAME) --mode NAME [--json] [--plot DIR]
    flight-analyze design     --vehicle QUAD [--method pole-placement|lqr] [--json] [--plot DIR]
    flight-analyze atmosphere [--altitudes A:B:STEP] [--json] [--plot DIR]
    flight-analyze bag ...    (dispatched to flight_control.analysis.bag_tools)

``modes`` and ``linearize`` also take a quadrotor (about hover); ``modes``/``tf`` take
``--decouple``, ``modes --eigenvectors``, ``tf --output a,b`` (one figure).  Reference:
docs/analyze.md.

A vehicle is named by its file stem (``config/vehicles/<stem>.yaml``) or a path; ``--model`` names
a reference linear model (``config/models/<stem>.yaml``, e.g. ``seed000_printed``).  Speeds in m/s,
altitudes in m, density in kg/m³; angles are printed in degrees for humans, JSON is SI/radians
except keys ending in ``_deg``.  The trim-condition options (:mod:`flight_apps.analyze_trim`,
docs/trim.md) apply to every vehicle command.  Trim and linearization of a vehicle use
:mod:`flight_sim.trim` and :mod:`flight_sim.linearize`; ``--method seed`` uses the seed-000
successive approximation (:mod:`flight_sim.seed000`, coefficient-model vehicles), ``--method
linear`` the seed-001 linear estimate (:mod:`flight_sim.trim_linear`).  The seed workflows added
beside these (``locus``, ``bode``, ``response``, ``design``, ``atmosphere``) are in
:mod:`flight_apps.analyze_extra`.

Exit status (docs/analyze.md): 0 success; 1 the analysis failed on valid input (trim did not
converge, no such mode, a loop that cannot be formed); 2 bad input or usage (unknown vehicle,
option out of range, unwritable ``--plot`` directory), with one line on stderr naming the argument.
A reader that closes the pipe early (``| head``) ends the command silently with status 0; an
unexpected exception (a defect) is one line with status 1, its traceback with
``FLIGHT_ANALYZE_TRACEBACK=1``.
"""

import argparse
import contextlib
import importlib
import os
import sys

from flight_apps import analyze_extra, analyze_trim
from flight_apps.analyze_commands import COMMANDS, AnalysisError, CliError
from flight_sim.config import ConfigError
from flight_sim.simulator_declarations import INITIAL

# the last four: a quadrotor's decoupled hover subsystems (flight_apps.analyze_quad)
FORMS = (
    "full",
    "etkin-lon",
    "etkin-lat",
    "seed000",
    "longitudinal",
    "lateral",
    "vertical",
    "spin",
)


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
        "--output",
        required=True,
        help="output or state name, or a comma list on one figure (e.g. q, gamma_z, alpha,q)",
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
    analyze_extra.add_stability_options(st)
    analyze_extra.add_modes_options(m)
    analyze_extra.add_tf_options(tf)
    analyze_extra.add_parsers(sub, common)
    # listed for --help only: main() hands `bag ...` to bag_tools before this parser runs
    sub.add_parser(
        "bag",
        help="bag tools: csv, plot, step, identify ... (flight-analyze bag --help)",
        add_help=False,
    )
    return p


def _bag(argv):
    # through importlib on dispatch: only `bag` loads bag_tools, and a test substitutes it in
    # sys.modules
    try:
        bag_tools = importlib.import_module("flight_control.analysis.bag_tools")
    except ImportError as exc:
        sys.stderr.write(f"flight-analyze bag: bag tools are not available ({exc})\n")
        return 2
    try:
        return bag_tools.main(argv)
    except BrokenPipeError:  # `flight-analyze bag csv ... | head`
        return _closed_stdout(sys.stdout)


def main(argv=None, out=None):
    """Entry point of the ``flight-analyze`` console script; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    out = out or sys.stdout
    if argv and argv[0] == "bag":
        return _bag(argv[1:])
    args = _parser().parse_args(argv)
    commands = {**COMMANDS, **analyze_extra.commands()}
    try:
        return commands[args.command](args, out)
    except BrokenPipeError:
        return _closed_stdout(out)
    except AnalysisError as exc:
        return _error(args.command, str(exc), 1)
    except (CliError, ConfigError, KeyError, ValueError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
        return _error(args.command, msg, 2)
    except OSError as exc:  # an output that cannot be written (--plot DIR on a read-only disk)
        what = f"cannot write {exc.filename}" if exc.filename else "cannot write the output"
        return _error(args.command, f"{what}: {exc.strerror or exc}", 2)
    except Exception as exc:  # a defect of ours: still one line, the traceback on request
        if os.environ.get("FLIGHT_ANALYZE_TRACEBACK"):
            raise
        return _error(
            args.command,
            f"internal error {type(exc).__name__}: {exc} (FLIGHT_ANALYZE_TRACEBACK=1 shows where)",
            1,
        )


def _error(command, msg, status):
    # one line: a message that spans lines (a python-control warning, a YAML excerpt) is joined
    text = " ".join(str(msg).split())
    # stderr closed too (BrokenPipeError): the status is all that is left to report
    with contextlib.suppress(BrokenPipeError):
        sys.stderr.write(f"flight-analyze {command}: error: {text}\n")
    return status


def _closed_stdout(out):
    # the reader went away (`| head`): what it wanted was delivered.  Point the file descriptor
    # at /dev/null so that the interpreter's final flush does not raise again (Python docs,
    # "Note on SIGPIPE")
    if out is sys.stdout or out is sys.__stdout__:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    return 0


if __name__ == "__main__":
    sys.exit(main())
