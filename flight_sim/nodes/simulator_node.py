"""``simulator``: the vehicle simulation as a ROS 2 node (topics, QoS and protocol: docs/topics.md).

The physics, command hold, failsafe and lockstep bookkeeping live in :class:`flight_sim.simulation.Simulation`,
the halt / stop / real-time catch-up rules in :class:`flight_sim.run_control.RunControl`; this node converts
messages, drives the loop and reports:

* lockstep: publish ``/clock`` = t_k, ``aero/state`` (everything a controller needs in one message), then
  the other ``aero/*`` topics, ``actuators``, ``imu`` and ``odom`` (last: the trigger for controllers that
  read ``odom``), all stamped t_k (topics without a subscriber are skipped); advance only when every due participant of
  ``lockstep_controllers`` has answered on ``actuator_cmd`` with ``header.stamp`` = t_k and
  ``header.frame_id`` = its name.  A participant silent for ``lockstep_timeout_s`` of wall time is
  reported by name (log + ``/diagnostics``) and no longer waited for until it answers again.
* realtime: frames on absolute wall-clock deadlines (:meth:`SimulatorNode.fast_pacer`, paced by
  ``spin_fast``; an rclpy timer at the frame rate with ``FLIGHT_STACK_FAST_SPIN=0``); commands are held;
  overruns, missed ticks and the state→command latency go to ``/diagnostics``.

The node itself runs on wall time (it is the source of ``/clock``); ``use_sim_time`` is ignored.
"""
import math
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_srvs.srv import Trigger

from flight_ros import cdr_joint_state as cdr
from flight_ros import ros_convert as rc
from flight_sim import commands, simulator_declarations
from flight_sim.initial_condition import InitialCondition
from flight_sim.sim_builder import build_simulation
from flight_sim.simtime import NS_PER_S, ns_from_s
from flight_sim.simulator_settings import SimulatorSettings

#: QoS of the state topics and of actuator_cmd: reliable (lockstep must not lose a frame), volatile.
STATE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=20, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)
#: Depth 100, not 1: a reliable writer resends only what it still holds, so with one sample a reader that
#: lost one under load (the recorder) was sent a gap instead, and a recorder that misses a clock sample
#: stamps that whole frame with the previous time (seen once as two lockstep bags differing).  100 frames
#: leave 0.1 s for the resend at ~1000 lockstep frames/s; a clock sample is 8 bytes of payload.
CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE)
DIAG_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)

REPUBLISH_PERIOD_S = 0.25
WATCHDOG_PERIOD_S = 0.02
DIAG_PERIOD_S = 0.5
FREE_RUN_BATCH_S = 0.01


