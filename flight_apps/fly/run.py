"""One run of ``fly``: run directory, children started before ROS, the participant spun to the end,
the children stopped, the acceptance criteria evaluated and the verdict printed
(:mod:`flight_apps.fly`)."""

import os
import shutil
import sys
import tempfile
from datetime import datetime
from pathlib import Path

import numpy as np

from flight_apps.fly.processes import build_processes, clean_exit, stop_processes, wait_until_idle
from flight_apps.fly.status import EXIT_CRITERIA, EXIT_NODE, EXIT_OK, EXIT_USAGE, VERDICTS
from flight_sim import scenario as sc
from flight_sim.config import REPO_ROOT, config_dir

#: Longest wait for the recorder to drain its queues after the end of the run [s].
RECORDER_DRAIN_TIMEOUT_S = 60.0


#: Fast DDS profile of fly's own participant (short writer heartbeat; the file says why).
FLY_DDS_PROFILE = "dds/fly_participant.xml"


def use_fly_dds_profile() -> None:
    """Select :data:`FLY_DDS_PROFILE` for this process (not the children, already started) unless
    the user set their own ``FASTRTPS_DEFAULT_PROFILES_FILE``; call before rclpy is loaded."""
    profile = config_dir() / FLY_DDS_PROFILE
    if "FASTRTPS_DEFAULT_PROFILES_FILE" not in os.environ and profile.is_file():
        os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(profile)


def default_log_dir():
    """Where a scenario with ``logging: true`` logs without ``--log-dir``: ``<repo>/out`` in a
    source tree (gitignored; not the repository's ``bags/``), else ``./out``."""
    if (REPO_ROOT / ".git").exists() and os.access(REPO_ROOT, os.W_OK):
        return REPO_ROOT / "out"
    return Path.cwd() / "out"


class Interrupted:
    """Signal handler that only records the signal; the run loop polls ``signum`` and stops the
    children."""

    def __init__(self):
        self.signum = None

    def __call__(self, signum, frame):
        self.signum = signum


def run(
    scenario,
    *,
    log_dir=None,
    record_path=None,
    bin_dir=None,
    stop_timeout_s=5.0,
    stall_timeout_s=30.0,
    startup_timeout_s=60.0,
    out=sys.stdout,
    err=sys.stderr,
    interrupted=None,
):
    """Fly ``scenario``; returns ``(exit status, Recording or None, metrics list)``.

    The steps are in the docstring of :mod:`flight_apps.fly`.
    """
    bin_dir = Path(bin_dir or Path(sys.executable).parent)
    interrupted = interrupted or Interrupted()
    if log_dir is None and scenario.logging:
        log_dir = default_log_dir()
    keep_dir = log_dir is not None
    if log_dir is not None:
        stamp = datetime.now().strftime("%Y%m%d_%H%M%S")
        run_dir = Path(log_dir) / f"{scenario.name}_{stamp}_{os.getpid()}"
        run_dir.mkdir(parents=True, exist_ok=False)
        bag_path = run_dir / "bag"
    else:
        run_dir = Path(tempfile.mkdtemp(prefix=f"fly_{scenario.name}_"))
        bag_path = None
    procs = build_processes(scenario, run_dir, bin_dir, bag_path=bag_path)
    missing = [
        p.argv[0] for p in procs if not (Path(p.argv[0]).exists() or shutil.which(p.argv[0]))
    ]
    if missing:
        print(f"fly: executable not found: {', '.join(missing)}", file=err)
        shutil.rmtree(run_dir, ignore_errors=True) if not keep_dir else None
        return EXIT_USAGE, None, []
    env = dict(os.environ)
    env.setdefault("PYTHONUNBUFFERED", "1")
    status = EXIT_OK
    rec = None
    metrics = []
    try:
        for p in procs:
            p.start(env)
        # rclpy, its DDS libraries and the message packages are loaded only now: the children above
        # were forked from a process without them, and a run refused before this point (bad
        # scenario, missing executable) never pays their start-up
        use_fly_dds_profile()
        from flight_apps.fly.participant import LockstepParticipant

        runner = LockstepParticipant(
            scenario,
            procs,
            out,
            err,
            interrupted,
            stall_timeout_s,
            startup_timeout_s,
            expect_recorder=bag_path is not None,
        )
        status = runner.spin()
        rec = runner.recording()
        if bag_path is not None and status == EXIT_OK:
            recorder = next(p for p in procs if p.name == "analysis")
            if not wait_until_idle(
                recorder, RECORDER_DRAIN_TIMEOUT_S, stop=lambda: interrupted.signum is not None
            ):
                print(
                    f"fly: the recorder was still busy after {RECORDER_DRAIN_TIMEOUT_S:g} s; the "
                    "bag may miss the "
                    "end of the run",
                    file=err,
                )
    finally:
        stop_processes(procs, stop_timeout_s, out=err)
    for p in procs:
        if p.died_early:
            continue
        if not clean_exit(p):
            print(
                f"fly: {p.name} did not stop cleanly (exit {p.exit_code}, needed "
                f"{p.signal_needed}); log "
                f"{p.log_path}:\n{p.tail()}",
                file=err,
            )
            if status == EXIT_OK:
                status = EXIT_NODE
    if rec is not None and rec.t_s.size:
        metrics = sc.evaluate(scenario, rec, runner.offsets_by_name())
        print(
            sc.format_table(
                metrics,
                f"tracking metrics: {scenario.name} ({scenario.vehicle}, {scenario.mode}, "
                f"{rec.end_s:.2f} s sim time, {rec.t_s.size} samples)",
            ),
            file=out,
        )
        if status == EXIT_OK and not sc.all_passed(metrics):
            status = EXIT_CRITERIA
        if record_path is not None:
            np.savez(
                record_path,
                t_s=rec.t_s,
                data=rec.data,
                x=rec.x,
                signal_names=np.array(sc.SIGNAL_NAMES),
            )
    if bag_path is not None:
        print(f"fly: bag {bag_path}", file=out)
    verdict = VERDICTS.get(status, f"status {status}")
    print(f"fly: {scenario.name}: {verdict}", file=out)
    if keep_dir:
        print(f"fly: node logs in {run_dir}", file=out)
    elif status == EXIT_OK:
        shutil.rmtree(run_dir, ignore_errors=True)
    else:
        print(f"fly: node logs kept in {run_dir}", file=err)
    return status, rec, metrics
