"""``analysis`` node: records topics into a rosbag2-compatible MCAP bag and serves linear models.
Size: one node class holding the recorder's subscriptions, QoS matching, status and writer; the
bag format, clock stamps, gap counting, clash rule, parameter checks and linear-model worker are
in bag.writer / bag.simclock / bag.gaps / recorder_types / analysis_params / linearize_service.

Every parameter (name, unit, range, default, doc) is declared once in
:data:`flight_sim.recorder_declarations.ANALYSIS` (``docs/settings.md``); the recording ones are
read-only, read at start.

Recording
---------
Every ``discovery_period_s`` the node lists the graph's topics and subscribes to each new one that
``topics`` selects (empty = every topic that has a publisher, minus ``exclude_topics``), with
``raw=True`` so the CDR bytes go straight into the file (no deserialization).  A topic whose
publishers disagree on the type (a ``std_msgs/String`` publisher on ``/clock`` beside the
simulator's ``rosgraph_msgs/Clock``) is recorded with one type, chosen by
:mod:`flight_sim.nodes.recorder_types` (the standard type of a ROS topic, else the type most other
nodes use), and the others are refused; the clash is logged and reported on ``/diagnostics``
(status ``analysis: topic types``).  Only ``rosgraph_msgs/Clock`` samples of ``/clock`` feed the
sim-time stamping.
The subscription
QoS adapts to the publishers as ``ros2 bag record`` does: reliable only if every publisher is
reliable, transient-local only if every publisher is; depth ``queue_depth``.  The offered QoS of
the publishers is stored with the topic.

Log time = receive time.  Without sim time: the middleware's reception timestamp of the sample
(``MessageInfo`` ``received_timestamp``), so time spent in the executor queue does not count.
With ``use_sim_time``: the sim time in effect when the sample was sent, from its DDS source
timestamp and those of the ``/clock`` samples (:class:`flight_sim.bag.simclock.SimClockStamper`):
a message waits (at most one clock period, or 0.5 s of wall time if the clock stops; no wall-time
limit in deterministic mode) until a later clock sample has arrived, so the stamp does not depend
on delivery order or machine load.  The recorded ``/clock`` samples feed the stamper as well as the
node's own ``/clock`` subscription (a clock writer that keeps one sample, as many do, cannot resend
one a lagging reader lost, and a missed sample stamps a whole frame with the previous time; ours
keeps 100). When the recorder keeps up this is the receive time on the sim clock; a lockstep run
therefore gives the same log times on every run.  Messages sent before the first ``/clock`` sample
the recorder received (a recorder started by hand beside a running simulation) get their header
stamp when they have one and it is at most the first clock value, else that value
(:mod:`flight_sim.bag.simclock`).

Nothing lost silently: every sample's DDS publication sequence number is checked
(:mod:`flight_sim.bag.gaps`); samples that never arrived (the recorder fell behind and a
publisher's history or its own queue overwrote them) are counted per topic, logged, published on
``/diagnostics`` (status ``analysis: gaps``, every discovery pass once a sample was lost, always in
deterministic mode) and written into the bag's
metadata (``custom_data`` ``flight_stack.gaps``: ``<topic>=<gaps> gaps/<lost> lost``).

Deterministic recording (``deterministic``, bool, default false; requires ``use_sim_time``, else
the node refuses to start with exit status 2): two lockstep runs give byte-identical bags
(``.mcap`` files and ``metadata.yaml``).  While recording, the bag is written as below (arrival
order, flushed on the timer, so a killed recorder still leaves a readable bag up to its last
flush); at a clean close it is rewritten in canonical form (:mod:`flight_sim.bag.writer`): messages
sorted by (log time, topic, CDR bytes) with exact duplicates (the simulator's re-offered frames)
dropped, topics and channels registered in sorted order, chunks cut by content only, no wall-clock
byte.  The offered QoS stored with a topic is re-read at every discovery, the longest list seen
(one entry per publisher) stored sorted.  The wall-clock topics ``/diagnostics``, ``/rosout`` and
``/parameter_events`` (their content is wall-clock measurement: latencies, log stamps) are not
recorded in this mode unless ``topics`` lists them.  Messages must carry no wall-clock data of
their own for the bags to be identical.

In deterministic mode, every discovery pass the recorder publishes on ``/diagnostics`` (which it
then does not record, unless listed) the status ``analysis: recording``: one value per recorded
topic, ``"<matched>/<in graph>"`` publishers (matched = publishers whose samples reach the
recorder's subscription, ``Subscription.get_publisher_count``), level OK when every publisher in
the graph has matched, else WARN.  ``fly`` waits for it before the first lockstep answer:
the graph shows a publisher before DDS has matched it with the recorder (seconds on a loaded
machine), and its messages until then are lost.  With it goes the status ``analysis: received``
(frames received per topic and the newest stamp, :mod:`flight_sim.nodes.recorder_progress`),
also published within ``QUIET_CHECK_PERIOD_S`` (50 ms) of the samples' stopping: at the end of a
lockstep run ``fly`` keeps the simulator running until it shows every frame of every frame topic
(a sample the recorder lost can only be resent while its writer exists).

The bag is flushed every ``flush_period_s`` of wall time (a steady-clock timer, so it runs even
when sim time is paused): a SIGKILL loses at most that much.  SIGINT/SIGTERM close the bag cleanly.
A write error (disk full, unwritable directory) is logged with the file and reason, recording
stops, the bag stays readable up to its last flush, and the process exits with status 1.

Parameters
----------
A live change of a recording parameter (``ros2 param set``) is refused with the reason (read at
start only); a ``~/linearize`` parameter is validated before it is accepted
(:mod:`flight_sim.nodes.analysis_params`).

Linear models
-------------
Service ``~/linearize`` (std_srvs/Trigger), answered by a low-priority worker process
(:class:`flight_sim.nodes.linearize_service.LinearizeWorker`, ``nice`` +5; started with the node
when ``vehicle`` is given, except in deterministic mode, else at the first request) while the
recorder
keeps recording: the service callback is a coroutine that waits for the worker's answer without
blocking the loop.  Parameters (read at each request, so ``ros2 param
set`` chooses): ``vehicle`` (a vehicle file stem or path), ``trim`` (``nominal``, a spec such as
``speed=230,altitude=12000,bank_deg=20``, or ``current`` = about the last state received on
``state_topic`` with the actuator positions of ``actuators_topic``), ``form`` (``full``,
``etkin-lon``, ``etkin-lat``); see :mod:`flight_control.analysis.linear_report`.  The answer's
``message`` is the JSON document of
:func:`flight_control.analysis.linear_report.linear_model_document` (trim, A/B/C/D with names and
units, eigenvalues, named modes with damping and frequency).  The same document is published on
``~/linear_model`` (std_msgs/String, transient-local) and written into the bag on that topic. A bad
request (no vehicle, unknown trim spec, trim not converged) answers ``success=false`` and the
reason.
"""

import os
import struct
import sys
import time
from datetime import datetime
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger

from flight_ros import parameters
from flight_ros.messages import message_class
from flight_ros.node_shutdown import construct_node, init_ros, stop_signal_handling
from flight_ros.spin import spin_fast
from flight_sim.bag.gaps import GapCounter
from flight_sim.bag.schema import SchemaError
from flight_sim.bag.simclock import SimClockStamper, header_stamp_ns
from flight_sim.bag.writer import BagWriteError, BagWriter, WriterOptions
from flight_sim.nodes.analysis_params import on_set_parameters
from flight_sim.nodes.linearize_service import LinearizeWorker, linearize_answer
from flight_sim.nodes.recorder_progress import STATUS_NAME as RECEIVED_STATUS
from flight_sim.nodes.recorder_progress import FrameCounter
from flight_sim.nodes.recorder_qos import qos_from_rclpy, subscription_qos
from flight_sim.nodes.recorder_types import choose_type
from flight_sim.recorder_declarations import ANALYSIS

# rosgraph_msgs/Clock in CDR, little endian, after the 4-byte encapsulation header: int32 sec,
# uint32 nanosec.
_CLOCK_CDR = struct.Struct("<iI")

# Topics never recorded: the ROS graph's own bookkeeping.
ALWAYS_EXCLUDED = ("/parameter_events", "/rosout")
# Topics whose content is wall-clock measurement: not recorded in deterministic mode unless listed
# in ``topics``.
WALL_CLOCK_TOPICS = ("/diagnostics", "/parameter_events", "/rosout")
#: Deterministic mode: wall time between two looks at whether the samples stopped coming [s]; the
#: ``analysis: received`` status is published on the first look that finds none since the last
#: (``fly`` waits for it at the end of a run, :mod:`flight_sim.nodes.recorder_progress`).
QUIET_CHECK_PERIOD_S = 0.05


