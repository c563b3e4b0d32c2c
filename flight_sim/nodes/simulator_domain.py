"""One simulator per ROS domain: the simulator node's check for another simulator or another
``/clock`` source beside it (docs/topics.md, "One simulator per domain"; issue 18).

Two simulators in one domain spoil each other silently: both publish ``/clock`` (it went backwards
on 300 of 600 samples), the controllers answer both, and each run's verdict is wrong.  Every
:data:`CHECK_PERIOD_S` the simulator therefore

1. asks the graph for the other publishers of ``/clock`` and of its ``odom`` topic and for other
   nodes with its own name and namespace, and **warns** (log and ``/diagnostics``, status
   ``simulator: domain``) while any is listed.  The graph alone cannot be trusted to refuse: a
   simulator killed with SIGKILL stays listed until its DDS participant lease runs out (20 s with
   Fast DDS's default), and restarting a crashed simulator at once is a legitimate use;
2. watches ``/clock`` itself, with a subscription on a hidden helper node that no executor spins
   (its samples are taken here, once per check, never on the frame path), and **refuses** to run
   on when another writer's samples arrive: the run stops (nothing more is published), the reason
   is logged and published, and :data:`LINGER_S` later the node exits with status 2 (the
   environment is wrong, as for a node that cannot start).
   The newcomer goes: a simulator younger than :data:`YOUNG_S` refuses at the first check that
   finds :data:`REFUSE_AFTER_FOREIGN` foreign samples; an older one reports the intrusion (ERROR)
   and refuses only if it persists for :data:`PERSIST_CHECKS` checks in a row (a second clock that
   does not stop by itself, e.g. ``replay`` or a simulator without this check).  So a careless
   second start into a running domain stops within about a second and the run already there
   goes on with a report of it; two simulators started together may both stop.

Telling our own ``/clock`` samples from another's: DDS numbers every writer's samples 1, 2, 3, …
(the RTPS sequence number, in ``MessageInfo.publication_sequence_number``) and stamps them with the
writer's wall clock (``source_timestamp``, CLOCK_REALTIME).  :class:`ClockRecord` keeps, for the
last :data:`ClockRecord.SIZE` publications of our writer, the sequence number, the value and the
wall-clock interval around the ``publish`` call; a sample is ours only if all three match.  A
second simulator's samples match neither (two deterministic runs may publish equal values with
equal numbers, but not within the same microseconds).  rclpy 7.1 (Jazzy) gives a callback no
publisher GID (its MessageInfo holds the two timestamps and two sequence numbers only), which is
why the sample's origin is established this way.
"""

import os
import time
from array import array

from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

#: Wall time between two checks [s].  A graph query costs ~0.2-1 ms; once a second keeps it out
#: of the way of the real-time frame loop.
CHECK_PERIOD_S = 1.0
#: Samples from another writer of /clock after which a young simulator refuses to run on.
REFUSE_AFTER_FOREIGN = 3
#: Wall time since start [s] within which a simulator counts as the newcomer.
YOUNG_S = 5.0
#: Checks in a row with foreign /clock samples after which an older simulator refuses too.
PERSIST_CHECKS = 3
#: Exit status of a simulator that refused to run on.
EXIT_REFUSED = 2
#: Wall time [s] a refusing simulator stays in the graph, halted (publishing nothing), before it
#: exits: the other simulator sees it there and reports it (its own check runs once a second,
#: and discovery takes a moment).
LINGER_S = 2.0

_WATCH_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=20, reliability=ReliabilityPolicy.BEST_EFFORT
)


class ClockRecord:
    """The last :attr:`SIZE` ``/clock`` publications of this process's writer: sequence number,
    value [ns] and the wall-clock interval [ns, CLOCK_REALTIME] around the ``publish`` call."""

    SIZE = 4096

    def __init__(self):
        self.count = 0  # samples written so far = the sequence number of the last one
        self._seq = array("q", bytes(8 * self.SIZE))
        self._t_ns = array("q", bytes(8 * self.SIZE))
        self._before = array("q", bytes(8 * self.SIZE))
        self._after = array("q", bytes(8 * self.SIZE))

    def note(self, t_ns, before_ns, after_ns):
        """One more publication of value ``t_ns`` written between ``before_ns`` and
        ``after_ns``."""
        self.count += 1
        k = self.count % self.SIZE
        self._seq[k], self._t_ns[k] = self.count, t_ns
        self._before[k], self._after[k] = before_ns, after_ns

    def is_ours(self, seq, t_ns, source_ns):
        """True if (sequence number, value, source timestamp) is one of ours, False otherwise;
        None when that cannot be decided: no number or timestamp, or a number older than the
        record with a timestamp older than the record too (one of ours delivered very late, or
        not).  A number outside the record stamped while the record was written is another
        writer's (a simulator started later numbers its samples from 1)."""
        if seq is None or source_ns is None:
            return None
        if seq > self.count:
            return False
        k = seq % self.SIZE
        if self._seq[k] != seq:
            oldest = self._before[(self.count + 1) % self.SIZE if self.count >= self.SIZE else 1]
            return False if source_ns >= oldest else None
        # 1 ms of slack: the two clocks are read by different code, with their own granularity
        return (
            self._t_ns[k] == t_ns
            and self._before[k] - 1_000_000 <= source_ns <= self._after[k] + 1_000_000
        )


