"""The scenario's setpoints on the sim clock: which changed at a frame, publishing them, waiting
for the acks.

Setpoints are published reliable and transient-local (depth 1,
:data:`flight_ros.qos.SETPOINT_PUB_QOS`); the controllers subscribe volatile, so in lockstep frame
0 waits until every subscription is matched (:meth:`SetpointPublisher.unmatched`), and in real time
a subscription matched later gets the present values again.  In lockstep each publication waits
until every subscriber has acknowledged it (``wait_for_all_acked``): the setpoints then sit in the
controllers' queues before the simulator can publish the state they apply to (module docstring of
:mod:`flight_apps.fly`).
"""

import numpy as np
from geometry_msgs.msg import PointStamped, Vector3Stamped
from rclpy.duration import Duration
from rclpy.event_handler import PublisherEventCallbacks
from std_msgs.msg import Float64

from flight_ros import ros_convert as rc
from flight_ros.qos import SETPOINT_PUB_QOS

#: Wall time a setpoint publication may take to be acknowledged by every subscriber [s].
ACK_TIMEOUT_S = 5.0

#: Message class of each scenario ``msg_type``.
MESSAGE_TYPES = {"float64": Float64, "point": PointStamped, "vector3": Vector3Stamped}


class SetpointPublisher:
    """One publisher per setpoint of the scenario on ``node``; remembers the last value sent of
    each."""

    def __init__(self, node, setpoints, lockstep, err):
        qos = SETPOINT_PUB_QOS
        self.lockstep = lockstep
        self.err = err
        self.ack_timeout = Duration(seconds=ACK_TIMEOUT_S)
        self.pubs = [
            (
                s,
                node.create_publisher(
                    MESSAGE_TYPES[s.msg_type],
                    s.topic,
                    qos,
                    # real time: a controller matched after the last publication gets it again
                    # (lockstep waits for the matches before frame 0 instead)
                    event_callbacks=None if lockstep else self._on_matched(s),
                ),
                MESSAGE_TYPES[s.msg_type],
            )
            for s in setpoints
        ]
        self.setpoints = list(setpoints)
        self.offsets = None  # {setpoint name: offsets}, from the first complete sample
        self.last_sent = {}
        self.last_message = {}  # {setpoint name: the message last published}

    def set_offsets(self, signals):
        """Offsets of the relative setpoints from the first complete sample's ``signals`` (later
        calls: no-op)."""
        if self.offsets is None:
            self.offsets = {s.name: s.offsets(signals) for s in self.setpoints}

    def topics(self):
        return [s.topic for s in self.setpoints]

    def unmatched(self, node):
        """The setpoint topics not yet matched with every subscription the graph shows (at least
        one): the controllers subscribe volatile (:mod:`flight_ros.qos`), so a value published
        before DDS has matched a subscription would never reach it."""
        out = []
        for s, pub, _cls in self.pubs:
            in_graph = node.count_subscribers(s.topic)
            if in_graph < 1 or pub.get_subscription_count() < in_graph:
                out.append(f"a matched subscriber on {s.topic}")
        return out

    def changes(self, t_ns):
        """[(spec, publisher, class, value)] of the setpoints whose value at ``t_ns`` differs from
        the last sent."""
        if self.offsets is None:
            return []
        t_s = t_ns * 1e-9
        out = []
        for s, pub, cls in self.pubs:
            v = s.value_at(t_s, self.offsets[s.name])
            last = self.last_sent.get(s.name)
            if last is None or not np.array_equal(last, v):
                out.append((s, pub, cls, v))
        return out

    @staticmethod
    def _message(s, cls, v, t_ns):
        m = cls()
        if s.msg_type == "float64":
            m.data = float(v[0])
        else:
            rc.set_stamp(m.header.stamp, t_ns)
            m.header.frame_id = s.frame_id
            tgt = m.point if s.msg_type == "point" else m.vector
            tgt.x, tgt.y, tgt.z = (float(e) for e in v)
        return m

    def _on_matched(self, spec):
        def cb(info):
            m = self.last_message.get(spec.name)
            if info.current_count_change > 0 and m is not None:
                for s, pub, _cls in self.pubs:
                    if s is spec:
                        pub.publish(m)

        return PublisherEventCallbacks(matched=cb)

    def publish(self, t_ns, changes=None):
        """Publish ``changes`` (default: every setpoint whose value at ``t_ns`` changed); in
        lockstep wait until every subscriber acknowledged them (reliable QoS), so that they sit in
        the controllers' queues before the simulator can publish the state they apply to."""
        if changes is None:
            changes = self.changes(t_ns)
        sent = []
        for s, pub, cls, v in changes:
            self.last_sent[s.name] = v
            m = self._message(s, cls, v, t_ns)
            self.last_message[s.name] = m
            pub.publish(m)
            sent.append((s, pub))
        if self.lockstep:
            for s, pub in sent:
                if not pub.wait_for_all_acked(self.ack_timeout):
                    print(
                        f"fly: setpoint {s.topic} not acknowledged within {ACK_TIMEOUT_S:g} s",
                        file=self.err,
                    )
