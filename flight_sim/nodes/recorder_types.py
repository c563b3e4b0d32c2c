"""Which type the recorder records when a topic's publishers disagree (issue 18 item 8).

One DDS participant cannot hold one topic name with two types (rmw refuses the second
subscription: "Failed to create subscription: invalid allocator"), so the recorder, like
``ros2 bag record``, records one type per topic at a time, and says which type it refused.  The
type recorded is, in this order:

1. the standard type of a ROS topic (``/clock``: ``rosgraph_msgs/msg/Clock``, ``/tf``,
   ``/tf_static``, ``/diagnostics``, ``/rosout``, ``/parameter_events``): a ``std_msgs/String``
   publisher on ``/clock`` is not the clock;
2. the type with the most endpoints of other nodes (publishers and subscribers: the simulator
   subscribes to ``actuator_cmd`` as ``sensor_msgs/JointState``, an impostor's String publisher
   has no reader);
3. the type already recorded (no switch on a tie), then the name.

A switch (the better type appears after the recorder subscribed to another one) ends the old
subscription and starts the new one; the bag keeps both channels (one per type), the refused
type's with what was recorded before the switch.
"""

#: Topics whose type ROS fixes.
STANDARD_TYPES = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/rosout": "rcl_interfaces/msg/Log",
    "/parameter_events": "rcl_interfaces/msg/ParameterEvent",
}


def choose_type(topic, endpoints, current=None):
    """The type to record on ``topic`` given ``endpoints`` = {type: endpoints of other nodes}
    (module docstring) and the ``current`` type recorded (or None)."""
    types = sorted(endpoints)
    standard = STANDARD_TYPES.get(topic)
    if standard in endpoints:
        return standard
    return max(types, key=lambda t: (endpoints[t], t == current, [-ord(c) for c in t]))
