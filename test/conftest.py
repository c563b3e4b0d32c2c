"""Shared test fixtures, and the kinds of test.

Kinds, one folder each (the marker of the same name is applied here from the folder, so that
``pytest -m unit`` or ``make test-unit`` select a kind):

* ``test/unit/``: in one process, without ROS middleware: no node, no DDS traffic (rclpy's
  serializer and message classes may be used in-process; a console script may be run once to check
  its exit status);
* ``test/ros/``: multi-process tests that start nodes or ``fly`` as subprocesses and talk over DDS;
* ``test/slow/``: long runs (fuzz campaigns, network-namespace links); still part of ``make test``.

Multi-process tests start nodes as subprocesses from the venv. Each test gets its own
``ROS_DOMAIN_ID`` from a block of domain ids that this test process holds with a file lock (so two
test runs on one machine, or two pytest-xdist workers of one run, never see each other) and
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``.

No process outlives its test: every environment made here carries :data:`OWNER_ENV` = this
pytest process's id, and after each test (:func:`_no_process_left_behind`) and at the end of the
session every process still running that carries it, or descends from this process, is ended
(SIGTERM to its process group, then SIGKILL): a test that fails half-way through its own teardown
(issue 17: a lockstep test left its ``roll_autopilot`` running, reparented to init, 15 minutes
later) cannot leave a node behind to disturb the next test.

Tests marked ``exclusive`` measure wall-clock timing: ``make test`` runs them after the others, in
one process, collecting only the files that mark them (:data:`EXCLUSIVE_MARK_TEXT`); under a direct
``pytest -n`` they run with no other test of the run beside them (see
:func:`pytest_runtest_protocol`).
"""

import contextlib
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
    """Claim one of the blocks 1-20, 21-40, ..., 81-100 for this process with a file lock.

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


_BLOCK = None


def next_domain_id():
    """A ROS domain id in this process's block (1..100), a new one per request, cycling within the
    block.

    The block is claimed at the first request, so that the pytest-xdist controller process, which
    runs no test, holds none."""
    global _BLOCK
    if _BLOCK is None:
        _BLOCK = _claim_domain_block()
    return 1 + _BLOCK * DOMAIN_BLOCK + next(_domains) % DOMAIN_BLOCK


#: Environment variable that marks a process as started by this test process (value: its pid).
OWNER_ENV = "FLIGHT_STACK_TEST_OWNER"
#: Seconds a leftover process gets after SIGTERM before SIGKILL.
LEFTOVER_GRACE_S = 3.0
# Inherited by every child, however the test starts it (its own environment dict copies this one);
# each pytest process (an xdist worker too) marks its own children.
os.environ[OWNER_ENV] = str(os.getpid())


def _proc_table():
    """{pid: (ppid, pgid)} of every process readable in /proc."""
    table = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as fh:
                stat = fh.read()
        except OSError:
            continue
        # the command name may hold spaces and parentheses: the fields follow the last ')'
        fields = stat[stat.rfind(b")") + 2 :].split()
        if fields[0] != b"Z":  # a zombie is already dead (its parent reaps it)
            table[int(entry)] = (int(fields[1]), int(fields[2]))
    return table


def _owned(pid):
    try:
        with open(f"/proc/{pid}/environ", "rb") as fh:
            return f"{OWNER_ENV}={os.getpid()}".encode() in fh.read().split(b"\0")
    except OSError:
        return False


def processes_of_this_run():
    """Process ids of the live descendants of this process and of every process carrying this
    process's :data:`OWNER_ENV` (reparented ones included), sorted."""
    table = _proc_table()
    me = os.getpid()
    children = {}
    for pid, (ppid, _) in table.items():
        children.setdefault(ppid, []).append(pid)
    found, todo = set(), list(children.get(me, ()))
    while todo:
        pid = todo.pop()
        if pid not in found:
            found.add(pid)
            todo.extend(children.get(pid, ()))
    found |= {pid for pid in table if pid != me and _owned(pid)}
    return sorted(found)