def clock_ns(data):
    """The value [ns] of a serialized rosgraph_msgs/Clock (CDR: 4-byte encapsulation, int32 sec,
    uint32 nanosec), or None."""
    if len(data) < 12 or data[0:2] not in (b"\x00\x01", b"\x00\x00"):
        return None
    order = "little" if data[1] == 1 else "big"
    sec = int.from_bytes(data[4:8], order, signed=True)
    nsec = int.from_bytes(data[8:12], order)
    return sec * 1_000_000_000 + nsec


class DomainWatch:
    """The checks of the module docstring for ``node`` (a :class:`SimulatorNode`), whose frame
    publisher notes its /clock publications in ``record`` (:class:`ClockRecord`)."""

    def __init__(self, node, record, odom_topic):
        self.node = node
        self.record = record
        self.odom_topic = odom_topic
        self.foreign = 0  # samples of another /clock writer seen so far
        self.foreign_checks = 0  # checks in a row that found some
        self.started_s = time.monotonic()
        self.others = ()  # what the last graph query listed
        self.refused = None  # the refusal message, once refused
        self._last_warning = None
        self._watch = Node(
            f"_{node.get_name()}_clock_watch",
            namespace=node.get_namespace(),
            context=node.context,
            use_global_arguments=False,
            enable_rosout=False,
            start_parameter_services=False,
        )
        self._sub = self._watch.create_subscription(
            Clock, "/clock", self._never_called, _WATCH_QOS, raw=True
        )

    @staticmethod
    def _never_called(msg, info):
        """No executor spins the watch node; :meth:`check` takes its samples."""

    def destroy(self):
        self._watch.destroy_node()

    def graph_others(self):
        """Descriptions of the other /clock and odom publishers and of other nodes with this
        node's name, from the graph (sorted, unique)."""
        node = self.node
        me = (node.get_name(), node.get_namespace())
        out = set()
        for topic in ("/clock", self.odom_topic):
            mine = 0
            for info in node.get_publishers_info_by_topic(topic):
                who = (info.node_name, info.node_namespace)
                if who == me:
                    mine += 1
                else:
                    out.add(f"{_full(*who)} publishes {topic}")
            if mine > 1:
                out.add(f"another node named {_full(*me)} publishes {topic}")
        same = sum(1 for n in node.get_node_names_and_namespaces() if tuple(n) == me)
        if same > 1:
            out.add(f"{same} nodes are named {_full(*me)}")
        return tuple(sorted(out))

    def take_foreign(self):
        """Take the watch subscription's samples; returns how many came from another writer."""
        n = 0
        handle = self._sub.handle
        with handle:
            for _ in range(_WATCH_QOS.depth * 4):
                taken = handle.take_message(Clock, True)
                if taken is None:
                    break
                data, info = taken
                ours = self.record.is_ours(
                    info.get("publication_sequence_number"),
                    clock_ns(data),
                    info.get("source_timestamp"),
                )
                if ours is False:
                    n += 1
        return n

    def check(self):
        """One check; returns ``(warning, refusal)``: a warning text while the graph lists another
        source or its samples arrive (None else), and the refusal text once the simulator must
        stop (None else)."""
        if self.refused:
            return None, self.refused
        self.others = self.graph_others()
        new = self.take_foreign()
        self.foreign += new
        self.foreign_checks = self.foreign_checks + 1 if new else 0
        try:
            domain = str(self.node.context.get_domain_id())
        except Exception:  # the message must not fail on it
            domain = os.environ.get("ROS_DOMAIN_ID", "0")
        listed = "; ".join(self.others) or "not in the graph yet"
        warning = None
        if self.others or new:
            warning = (
                f"another /clock source in ROS_DOMAIN_ID {domain}: {listed}"
                + (f" ({new} of its /clock samples in the last check)" if new else "")
                + ". Two simulators in one domain corrupt each other's runs: give each run its "
                "own ROS_DOMAIN_ID (a process killed a moment ago stays listed until its DDS "
                "lease ends, ~20 s)"
            )
        young = time.monotonic() - self.started_s < YOUNG_S
        if (young and self.foreign >= REFUSE_AFTER_FOREIGN) or (
            self.foreign_checks >= PERSIST_CHECKS
        ):
            self.refused = (
                f"refusing to run on: {self.foreign} /clock samples from another publisher in "
                f"ROS_DOMAIN_ID {domain} ({listed}); two clocks in one domain corrupt both runs: "
                "give each run its own ROS_DOMAIN_ID"
            )
            return warning, self.refused
        return warning, None

    def warning_is_new(self, warning):
        """True if ``warning`` differs from the last one reported (log it then; /diagnostics
        carries it at every publication)."""
        new = warning != self._last_warning
        self._last_warning = warning
        return new and warning is not None


def _full(name, namespace):
    return f"{namespace.rstrip('/')}/{name}"


def wall_ns():
    """CLOCK_REALTIME [ns], the clock of DDS source timestamps."""
    return time.time_ns()
