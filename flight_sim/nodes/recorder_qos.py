"""The recorder's subscription QoS: the publishers' offered QoS as stored in the bag
(:class:`flight_sim.bag.schema.QosProfile`) and the adaptive subscription QoS of
``ros2 bag record`` (:mod:`flight_sim.nodes.analysis_node`).
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from flight_sim.bag.schema import DURATION_INFINITE_NS, QosProfile


def _duration_ns(d):
    ns = int(getattr(d, "nanoseconds", 0))
    return DURATION_INFINITE_NS if ns >= DURATION_INFINITE_NS or ns < 0 else ns


def qos_from_rclpy(q):
    """rclpy QoSProfile (offered QoS from the graph) →
    :class:`flight_sim.bag.schema.QosProfile`."""

    def name(policy):
        return policy.name.lower() if policy is not None else "unknown"

    return QosProfile(
        history=name(q.history),
        depth=int(q.depth),
        reliability=name(q.reliability),
        durability=name(q.durability),
        deadline_ns=_duration_ns(q.deadline),
        lifespan_ns=_duration_ns(q.lifespan),
        liveliness=name(q.liveliness),
        liveliness_lease_duration_ns=_duration_ns(q.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(q.avoid_ros_namespace_conventions),
    )


def subscription_qos(offered, depth):
    """Adaptive QoS, as ``ros2 bag record``: reliable/transient-local only when every publisher
    is."""
    reliable = bool(offered) and all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
    latched = bool(offered) and all(
        q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered
    )
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )
