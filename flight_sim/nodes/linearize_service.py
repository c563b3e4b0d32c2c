"""The analysis node's ``~/linearize`` answer (the "Linear models" section of
:mod:`flight_sim.nodes.analysis_node`): the JSON linear-model document of
:func:`flight_control.analysis.linear_report.linearize_request`, or the reason it cannot be given,
computed in a low-priority worker process so that it cannot starve the recorder.

Why a process: a trim and linearization is pure-Python/numpy CPU work (0.2 s for the 747 once the
modules are loaded, 1.8 s to import them and load the numba kernels on the 2-core machine, ~5 s
under load when it ran inside the recorder).  In a thread it would hold the GIL for most of that
time and the recorder's loop would not take its samples; in its own process at ``nice`` +10
(:data:`WORKER_NICE`) the scheduler gives the recorder and the simulator the CPU first.  The
worker is started (and its modules imported) when the node starts, so the first request does not
pay the import.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import multiprocessing
import os
import signal
from dataclasses import dataclass

#: Niceness added to the worker process (Linux: 0 = normal, 19 = lowest priority).
WORKER_NICE = 10
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


@dataclass(frozen=True)
class LinearizeAnswer:
    """``ok``: ``text`` is the JSON document; else ``text`` is the reason, ``failed`` telling an
    error of the linearization (logged as an error) from a refused request (bad vehicle, trim spec,
    ...)."""

    ok: bool
    text: str
    failed: bool = False


def describe_current_point(doc):
    """With ``trim = current`` the document's ``trim`` block describes the operating point
    linearized about, i.e. the current state, not the level trim used for the inputs not received
    (issue 17 item 8: φ ≈ 0 in the summary, 0.53 rad in the state).

    ``doc["trim"]``: ``phi_rad``, ``theta_rad``, ``alpha_rad`` = atan2(w, u), ``beta_rad`` =
    asin(v / V), ``airspeed_mps`` = V = |(u, v, w)| (body-axis velocity in still air),
    ``gamma_rad`` = asin(−v_d / V) with v_d = −u sinθ + (v sinφ + w cosφ) cosθ, the down row of
    the FRD → NED rotation of the 3-2-1 Euler angles; the level-trim values go to
    ``doc["trim"]["level_trim"]``.  Modified in place; returned."""
    info = doc["trim"]
    x = info.get("state") or {}
    need = ("phi_rad", "theta_rad", "u_mps", "v_mps", "w_mps")
    if not all(k in x for k in need):
        return doc
    phi, theta, u, v, w = (float(x[k]) for k in need)
    speed = math.sqrt(u * u + v * v + w * w)
    keys = ("alpha_rad", "beta_rad", "theta_rad", "phi_rad", "gamma_rad", "airspeed_mps")
    info["level_trim"] = {k: info[k] for k in keys if k in info}
    v_down = -u * math.sin(theta) + (v * math.sin(phi) + w * math.cos(phi)) * math.cos(theta)
    info.update(
        phi_rad=phi,
        theta_rad=theta,
        alpha_rad=math.atan2(w, u),
        beta_rad=math.asin(max(-1.0, min(1.0, v / speed))) if speed > 0 else 0.0,
        gamma_rad=math.asin(max(-1.0, min(1.0, -v_down / speed))) if speed > 0 else 0.0,
        airspeed_mps=speed,
    )
    return doc


def linearize_answer(vehicle, trim, form, last_state, last_controls):
    """Answer one request for ``vehicle`` at ``trim`` (``current``: about ``last_state``, a
    nav_msgs/Odometry, its CDR bytes or None, with the actuator positions ``last_controls``) in
    ``form``; never raises."""
    from flight_control.analysis import linear_report

    state = None
    try:
        if trim.strip() == "current":
            # here, not at the top: ros_convert loads numpy and the numba kernels (0.5 s, ~120 MB
            # RSS), which a recorder that is never asked for the current state does not need
            from flight_ros import ros_convert

            if isinstance(last_state, bytes | bytearray):
                from nav_msgs.msg import Odometry
                from rclpy.serialization import deserialize_message

                last_state = deserialize_message(bytes(last_state), Odometry)
            state = (
                linear_report.NO_STATE
                if last_state is None
                else ros_convert.odometry_to_state(last_state)
            )
        doc = linear_report.linearize_request(
            vehicle, trim, current_state=state, form=form, current_controls=last_controls
        )
        if state is not None:
            describe_current_point(doc)
        return LinearizeAnswer(True, linear_report.to_json(doc))
    except linear_report.LinearizeRequestError as exc:
        return LinearizeAnswer(False, str(exc))
    except Exception as exc:  # noqa: BLE001 - a hostile state must not take the recorder down
        return LinearizeAnswer(
            False, f"linearization failed: {type(exc).__name__}: {exc}", failed=True
        )


def _worker_main(conn):
    """The worker process: lower its priority, import what a request needs (so the first answer
    does not wait for it), then answer ``(vehicle, trim, form, state, controls)`` requests from
    ``conn`` until ``None`` or the recorder's end of the pipe closes."""
    os.nice(WORKER_NICE)
    # Ctrl-C in a terminal reaches the whole process group: the recorder stops the worker itself
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.suppress(OSError, AttributeError):
        # Linux: SIGTERM to the worker when the recorder dies without closing it (kill -9)
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    from flight_control.analysis import linear_report  # noqa: F401 - loaded for the requests
    from flight_ros import ros_convert  # noqa: F401 - loads numpy and the numba kernels
    from flight_sim import vehicle  # noqa: F401

    while True:
        try:
            request = conn.recv()
        except (EOFError, OSError):
            return
        if request is None:
            return
        if request == "info":
            conn.send((os.getpid(), os.nice(0)))
            continue
        conn.send(linearize_answer(*request))