RCLError = _rclpy.RCLError
CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
STRING_TYPE = "std_msgs/msg/String"


class _Poll:
    """Awaitable that gives the executor back once (rclpy's Task resumes a pending coroutine on
    each executor pass)."""

    def __await__(self):
        yield


LINEAR_MODEL_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)


class AnalysisNode(Node):
    """See the module docstring."""

    def __init__(self, **kwargs):
        super().__init__("analysis", **kwargs)
        self._fast_subs = ()
        p = self._declare_settings()
        self.add_on_set_parameters_callback(on_set_parameters)
        self.add_post_set_parameters_callback(self._after_set_parameters)
        self.record = p["record"]
        bag = p["bag"] or f"flight_{datetime.now().strftime('%Y%m%d_%H%M%S')}"
        self.topics_param = list(p["topics"] or ())
        self.exclude_param = list(p["exclude_topics"] or ())
        self.discovery_period_s = p["discovery_period_s"]
        self.flush_period_s = p["flush_period_s"]
        self.queue_depth = p["queue_depth"]
        compression = p["compression"]
        max_file_mb = p["max_file_mb"]
        max_file_duration_s = p["max_file_duration_s"]
        self.deterministic = p["deterministic"]
        self.state_topic = p["state_topic"]
        self.actuators_topic = p["actuators_topic"]
        self.selected = {t for t in self.topics_param if t}
        self.excluded = set(ALWAYS_EXCLUDED) | {t for t in self.exclude_param if t}
        self.error = None
        self.writer = None
        self.diag_pub = None
        self.use_sim_time = bool(self.get_parameter("use_sim_time").value)
        if self.deterministic:
            if not self.use_sim_time:
                raise ValueError(
                    "parameter deterministic=true requires use_sim_time:=true (log times must be "
                    "sim time to be the same on every run)"
                )
            self.excluded = (self.excluded | set(WALL_CLOCK_TOPICS)) - self.selected
        # deterministic: a message waits for a later clock sample however long that takes (a
        # wall-time expiry stamps with a stale clock when the recorder's /clock queue lags under
        # load)
        self.stamper = SimClockStamper(max_hold_ns=2**62 if self.deterministic else int(0.5e9))
        if self.use_sim_time:
            # our own /clock subscription, created before any recording subscription so that it is
            # served first when both are ready (spin_fast and rclpy's executor go in creation
            # order)
            self.create_subscription(ClockMsg, "/clock", self._on_clock, 100)
        self.subs = {}  # (topic, type) -> Subscription, or None when refused
        self.gaps = GapCounter()
        self._pub_counts = {}  # (topic, type) -> publishers in the graph (last discovery pass)
        self._gaps_logged = {}  # (topic, type) -> lost samples already logged
        self._clashes = {}  # topic -> (type recorded, types refused), when several
        self._recorded_type = {}  # topic -> the type subscribed
        self._subscribe_failed = set()  # (topic, type) whose subscription rmw refused (logged)
        # started (and warmed) with the vehicle given at start, else when one is set: a recorder
        # never asked for a linear model runs no worker.  Not in deterministic mode (fly's
        # scenario recordings, which never ask): there the ~2 s of CPU of its imports would go to
        # the lockstep run; it starts at the first request instead.
        self.worker = LinearizeWorker(
            p["vehicle"] or "", start=bool(p["vehicle"]) and not self.deterministic
        )
        self.received = 0
        # deterministic: frames received per topic, reported when the samples stop coming
        self.frames = FrameCounter()
        self._received_at_check = -1
        self._last_state = None
        self._last_controls = {}
        self.linear_model_topic = self.resolve_topic_name("~/linear_model")
        self.excluded.add(self.linear_model_topic)  # written directly, see _publish_document
        self.model_pub = self.create_publisher(String, "~/linear_model", LINEAR_MODEL_QOS)
        self.srv = self.create_service(Trigger, "~/linearize", self._on_linearize)
        self._worker_logged = False
        self.create_timer(0.5, self._poll_worker, clock=Clock(clock_type=ClockType.STEADY_TIME))
        if self.record:
            options = WriterOptions(
                compression=compression,
                max_file_bytes=int(max_file_mb * 1e6),
                max_file_duration_ns=int(max_file_duration_s * 1e9),
                deterministic=self.deterministic,
            )
            try:
                self.writer = BagWriter(bag, options)
            except BagWriteError as exc:
                self._fail(exc)
                return
            self.writer.add_topic(
                self.linear_model_topic, STRING_TYPE, [qos_from_rclpy(LINEAR_MODEL_QOS)]
            )
            # deterministic: at once (fly waits for the match status); else at the first status
            # to report, so that a recording with nothing to report has no /diagnostics topic of
            # its own
            if self.deterministic:
                self.diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
                self.create_timer(
                    QUIET_CHECK_PERIOD_S,
                    self._report_when_quiet,
                    clock=Clock(clock_type=ClockType.STEADY_TIME),
                )
            steady = Clock(clock_type=ClockType.STEADY_TIME)
            self.create_timer(self.discovery_period_s, self._discover, clock=steady)
            self.create_timer(self.flush_period_s, self._flush, clock=steady)
            self.get_logger().info(f"recording into {Path(bag).resolve()}")
            self._discover()
        self._subscribe_state()

    def _declare_settings(self):
        """Declare every parameter from :data:`flight_sim.recorder_declarations.ANALYSIS`;
        ``{name: value}`` checked by the declarations (None = not given; SettingError, a
        ValueError, on refusal).  The ``~/linearize`` parameters are read again at each request."""
        out = {}
        parameters.accept_integers_for_doubles(self)  # `-p flush_period_s:=2` is a double
        for setting in ANALYSIS:
            value = parameters.declare(
                self,
                setting.param,
                setting.param_default(),
                parameters.descriptor_from_setting(setting),
            ).value
            value = setting.from_param(value)
            out[setting.name] = None if value is None else setting.check(value)
        return out

    # -- recording ------------------------------------------------------------------------------
    def fast_subscriptions(self):
        """Every subscription of the node in creation order (our own ``/clock`` first), for
        :func:`flight_ros.spin.spin_fast`: the same tuple until discovery adds one."""
        subs = tuple(self.subscriptions)
        if subs != self._fast_subs:
            self._fast_subs = subs
        return self._fast_subs

    def _wanted(self, topic):
        if topic in self.excluded:
            return False
        return not self.selected or topic in self.selected

    def _discover(self):
        if self.writer is None or self.error is not None:
            return
        for topic, types in self.get_topic_names_and_types():
            if not self._wanted(topic):
                continue
            pubs = self.get_publishers_info_by_topic(topic)
            if len(types) > 1:
                self._resolve_clash(topic, types, pubs)
            else:
                self._discover_type(topic, types[0], pubs)
        self._report_gaps()
        self._publish_status()

    def _resolve_clash(self, topic, types, pubs):
        """Publishers of several types on ``topic``: record the one
        :func:`flight_sim.nodes.recorder_types.choose_type` picks, refuse the others, say so."""
        me = (self.get_name(), self.get_namespace())
        endpoints = dict.fromkeys(types, 0)
        for info in [*pubs, *self.get_subscriptions_info_by_topic(topic)]:
            if info.topic_type in endpoints and (info.node_name, info.node_namespace) != me:
                endpoints[info.topic_type] += 1
        current = self._recorded_type.get(topic)
        chosen = choose_type(topic, endpoints, current)
        if current is not None and current != chosen:
            sub = self.subs.pop((topic, current), None)
            if sub is not None:
                self.destroy_subscription(sub)
            del self._recorded_type[topic]
        self._discover_type(topic, chosen, pubs)
        refused = sorted(t for t in types if t != chosen)
        report = (chosen, tuple(refused))
        if self._clashes.get(topic) != report:
            self._clashes[topic] = report
            self.get_logger().warning(
                f"{topic} has publishers of {len(types)} types: recording {chosen}"
                + (f" (switched from {current})" if current not in (None, chosen) else "")
                + ", refusing "
                + ", ".join(
                    f"{t} ({sum(1 for i in pubs if i.topic_type == t)} publishers)"
                    for t in refused
                )
            )

    def _discover_type(self, topic, type_name, pubs):
        """Subscribe to ``topic`` with ``type_name`` if a publisher of that type is in ``pubs``
        (the graph's publisher infos of the topic) and it is not subscribed yet."""
        key = (topic, type_name)
        offered = [i.qos_profile for i in pubs if i.topic_type == type_name]
        self._pub_counts[key] = len(offered)
        if self.subs.get(key) is not None:
            if self.deterministic and offered:
                # publishers found after the subscription (a node that started later): the longest
                # list seen is stored, so that it does not depend on discovery timing
                self.writer.update_topic_qos(
                    topic, [qos_from_rclpy(q) for q in offered], type_name=type_name
                )
            return
        if key in self.subs or not offered:
            return
        try:
            cls = message_class(type_name)
            self.writer.add_topic(topic, type_name, [qos_from_rclpy(q) for q in offered])
        except (ImportError, AttributeError, ValueError, SchemaError) as exc:
            self.get_logger().warning(f"not recording {topic} ({type_name}): {exc}")
            self.subs[key] = None
            return
        try:
            self.subs[key] = self.create_subscription(
                cls,
                topic,
                lambda data, info, k=key: self._on_message(k, data, info),
                subscription_qos(offered, self.queue_depth),
                raw=True,
            )
        except RCLError as exc:
            # the node still reads the topic with another type (its own /clock reader, or the
            # subscription just replaced, destroyed once the spin loop lets go of it): tried
            # again at the next discovery pass
            if key not in self._subscribe_failed:
                self._subscribe_failed.add(key)
                self.get_logger().warning(
                    f"cannot record {topic} as {type_name} yet (retried): {exc}"
                )
            return
        self._recorded_type[topic] = type_name
        self.get_logger().info(f"recording {topic} [{type_name}]")

    def _report_gaps(self):
        """New holes since the last pass: logged, and the totals put into the bag's metadata."""
        found = self.gaps.summary()
        for key, g in sorted(found.items()):
            if g.lost != self._gaps_logged.get(key, 0):
                self.get_logger().warning(
                    f"{key[0]} [{key[1]}]: {g.lost - self._gaps_logged.get(key, 0)} samples never "
                    f"received since the last report ({g.lost} in {g.gaps} gaps so far): the "
                    "recorder fell behind"
                )
                self._gaps_logged[key] = g.lost
        if found and self.writer is not None:
            self.writer.custom_data["flight_stack.gaps"] = ", ".join(
                f"{k[0]}={g.gaps} gaps/{g.lost} lost" for k, g in sorted(found.items())
            )

    def _publish_status(self):
        """``/diagnostics``: ``analysis: gaps`` once a sample was lost or a type refused (in
        deterministic mode always), ``analysis: topic types`` on a clash, ``analysis: recording``
        in deterministic mode (``fly`` waits for it).  A normal recording in which nothing goes
        wrong publishes nothing (it would record its own status)."""
        if self.writer is None:
            return
        statuses = []
        if self.deterministic or self.gaps.summary() or self._clashes:
            statuses.append(self._gaps_status())
        if self._clashes:
            statuses.append(
                DiagnosticStatus(
                    name="analysis: topic types",
                    hardware_id="analysis",
                    level=DiagnosticStatus.WARN,
                    message="topics with publishers of several types, one recorded: "
                    + ", ".join(sorted(self._clashes)),
                    values=[
                        KeyValue(key=t, value=f"recording {rec}; refused {', '.join(refused)}")
                        for t, (rec, refused) in sorted(self._clashes.items())
                    ],
                )
            )
        if self.deterministic:
            statuses.append(self._match_status())
            statuses.append(self._received_status())
        self._publish_diagnostics(statuses)

    def _publish_diagnostics(self, statuses):
        if not statuses:
            return
        if self.diag_pub is None:
            self.diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        msg = DiagnosticArray(status=statuses)
        msg.header.stamp = self.get_clock().now().to_msg()
        self.diag_pub.publish(msg)

    def _received_status(self):
        """Status ``analysis: received``: frames received per topic with a stamp
        (:mod:`flight_sim.nodes.recorder_progress`)."""
        values = self.frames.values()
        return DiagnosticStatus(
            name=RECEIVED_STATUS,
            hardware_id="analysis",
            level=DiagnosticStatus.OK,
            message=f"{len(values)} topics, {self.received} samples received",
            values=[KeyValue(key=t, value=v) for t, v in values],
        )

    def _report_when_quiet(self):
        """Deterministic mode, every :data:`QUIET_CHECK_PERIOD_S`: publish ``analysis: received``
        once no sample came since the last check and a frame was counted since the last report
        (the end of a lockstep run, or a pause of it: seconds of status traffic saved while the
        run goes on)."""
        if self.frames.changed and self.received == self._received_at_check:
            self._publish_diagnostics([self._received_status()])
        self._received_at_check = self.received

    def _gaps_status(self):
        found = self.gaps.summary()
        st = DiagnosticStatus(name="analysis: gaps", hardware_id="analysis")
        st.level = DiagnosticStatus.WARN if found else DiagnosticStatus.OK
        st.message = (
            "samples never received: "
            + ", ".join(f"{k[0]} {g.lost} in {g.gaps} gaps" for k, g in sorted(found.items()))
            if found
            else "no sample lost"
        )
        st.values = [
            KeyValue(key=k[0], value=f"{g.lost} lost in {g.gaps} gaps")
            for k, g in sorted(found.items())
        ]
        return st

    def _match_status(self):
        """Status ``analysis: recording``: matched/graph publishers per recorded topic (every
        type's subscription counted)."""
        st = DiagnosticStatus(name="analysis: recording", hardware_id="analysis")
        unmatched = []
        matched_by_topic = {}
        for (topic, _type), sub in self.subs.items():
            if sub is not None:
                matched_by_topic[topic] = (
                    matched_by_topic.get(topic, 0) + sub.get_publisher_count()
                )
        for topic in sorted(matched_by_topic):
            matched, in_graph = matched_by_topic[topic], self.count_publishers(topic)
            st.values.append(KeyValue(key=topic, value=f"{matched}/{in_graph}"))
            if matched < in_graph:
                unmatched.append(f"{topic} ({matched} of {in_graph})")
        st.level = DiagnosticStatus.WARN if unmatched else DiagnosticStatus.OK
        st.message = (
            ("publishers not matched yet: " + ", ".join(unmatched))
            if unmatched
            else f"{len(st.values)} topics, every publisher matched"
        )
        return st

    def _on_clock(self, msg, info):
        src = info.get("source_timestamp") or info.get("received_timestamp") or time.time_ns()
        for item in self.stamper.on_clock(src, msg.clock.sec * 1_000_000_000 + msg.clock.nanosec):
            self._write(*item)

    def _on_message(self, key, data, info=None):
        """One recorded sample of ``key`` = (topic, type)."""
        if self.error is not None:
            return
        self.received += 1
        info = info or {}
        self.gaps.observe(
            key, info.get("publication_sequence_number"), self._pub_counts.get(key, 1)
        )
        if self.use_sim_time:
            src = info.get("source_timestamp") or info.get("received_timestamp") or time.time_ns()
            if key == ("/clock", CLOCK_TYPE) and len(data) >= 12 and data[:2] == b"\x00\x01":
                # the recorded clock sample feeds the stamper too (our own /clock reader may have
                # missed it)
                sec, nanosec = _CLOCK_CDR.unpack_from(data, 4)
                clock_ns = sec * 1_000_000_000 + nanosec
                if self.deterministic:
                    self.frames.observe(key[0], clock_ns)
                for item in self.stamper.on_clock(src, clock_ns):
                    self._write(*item)
            elif self.deterministic:
                self.frames.observe(key[0], header_stamp_ns(key[1], data))
            # the header stamp: the log time before the first clock sample, and where clock
            # samples were lost around this message (SimClockStamper._stamp)
            header_ns = header_stamp_ns(key[1], data)
            for item in self.stamper.on_message(src, time.time_ns(), key, data, header_ns):
                self._write(*item)
        else:
            self._write(
                key, data, info.get("received_timestamp") or self.get_clock().now().nanoseconds
            )

    def _write(self, key, data, log_time_ns):
        try:
            self.writer.write(key[0], data, log_time_ns, type_name=key[1])
        except BagWriteError as exc:
            self._fail(exc)

    def _flush(self):
        if self.writer is None or self.error is not None:
            return
        for item in self.stamper.expire(time.time_ns()):
            self._write(*item)
        self._report_gaps()
        try:
            self.writer.flush()
        except BagWriteError as exc:
            self._fail(exc)

    def _fail(self, exc):
        self.error = exc
        self.get_logger().error(f"recording stopped: {exc}")
        for sub in self.subs.values():
            if sub is not None:
                self.destroy_subscription(sub)
        self.subs = {t: None for t in self.subs}

    def _closing_logger(self):
        """The node's logger, or after SIGINT (rclpy has shut the context down by then) a
        console-only child logger: the node's own would try to publish on /rosout and print an rcl
        error instead."""
        if self.context.ok():
            return self.get_logger()
        return rclpy.logging.get_logger(f"{self.get_name()}.bag")

    def close(self):
        """Close the bag (final summary + metadata.yaml); returns the process exit status."""
        self.worker.close()
        if self.writer is not None and self.error is None:
            for item in self.stamper.drain():
                self._write(*item)
            self._report_gaps()
        if self.writer is not None:
            try:
                self.writer.close()
            except BagWriteError as exc:
                if self.error is None:
                    self.error = exc
                self._closing_logger().error(f"closing the bag failed: {exc}")
            else:
                self._closing_logger().info(
                    f"bag closed: {self.writer.message_count} messages in {self.writer.path}"
                )
        return 1 if self.error is not None else 0

    # -- linear models ----------------------------------------------------------------------------
    def _subscribe_state(self):
        self.create_subscription(Odometry, self.state_topic, self._on_state, 10, raw=True)
        self.create_subscription(JointState, self.actuators_topic, self._on_actuators, 10)

    def _on_state(self, msg, info=None):
        self._last_state = msg  # CDR bytes (raw subscription): the worker decodes it

    def _on_actuators(self, msg, info=None):
        self._last_controls = dict(zip(msg.name, msg.position, strict=False))

    def _after_set_parameters(self, params):
        for param in params:
            if param.name == "vehicle" and param.value:
                self.worker.ensure_started(param.value)

    def _poll_worker(self):
        """Log once when the ``~/linearize`` worker has loaded its modules (then requests are
        answered within ~0.5 s, docs/bags.md)."""
        if self._worker_logged or not self.worker.started:
            return
        self.worker.poll()
        if self.worker.ready is not None:
            self._worker_logged = True
            pid, nice = self.worker.ready
            self.get_logger().info(f"linearize worker ready (pid {pid}, nice {nice})")

    async def _on_linearize(self, request, response):
        """Hand the request to the worker process and wait for its answer without blocking the
        executor (each pass polls for at most 1 ms)."""
        request_args = (
            self.get_parameter("vehicle").value,
            self.get_parameter("trim").value,
            self.get_parameter("form").value,
            self._last_state,
            dict(self._last_controls),
        )
        if not request_args[0]:
            answer = linearize_answer(*request_args)  # refused at once: no vehicle
        else:
            while self.worker.busy:  # one request at a time: a second caller waits its turn
                await _Poll()
            self.worker.submit(*request_args)
            while not self.worker.done(timeout_s=0.001):
                await _Poll()
            answer = self.worker.answer()
        response.success, response.message = answer.ok, answer.text
        if answer.ok:
            self._publish_document(answer.text)
        elif answer.failed:
            self.get_logger().error(f"~/linearize: {answer.text}")
        else:
            self.get_logger().warning(f"~/linearize refused: {answer.text}")
        return response

    def _publish_document(self, text):
        msg = String(data=text)
        self.model_pub.publish(msg)
        if self.writer is not None and self.error is None:
            try:
                self.writer.write(
                    self.linear_model_topic,
                    serialize_message(msg),
                    self.get_clock().now().nanoseconds,
                )
                self.writer.flush()
            except BagWriteError as exc:
                self._fail(exc)


