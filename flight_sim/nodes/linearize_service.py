"""The analysis node's ``~/linearize`` answer (the "Linear models" section of
:mod:`flight_sim.nodes.analysis_node`): the JSON linear-model document of
:func:`flight_control.analysis.linear_report.linearize_request`, or the reason it cannot be given,
computed in a low-priority worker process so that it cannot starve the recorder.

Why a process: a trim and linearization is pure-Python/numpy CPU work (0.2 s for the 747 once the
modules are loaded, 1.8 s to import them and load the numba kernels on the 2-core machine, ~5 s
under load when it ran inside the recorder).  In a thread it would hold the GIL for most of that
time and the recorder's loop would not take its samples; in its own process at ``nice`` +5
(:data:`WORKER_NICE`) the scheduler gives the recorder and the simulator the CPU first: CFS
weights 335 against 1024, so beside a busy process of normal priority on each core it still gets
about a quarter of one (+10, weight 110, took 22 s to import and over 1 s per answer beside two
CPU hogs on the 2-core machine; measured in test/ros/test_recorder_trust.py).  The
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
WORKER_NICE = 5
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


def _worker_main(conn, warm_vehicle=""):
    """The worker process: lower its priority, import what a request needs and, given
    ``warm_vehicle``, linearize it once at its nominal trim (loads the file and the plant's
    kernels: the first answer took 4.9 s instead of 0.3 s beside two CPU hogs without it), then
    answer ``(vehicle, trim, form, state, controls)`` requests from ``conn`` until ``None`` or the
    recorder's end of the pipe closes."""
    os.nice(WORKER_NICE)
    # Ctrl-C in a terminal reaches the whole process group: the recorder stops the worker itself
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.suppress(OSError, AttributeError):
        # Linux: SIGTERM to the worker when the recorder dies without closing it (kill -9)
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    from flight_control.analysis import linear_report  # noqa: F401 - loaded for the requests
    from flight_ros import ros_convert  # noqa: F401 - loads numpy and the numba kernels
    from flight_sim import vehicle  # noqa: F401

    if warm_vehicle:
        linearize_answer(warm_vehicle, "nominal", "full", None, {})  # a failure is answered later
    conn.send(("ready", os.getpid(), os.nice(0)))
    while True:
        try:
            request = conn.recv()
        except (EOFError, OSError):
            return
        if request is None:
            return
        conn.send(linearize_answer(*request))


class LinearizeWorker:
    """One low-priority worker process answering :func:`linearize_answer` requests, one at a time.

    ``spawn`` start method: the recorder process runs rclpy (DDS threads), which a ``fork`` would
    copy half-way.  A worker that died (killed, out of memory) is replaced at the next request;
    the request it was computing answers that it died."""

    def __init__(self, warm_vehicle="", start=True):
        self._warm_vehicle = warm_vehicle or ""
        self._ctx = multiprocessing.get_context("spawn")
        self._proc = None
        self._conn = None
        self.busy = False
        self.ready = None  # (pid, niceness) once the worker has loaded its modules
        self._answer = None
        if start:
            self._start()

    @property
    def started(self):
        return self._proc is not None

    def ensure_started(self, warm_vehicle=""):
        """Start the worker (warmed with ``warm_vehicle``) unless it runs already."""
        if self._proc is None:
            self._warm_vehicle = warm_vehicle or self._warm_vehicle
            self._start()

    def _start(self):
        self.ready = None
        self._conn, child = self._ctx.Pipe()
        self._proc = self._ctx.Process(
            target=_worker_main,
            args=(child, self._warm_vehicle),
            name="analysis-linearize",
            daemon=True,
        )
        self._proc.start()
        child.close()

    def poll(self, timeout_s=0.0):
        """Read what the worker sent (its ready note, an answer); never blocks longer than
        ``timeout_s``."""
        if self._conn is None:
            return
        try:
            while self._conn is not None and self._conn.poll(timeout_s):
                msg = self._conn.recv()
                timeout_s = 0.0
                if isinstance(msg, tuple) and msg and msg[0] == "ready":
                    self.ready = (msg[1], msg[2])
                else:
                    self._answer = msg
        except (EOFError, OSError, ValueError):
            return  # the worker died: done() says so

    def submit(self, vehicle, trim, form, state_cdr, controls):
        """Send one request (the worker must not be ``busy``); poll :meth:`done`, then read
        :meth:`answer`."""
        if self._proc is None or not self._proc.is_alive():
            self._restart()
        self.busy = True
        self._answer = None
        try:
            self._conn.send((vehicle, trim, form, state_cdr, controls))
        except (OSError, ValueError):
            self._restart()
            self._conn.send((vehicle, trim, form, state_cdr, controls))

    def done(self, timeout_s=0.0):
        """True when the answer is there or the worker died."""
        self.poll(timeout_s)
        return self._answer is not None or self._proc is None or not self._proc.is_alive()

    def answer(self):
        """The :class:`LinearizeAnswer` of the request sent (after :meth:`done`)."""
        self.busy = False
        self.poll()
        answer, self._answer = self._answer, None
        if answer is not None:
            return answer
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
