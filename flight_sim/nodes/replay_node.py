"""``replay BAG``: play a recorded bag with its recorded timing, publishing ``/clock`` from the
bag.
Size: the node that plays a bag (timing, clock, lockstep compare, type and payload checks) and
its main, one command; its options, progress line, bag reading and command comparison are already
in replay_options / replay_progress / flight_sim.bag.reader / flight_sim.bag.compare.

Usage::

    replay BAG [--rate R] [--start-offset S] [--duration S] [--loop] [--topics T [T ...]]
               [--exclude T [T ...]] [--remap /OLD=/NEW ...] [--no-clock]
               [--wait-for-subscribers [TIMEOUT_S] [--wait-for T ...]]
               [--compare-command TOPIC [--tolerance TOL] [--report FILE] [--lockstep TRIGGER]]
               [--progress auto|never] [--ros-args ...]

Options are parsed and checked in :mod:`flight_sim.nodes.replay_options` (finite, in range, one
line naming the option); the progress line is :mod:`flight_sim.nodes.replay_progress`.

A bag is untrusted input.  Message types are resolved only against the ROS interface packages
installed here (:func:`flight_ros.messages.message_class`, the ament index), never imported by
a name from the file: a topic of an unknown type is not played (one line says so), and one named
by ``--topics``, ``--compare-command`` or ``--lockstep`` is an error.  A recorded message that
does not deserialize as its type is not published (a subscriber's middleware would drop it
without a word), and is counted and reported as damage (exit 3).

Stopping: SIGINT or SIGTERM ends the replay within ~50 ms, also in a long gap between log times
(the waits are slices that check the ROS context, which rclpy's signal handler shuts down).

Timing: message k is published at wall time ``t_start + (log_time_k − log_time_0 − S) / R`` (log
time = receive time when it was recorded).  ``/clock`` (rosgraph_msgs/Clock) carries the log
time of the message(s) it precedes, so nodes running with ``use_sim_time`` see the recorded clock
(a recorded ``/clock`` topic is not replayed: the synthesized one replaces it).

Clock/data ordering: every message is preceded by a ``/clock`` sample with its log time (messages
with equal log times share one).  The analysis node stamps by DDS source timestamps
(:mod:`flight_sim.bag.simclock`), so a re-recording with ``use_sim_time`` reproduces the log times
exactly whatever the delivery order.  A subscriber that instead reads its node clock inside a data
callback may see the previous clock value, because DDS does not order samples across topics; for
it, ``--clock-lead-ms L`` keeps L of wall time between a message, the next clock sample and the
messages it stamps, and ``--clock-group-ms G`` lets messages within G of log time share a clock
value (at most one clock value per 2 L of wall time, so a dense bag then plays slower than real
time).

Compare mode (``--compare-command TOPIC``): the recorded messages on TOPIC are *not* played; a live
controller (started by the caller, with ``use_sim_time``) receives the recorded states and clock,
and its commands on TOPIC are collected and compared with the recorded ones (see
:mod:`flight_sim.bag.compare`).  A JSON report is printed on stdout (and written to ``--report``).

``--lockstep TRIGGER`` makes the comparison independent of machine load: after each message on the
trigger topic (the simulator's last state topic of a frame, ``/odom``) the replay waits for the
live command stamped with that frame (up to ``--lockstep-timeout``) before it goes on, as the
simulator does in lockstep; a controller that does not answer every frame costs one timeout per
frame it skips.

A damaged or truncated bag: every readable message is played, then the damage is reported on
stderr (file and reason).

Exit status: 0 = played to the end (and, in compare mode, commands within ``--tolerance``), or
stopped by SIGINT/SIGTERM; 2 = bad arguments, unreadable bag, or nothing in it of an installed
type; 3 = bag damaged (what was readable was played; undecodable messages count as damage);
4 = compare mode found differences above the tolerance or nothing to compare.
"""

import json
import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rclpy.utilities import remove_ros_args
from rosgraph_msgs.msg import Clock

from flight_ros.messages import UnknownMessageType, message_class
from flight_ros.node_shutdown import (
    construct_node,
    init_ros,
    ros_args_error_text,
    stop_signal_handling,
)
from flight_sim.bag.compare import compare_commands, flatten
from flight_sim.bag.reader import BagReader, BagReadError
from flight_sim.nodes.replay_options import parse_args
from flight_sim.nodes.replay_progress import Progress

#: Longest single sleep or spin while waiting for a message's wall time [s]: the stop latency.
WAIT_SLICE_S = 0.05


