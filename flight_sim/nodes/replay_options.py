"""The command line of ``replay`` (:mod:`flight_sim.nodes.replay_node`): parsing and validation.

Every option is checked before the bag is opened or ROS is started: a number must be finite and
in its range, and a bad option ends ``replay`` with one line naming it, ``replay: --NAME: ...``,
and exit status 2 (argparse's own errors, such as a value that is not a number, take the same
one-line form).  ``--start-offset nan`` used to end in a traceback ("cannot convert float NaN to
integer", issue 18, item 12).
"""

import argparse
import math
import sys

#: Exit status for bad arguments (the table in the replay module docstring).
EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """argparse whose errors are one line, ``replay: <what> (replay --help)``, exit 2 (argparse
    prints the usage block first)."""

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _number(ap, args, dest, *, lo=None, hi=None, lo_open=False, optional=False):
    """Refuse ``args.<dest>`` unless finite and within [lo, hi] (``lo_open``: > lo)."""
    value = getattr(args, dest)
    if value is None and optional:
        return
    flag = "--" + dest.replace("_", "-")
    if not math.isfinite(value):
        ap.error(f"{flag} must be a finite number, got {value}")
    if lo is not None and (value < lo or (lo_open and value == lo)):
        ap.error(f"{flag} must be {'>' if lo_open else '>='} {lo:g}, got {value:g}")
    if hi is not None and value > hi:
        ap.error(f"{flag} must be <= {hi:g}, got {value:g}")


def build_parser():
    ap = _Parser(prog="replay", description="Play a flight_stack/rosbag2 MCAP bag.")
    ap.add_argument("bag", help="bag directory or .mcap file")
    ap.add_argument(
        "--rate", type=float, default=1.0, help="playback rate factor (> 0), default 1"
    )
    ap.add_argument(
        "--start-offset",
        type=float,
        default=0.0,
        metavar="S",
        help="skip the first S seconds of the bag [s]",
    )
    ap.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="S",
        help="play only S seconds of bag time (after the start offset)",
    )
    ap.add_argument(
        "--loop", action="store_true", help="play again from the start at the end (until SIGINT)"
    )
    ap.add_argument(
        "--topics", nargs="+", default=None, metavar="T", help="play only these topics"
    )
    ap.add_argument(
        "--exclude", nargs="+", default=[], metavar="T", help="do not play these topics"
    )
    ap.add_argument(
        "--remap",
        nargs="+",
        default=[],
        metavar="/OLD=/NEW",
        help="publish OLD under the name NEW (ROS's own '--ros-args -r OLD:=NEW' works too)",
    )
    ap.add_argument("--no-clock", action="store_true", help="do not publish /clock")
    ap.add_argument(
        "--clock-lead-ms",
        type=float,
        default=0.0,
        metavar="MS",
        help="wall time between /clock and the messages around it (default 0; see doc)",
    )
    ap.add_argument(
        "--clock-group-ms",
        type=float,
        default=0.0,
        metavar="MS",
        help="messages this close in log time share one /clock value (default 0)",
    )
    ap.add_argument(
        "--wait-for-subscribers",
        type=float,
        nargs="?",
        const=10.0,
        default=None,
        metavar="TIMEOUT_S",
        help="wait (at most TIMEOUT_S, default 10) until every topic has a subscriber",
    )
    ap.add_argument(
        "--wait-for",
        nargs="+",
        default=None,
        metavar="T",
        help="with --wait-for-subscribers: wait only for subscribers of these topics",
    )
    ap.add_argument(
        "--compare-command",
        default=None,
        metavar="TOPIC",
        help="compare a live controller's commands on TOPIC with the recorded ones",
    )
    ap.add_argument(
        "--tolerance", type=float, default=1e-9, help="compare mode: largest allowed difference"
    )
    ap.add_argument(
        "--lockstep",
        default=None,
        metavar="TRIGGER_TOPIC",
        help="compare mode: after each message on TRIGGER_TOPIC (e.g. /odom) wait for the live "
        "command with its header stamp before going on",
    )
    ap.add_argument(
        "--lockstep-timeout",
        type=float,
        default=1.0,
        metavar="S",
        help="compare mode: longest wait for that command [s wall] (default 1)",
    )
    ap.add_argument(
        "--settle",
        type=float,
        default=1.0,
        metavar="S",
        help="compare mode: wait S seconds after the last message for the last commands",
    )
    ap.add_argument(
        "--report",
        default=None,
        metavar="FILE",
        help="compare mode: also write the JSON report here",
    )
    ap.add_argument(
        "--progress",
        choices=("auto", "never"),
        default="auto",
        help="a progress line on stderr (log time, wall time, messages sent): auto = in place "
        "on a terminal, a line every 10 s otherwise; never = none",
    )
    return ap


#: Longest accepted wait or duration option [s] (a day: beyond it a typo, not a plan).
MAX_SECONDS = 86_400.0


def parse_args(argv):
    """The options of ``replay``; exits 2 with one line on the first bad one."""
    ap = build_parser()
    args = ap.parse_args(argv)
    _number(ap, args, "rate", lo=0.0, lo_open=True, hi=1e6)
    _number(ap, args, "start_offset", lo=0.0, hi=1e9)
    _number(ap, args, "duration", lo=0.0, lo_open=True, hi=1e9, optional=True)
    _number(ap, args, "clock_lead_ms", lo=0.0, hi=100.0)
    _number(ap, args, "clock_group_ms", lo=0.0, hi=100.0)
    _number(ap, args, "wait_for_subscribers", lo=0.0, hi=MAX_SECONDS, optional=True)
    _number(ap, args, "tolerance", lo=0.0)
    _number(ap, args, "lockstep_timeout", lo=0.0, lo_open=True, hi=MAX_SECONDS)
    _number(ap, args, "settle", lo=0.0, hi=MAX_SECONDS)
    if args.lockstep and not args.compare_command:
        ap.error("--lockstep needs --compare-command")
    if args.wait_for and args.wait_for_subscribers is None:
        ap.error("--wait-for needs --wait-for-subscribers")
    remap = {}
    for item in args.remap:
        old, sep, new = item.partition("=")
        if not sep or not old.startswith("/") or not new.startswith("/"):
            ap.error(f"--remap expects /OLD=/NEW, got {item!r}")
        remap[old] = new
    args.remap = remap
    if args.progress == "auto":
        args.progress = "tty" if sys.stderr.isatty() else "lines"  # Progress's modes
    return args
