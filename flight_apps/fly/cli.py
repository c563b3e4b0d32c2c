"""``fly`` command line: parse and check the arguments, load the scenario, run it under a signal
handler."""

import argparse
import dataclasses
import math
import os
import signal
import sys
from pathlib import Path

from flight_apps.fly.domain import parse_domain_option
from flight_apps.fly.run import Interrupted, default_log_dir, run
from flight_apps.fly.status import EXIT_NODE, EXIT_USAGE
from flight_sim import scenario as sc
from flight_sim.config import ConfigError


def check_writable_dir(path, what):
    """ValueError (one line naming ``what``) unless ``path`` is, or can be created as, a directory
    this process may write into: checked before the run, not found out after it."""
    p = Path(path)
    probe = p
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if not probe.is_dir():
        raise ValueError(f"{what} {path}: {probe} is not a directory")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ValueError(f"{what} {path}: {probe} is not writable")


def check_writable_file(path, what):
    """ValueError unless ``path`` can be written as a file (its directory exists and is writable;
    the file, if there, is a writable regular file)."""
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{what} {path}: is a directory")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"{what} {path}: directory {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise ValueError(f"{what} {path}: not writable")


def main(argv=None):
    """Console script ``fly``."""
    parser = argparse.ArgumentParser(
        prog="fly",
        description="Fly a scenario: start its nodes, drive its setpoints, "
        "check its acceptance criteria (exit 0 pass, 1 criteria failed, 2 bad input, "
        "3 node/run error, 4 flight passed but recording failed, 130 interrupted; "
        "docs/scenarios.md).",
    )
    parser.add_argument("scenario", help="scenario file (path) or name under config/scenarios/")
    sc.SCENARIO["duration_s"].add_argument(
        parser, "--duration", help="override the scenario duration (sim time)"
    )
    parser.add_argument(
        "--log-dir",
        default=None,
        help="log the run (MCAP bag via the analysis node, node logs) under this directory",
    )
    parser.add_argument(
        "--no-log", action="store_true", help="no bag even if the scenario has logging: true"
    )
    parser.add_argument(
        "--record", default=None, help="write the recorded samples to this .npz file"
    )
    parser.add_argument(
        "--stop-timeout",
        type=float,
        default=5.0,
        help="wall seconds per stop signal (default 5; the recorder, closing its bag, gets this "
        "again and again while it keeps working)",
    )
    parser.add_argument(
        "--domain",
        default="auto",
        help="ROS domain of the run: auto (default: a free domain of its own, locked against "
        "other fly runs), inherit (the caller's ROS_DOMAIN_ID and discovery settings) or an id "
        "0..232",
    )
    parser.add_argument(
        "--no-plots",
        action="store_true",
        help="no PNG time histories and report.md in the run directory (written when it is kept)",
    )
    parser.add_argument(
        "--stall-timeout",
        type=float,
        default=30.0,
        help="wall seconds without sim progress before the run is declared stalled (default 30)",
    )
    args = parser.parse_args(argv)
    try:
        domain = parse_domain_option(args.domain)
        if args.record is not None:
            check_writable_file(args.record, "--record")
        if args.log_dir is not None:
            check_writable_dir(args.log_dir, "--log-dir")
        scen = sc.load_scenario(args.scenario)
        if args.duration is not None:
            duration_s = sc.SCENARIO["duration_s"].option_value(args.duration, "--duration")
            scen = scen.with_duration(duration_s)
        if args.no_log:
            if args.log_dir is not None:
                raise ValueError("--no-log and --log-dir exclude each other")
            scen = dataclasses.replace(scen, logging=False)
        for name, v in (
            ("--stop-timeout", args.stop_timeout),
            ("--stall-timeout", args.stall_timeout),
        ):
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be > 0, got {v!r}")
        if scen.logging and args.log_dir is None:
            check_writable_dir(default_log_dir(), "the default log directory")
    except (ConfigError, ValueError) as exc:
        print(f"fly: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except (MemoryError, RecursionError) as exc:
        # a YAML alias bomb or a deeply nested file, before the loader refused it: bad input too
        print(
            f"fly: {args.scenario}: too large or too deeply nested to load ({type(exc).__name__})",
            file=sys.stderr,
        )
        return EXIT_USAGE
    handler = Interrupted()
    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        status, _rec, _metrics = run(
            scen,
            log_dir=args.log_dir,
            record_path=args.record,
            stop_timeout_s=args.stop_timeout,
            stall_timeout_s=args.stall_timeout,
            interrupted=handler,
            domain=domain,
            plots=not args.no_plots,
        )
    except OSError as exc:
        print(f"fly: {exc}", file=sys.stderr)
        status = EXIT_NODE
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    return status


if __name__ == "__main__":
    sys.exit(main())