def qos_for(topic_info):
    """Publisher QoS from the first offered profile recorded for the topic."""
    q = topic_info.qos[0] if topic_info.qos else None
    depth = max(1, q.depth) if q is not None and q.history == "keep_last" else 100
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.BEST_EFFORT
        if q is not None and q.reliability == "best_effort"
        else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL
        if q is not None and q.durability == "transient_local"
        else DurabilityPolicy.VOLATILE,
    )


def message_to_dict(msg):
    """A generated ROS message → nested dict of its fields (arrays as lists)."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {
            name: message_to_dict(getattr(msg, name)) for name in msg.get_fields_and_field_types()
        }
    if isinstance(msg, (str, bytes, bool, int, float)):
        return msg
    try:
        return [message_to_dict(v) for v in msg]
    except TypeError:
        return msg


def command_key(msg):
    """``(header.stamp [ns], header.frame_id)`` of a command, or None without a header.

    The frame id is part of the key because several controllers answer the same state on one
    command topic (the lockstep protocol: ``frame_id`` = the controller's name)."""
    header = getattr(msg, "header", None)
    if header is None:
        return None
    return (header.stamp.sec * 1_000_000_000 + header.stamp.nanosec, header.frame_id)


class ReplayNode(Node):
    """Publishers for the played topics, ``/clock``, and (compare mode) the command
    subscription."""

    def __init__(self, reader, args):
        super().__init__("replay")
        self.args = args
        self.reader = reader
        topics = reader.topics()
        self.compare_topic = args.compare_command
        excluded = (
            set(args.exclude)
            | {"/clock"}
            | ({self.compare_topic} if self.compare_topic else set())
        )
        wanted = set(args.topics) if args.topics else None
        unknown = (wanted or set()) - set(topics)
        if unknown:
            raise ValueError(
                f"topics not in the bag: {', '.join(sorted(unknown))} "
                f"(the bag has: {', '.join(sorted(topics))})"
            )
        self.pubs = {}
        #: ``{topic: reason}`` of the topics not played because their type is not installed
        self.refused = {}
        #: ``{topic: [count, first error]}`` of recorded messages that did not deserialize
        self.undecodable = {}
        self.classes = {}
        for name, info in topics.items():
            if name in excluded or (wanted is not None and name not in wanted):
                continue
            try:
                cls = message_class(info.type_name)
            except UnknownMessageType as exc:
                if wanted is not None:
                    raise ValueError(f"--topics {name}: {exc}") from None
                self.refused[name] = str(exc)
                continue
            self.classes[name] = cls
            self.pubs[name] = self.create_publisher(cls, args.remap.get(name, name), qos_for(info))
        if self.refused and not self.pubs and not self.compare_topic:
            raise ValueError(
                "nothing to play: "
                + "; ".join(f"{t}: {reason}" for t, reason in sorted(self.refused.items()))
            )
        self.clock_pub = None if args.no_clock else self.create_publisher(Clock, "/clock", 10)
        self.played_log_s = 0.0  # log time of the last message published [s from the start]
        self.sent = 0  # messages published, over every loop
        self.live = []
        self.live_stamps = set()
        self.lockstep_timeouts = 0
        self.recorded = []
        if args.lockstep:
            if args.lockstep not in self.pubs:
                raise ValueError(
                    f"--lockstep {args.lockstep}: not a played topic (played: "
                    f"{', '.join(sorted(self.pubs))})"
                )
            self.trigger_cls = self.classes[args.lockstep]
        if self.compare_topic:
            if self.compare_topic not in topics:
                raise ValueError(f"--compare-command {self.compare_topic}: not in the bag")
            try:
                self.command_cls = message_class(topics[self.compare_topic].type_name)
            except UnknownMessageType as exc:
                raise ValueError(f"--compare-command {self.compare_topic}: {exc}") from None
            self.create_subscription(
                self.command_cls,
                args.remap.get(self.compare_topic, self.compare_topic),
                self._on_command,
                qos_for(topics[self.compare_topic]),
            )

    def _on_command(self, msg):
        key = command_key(msg)
        self.live.append((key, flatten(message_to_dict(msg))))
        if key is not None:
            self.live_stamps.add(key[0])

    def decode(self, topic, data, cls):
        """A recorded message deserialized as ``cls``, or None (counted in
        :attr:`undecodable`) when its bytes are not a valid CDR message of that type: a bag is
        untrusted, and rclpy's RMWError used to end a compare run with a traceback."""
        try:
            return deserialize_message(data, cls)
        except Exception as exc:  # rclpy raises RMWError (a RuntimeError) for bad CDR
            reason = " ".join(str(exc).split()).split(", at /")[0]  # without rmw source lines
            entry = self.undecodable.setdefault(topic, [0, reason[:160]])
            entry[0] += 1
            return None

    def _wait_for_answer(self, executor, data):
        """Lockstep compare: spin until a live command stamped like trigger message ``data``
        arrives."""
        trigger = self.decode(self.args.lockstep, data, self.trigger_cls)
        if trigger is None:
            return  # counted; no stamp to wait for
        stamp = command_key(trigger)
        if stamp is None:
            raise ValueError(
                f"--lockstep {self.args.lockstep}: the trigger messages have no header"
            )
        deadline = time.monotonic() + self.args.lockstep_timeout
        while stamp[0] not in self.live_stamps and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.01)
        if stamp[0] not in self.live_stamps:
            self.lockstep_timeouts += 1

    def wait_for_subscribers(self, executor, timeout_s):
        """Wait until every played topic has a subscriber (then up to 2 s more for a ``/clock``
        subscriber: a recorder with sim time has one, a plain controller may not)."""
        deadline = time.monotonic() + timeout_s
        if self.args.wait_for:
            unknown = [t for t in self.args.wait_for if t not in self.pubs]
            if unknown:
                raise ValueError(
                    f"--wait-for: not played: {', '.join(unknown)} (played: "
                    f"{', '.join(sorted(self.pubs))})"
                )
            pubs = [self.pubs[t] for t in self.args.wait_for]
        else:
            pubs = list(self.pubs.values())
        ok = False
        while time.monotonic() < deadline:
            if all(p.get_subscription_count() > 0 for p in pubs):
                ok = True
                break
            executor.spin_once(timeout_sec=0.05)
        if not ok:
            missing = [p.topic_name for p in pubs if p.get_subscription_count() == 0]
            self.get_logger().warning(
                f"no subscriber after {timeout_s} s on: {', '.join(missing)}; playing anyway"
            )
        if self.clock_pub is not None:
            clock_deadline = min(deadline, time.monotonic() + 2.0)
            while (
                self.clock_pub.get_subscription_count() == 0 and time.monotonic() < clock_deadline
            ):
                executor.spin_once(timeout_sec=0.05)
        time.sleep(0.2)  # matching is reported before the last discovery handshakes settle
        return ok

    def _wait_until(self, executor, t, progress=None, log_s=0.0, sent=0):
        """Wait until monotonic time ``t`` [s] in slices of at most :data:`WAIT_SLICE_S`,
        ending early (ExternalShutdownException) once the context is shut down.

        rclpy's signal handler shuts the context down on SIGINT/SIGTERM but raises nothing where
        SIGINT has no Python handler (a process started in the background of a script: SIGINT
        ignored) or for SIGTERM: one long sleep sat out a gap between log times (20 s)."""
        while True:
            if not self.context.ok():
                raise ExternalShutdownException()
            wait = t - time.monotonic()
            if wait <= 0:
                return
            if progress is not None:
                # the bag time now: the coming message's log time less the wait still ahead
                progress.update(max(self.played_log_s, log_s - wait * self.args.rate), sent)
            if self.compare_topic:
                executor.spin_once(timeout_sec=min(wait, WAIT_SLICE_S))
            else:
                time.sleep(min(wait, WAIT_SLICE_S))

    def play_once(self, executor, progress=None):
        """Play the bag once with recorded timing; returns the number of messages published.

        ``progress`` (a :class:`~flight_sim.nodes.replay_progress.Progress`) is told the log
        time played and :attr:`sent`."""
        args = self.args
        clock = Clock()
        t0 = None
        start = None
        n = 0
        last_clock = None
        pending = None  # lockstep: (log time, data) of the trigger message awaiting its answer
        lead_s = args.clock_lead_ms / 1e3
        group_ns = int(args.clock_group_ms * 1e6)
        last_data_wall = -1.0
        wanted = set(self.pubs) | ({self.compare_topic} if self.compare_topic else set())
        for m in self.reader.messages(topics=wanted, log_time_order=True):
            if t0 is None:
                t0 = m.log_time_ns + int(args.start_offset * 1e9)
                start = time.monotonic()
            if m.log_time_ns < t0:
                continue
            if args.duration is not None and m.log_time_ns >= t0 + args.duration * 1e9:
                break
            log_s = (m.log_time_ns - t0) / 1e9
            if m.topic == self.compare_topic:
                msg = self.decode(m.topic, m.data, self.command_cls)
                if msg is not None:
                    self.recorded.append((command_key(msg), flatten(message_to_dict(msg))))
                continue
            # a payload that does not deserialize as its type would be dropped silently by every
            # subscriber's middleware (measured: an rclpy subscriber got 5 of 10, no error): it is
            # counted and reported as damage instead, and not published
            if self.decode(m.topic, m.data, self.classes[m.topic]) is None:
                continue
            if pending is not None and m.log_time_ns != pending[0]:
                t_wait = time.monotonic()
                self._wait_for_answer(executor, pending[1])
                start += time.monotonic() - t_wait  # the wait does not count as lateness
                pending = None
            target = start + (m.log_time_ns - t0) / 1e9 / args.rate
            if self.clock_pub is not None and (
                last_clock is None or m.log_time_ns - last_clock >= max(group_ns, 1)
            ):
                self._wait_until(
                    executor,
                    max(target - lead_s, last_data_wall + lead_s),
                    progress,
                    log_s,
                    self.sent,
                )
                clock.clock.sec, clock.clock.nanosec = divmod(m.log_time_ns, 1_000_000_000)
                self.clock_pub.publish(clock)
                last_clock = m.log_time_ns
                target = max(target, time.monotonic() + lead_s)
            self._wait_until(executor, target, progress, log_s, self.sent)
            self.pubs[m.topic].publish(m.data)
            last_data_wall = time.monotonic()
            n += 1
            self.sent += 1
            self.played_log_s = log_s
            if progress is not None:
                progress.update(log_s, self.sent)
            if args.lockstep and m.topic == args.lockstep and pending is None:
                pending = (m.log_time_ns, m.data)  # wait once the rest of this frame is out
        if pending is not None:
            self._wait_for_answer(executor, pending[1])
        return n


