"""Wall time of ``fly b747_bank_turn`` (41 s of sim time, 4,101 lockstep frames, simulator and
three controller processes; no bag), the figure of issue 17 (goal: at most 8 s on a quiet 2-core
machine; 16.2 s before the start-up work).

* ours: ``fly`` as shipped (nodes forked from the launcher with their modules imported once,
  :mod:`flight_apps.fly.forked`);
* peer: the same run with ``FLY_SPAWN=exec`` (every node exec'd, each importing numpy, numba,
  scipy and rclpy itself: the start-up ``fly`` had), alternated with ours in the same load.

Each run's phases come from fly's own ``fly: wall … start-up … flight … stop …`` line.  Prints
``BENCH fly_b747_bank_turn_wall ours=<median s> peer=<median s> ratio=<ours/peer> unit=s``, the
same for ``fly_b747_bank_turn_startup``, ``_flight`` and ``_stop``, and ``# goal`` with the
machine's load average (the figure depends on it: measure on a quiet machine).  Options:
``--runs`` (pairs, default 3), ``--scenario``, ``--baseline FLY`` (another fly executable as the
peer, e.g. an older checkout's, for the wall figure; with ``ROS_DOMAIN_ID`` set by the caller,
since an older fly has no domain of its own).
"""

import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

BIN = Path(sys.executable).parent
_SUMMARY = re.compile(
    r"fly: wall (?P<wall>[\d.]+) s: start-up (?P<startup>[\d.]+) s, flight (?P<flight>[\d.]+) s"
    r".*stop (?P<stop>[\d.]+) s"
)
GOAL_S = 8.0


def one_run(scenario, spawn, fly=None):
    """(process wall time [s], {phase: s}) of one ``fly`` run; raises on failure.  ``fly``: another
    fly executable (``--baseline``), whose phases are not known (NaN)."""
    env = dict(os.environ, FLY_SPAWN=spawn)
    t0 = time.monotonic()
    r = subprocess.run(
        [fly, scenario] if fly else [str(BIN / "fly"), scenario, "--no-plots"],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    wall = time.monotonic() - t0
    if r.returncode != 0:
        raise RuntimeError(f"fly {scenario} ({spawn}) exit {r.returncode}:\n{r.stdout}{r.stderr}")
    m = _SUMMARY.search(r.stdout)
    if fly:
        return wall, dict.fromkeys(("wall", "startup", "flight", "stop"), math.nan)
    if m is None:
        raise RuntimeError(f"no wall-time summary in fly's output:\n{r.stdout}")
    return wall, {k: float(v) for k, v in m.groupdict().items()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3, help="pairs of runs (default 3)")
    parser.add_argument("--scenario", default="b747_bank_turn")
    parser.add_argument(
        "--baseline",
        default=None,
        help="another fly executable as the peer (e.g. an older checkout's .venv/bin/fly), run in "
        "the caller's environment; prints only the wall figure then",
    )
    args = parser.parse_args(argv)
    load0 = os.getloadavg()[0]
    ours, peer = [], []
    for _ in range(args.runs):
        ours.append(one_run(args.scenario, "fork"))
        peer.append(one_run(args.scenario, "exec", args.baseline))
    name = f"fly_{args.scenario}"

    def med(runs, key):
        return statistics.median(w if key == "process" else p[key] for w, p in runs)

    keys = (("process", "wall"), ("startup", "startup"), ("flight", "flight"))
    for key, suffix in keys[:1] if args.baseline else keys:
        o, p = med(ours, key), med(peer, key)
        print(
            f"BENCH {name}_{suffix} ours={o:.2f} peer={p:.2f} ratio={o / p:.2f} unit=s",
            flush=True,
        )
    o, p = med(ours, "stop"), med(peer, "stop")
    if not args.baseline:
        print(f"BENCH {name}_stop ours={o:.2f} peer={p:.2f} unit=s")
    print(
        f"# goal wall <= {GOAL_S:g} s on a quiet 2-core machine; load average "
        f"{load0:.2f} -> {os.getloadavg()[0]:.2f} during these {2 * args.runs} runs; "
        f"ours {', '.join(f'{w:.1f}' for w, _ in ours)} s, peer "
        f"{', '.join(f'{w:.1f}' for w, _ in peer)} s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
