"""Message classes by their ROS type name, for the nodes that meet types at run time (the recorder,
which subscribes to whatever topics it discovers, and replay, which publishes what a bag holds).
Free of heavy imports (numpy, numba), like :mod:`flight_ros.node_shutdown`.

A type name from a bag's schema or from another participant's discovery data is untrusted: it is
resolved only against the ROS interface packages installed here, as the ament index lists them
(``share/ament_index/resource_index/rosidl_interfaces/<package>``, one line per interface file,
``msg/Pose.msg``), and only a name of the ROS form ``package/msg/Type`` is looked up at all.
Before this, ``importlib.import_module`` ran on whatever the name said: a bag whose schema was
``this/msg/Zen`` printed the Zen of Python (issue 18, item 5).
"""

import importlib
import os
import re
import sys
from pathlib import Path

#: ``package/namespace/Type`` as ROS 2 names interfaces (rosidl: package names are lower case
#: with underscores, type names CamelCase).
_TYPE_NAME = re.compile(r"([a-z][a-z0-9_]{0,99})/(msg|srv|action)/([A-Z][A-Za-z0-9_]{0,99})")
#: Topic types derived from a service or an action (their messages are generated alongside).
_DERIVED_SUFFIXES = {
    "msg": ("",),
    "srv": ("_Request", "_Response", "_Event"),
    "action": (
        "_Goal",
        "_Result",
        "_Feedback",
        "_FeedbackMessage",
        "_SendGoal_Request",
        "_SendGoal_Response",
        "_SendGoal_Event",
        "_GetResult_Request",
        "_GetResult_Response",
        "_GetResult_Event",
    ),
}
_INDEX = Path("share") / "ament_index" / "resource_index" / "rosidl_interfaces"


class UnknownMessageType(ValueError):
    """A type name that is not an installed ROS message type; the message says which and why."""


def _shown(type_name):
    """The type name for a message: cut, and quoted so that control characters stay visible."""
    text = str(type_name)
    return repr(text if len(text) <= 80 else text[:77] + "...")


def interface_prefixes():
    """Install prefixes whose ament index is searched: ``AMENT_PREFIX_PATH`` (a sourced ROS 2
    install or colcon workspace), then the running interpreter's prefix (the project's venv,
    where the interface wheels install their index files)."""
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    return [Path(p) for p in dict.fromkeys(prefixes)]


def installed_interfaces(package):
    """``{(namespace, name)}`` of the interfaces the ament index lists for ``package`` (e.g.
    ``{("msg", "Pose"), ...}``); empty when no prefix has the package."""
    found = set()
    for prefix in interface_prefixes():
        try:
            text = (prefix / _INDEX / package).read_text(encoding="utf-8", errors="replace")
        except OSError:
            continue
        for line in text.splitlines():
            ns, _, file_name = line.strip().partition("/")
            stem, dot, _ = file_name.rpartition(".")
            if dot and ns in _DERIVED_SUFFIXES:
                found.add((ns, stem))
    return found


def message_class(type_name):
    """``'geometry_msgs/msg/Pose'`` → the generated Python class.

    Raises
    ------
    UnknownMessageType
        (a ``ValueError``) when the name is not of the form ``package/msg/Type`` (or a service's
        or action's derived ``_Request``, ``_Event``, ``_FeedbackMessage``, ...), when no
        installed interface package lists the type in the ament index, or when the imported
        module lacks a generated message class of that name.  Nothing is imported for a name
        the index does not list.
    """
    match = _TYPE_NAME.fullmatch(type_name) if isinstance(type_name, str) else None
    if match is None:
        raise UnknownMessageType(
            f"{_shown(type_name)} is not a ROS message type name (package/msg/Type)"
        )
    package, ns, name = match.groups()
    listed = installed_interfaces(package)
    base = next(
        (
            name.removesuffix(suffix)
            for suffix in _DERIVED_SUFFIXES[ns]
            if name.endswith(suffix) and (ns, name.removesuffix(suffix)) in listed
        ),
        None,
    )
    if base is None:
        raise UnknownMessageType(
            f"message type {_shown(type_name)} is not installed (no interface package "
            f"{package!r} listing {ns}/{name} in the ament index)"
        )
    module = importlib.import_module(f"{package}.{ns}")
    cls = getattr(module, name, None)
    # a generated class: its metaclass holds the type support that rclpy (de)serializes with
    if not isinstance(cls, type) or not hasattr(cls, "_TYPE_SUPPORT"):
        raise UnknownMessageType(
            f"message type {_shown(type_name)}: {package}.{ns} has no generated class {name}"
        )
    return cls
