"""The QoS profiles of the setpoint and command topics, in one place (docs/topics.md, "QoS").

DDS matches a publisher with a subscription only when what the publisher offers is at least what
the subscription requests (reliability: reliable ≥ best effort; durability: transient local ≥
volatile).  ``ros2 topic pub`` offers reliable + volatile (its default profile, depth 10,
ros2topic's ``add_qos_arguments(parser, 'publish', 'default')``); a latched publisher (``fly``,
``--qos-durability transient_local``) offers reliable + transient local.  A subscription that
requests **reliable + volatile** matches both, so that is what every controller's setpoint
subscriptions and the simulator's ``actuator_cmd`` subscription request.  A transient-local
subscription (what the setpoints had) refuses every volatile publisher: the README's
``ros2 topic pub /setpoint/roll ...`` never arrived.

What a volatile subscription gives up: a latched publisher's stored sample is not delivered to a
subscription that matches it *after* the sample was written (DDS hands historical data only to
transient-local readers).  The controllers make up for it: when a transient-local publisher
matches a setpoint topic before any value has arrived, the node opens a transient-local
subscription for a few seconds (``controller_setpoints.CATCH_UP_S``) that takes the latched
sample and only fills a setpoint still missing; it is short-lived because while it exists a
volatile publisher (``ros2 topic pub``) prints "requesting incompatible QoS ... DURABILITY" (the
volatile subscription still gets its messages).  A volatile publisher's messages written before
the controller matched are lost, as with any volatile topic; ``ros2 topic pub`` repeats its
message every second by default (``-r 1``), and with ``--once`` it waits for a matching
subscription before it publishes (``--wait-matching-subscriptions`` defaults to 1 then).
``fly`` waits until every setpoint subscription is matched before it publishes
(``SetpointPublisher.unmatched``).

Best-effort publishers are refused (reliability is requested because a setpoint or a lockstep
answer that is lost is not sent again); the refusal is reported by the subscriber (a warning
naming the topic and the policy, counted) and by DDS to the publisher (``ros2 topic pub`` prints
"requesting incompatible QoS").
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

#: Setpoint subscriptions of the controllers (std_msgs/Float64, geometry_msgs/PointStamped):
#: reliable + volatile, so that volatile (``ros2 topic pub``) and transient-local (latched)
#: publishers both match; depth 1 because only the latest value is used.
SETPOINT_SUB_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)

#: Setpoint publishers of the project (``fly``): reliable + transient local, depth 1 (latched:
#: also matches a transient-local subscriber of a user's own node, which then gets the present
#: value on joining).
SETPOINT_PUB_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)

#: ``actuator_cmd``, both ends (the controllers' publishers, the simulator's subscription):
#: reliable + volatile, depth 20 (one lockstep answer per participant and frame; 20 frames of
#: slack in real time).  Matches ``ros2 topic pub`` and latched publishers alike.
COMMAND_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=20,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)


def policy_text(profile):
    """``reliable, volatile, depth 1``: a profile as one line for log messages and docs."""
    return (
        f"{profile.reliability.name.lower()}, {profile.durability.name.lower()}, "
        f"depth {profile.depth}"
    )