def main(args=None):
    try:
        argv = remove_ros_args(sys.argv if args is None else args)[1:]
    except Exception as exc:  # rclpy's UnknownROSArgsError / RCLError: invalid --ros-args
        print(f"replay: cannot start: {ros_args_error_text(exc)}", file=sys.stderr)
        return 2
    try:
        opts = parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        reader = BagReader(opts.bag)
        reader.topics()
    except BagReadError as exc:
        print(f"replay: {exc}", file=sys.stderr)
        return 2
    # here, not at the top: ros_convert loads the numba kernels (0.5 s, ~120 MB RSS); only a replay
    # that got this far (valid bag) pays for them
    from flight_ros.ros_convert import make_executor

    if not init_ros(args, "replay"):
        return 2
    status = 0
    node = None
    progress = Progress("never")
    try:
        node = construct_node(ReplayNode, reader, opts)
        for topic, reason in sorted(node.refused.items()):
            print(f"replay: not playing {topic}: {reason}", file=sys.stderr)
        executor = make_executor()
        executor.add_node(node)
        if opts.wait_for_subscribers is not None:
            node.wait_for_subscribers(executor, opts.wait_for_subscribers)
        progress = Progress(opts.progress)  # wall time counts from the first message
        while True:
            n = node.play_once(executor, progress)
            node.get_logger().info(f"played {n} messages from {opts.bag}")
            if not opts.loop or n == 0:
                break
        if opts.compare_command:
            deadline = time.monotonic() + opts.settle
            while time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            result = compare_commands(node.recorded, node.live)
            report = {
                "bag": str(opts.bag),
                "command_topic": opts.compare_command,
                "tolerance": opts.tolerance,
                "within_tolerance": result.within(opts.tolerance),
                "lockstep_timeouts": node.lockstep_timeouts,
                **result.to_dict(),
            }
            text = json.dumps(report, indent=1)
            print(text, flush=True)
            if opts.report:
                with open(opts.report, "w") as f:
                    f.write(text + "\n")
            if not report["within_tolerance"]:
                status = 4
        else:
            time.sleep(
                0.2
            )  # let the middleware hand the last samples over before the publishers go
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as exc:
        print(f"replay: {exc}", file=sys.stderr)
        status = 2
    except Exception:
        if rclpy.ok():
            raise
        # SIGINT/SIGTERM shut the context down while a publish or a wait was under way: a clean
        # stop
    finally:
        # before anything is destroyed (rclpy's signal thread; see node_shutdown)
        stop_signal_handling()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    if node is not None and opts.progress != "never":
        progress.finish(node.played_log_s, node.sent)
    for problem in reader.problems:
        print(f"replay: damaged bag: {problem}", file=sys.stderr)
    undecodable = node.undecodable if node is not None else {}
    for topic, (count, first) in sorted(undecodable.items()):
        print(
            f"replay: damaged bag: {count} message(s) on {topic} do not deserialize as their "
            f"type, skipped (first: {first})",
            file=sys.stderr,
        )
    if (reader.problems or undecodable) and status == 0:
        status = 3
    return status


if __name__ == "__main__":
    sys.exit(main())