def end_processes(pids, grace_s=LEFTOVER_GRACE_S):
    """SIGTERM to each process (to its whole group when it leads one, as a node started with
    ``start_new_session`` does), SIGKILL to whatever is left after ``grace_s``; returns the
    ``(pid, command line)`` of those that were running."""
    import time

    ended = []
    for pid in pids:
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                cmd = fh.read().replace(b"\0", b" ").decode(errors="replace").strip()
        except OSError:
            continue
        ended.append((pid, cmd))
        _signal(pid, signal.SIGTERM)
    end = time.monotonic() + grace_s
    while time.monotonic() < end and any(_alive(pid) for pid, _ in ended):
        time.sleep(0.05)
    for pid, _ in ended:
        if _alive(pid):
            _signal(pid, signal.SIGKILL)
    return ended


def _signal(pid, sig):
    try:
        if os.getpgid(pid) == pid and pid != os.getpgid(0):
            os.killpg(pid, sig)
        else:
            os.kill(pid, sig)
    except (ProcessLookupError, PermissionError):
        return  # already gone, or not ours to signal


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read()
    except OSError:
        return False
    if stat[stat.rfind(b")") + 2 :].split()[0] == b"Z":
        with contextlib.suppress(ChildProcessError):  # not our child: init reaps it
            os.waitpid(pid, os.WNOHANG)  # our own child: reap it
        return False
    return True


@pytest.fixture(autouse=True)
def _no_process_left_behind(request):
    """After every test: end any process it started that is still running (module docstring),
    and say so in a warning naming them."""
    before = set(processes_of_this_run())
    yield
    left = [pid for pid in processes_of_this_run() if pid not in before]
    if left:
        ended = end_processes(left)
        if ended:
            request.node.warn(
                pytest.PytestWarning(
                    "processes still running after the test were ended: "
                    + "; ".join(f"{pid} {cmd[:160]}" for pid, cmd in ended)
                )
            )


def pytest_sessionfinish(session, exitstatus):
    """The end of the session (also after Ctrl-C): nothing of this run keeps running.  Not in the
    pytest-xdist controller, whose descendants are the workers (each cleans up its own)."""
    controller = not hasattr(session.config, "workerinput") and (
        session.config.pluginmanager.has_plugin("dsession")
    )
    if not controller:
        end_processes(processes_of_this_run())


def die_with_parent():
    """``preexec_fn`` for a test's node process: it gets SIGTERM when the test process dies, even
    by SIGKILL (prctl PR_SET_PDEATHSIG), when no teardown of ours can run."""
    import ctypes

    ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM, 0, 0, 0)  # PR_SET_PDEATHSIG = 1


def kill_hung(proc, grace_s=5.0):
    """End a subprocess that did not exit in time: SIGABRT first, so that Python's faulthandler
    (``PYTHONFAULTHANDLER=1`` in :func:`ros_env`) writes where every thread of it hangs into its
    output, then SIGKILL if it is still there after ``grace_s``."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGABRT)
        try:
            proc.wait(timeout=grace_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.fixture
def ros_env():
    """Environment for subprocess nodes: unique domain, localhost discovery, this venv on PATH."""
    env = dict(os.environ)
    env[OWNER_ENV] = str(os.getpid())  # found and ended after the test (module docstring)
    env["ROS_DOMAIN_ID"] = str(next_domain_id())
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["PATH"] = f"{VENV_BIN}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONUNBUFFERED"] = "1"
    # a node that crashes or is aborted by kill_hung() prints every thread's Python stack
    env["PYTHONFAULTHANDLER"] = "1"
    env.pop("ROS_LOCALHOST_ONLY", None)
    return env


# ------------------------------------------------------------------------------- kinds and order
TEST_DIR = Path(__file__).resolve().parent
KINDS = ("unit", "ros", "slow")
#: Run order of the kinds. In one process: unit first, for fast failures (the in-process unit tests
#: also fill numba's on-disk cache that the node processes of the later kinds then load instead of
#: compiling). Under pytest-xdist: the tests marked ``exclusive`` first, in a row (``--dist
#: worksteal`` hands each worker a contiguous part of the list, so one worker runs them as one
#: block and the other waits once, not once per test), then the long kinds, so that the short unit
#: tests fill both workers at the end (longest first: no worker is left with one long test while
#: the other idles).
_UNDER_XDIST = "PYTEST_XDIST_WORKER" in os.environ
_KIND_RANK = {kind: rank for rank, kind in enumerate(reversed(KINDS) if _UNDER_XDIST else KINDS)}


def _kind_of(path):
    rel = Path(path).resolve().relative_to(TEST_DIR)
    return rel.parts[0] if len(rel.parts) > 1 and rel.parts[0] in KINDS else None


def _run_order(item):
    kind_rank = _KIND_RANK.get(_kind_of(item.path), -1)
    return (not _is_exclusive(item), kind_rank) if _UNDER_XDIST else (kind_rank,)


def pytest_collection_modifyitems(config, items):
    """Mark every test with its folder's kind and put the items in run order (stable otherwise)."""
    unplaced = set()
    for item in items:
        kind = _kind_of(item.path)
        if kind is not None:
            item.add_marker(kind)
        elif item.path not in unplaced:
            unplaced.add(item.path)
            item.warn(
                pytest.PytestWarning(
                    f"{item.path.name} is in no kind folder: move it to test/unit, "
                    "test/ros or test/slow (see test/conftest.py)"
                )
            )
    _check_exclusive_files(items)
    items.sort(key=_run_order)


