"""Common machinery of the controller nodes (one autopilot loop per process), docs/topics.md.
Size: one base class whose state intake, watchdog, setpoints and publishing share each
controller's lockstep bookkeeping; gain parameters and sampling are in controller_gains/_sample.

A controller node

* subscribes to the simulator's ``aero/state`` (sensor_msgs/JointState, reliable, depth 20): one
  message per frame with the NED/FRD rigid-body state, the air data and the applied actuators of
  stamp t_k, so each frame costs one delivery and one wake-up, and the sample is consistent by
  construction (an earlier version assembled it from ``odom`` + ``aero/air_data`` + ``actuators``:
  three deliveries per frame and controller, which made lockstep 2-3 times slower);
* subscribes to its setpoint topics (std_msgs/Float64, or geometry_msgs/PointStamped for the
  quadrotor; reliable, volatile, depth 1: both ``ros2 topic pub`` and a latched publisher match,
  :mod:`flight_ros.qos`; a controller that starts after a latched setpoint was published catches
  up on it with a short-lived transient-local subscription; a publisher that cannot match is
  reported and counted), created before the state subscriptions;
* publishes only its own channel(s) on ``actuator_cmd`` (sensor_msgs/JointState, ``name`` =
  channels, ``position`` = values [rad, fraction or rad/s], ``header.stamp`` = t_k of the state
  answered, ``header.frame_id`` = the participant name, default the node name) - the lockstep
  answer;
* runs at ``rate_hz`` on the sim clock: it steps on the first sample of each period
  (``t_k // T > t_prev // T``, T = 1/rate_hz) and answers only those samples, which is the
  simulator's ``name@rate_hz`` decimation rule; a repeated sample (the simulator re-offering a
  frame) is answered again with the same command, without stepping; a stamp going back in time
  (simulator reset) resets the loop;
* exposes its gains as ROS parameters ``<section>.<field>`` (the gains-file sections of
  :func:`flight_control.autopilot.load_gains`, SI/radian values), changeable live: each change is
  validated by the loop's own ``set_gains`` (refused with its reason, nothing changed) and applied
  bumplessly by it;
* ``~/engage`` (std_srvs/SetBool): disengaged, it commands the trim value of its channel(s) (the
  simulator's neutral, read from ``actuators`` at the first sample) and keeps answering; engaging
  again starts from the actuator position it had (bumpless transfer).

Time base: the stamps of ``aero/state`` (sim time in every mode); the node's clock drives nothing
(its one timer, the state watchdog, runs on the steady clock) and stamps only a report made before
the first sample.  ``use_sim_time`` therefore changes nothing but that, and ``fly`` starts the
controllers without it: each one's ``/clock`` subscription cost the simulator one more delivery
per frame (docs/scenarios.md, "Wall time of a run").

With ``wait_for_setpoint`` true the node does not answer until every setpoint topic has delivered a
value (deterministic lockstep starts when a launcher publishes the setpoints); otherwise a setpoint
not yet received means "hold the value at engagement".
"""

import math
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool

from flight_control.autopilot import load_gains
from flight_control.nodes import sensor_inputs
from flight_control.nodes.controller_gains import declare_gain_parameters, on_set_gain_parameters
from flight_control.nodes.controller_sample import sample_from_state, sample_problem, state_problem
from flight_control.nodes.controller_setpoints import (  # noqa: F401 (SetpointDef: re-exported)
    SetpointDef,
    SetpointInputs,
)
from flight_control.settings import CONTROLLER
from flight_ros import cdr_joint_state as cdr
from flight_ros import parameters, qos
from flight_ros import ros_convert as rc
from flight_ros.log_limit import LogRateLimiter
from flight_sim import rigid_body
from flight_sim.simtime import NS_PER_S

#: ``aero/state``: as the simulator publishes it (reliable, volatile, depth 20).
STATE_QOS = qos.COMMAND_QOS
_COMPLETE = 1  # one aero/state message is a complete sample


