"""The scenario's setpoints on the sim clock: which changed at a frame, publishing them, waiting
for the acks.

Setpoints are published reliable and transient-local (depth 1), so a late subscriber still gets the
present value.  In lockstep each publication waits until every subscriber has acknowledged it
(``wait_for_all_acked``): the setpoints then sit in the controllers' queues before the simulator
can publish the state they apply to (module docstring of :mod:`flight_apps.fly`).
"""

import numpy as np
from geometry_msgs.msg import PointStamped, Vector3Stamped
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64

from flight_ros import ros_convert as rc

#: Wall time a setpoint publication may take to be acknowledged by every subscriber [s].
ACK_TIMEOUT_S = 5.0

#: Message class of each scenario ``msg_type``.
MESSAGE_TYPES = {"float64": Float64, "point": PointStamped, "vector3": Vector3Stamped}


class SetpointPublisher:
    """One publisher per setpoint of the scenario on ``node``; remembers the last value sent of
    each."""

    def __init__(self, node, setpoints, lockstep, err):
        qos = QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=1,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        self.lockstep = lockstep
        self.err = err
        self.ack_timeout = Duration(seconds=ACK_TIMEOUT_S)
        self.pubs = [
            (
                s,
                node.create_publisher(MESSAGE_TYPES[s.msg_type], s.topic, qos),
                MESSAGE_TYPES[s.msg_type],
            )
            for s in setpoints
        ]
        self.setpoints = list(setpoints)
        self.offsets = None  # {setpoint name: offsets}, from the first complete sample
        self.last_sent = {}

    def set_offsets(self, signals):
        """Offsets of the relative setpoints from the first complete sample's ``signals`` (later
        calls: no-op)."""
        if self.offsets is None:
            self.offsets = {s.name: s.offsets(signals) for s in self.setpoints}

    def topics(self):
        return [s.topic for s in self.setpoints]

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

    def publish(self, t_ns, changes=None):
        """Publish ``changes`` (default: every setpoint whose value at ``t_ns`` changed); in
        lockstep wait until every subscriber acknowledged them (reliable QoS), so that they sit in
        the controllers' queues before the simulator can publish the state they apply to."""
        if changes is None:
            changes = self.changes(t_ns)
        sent = []
        for s, pub, cls, v in changes:
            self.last_sent[s.name] = v
            m = cls()
            if s.msg_type == "float64":
                m.data = float(v[0])
            else:
                rc.set_stamp(m.header.stamp, t_ns)
                m.header.frame_id = s.frame_id
                tgt = m.point if s.msg_type == "point" else m.vector
                tgt.x, tgt.y, tgt.z = (float(e) for e in v)
            pub.publish(m)
            sent.append((s, pub))
        if self.lockstep:
            for s, pub in sent:
                if not pub.wait_for_all_acked(self.ack_timeout):
                    print(
                        f"fly: setpoint {s.topic} not acknowledged within {ACK_TIMEOUT_S:g} s",
                        file=self.err,
                    )
