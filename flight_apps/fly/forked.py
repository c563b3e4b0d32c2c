"""Starting this package's own nodes by ``fork`` from the launcher, with their modules imported
once, instead of ``exec`` of their console scripts, each of which imports numpy, numba, scipy,
rclpy and the message packages again.

Why: on the 2-core machine the start-up of a scenario is bound by CPU, and most of it was imports:
a controller node used 0.9 s of CPU from exec to its first frame, 0.68 s of it importing (615
modules); the simulator 1.7 s, ~0.8 s of it importing.  Four nodes and the launcher importing at
once on two cores made the 747 bank turn's start-up 4.2 s (profile in docs/scenarios.md).  Here the
launcher imports a node's module (``importlib.import_module``: once per module, shared
copy-on-write by every child) and forks; the child sets itself up as ``exec`` would have (own
session, parent-death signal, stdin from /dev/null, stdout and stderr into its log, the run's
environment, default SIGINT/SIGTERM, ``sys.argv`` of the console script) and calls the entry
point.

Safe because the launcher forks before it starts ROS: rclpy is imported but not initialised (no
DDS participant, no executor), so no thread of the launcher holds a lock the child could inherit
locked; the threads a plain import starts (OpenBLAS's pool, which re-initialises itself after
``fork`` through its ``pthread_atfork`` handlers) are the same a freshly exec'd node starts.
``FLY_SPAWN=exec`` in the environment turns this off (every node exec'd, as a user's command
always is).

Seen from outside, a forked node keeps the launcher's command line and initial environment in
``/proc/<pid>/cmdline`` / ``environ`` (``ps`` shows ``fly …``); its thread name (``comm``, what
``top`` and ``ps -o comm`` show) is set to the node's executable name.
"""

import contextlib
import ctypes
import importlib
import os
import signal
import sys
import time
import traceback
from functools import cache
from importlib import metadata
from pathlib import Path

#: The distribution whose console scripts are started by fork.
DISTRIBUTION = "flight_stack"
_PR_SET_PDEATHSIG = 1
_PR_SET_NAME = 15


@cache
def _console_scripts():
    """{script name: "module:function"} of :data:`DISTRIBUTION` (empty when not installed)."""
    try:
        dist = metadata.distribution(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return {}
    return {e.name: e.value for e in dist.entry_points if e.group == "console_scripts"}


def entry_point(executable):
    """``"module:function"`` when ``executable`` is a console script of this package in the
    running interpreter's own bin directory (so it would run this interpreter and these modules),
    else None (exec it)."""
    if os.environ.get("FLY_SPAWN", "fork") == "exec":
        return None
    path = Path(executable)
    if path.parent.resolve() != Path(sys.executable).parent.resolve():
        return None
    return _console_scripts().get(path.name)


class ForkedProcess:
    """The parts of :class:`subprocess.Popen` the launcher uses (``pid``, ``poll``, ``wait``,
    ``returncode``: negative signal number when a signal ended it) for a forked child."""

    def __init__(self, pid):
        self.pid = pid
        self.returncode = None

    def poll(self):
        if self.returncode is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                self.returncode = self.returncode if self.returncode is not None else -1
                return self.returncode
            if pid:
                self.returncode = (
                    -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
                )
        return self.returncode

    def wait(self, timeout=None):
        """Exit status; :class:`subprocess.TimeoutExpired` after ``timeout`` s."""
        import subprocess  # the exception type callers catch, as with Popen

        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() >= deadline:
                raise subprocess.TimeoutExpired(str(self.pid), timeout)
            time.sleep(0.01)
        return self.returncode


def start_forked(value, argv, env, log_file):
    """Import ``value``'s module here, fork, and run ``module:function`` in the child (module
    docstring); returns a :class:`ForkedProcess`."""
    module_name, _, func_name = value.partition(":")
    func = getattr(importlib.import_module(module_name), func_name)
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(
            OSError, ValueError
        ):  # a closed or broken stream: nothing to lose
            stream.flush()
    parent = os.getpid()
    pid = os.fork()
    if pid:
        return ForkedProcess(pid)
    code = 1
    try:
        _become_child(parent, argv, env, log_file)
        try:
            result = func()
        except SystemExit as exc:
            result = exc.code
        code = result if isinstance(result, int) else (0 if result is None else 1)
    except BaseException:
        with contextlib.suppress(BaseException):  # the log may be gone: nothing else to tell
            traceback.print_exc()
    finally:
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(BaseException):  # as above
                stream.flush()
        os._exit(code)  # never back into the launcher's stack (its finally clauses stop children)


def _become_child(parent, argv, env, log_file):
    """What ``Popen(argv, env=env, stdout=log, stderr=STDOUT, stdin=DEVNULL,
    start_new_session=True)`` plus the parent-death signal would have given the child."""
    os.setsid()
    with contextlib.suppress(OSError, AttributeError):  # not Linux/glibc: no parent-death signal
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
        libc.prctl(_PR_SET_NAME, ctypes.c_char_p(Path(argv[0]).name.encode()[:15]))
    if os.getppid() != parent:  # the launcher died before the line above
        os._exit(1)
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    os.close(devnull)
    os.dup2(log_file.fileno(), 1)
    os.dup2(log_file.fileno(), 2)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    os.environ.clear()
    os.environ.update(env)
    sys.argv = list(argv)
    sys.stdin = open(os.devnull)  # noqa: SIM115 - the child's stdin for the rest of its life
    with contextlib.suppress(AttributeError, ValueError):  # a replaced stream: leave it
        sys.stdout.reconfigure(line_buffering=True)