class LinearizeWorker:
    """One low-priority worker process answering :func:`linearize_answer` requests, one at a time.

    ``spawn`` start method: the recorder process runs rclpy (DDS threads), which a ``fork`` would
    copy half-way.  A worker that died (killed, out of memory) is replaced at the next request;
    the request it was computing answers that it died."""

    def __init__(self):
        self._ctx = multiprocessing.get_context("spawn")
        self._proc = None
        self._conn = None
        self.busy = False
        self._start()

    def _start(self):
        self._conn, child = self._ctx.Pipe()
        self._proc = self._ctx.Process(
            target=_worker_main, args=(child,), name="analysis-linearize", daemon=True
        )
        self._proc.start()
        child.close()

    def info(self, timeout_s=60.0):
        """``(pid, niceness)`` of the worker process (waits until it is up); for tests."""
        self._conn.send("info")
        if not self._conn.poll(timeout_s):
            raise TimeoutError("linearize worker did not answer")
        return self._conn.recv()

    def submit(self, vehicle, trim, form, state_cdr, controls):
        """Send one request (the worker must not be ``busy``); poll :meth:`done`, then read
        :meth:`answer`."""
        if self._proc is None or not self._proc.is_alive():
            self._start()
        self.busy = True
        try:
            self._conn.send((vehicle, trim, form, state_cdr, controls))
        except (OSError, ValueError):
            self._restart()
            self._conn.send((vehicle, trim, form, state_cdr, controls))

    def done(self, timeout_s=0.0):
        """True when the answer is there or the worker died."""
        try:
            return self._conn.poll(timeout_s) or not self._proc.is_alive()
        except (OSError, ValueError):
            return True

    def answer(self):
        """The :class:`LinearizeAnswer` of the request sent (after :meth:`done`)."""
        self.busy = False
        try:
            if self._conn.poll(0):
                return self._conn.recv()
        except (EOFError, OSError, ValueError):
            pass  # the worker died: answered below
        self._restart()
        return LinearizeAnswer(
            False, "linearization failed: the worker process died (it is restarted)", failed=True
        )

    def _restart(self):
        self.close()
        self._start()

    def close(self, timeout_s=2.0):
        """Stop the worker: asked, then SIGTERM, then SIGKILL."""
        proc, conn, self._proc, self._conn = self._proc, self._conn, None, None
        if proc is None:
            return
        with contextlib.suppress(OSError, ValueError):
            conn.send(None)
        proc.join(timeout_s)
        if proc.is_alive():
            proc.terminate()
            proc.join(timeout_s)
        if proc.is_alive():
            proc.kill()
            proc.join(timeout_s)
        with contextlib.suppress(OSError):
            conn.close()