class SimulatorNode(Node):
    """The simulator node; see the module docstring and docs/topics.md."""

    def __init__(self, **kwargs):
        super().__init__("simulator", **kwargs)
        p = self._declare_parameters()
        self.settings = SimulatorSettings(
            vehicle=p["vehicle"], rate_hz=p["rate_hz"], publish_every=p["publish_every"], mode=p["mode"],
            command_timeout_s=p["command_timeout_s"], lockstep_controllers=tuple(p["lockstep_controllers"]),
            initial=InitialCondition.from_values(
                kind=p["initial.kind"], airspeed_mps=p["initial.airspeed_mps"], mach=p["initial.mach"],
                altitude_m=p["initial.altitude_m"], bank_deg=p["initial.bank_deg"],
                flight_path_deg=p["initial.flight_path_deg"], heading_deg=p["initial.heading_deg"],
                state=tuple(p["initial.state"])),
            wind_ned_mps=tuple(p["wind_ned_mps"]), stop_at_s=p["stop_at_s"])
        self.realtime_priority = rc.declare_realtime_priority(self)
        self.lockstep_timeout_s = p["lockstep_timeout_s"]
        self.startup_timeout_s = p["startup_timeout_s"]
        self.built = build_simulation(self.settings)
        self.sim = self.built.sim
        self.run_control = self.built.run_control
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.pub_clock = self.create_publisher(Clock, "/clock", CLOCK_QOS)
        self.pub_odom = self.create_publisher(Odometry, "odom", STATE_QOS)
        self.pub_imu = self.create_publisher(Imu, "imu", STATE_QOS)
        self.pub_euler = self.create_publisher(Vector3Stamped, "aero/euler_ned", STATE_QOS)
        self.pub_rates = self.create_publisher(Vector3Stamped, "aero/rates_frd", STATE_QOS)
        self.pub_air = self.create_publisher(JointState, "aero/air_data", STATE_QOS)
        self.pub_act = self.create_publisher(JointState, "actuators", STATE_QOS)
        self.pub_state = self.create_publisher(JointState, "aero/state", STATE_QOS)
        self.pub_extra = None
        if self.built.extra_state_names:
            self.pub_extra = self.create_publisher(JointState, "rotors", STATE_QOS)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", DIAG_QOS)
        # raw: the commands are read from their CDR bytes (flight_ros.cdr_joint_state), rclpy's
        # deserializer is the fallback for anything unusual
        self.sub_cmd = self.create_subscription(JointState, "actuator_cmd", self._on_command_raw, STATE_QOS, raw=True)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.create_service(Trigger, "~/retrim", self._on_retrim)

        # Reused messages.
        self.m_clock = Clock()
        self.m_odom = Odometry()
        self.m_odom.header.frame_id = rc.ODOM_FRAME
        self.m_odom.child_frame_id = rc.BASE_FRAME
        self.m_imu = Imu()
        self.m_imu.header.frame_id = rc.BASE_FRAME
        self.m_euler = Vector3Stamped()
        self.m_euler.header.frame_id = rc.NED_FRAME
        self.m_rates = Vector3Stamped()
        self.m_rates.header.frame_id = rc.FRD_FRAME
        self.m_air = JointState()
        self.m_air.name = list(rc.AIR_DATA_NAMES)
        self.m_act = JointState()
        self.m_act.name = list(self.sim.input_names)
        self.m_state = JointState()
        self.m_state.name = rc.aero_state_names(self.sim.input_names)
        self.m_state.position = [0.0] * len(self.m_state.name)
        self._state_template = cdr.Template(self.m_state)
        self.m_extra = JointState()
        self.m_extra.name = list(self.built.extra_state_names)

        self._events = []          # (level, message) raised since the last diagnostics publication
        self._future_reported = {}  # source -> wall time of its last "stamped in the future" event
        self._rejection_log = {}    # cause -> (wall time of its last log line, refusals since)
        self._last_failsafe = ()
        self._last_publish_wall = 0.0
        self.publish_frame()
        self.sim.barrier.frame_open_wall_s = time.monotonic()
        if self.sim.mode == "lockstep":
            self.create_timer(WATCHDOG_PERIOD_S, self._on_watchdog)
            self._free_run_timer = None
            if not self.sim.barrier.participants:
                self._free_run_timer = self.create_timer(0.001, self._on_free_run)
        else:
            self._rt_timer = self.create_timer(self.sim.frame_ns / NS_PER_S, self._on_realtime_tick)
        self.create_timer(DIAG_PERIOD_S, self.publish_diagnostics)
        self.get_logger().info(
            f"vehicle {self.settings.vehicle}, {self.sim.mode}, dt {self.sim.dt_s:g} s, frame {self.sim.frame_ns * 1e-9:g} s, "
            f"participants: {', '.join(s for s in self.settings.lockstep_controllers) or 'none'}")

    def fast_subscriptions(self):
        """Lockstep with participants and real time: serve ``actuator_cmd`` on the short wait set of
        :func:`flight_ros.spin.spin_fast` (timers and services every 20 ms; real time paced by
        :meth:`fast_pacer`).  Free run keeps the normal executor (its timer is the clock)."""
        if self.sim.mode == "realtime" or self.sim.barrier.participants:
            return (self.sub_cmd,)
        return ()

    def fast_pacer(self):
        """Real time on the fast path: the frame loop is paced by :func:`~flight_ros.spin.spin_fast`
        from absolute deadlines (``t_start + k * frame``, monotonic clock) instead of the rclpy timer, which
        is cancelled here; None in lockstep (no pacing: the answers drive it)."""
        if self.sim.mode != "realtime":
            return None
        self._rt_timer.cancel()
        return _RealtimePacer(self)

    # ------------------------------------------------------------------ parameters
    def _declare_parameters(self):
        """Every parameter from its declaration (:data:`flight_sim.simulator_declarations.SIMULATOR`, ``INITIAL``)."""
        values = {}
        for s in (*simulator_declarations.SIMULATOR, *simulator_declarations.INITIAL):
            values[s.param] = self.declare_parameter(s.param, s.param_default(), rc.descriptor_from_setting(s)).value
        # an empty list on the command line (`lockstep_controllers:=[]`) arrives as an unset value (None)
        values["lockstep_controllers"] = [s for s in (values["lockstep_controllers"] or []) if s.strip()]
        if not values["initial.state"] or list(values["initial.state"]) == [0.0]:
            values["initial.state"] = []
        values["wind_ned_mps"] = list(values["wind_ned_mps"] or [])
        if len(values["wind_ned_mps"]) != 3:
            raise ValueError(f"parameter wind_ned_mps must have 3 entries, got {len(values['wind_ned_mps'])}")
        return values

    def _on_set_parameters(self, params):
        """Validate live changes: rclpy checks read-only and the descriptor ranges, the declarations the rest
        (finite values, exclusive bounds)."""
        for prm in params:
            if prm.name in simulator_declarations.SIMULATOR:
                try:
                    simulator_declarations.SIMULATOR[prm.name].check(prm.value)
                except ValueError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        for prm in params:
            if prm.name == "lockstep_timeout_s":
                self.lockstep_timeout_s = prm.value
            elif prm.name == "startup_timeout_s":
                self.startup_timeout_s = prm.value
            elif prm.name == "command_timeout_s":
                self.sim.command_timeout_ns = ns_from_s(prm.value)
            elif prm.name == "stop_at_s":
                self.run_control.stop_at_ns = ns_from_s(prm.value)
                self._restart_free_run()
        return SetParametersResult(successful=True)

    # ------------------------------------------------------------------ publishing
    def publish_frame(self):
        """Publish the current frame: ``/clock``, then ``aero/state`` (the sample our controllers answer,
        so they start computing while the rest goes out), then the other state topics with ``odom`` last
        (the trigger for a controller that reads ``odom`` + ``imu``/``aero/*``), all stamped t_k.

        A state topic nobody subscribes to is neither filled nor published (its samples would be dropped
        anyway: the topics are volatile); a new subscriber receives from the next frame on.
        """
        sim = self.sim
        t_ns = sim.t_ns
        x = sim.x
        rc.set_stamp(self.m_clock.clock, t_ns)
        self.pub_clock.publish(self.m_clock)
        out = self.built.outputs()
        state = self._state_template.serialize(t_ns, rc.aero_state_values(x, out, sim.u_applied))
        wall = time.monotonic()
        sim.mark_published(wall)
        self._last_publish_wall = wall
        self.pub_state.publish(state)
        if self.pub_euler.get_subscription_count():
            rc.vector3_fill(self.m_euler, t_ns, (out.phi_rad, out.theta_rad, out.psi_rad))
            self.pub_euler.publish(self.m_euler)
        if self.pub_rates.get_subscription_count():
            rc.vector3_fill(self.m_rates, t_ns, x[10:13])
            self.pub_rates.publish(self.m_rates)
        if self.pub_air.get_subscription_count():
            rc.joint_state_fill(self.m_air, t_ns, rc.air_data_values(out))
            self.pub_air.publish(self.m_air)
        if self.pub_act.get_subscription_count():
            rc.joint_state_fill(self.m_act, t_ns, sim.u_applied)
            self.pub_act.publish(self.m_act)
        if self.pub_extra is not None and self.pub_extra.get_subscription_count():
            rc.joint_state_fill(self.m_extra, t_ns, x[13:13 + len(self.m_extra.name)], field="velocity")
            self.pub_extra.publish(self.m_extra)
        if self.pub_imu.get_subscription_count():
            rc.imu_fill(self.m_imu, t_ns, x, sim.specific_force_frd())
            self.pub_imu.publish(self.m_imu)
        if self.pub_odom.get_subscription_count():
            rc.state_to_odometry(x, t_ns, self.m_odom)
            self.pub_odom.publish(self.m_odom)

    def _event(self, level, message):
        self._events.append((level, message))
        if level == DiagnosticStatus.OK:
            self.get_logger().info(message)
        else:
            self.get_logger().warning(message)

    def publish_diagnostics(self):
        try:
            self.pub_diag.publish(self._diagnostics())
        except Exception as exc:  # never die from a diagnostics formatting problem
            self.get_logger().error(f"diagnostics: {exc}")

    def _diagnostics(self):
        sim = self.sim
        now = self.get_clock().now().to_msg()
        arr = DiagnosticArray()
        arr.header.stamp = now

        def status(name, level, message, values):
            s = DiagnosticStatus(level=level, name=f"simulator: {name}", message=message, hardware_id=self.settings.vehicle)
            s.values = [KeyValue(key=k, value=str(v)) for k, v in values]
            return s

        b = sim.barrier
        late = sorted(b.timed_out)
        lvl = DiagnosticStatus.WARN if late else DiagnosticStatus.OK
        msg = f"timed out: {', '.join(late)}" if late else ("finished" if self.run_control.finished else "running")
        if self.run_control.halted:
            lvl, msg = DiagnosticStatus.ERROR, f"stopped: {self.run_control.halted}"
        lock_values = [("mode", sim.mode), ("t_s", f"{sim.t_s:.6f}"), ("frame", sim.frame_index),
                       ("waiting", ",".join(b.waiting)), ("timed_out", ",".join(late))]
        lock_values += [(f"timeouts.{n}", c) for n, c in sorted(b.timeout_counts.items())]
        lock_values += [(f"protocol_errors.{n}", c) for n, c in sorted(b.protocol_errors.items())]
        arr.status.append(status("lockstep", lvl, msg, lock_values))
        fs = sim.failsafe_channels
        arr.status.append(status("failsafe", DiagnosticStatus.WARN if fs else DiagnosticStatus.OK,
                                 f"neutral: {', '.join(fs)}" if fs else "all channels commanded or never commanded",
                                 [("channels", ",".join(fs))]))
        lat, comp = sim.latency, sim.ticks.compute
        arr.status.append(status("timing", DiagnosticStatus.OK, "state->command latency and tick statistics", [
            ("latency_count", lat.count), ("latency_p50_ms", f"{lat.percentile(50) * 1e3:.4f}"),
            ("latency_p99_ms", f"{lat.percentile(99) * 1e3:.4f}"), ("latency_max_ms", f"{lat.max * 1e3:.4f}"),
            ("ticks", sim.ticks.ticks), ("missed_ticks", sim.ticks.missed), ("overruns", sim.ticks.overruns),
            ("compute_p99_ms", f"{comp.percentile(99) * 1e3:.4f}")]))
        rej = sorted(sim.rejections.items())
        arr.status.append(status("commands", DiagnosticStatus.WARN if rej else DiagnosticStatus.OK,
                                 "rejected commands" if rej else "no rejected commands",
                                 [(f"{src or '?'}.{reason}", n) for (src, reason), n in rej]))
        for level, message in self._events[-20:]:
            arr.status.append(status("event", level, message, []))
        self._events.clear()
        return arr

    # ------------------------------------------------------------------ commands and stepping
    def _on_command_raw(self, data):
        """``actuator_cmd`` as CDR bytes: the fields straight from the bytes, else rclpy's deserializer."""
        try:
            fields = cdr.parse(data)
            if fields is not None:
                t_ns, source, names, values = fields[:4]
            else:
                try:
                    msg = deserialize_message(data, JointState)
                except Exception as exc:
                    self.sim.reject("?", commands.UNKNOWN_CHANNEL)
                    self._log_rejection("undecodable", f"actuator_cmd: a sample that is not a JointState refused: {exc}")
                    return
                t_ns, source, names, values = rc.stamp_to_ns(msg.header.stamp), msg.header.frame_id, list(msg.name), list(msg.position)
            self._on_command(source, names, values, t_ns)
        except Exception as exc:  # a node never dies from a message
            self.get_logger().error(f"actuator_cmd handling failed: {type(exc).__name__}: {exc}")

    def _on_command(self, source, names, values, stamp_ns):
        """One command: ``source`` = header.frame_id, channel ``names`` with ``values`` (position), stamp [ns]."""
        try:
            if len(values) != len(names):
                self.sim.reject(source, commands.UNKNOWN_CHANNEL)
                self._log_rejection("malformed", f"actuator_cmd from {source[:64]!r} refused: JointState has "
                                                 f"{len(names)} names but {len(values)} positions")
                return
            result = self.sim.command(source, names, values, stamp_ns, time.monotonic())
            if result == commands.FUTURE:
                # Rate-limited (one event per source per 2 s, with the running count): a sender stuck on
                # future stamps must not flood the log and the diagnostics.
                now = time.monotonic()
                reported = self._future_reported
                if now - reported.get(source, -math.inf) >= 2.0 and len(reported) < 64:
                    reported[source] = now
                    count = self.sim.rejections.get((source, commands.FUTURE), 0)
                    self._event(DiagnosticStatus.ERROR, f"protocol error: {source[:64]!r} sent a command stamped in the future "
                                f"({stamp_ns * 1e-9:.6f} s > {self.sim.t_s:.6f} s); "
                                f"{count} so far")
            elif result in (commands.UNKNOWN_CHANNEL, commands.NOT_FINITE):
                self._log_rejection(result, f"actuator_cmd from {source[:64]!r} refused ({result}): names {names[:8]}; "
                                            f"known: {', '.join(self.sim.input_names)}")
            if self.sim.mode == "lockstep":
                self._advance_while_complete()
        except Exception as exc:  # a node never dies from a message
            self.get_logger().error(f"actuator_cmd handling failed: {type(exc).__name__}: {exc}")

    def _log_rejection(self, cause, text, period_s=2.0):
        """Log a refused command at most once per ``period_s`` per cause, with the count since the last line.

        The rate limit is checked here, before the logger: rclpy's ``throttle_duration_sec`` inspects the
        caller's stack on every call (~1 ms), which let a flood of bad commands starve the node.
        """
        now = time.monotonic()
        last, count = self._rejection_log.get(cause, (-math.inf, 0))
        count += 1
        if now - last < period_s:
            self._rejection_log[cause] = (last, count)
            return
        self._rejection_log[cause] = (now, 0)
        self.get_logger().warning(f"{text} [{count} refused for this cause since the last report]")

    def _report_halt(self, message):
        """The run halted (:class:`~flight_sim.run_control.RunControl`): log, /diagnostics (every publication,
        until ~/reset or ~/retrim)."""
        if message:
            self.get_logger().error(message)
            self._event(DiagnosticStatus.ERROR, message)
            self.publish_diagnostics()

    def _report_finished(self, message):
        if message:
            self._event(DiagnosticStatus.OK, message)
            self.publish_diagnostics()

    def _stopped(self):
        stopped, finished = self.run_control.poll_stop()
        self._report_finished(finished)
        return stopped

    def _advance_while_complete(self, max_frames=100000, budget_s=FREE_RUN_BATCH_S):
        """Advance while no participant is awaited, for at most ``budget_s`` of wall time: when every
        participant has timed out, frames stay complete, and an unbounded loop here blocked the executor
        (no command, rejoining answer, service or diagnostics served) for up to ``max_frames`` frames.
        The watchdog carries on with the next batch."""
        n = 0
        end = time.monotonic() + budget_s
        while self.sim.can_advance() and n < max_frames and not self._stopped():
            self._advance_one()
            n += 1
            if time.monotonic() > end:
                break

    def _advance_one(self):
        self._report_halt(self.run_control.advance_frame(time.monotonic()))
        self._check_failsafe()
        self.publish_frame()

    def _check_failsafe(self):
        fs = self.sim.failsafe_channels
        if fs != self._last_failsafe:
            if fs:
                self._event(DiagnosticStatus.WARN, f"failsafe: {', '.join(fs)} at neutral (no command for "
                            f"{self.sim.command_timeout_ns * 1e-9:g} s)")
            else:
                self._event(DiagnosticStatus.OK, "failsafe cleared: commands returned")
            self._last_failsafe = fs
            self.publish_diagnostics()

    def _on_watchdog(self):
        try:
            if self._stopped():
                return
            sim = self.sim
            now = time.monotonic()
            timeout = self.startup_timeout_s if sim.frame_index == 0 else self.lockstep_timeout_s
            late = sim.barrier.expire(now, timeout)
            if late:
                self._event(DiagnosticStatus.ERROR, f"lockstep: no answer from {', '.join(late)} for frame "
                            f"{sim.frame_index} (t = {sim.t_s:.6f} s) within {timeout:g} s; continuing without them")
                self.publish_diagnostics()
                self._advance_while_complete()
            elif sim.can_advance() and sim.barrier.participants:
                self._advance_while_complete()  # every participant timed out: run on, one batch per tick
            elif not sim.can_advance() and now - self._last_publish_wall > REPUBLISH_PERIOD_S:
                self.publish_frame()  # late joiners and lost samples: offer the current frame again
        except Exception as exc:
            self.get_logger().error(f"watchdog failed: {type(exc).__name__}: {exc}")

    def _on_free_run(self):
        """Lockstep with no participants: advance as fast as possible in short batches."""
        try:
            end = time.monotonic() + FREE_RUN_BATCH_S
            while time.monotonic() < end:
                if self._stopped():
                    self._free_run_timer.cancel()  # idle until reset or a new stop_at_s
                    return
                self._advance_one()
        except Exception as exc:
            self.get_logger().error(f"free run failed: {type(exc).__name__}: {exc}")

    def _on_realtime_tick(self):
        try:
            t0 = time.perf_counter()
            tick = self.run_control.realtime_tick(time.monotonic())
            self._report_finished(tick.finished_message)
            if not tick.ran:
                return
            self._report_halt(tick.halt_message)
            self._check_failsafe()
            self.publish_frame()
            self.sim.record_tick(time.perf_counter() - t0, self.run_control.frame_period_s, late_ticks=tick.frames_due - 1)
        except Exception as exc:
            self.get_logger().error(f"realtime tick failed: {type(exc).__name__}: {exc}")

    # ------------------------------------------------------------------ services
    def _restart_free_run(self):
        timer = getattr(self, "_free_run_timer", None)
        if timer is not None:
            timer.reset()

    def _on_reset(self, request, response):
        try:
            self.sim.reset()
            self.run_control.reset()
            self._restart_free_run()
            self._last_failsafe = ()
            self.publish_frame()
            self.sim.barrier.frame_open_wall_s = time.monotonic()
            response.success, response.message = True, "reset to the initial condition at t = 0"
        except Exception as exc:
            response.success, response.message = False, f"reset failed: {exc}"
        return response

    def _on_retrim(self, request, response):
        """Trim again at the configured condition and reset there (t = 0)."""
        try:
            x0, u0 = self.built.plant.initial_state_and_inputs(self.settings.initial)
            self.sim.reset(x0, u0)
            self.run_control.reset()
            self._restart_free_run()
            self.publish_frame()
            self.sim.barrier.frame_open_wall_s = time.monotonic()
            response.success = True
            response.message = "re-trimmed: " + ", ".join(f"{n}={v:.6g}" for n, v in zip(self.sim.input_names, u0))
        except Exception as exc:
            response.success, response.message = False, f"re-trim failed: {exc}"
        return response


class _RealtimePacer:
    """Deadlines of the real-time frame loop for :func:`flight_ros.spin.spin_fast`."""

    def __init__(self, node):
        self.node = node
        self.tick = node._on_realtime_tick

    def next_deadline_s(self):
        """Monotonic time [s] of the next frame (:meth:`flight_sim.run_control.RunControl.next_deadline_s`)."""
        return self.node.run_control.next_deadline_s(time.monotonic())


def main(args=None):
    """Console script ``simulator``."""
    return rc.run_node(SimulatorNode, args, "simulator")


if __name__ == "__main__":
    import sys
    sys.exit(main())
