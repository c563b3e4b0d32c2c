"""``make demo`` (console script ``flight-demo``): the 747 flies ``b747_bank_turn`` through
separate processes in lockstep and prints the table of tracking metrics.

What runs: the launcher :mod:`flight_apps.fly` with ``config/scenarios/b747_bank_turn.yaml`` — the
``simulator`` node (b747_cruise trimmed at 40,000 ft, M 0.8), the ``roll_autopilot``,
``yaw_damper`` and ``pitch_hold`` controller nodes, each in its own process, talking only through
topics — and the ``analysis`` node recording every topic into an MCAP bag under ``out/demo/``
(``--no-log`` turns the recording off).  The scenario's acceptance criteria (issue 5: 30° bank
settles within 10 s, overshoot < 10 %, |β| < 2°) decide the exit status: 0 when all pass, non-zero
otherwise (fly's codes).

The demo runs on a ROS domain of its own with localhost-only discovery (fly's default, ``fly
--domain auto``: a free domain locked against other runs, :mod:`flight_apps.fly.domain`), so it
does not meet other ROS graphs on the machine, nor another demo started beside it.
"""

import argparse
import sys

from flight_apps.fly import cli as fly_cli
from flight_apps.fly.run import default_log_dir

SCENARIO = "b747_bank_turn"


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="flight-demo", description=" ".join(__doc__.split("\n\n")[0].split())
    )
    parser.add_argument("--no-log", action="store_true", help="do not record an MCAP bag")
    parser.add_argument(
        "--duration", type=float, default=None, help="shorten the flight [s of sim time]"
    )
    args = parser.parse_args(argv)
    print(
        f"flight_stack demo: b747_cruise flies {SCENARIO} (30 deg bank turn, yaw damper) through "
        "separate "
        "processes in lockstep",
        flush=True,
    )
    fly_args = [SCENARIO]
    if not args.no_log:
        log_dir = default_log_dir() / "demo"
        fly_args += ["--log-dir", str(log_dir)]
    if args.duration is not None:
        fly_args += ["--duration", str(args.duration)]
    status = fly_cli.main(fly_args)
    print(f"flight_stack demo: {'PASS' if status == 0 else 'FAIL'} (exit {status})", flush=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