def main(args=None):
    """Run the node until SIGINT/SIGTERM (status 0) or a write error (status 1); 2 = bad
    parameters."""
    if not init_ros(args, "analysis"):
        return 2
    status = 0
    node = None
    try:
        node = construct_node(AnalysisNode)
        # SingleThreadedExecutor: rclpy's EventsExecutor cannot hand MessageInfo to raw callbacks
        executor = SingleThreadedExecutor()
        executor.add_node(node)

        def write_failed():
            return node.error is not None and node.record

        if (
            os.environ.get("FLIGHT_STACK_FAST_SPIN", "1") == "0"
        ):  # rclpy's executor alone, as the other nodes
            while rclpy.ok() and not write_failed():
                executor.spin_once(timeout_sec=0.2)
        elif not write_failed():
            # the subscriptions on a short wait set, each ready one drained; timers and services
            # every 20 ms (rclpy's executor alone: ~0.7 ms of CPU per sample, 0.8 of a core for the
            # 747 soak's 1,100/s)
            spin_fast(node, executor, node.fast_subscriptions, drain=True, stop=write_failed)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, ParameterException) as exc:
        # a value refused by its declaration: by the descriptor's range (rclpy) or Setting.check
        print(f"analysis: cannot start: {exc}", file=sys.stderr)
        status = 2
    except Exception:
        if rclpy.ok():
            raise
        # SIGINT/SIGTERM shut the context down while the executor was building its wait set
        # (RCLError "the given context is not valid"): a clean stop, the bag is closed below as for
        # any other
    finally:
        # before anything is destroyed (rclpy's signal thread; see node_shutdown)
        stop_signal_handling()
        if node is not None:
            status = node.close() or status
            node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())
