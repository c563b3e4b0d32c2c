"""Teardown after SIGINT/SIGTERM without the signal-thread race
(flight_ros.node_shutdown.stop_signal_handling).

rclpy runs a helper thread that triggers every registered SIGINT guard condition when a signal
arrives, walking the list without a lock; destroying a guard condition while it walks the list
crashed our nodes with SIGSEGV at SIGINT (about 1 stop in 7 in test_fuzz before the fix, native
stack in the commit message).  The fix joins that thread before anything is destroyed.  The race
itself is timing-dependent, so these tests check the mechanism deterministically: the thread is
gone after the call, later signals neither interrupt nor kill the teardown, and a node stopped by
SIGINT still exits 0.
"""

import subprocess
import textwrap

import pytest

from conftest import VENV_BIN

PROBE = textwrap.dedent("""
    import os, signal, sys, time
    import rclpy
    from rclpy.signals import SignalHandlerGuardCondition
    from flight_ros.node_shutdown import stop_signal_handling

    def threads():
        return len(os.listdir("/proc/self/task"))

    # Python's own SIGINT handler, which rclpy chains to: a shell that started the test run in the
    # background leaves SIGINT ignored in its children, and the negative control below then sees no
    # KeyboardInterrupt
    signal.signal(signal.SIGINT, signal.default_int_handler)
    rclpy.init()
    gc = SignalHandlerGuardCondition()
    before = threads()
    stop_signal_handling()
    after = threads()
    stop_signal_handling()            # a second call is harmless
    os.kill(os.getpid(), signal.SIGINT)
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(0.2)
    gc.destroy()                      # safe now: nothing can trigger it any more
    rclpy.try_shutdown()
    print(f"threads {before} -> {after}; survived SIGINT and SIGTERM", flush=True)
""")


def _run(code, ros_env):
    return subprocess.run(
        [str(VENV_BIN / "python"), "-c", code],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=60,
    )


def test_signal_thread_is_joined_and_later_signals_are_ignored(ros_env):
    res = _run(PROBE, ros_env)
    assert res.returncode == 0, res.stdout + res.stderr
    line = [ln for ln in res.stdout.splitlines() if ln.startswith("threads")]
    assert line, res.stdout + res.stderr
    before, after = (int(x) for x in line[0].split(";")[0].split()[1::2])
    # exactly rclpy's deferred signal thread ends (no DDS participant exists in this probe)
    assert after == before - 1, line[0]
    assert "Traceback" not in res.stderr, res.stderr


def test_without_the_fix_a_signal_during_teardown_interrupts_it(ros_env):
    """Negative control for the test above: with rclpy's handlers still installed, SIGINT during
    the teardown raises KeyboardInterrupt (Python's own handler, which rclpy chains to) in the
    middle of it."""
    code = PROBE.replace("stop_signal_handling()", "pass")
    res = _run(code, ros_env)
    assert res.returncode != 0 and "KeyboardInterrupt" in res.stderr, res.stdout + res.stderr


@pytest.mark.parametrize("exe", ["pitch_hold", "roll_autopilot"])
def test_controller_stops_cleanly_on_repeated_sigint(ros_env, exe):
    """SIGINT, then SIGINT again every 10 ms (an impatient Ctrl-C): exit status 0, no traceback."""
    import signal
    import time

    proc = subprocess.Popen(
        [str(VENV_BIN / exe)],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 60
        seen = []
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            seen.append(line)
            if "[INFO]" in line:  # the node logs its configuration once it is spinning
                break
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        time.sleep(0.002)
        # keep interrupting every 10 ms until it has exited: some signal then lands in every phase
        # of the teardown, the interpreter's finalization included (where Python resets its own
        # handlers)
        end = time.monotonic() + 20
        while proc.poll() is None and time.monotonic() < end:
            proc.send_signal(signal.SIGINT)
            time.sleep(0.01)
        out, _ = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    text = "".join(seen) + out
    assert proc.returncode == 0, text
    assert "Traceback" not in text, text