#: What a test file holds when it marks tests ``exclusive``: ``make test`` runs its exclusive pass
#: over the files that hold it (the Makefile's EXCLUSIVE_FILES, a grep), not over all of test/.
EXCLUSIVE_MARK_TEXT = "mark.exclusive"


def _check_exclusive_files(items):
    """Refuse an exclusive test whose file does not say ``mark.exclusive`` (a marker applied from
    elsewhere): ``make test`` would run it in neither pass."""
    seen = {}
    for item in items:
        if not _is_exclusive(item):
            continue
        if item.path not in seen:
            seen[item.path] = EXCLUSIVE_MARK_TEXT in item.path.read_text()
        if not seen[item.path]:
            raise pytest.UsageError(
                f"{item.nodeid} is marked exclusive but {item.path.name} does not say "
                f"{EXCLUSIVE_MARK_TEXT!r}: mark it in the file (the Makefile's EXCLUSIVE_FILES)"
            )


# --------------------------------------------------------------------- exclusive tests under xdist
_RUN_LOCK_DIR = Path(tempfile.gettempdir()) / "flight_stack_test_runs"
_held_exclusive = None  # this worker's handle on the run lock while it holds it exclusively


def _is_exclusive(item):
    return item is not None and item.get_closest_marker("exclusive") is not None


def _locked(path, mode):
    handle = open(path, "a")
    fcntl.flock(handle, mode)
    return handle


@pytest.hookimpl(wrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """Between the pytest-xdist workers of one run: a test marked ``exclusive`` runs alone (setup,
    call and teardown), every other test shares.

    A readers-writer lock on two files of this run (``PYTEST_XDIST_TESTRUNUID``): every test passes
    the turnstile ``gate`` (exclusively, briefly) and then holds ``run`` shared; an exclusive test
    holds the gate while it waits for ``run`` exclusively, so no new shared test starts meanwhile
    and it cannot starve, and keeps ``run`` through the exclusive tests that follow it on this
    worker. Without xdist nothing is shared and nothing is locked."""
    global _held_exclusive
    run_uid = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    if run_uid is None:
        return (yield)
    _RUN_LOCK_DIR.mkdir(exist_ok=True)
    gate, run = _RUN_LOCK_DIR / f"{run_uid}.gate", _RUN_LOCK_DIR / f"{run_uid}.run"
    exclusive = _is_exclusive(item)
    shared = None
    if exclusive and _held_exclusive is None:
        with _locked(gate, fcntl.LOCK_EX):
            _held_exclusive = _locked(run, fcntl.LOCK_EX)
    elif not exclusive:
        with _locked(gate, fcntl.LOCK_EX):
            shared = _locked(run, fcntl.LOCK_SH)
    try:
        return (yield)
    finally:
        if shared is not None:
            shared.close()  # closing the file releases its lock
        if exclusive and not _is_exclusive(nextitem):
            _held_exclusive.close()
            _held_exclusive = None
