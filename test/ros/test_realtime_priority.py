"""``realtime_priority``: SCHED_FIFO for every thread of a node process, refused values, refused by
the OS.

The policy is read back from the kernel (``sched_getscheduler`` of each thread in
``/proc/<pid>/task``), not from the node's own log.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from flight_ros.ros_convert import realtime_priority_allowed

BIN = Path(sys.executable).parent


def wait_for_line(proc, text, timeout_s=60.0):
    """Lines of ``proc``'s output until one contains ``text`` (AssertionError with the output on
    timeout)."""
    lines = []
    end = time.monotonic() + timeout_s
    os.set_blocking(proc.stdout.fileno(), False)
    while time.monotonic() < end:
        line = proc.stdout.readline()
        if line:
            lines.append(line)
            if text in line:
                return lines
        elif proc.poll() is not None:
            break
        else:
            time.sleep(0.05)
    raise AssertionError(f"no line with {text!r}; output:\n{''.join(lines)}")


def threads_policy(pid):
    return {tid: os.sched_getscheduler(int(tid)) for tid in os.listdir(f"/proc/{pid}/task")}


@pytest.mark.parametrize("exe", ["simulator", "pitch_hold"])
def test_every_thread_runs_under_sched_fifo(ros_env, exe):
    if not realtime_priority_allowed(5):
        pytest.skip("SCHED_FIFO is refused to this test process (needs root or CAP_SYS_NICE)")
    args = ["-p", "mode:=realtime"] if exe == "simulator" else []
    proc = subprocess.Popen(
        [str(BIN / exe), "--ros-args", *args, "-p", "realtime_priority:=5"],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        wait_for_line(proc, "SCHED_FIFO priority 5")
        policies = threads_policy(proc.pid)
        assert len(policies) > 1  # the DDS threads too, not only the Python thread
        assert set(policies.values()) == {os.SCHED_FIFO}, policies
        assert os.sched_getparam(proc.pid).sched_priority == 5
    finally:
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 0


def test_default_is_normal_scheduling(ros_env):
    proc = subprocess.Popen(
        [str(BIN / "yaw_damper")],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        wait_for_line(proc, "yaw_damper: ")  # the start-up line
        assert set(threads_policy(proc.pid).values()) == {os.SCHED_OTHER}
    finally:
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 0


def test_out_of_range_priority_is_refused_with_the_parameter_named(ros_env):
    p = subprocess.run(
        [str(BIN / "simulator"), "--ros-args", "-p", "realtime_priority:=100"],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 2
    assert "realtime_priority" in p.stderr
