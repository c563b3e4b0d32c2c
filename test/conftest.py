"""Shared test fixtures.

Multi-process tests start nodes as subprocesses from the venv.  Each test gets its own
``ROS_DOMAIN_ID`` from a block of domain ids that this test run holds with a file lock (so two test
runs on one machine never see each other) and ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``.
"""
import fcntl
import itertools
import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent
_domains = itertools.count()
DOMAIN_BLOCK = 20
_LOCK_DIR = Path(tempfile.gettempdir()) / "flight_stack_ros_domains"
_block_lock = None


def _claim_domain_block():
    """Claim one of the blocks 1-20, 21-40, ..., 81-100 for this test run with an exclusive file lock.

    The lock lives as long as the pytest process, so concurrent runs on one machine never share a
    domain.  When every block is taken, fall back to a block chosen from the process id.
    """
    global _block_lock
    _LOCK_DIR.mkdir(exist_ok=True)
    for block in range(100 // DOMAIN_BLOCK):
        handle = open(_LOCK_DIR / f"block_{block}.lock", "w")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _block_lock = handle
        return block
    return os.getpid() % (100 // DOMAIN_BLOCK)


_BLOCK = _claim_domain_block()


def next_domain_id():
    """A ROS domain id in this run's block (1..100), a new one per request, cycling within the block."""
    return 1 + _BLOCK * DOMAIN_BLOCK + next(_domains) % DOMAIN_BLOCK


def kill_hung(proc, grace_s=5.0):
    """End a subprocess that did not exit in time: SIGABRT first, so that Python's faulthandler
    (``PYTHONFAULTHANDLER=1`` in :func:`ros_env`) writes where every thread of it hangs into its output,
    then SIGKILL if it is still there after ``grace_s``."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGABRT)
        try:
            proc.wait(timeout=grace_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.fixture
def ros_env():
    """Environment for subprocess nodes: unique domain, localhost discovery, this venv first on PATH."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(next_domain_id())
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["PATH"] = f"{VENV_BIN}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONUNBUFFERED"] = "1"
    # a node that crashes or is aborted by kill_hung() prints every thread's Python stack in its output
    env["PYTHONFAULTHANDLER"] = "1"
    env.pop("ROS_LOCALHOST_ONLY", None)
    return env