class ControllerNode(SetpointInputs, Node):
    """Base class: subclasses set ``CHANNELS``, ``SETPOINTS`` and define the loop hooks below (the
    node calls them; there is no default implementation).

    Hooks
    -----
    ``build_loops(dt_s)``: create the pure loops (gains from ``self.gains_file``).
    ``gain_sections()``: ``{section: (loop_object_with_set_gains, gains_instance, declarations)}``
    (the gains' :class:`flight_sim.settings.SettingGroup`, whose parameter prefix is
    ``<section>.``). ``engage_loops(sample, setpoints, outputs)``: bumpless engagement, ``outputs``
    = applied actuators. ``compute(sample, setpoints) -> tuple``: one step, one value per channel.
    ``set_trim(trims)``: centre the loops' limits on the trim values (tuple per channel).
    """

    CHANNELS = ()
    SETPOINTS = ()
    DEFAULT_GAINS_FILE = "b747_autopilot"

    def __init__(self, default_name, **kwargs):
        super().__init__(default_name, **kwargs)
        # `ros2 param set ... roll.k_phi 2`: an integer for a double parameter is taken as 2.0
        parameters.accept_integers_for_doubles(self)
        self.gains_file = self._declare("gains_file", self.DEFAULT_GAINS_FILE)
        self.load_gains_file(self.gains_file)
        self.rate_hz = self._declare("rate_hz", float(self.default_rate_hz()))
        self.period_ns = int(round(NS_PER_S / self.rate_hz))
        self.participant = self._declare("participant_name", self.get_name())
        self.engaged = self._declare("engaged")
        self.wait_for_setpoint = self._declare("wait_for_setpoint")
        self.realtime_priority = rc.declare_realtime_priority(self)
        self.build_loops(1.0 / self.rate_hz)
        self._sections = self.gain_sections()
        self._declare_gains()
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.setpoints = {s.name: None for s in self.SETPOINTS}
        self._fast = []
        self._catch_up = {}  # setpoint name -> [transient-local subscription, monotonic end [s]]
        self._catch_up_idle = {}  # setpoint name -> its catch-up subscription, window over
        for s in self.SETPOINTS:  # created before the state subscriptions (executor order)
            self._fast.append(self.setpoint_subscription(s))
        self.pub_cmd = self.create_publisher(JointState, "actuator_cmd", qos.COMMAND_QOS)
        # state_source:=sensors: the sensors/* topics through the estimator (docs/sensors.md)
        self.sensor_inputs = sensor_inputs.attach(self, self._on_sample)
        if self.sensor_inputs is not None:
            self._fast.extend(self.sensor_inputs.subscriptions)
        # One message per frame carries the whole sample (state, air data, applied actuators): one
        # wake-up and one delivery per frame instead of three (docs/topics.md, "Controller nodes").
        # raw: read from the CDR bytes (flight_ros.cdr_joint_state), rclpy's deserializer as
        # fallback
        self._fast.append(
            self.create_subscription(
                JointState, "aero/state", self._on_state_raw, STATE_QOS, raw=True
            )
        )
        self._state_reader = cdr.CachedNamesReader()
        self._state_index = None
        self._state_names = None
        self.create_service(SetBool, "~/engage", self._on_engage)
        # Stale-state watchdog on the steady clock (runs even when sim time stops, i.e. the
        # simulator died).
        self.state_timeout_s = self._declare("state_timeout_s")
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self._last_sample_wall = None
        self.state_stale = False
        self.create_timer(
            0.1, self._on_state_watchdog, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )

        self.m_cmd = JointState()
        self.m_cmd.header.frame_id = self.participant
        self._cmd_template = None
        self._xs = [
            0.0
        ] * rigid_body.N_STATES  # the 13-entry state of the last aero/state (floats)
        self._stamp = -1
        self._have = 0
        self._air = None
        self._act = None
        self._last_step_ns = None
        self._last_answer = None
        self._loops_engaged = False
        self._trim = None
        self.steps = 0
        self.refused = {}  # cause -> count of refused inputs (hostile or corrupted messages)
        self._refusal_log = LogRateLimiter()
        self.time_went_back = 0  # samples whose stamp went back (simulator reset, replay loop)
        self.get_logger().info(
            f"{self.participant}: {', '.join(self.CHANNELS)} at {self.rate_hz:g} Hz, gains "
            f"{self.gains_file}, setpoints: {', '.join(s.topic for s in self.SETPOINTS) or 'none'}"
        )

    def fast_subscriptions(self):
        """The per-frame subscriptions, setpoints first (see :func:`flight_ros.spin.spin_fast`)."""
        return tuple(self._fast)

    # ------------------------------------------------------------------ hooks
    def load_gains_file(self, name):
        self.gains = load_gains(name)

    def default_rate_hz(self):
        return self.gains.rate_hz

    # ------------------------------------------------------------------ parameters
    def _declare(self, name, default=None):
        """Declare one of the node's own parameters from :data:`flight_control.settings.CONTROLLER`
        (``default`` overrides the declared one: the gains file's rate, the node name); the value
        is checked by the declaration."""
        s = CONTROLLER[name]
        value = parameters.declare(
            self,
            name,
            s.default if default is None else default,
            parameters.descriptor_from_setting(s),
        ).value
        return s.check(value)

    def _declare_gains(self):
        declare_gain_parameters(self, self._sections)

    def _on_set_parameters(self, params):
        return on_set_gain_parameters(self._sections, params, self.get_logger())

    # ------------------------------------------------------------------ inputs
    def refuse(self, cause, text, period_s=2.0):
        """Count a refused input under ``cause``; log it at most once per ``period_s`` per cause,
        with the count since the last line (:class:`flight_ros.log_limit.LogRateLimiter`)."""
        self.refused[cause] = self.refused.get(cause, 0) + 1
        since = self._refusal_log.admit(cause, period_s)
        if since is None:
            return
        self.get_logger().warning(
            f"{text[:300]} [{since} refused ({self.refused[cause]} in all) for cause '{cause}' "
            "since the last report]"
        )

    def _on_engage(self, request, response):
        try:
            if request.data and not self.engaged:
                self.engaged = True
                self._loops_engaged = (
                    False  # engage at the next sample from the present actuator value
                )
                response.message = f"{self.participant} engaged"
            elif not request.data and self.engaged:
                self.engaged = False
                self.disengage_loops()
                response.message = f"{self.participant} disengaged: commanding trim"
            else:
                response.message = (
                    f"{self.participant} already {'engaged' if self.engaged else 'disengaged'}"
                )
            response.success = True
        except Exception as exc:
            response.success, response.message = False, f"{type(exc).__name__}: {exc}"
        return response

    def disengage_loops(self):
        """Hook: leave the loops disengaged (default: nothing to do; the node sends trim)."""

    def _on_state_watchdog(self):
        """Report (log + /diagnostics) when complete state samples stop arriving, and when they
        resume.

        While stale the node sends nothing (it has nothing to answer): the simulator holds the last
        command it received, or engages its failsafe; the loops keep their state, and a simulator
        restart (sim time going back) resets them at the next sample."""
        try:
            if self._catch_up:
                self._end_catch_up(time.monotonic())
            last = self._last_sample_wall
            if last is None or self.state_stale:
                return
            age = time.monotonic() - last
            if age > self.state_timeout_s:
                self.state_stale = True
                text = (
                    f"state stale: no complete sample for {age:.2f} s (last t = "
                    f"{self._stamp * 1e-9:.6f} s); "
                    f"holding, last command {self._last_answer}"
                )
                self.get_logger().warning(text)
                self._report(1, text)
        except Exception as exc:  # never die from the watchdog
            self.get_logger().error(f"state watchdog failed: {type(exc).__name__}: {exc}")

    def _report(self, level, text):
        arr = DiagnosticArray()
        # sim time: the stamp of the last state sample (the node's time base; /clock is not
        # needed, see the module docstring), the node clock before the first one
        if self._stamp >= 0:
            rc.set_stamp(arr.header.stamp, self._stamp)
        else:
            arr.header.stamp = self.get_clock().now().to_msg()
        st = DiagnosticStatus(
            level=level,
            name=f"{self.participant}: state",
            message=text,
            hardware_id=self.participant,
        )
        st.values = [
            KeyValue(key="stale", value=str(self.state_stale)),
            KeyValue(key="time_went_back", value=str(self.time_went_back)),
        ] + [KeyValue(key=f"refused.{k}", value=str(v)) for k, v in sorted(self.refused.items())]
        arr.status.append(st)
        self.pub_diag.publish(arr)

    def _mark(self, stamp_ns, bit):
        if stamp_ns != self._stamp:
            self._stamp = stamp_ns
            self._have = 0
        self._have |= bit
        if self._have == _COMPLETE:
            self._have = 0
            self._last_sample_wall = time.monotonic()
            if self.state_stale:
                self.state_stale = False
                text = f"state resumed at t = {stamp_ns * 1e-9:.6f} s"
                self.get_logger().info(text)
                self._report(0, text)
            if self.sensor_inputs is not None:  # steps once the frame's sensor samples are in
                self.sensor_inputs.state_arrived(stamp_ns)
            else:
                self._on_sample(stamp_ns)

    def _on_state_raw(self, data):
        """``aero/state`` as CDR bytes (names :func:`flight_ros.ros_convert.aero_state_names`)."""
        try:
            fields = self._state_reader.parse(data)
            if fields is None:
                try:
                    msg = deserialize_message(data, JointState)
                except Exception as exc:
                    self.refuse(
                        "state", f"aero/state: a sample that is not a JointState refused: {exc}"
                    )
                    return
                fields = (
                    rc.stamp_to_ns(msg.header.stamp),
                    msg.header.frame_id,
                    msg.name,
                    msg.position,
                )
            self._on_state(fields[0], fields[2], fields[3])
        except Exception as exc:
            self.get_logger().error(f"aero/state handling failed: {type(exc).__name__}: {exc}")

    def _on_state(self, t_ns, names, pos):
        """One ``aero/state`` sample: stamp [ns], the name list and the ``position`` values."""
        try:
            if names is not self._state_names and names != self._state_names:
                self._state_index = self._index_state(names)
                self._state_names = names
            if self._state_index is None:
                return
            if len(pos) != len(names):
                self.refuse("state", f"aero/state has {len(names)} names but {len(pos)} positions")
                return
            ix, ia, ic = self._state_index
            self._xs = [pos[j] for j in ix]
            self._air = {k: pos[j] for k, j in ia.items()}
            self._act = {k: pos[j] for k, j in ic.items()}
            self._mark(t_ns, _COMPLETE)
        except Exception as exc:
            self.get_logger().error(f"aero/state handling failed: {type(exc).__name__}: {exc}")

    def _index_state(self, names):
        """Positions of the needed entries in an ``aero/state`` name list; None (refused) if any is
        missing."""
        where = {n: i for i, n in enumerate(names)}
        needed = rc.AERO_STATE_NAMES[:13]
        missing = [n for n in needed if n not in where]
        chans = {ch: where.get(rc.APPLIED_PREFIX + ch) for ch in self.CHANNELS}
        missing += [rc.APPLIED_PREFIX + ch for ch, j in chans.items() if j is None]
        if missing:
            self.refuse(
                "state",
                f"aero/state without {', '.join(missing[:4])}: not a state of this vehicle",
            )
            return None
        air = {k: where[k] for k in ("airspeed_mps", "alpha_rad", "beta_rad") if k in where}
        return [where[n] for n in needed], air, chans

    # ------------------------------------------------------------------ stepping
    def _sample(self, t_ns):
        """The :class:`Sample` of the last state received (of the estimate on sensors)."""
        if self.sensor_inputs is not None:
            return self.sensor_inputs.sample(t_ns, self._act)
        return sample_from_state(t_ns, self._xs, self._air, self._act)

    def _on_sample(self, t_ns):
        try:
            self._step(t_ns)
        except Exception as exc:  # a node never dies from a message
            self.refuse(
                "step",
                f"control step at t = {t_ns * 1e-9:.6f} s failed: {type(exc).__name__}: {exc}",
            )

    def _step(self, t_ns):
        last = self._last_step_ns
        if last is not None and t_ns < last:
            # at most one line per 2 s with the count (a replay looping over a bag, or stamps
            # alternating between two sources, gave 1,485 lines in one burst)
            self.time_went_back += 1
            since = self._refusal_log.admit("time_went_back", 2.0)
            if since is not None:
                self.get_logger().info(
                    f"sim time went back ({last * 1e-9:.3f} -> {t_ns * 1e-9:.3f} s): resetting "
                    f"[{since} time(s) since the last report, {self.time_went_back} in all]"
                )
            last = self._last_step_ns = None
            self._last_answer = None
            self._loops_engaged = False
            self._trim = None
        if last is not None and t_ns == last:
            if self._last_answer is not None:  # the same frame offered again: same answer, no step
                self._publish(t_ns, self._last_answer)
            return
        if last is not None and t_ns // self.period_ns <= last // self.period_ns:
            return  # not our sample (decimation)
        if self.wait_for_setpoint and any(v is None for v in self.setpoints.values()):
            return
        bad = state_problem(self._xs)
        sample = None if bad else self._sample(t_ns)
        bad = bad or sample_problem(sample, state_checked=True)
        if bad:
            # Corrupted or hostile state: do not feed it to the loops (a NaN would stay in an
            # integrator); answer this frame with the last command (hold), so lockstep goes on.
            self.refuse("state", f"state at t = {t_ns * 1e-9:.6f} s refused: {bad}")
            if self._last_answer is not None:
                self._publish(t_ns, self._last_answer)
            return
        if self._trim is None:
            self._trim = tuple(sample.actuators.get(ch, 0.0) for ch in self.CHANNELS)
            self.set_trim(self._trim)
        if self.engaged:
            if not self._loops_engaged:
                outputs = tuple(
                    sample.actuators.get(ch, t)
                    for ch, t in zip(self.CHANNELS, self._trim, strict=True)
                )
                self.engage_loops(sample, self.setpoints, outputs)
                self._loops_engaged = True
            values = tuple(float(v) for v in self.compute(sample, self.setpoints))
            if not all(math.isfinite(v) for v in values):
                self.refuse(
                    "output",
                    f"non-finite command {values} at t = {t_ns * 1e-9:.6f} s not sent; holding",
                )
                values = self._last_answer if self._last_answer is not None else self._trim
        else:
            values = self._trim
        self._last_step_ns = t_ns
        self._last_answer = values
        self.steps += 1
        self._publish(t_ns, values)

    def _publish(self, t_ns, values):
        """Answer on ``actuator_cmd``: this node's channels, stamped ``t_ns``, frame_id =
        participant name (serialized from a template made by rclpy once:
        :class:`flight_ros.cdr_joint_state.Template`; an ordinary JointState on the wire)."""
        if self._cmd_template is None:
            m = self.m_cmd
            m.name = list(self.CHANNELS)
            m.position = [0.0] * len(self.CHANNELS)
            self._cmd_template = cdr.Template(m)
        self.pub_cmd.publish(self._cmd_template.serialize(t_ns, values))


def main_for(cls, args=None, name=None):
    """Console-script body shared by the controller nodes; ``name`` (the executable, e.g.
    ``pitch_hold``) prefixes a start-up error, as the simulator's does."""
    return rc.run_node(cls, args, name or cls.__name__)
