"""Message classes by their ROS type name, for the nodes that meet types at run time (the recorder,
which subscribes to whatever topics it discovers, and replay, which publishes what a bag holds).
Free of heavy imports (numpy, numba), like :mod:`flight_ros.node_shutdown`."""

import importlib


def message_class(type_name):
    """``'geometry_msgs/msg/Pose'`` → the generated Python class (ImportError/AttributeError if
    absent)."""
    pkg, ns, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{ns}"), name)
