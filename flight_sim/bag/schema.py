"""Message definitions, type hashes and QoS profiles, as rosbag2 stores them.

* :func:`message_definition` builds the ``ros2msg`` schema text of a type the way rosbag2's
  ``LocalMessageDefinitionSource::get_full_text`` does: the type's own ``.msg`` text first, then
  each dependency (depth-first, each type once, dependencies of a type in sorted order) preceded by
  a line of 80 ``=`` and a line ``MSG: <pkg>/<Type>`` (the name as written in the field, with the
  package of the referring message when the field names no package).
* :func:`type_hash` reads the RIHS01 hash that ``rosidl_generator_type_description`` installs in
  ``share/<pkg>/msg/<Type>.json``.
* :class:`QosProfile` is the offered QoS of a publisher in the version-9 YAML form of rosbag2
  (``history: keep_last``, ``reliability: reliable``, durations as ``{sec, nsec}``).

The ``.msg`` and ``.json`` files are found under the ``share/`` directory of the installed message
packages: the ament prefixes in ``$AMENT_PREFIX_PATH`` and the prefix of the running interpreter
(the project's venv installs the ROS wheels there).
"""

from __future__ import annotations

import json
import os
import re
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import yaml

from flight_sim.safe_yaml import load_text

PRIMITIVE_TYPES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
        "wstring",
    }
)
DELIMITER = "=" * 80
# First token of each non-comment line: the field type (``pkg/Type`` or ``Type``, optional
# ``[..]``).
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_TYPE_NAME = re.compile(
    r"^([a-zA-Z][a-zA-Z0-9_]*)/(?:([a-zA-Z][a-zA-Z0-9_]*)/)?([a-zA-Z][a-zA-Z0-9_]*)$"
)

#: rmw's "infinite" duration (``RMW_DURATION_INFINITE`` = 2^63 - 1 ns) in rosbag2's {sec, nsec}.
DURATION_INFINITE_NS = 2**63 - 1


class SchemaError(LookupError):
    """A message type is malformed or its definition files are not installed."""


def share_dirs() -> list[Path]:
    """Candidate ``share/`` directories, ament prefixes first, then the interpreter's prefix."""
    dirs = []
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            dirs.append(Path(prefix) / "share")
    dirs.append(Path(sys.prefix) / "share")
    return dirs


def split_type(type_name: str) -> tuple[str, str, str]:
    """``'geometry_msgs/msg/Pose'`` or ``'geometry_msgs/Pose'`` →
    ``('geometry_msgs', 'msg', 'Pose')``."""
    m = _TYPE_NAME.match(type_name)
    if not m:
        raise SchemaError(f"message type {type_name!r} is not of the form pkg/msg/Type")
    return m.group(1), m.group(2) or "msg", m.group(3)


def _find(type_name: str, ext: str) -> Path:
    pkg, ns, name = split_type(type_name)
    for d in share_dirs():
        p = d / pkg / ns / f"{name}.{ext}"
        if p.is_file():
            return p
    raise SchemaError(
        f"no {name}.{ext} for {type_name!r} under share/{pkg}/{ns}/ "
        f"(searched {', '.join(str(d) for d in share_dirs())})"
    )


def _dependencies(text: str, package: str) -> list[str]:
    deps = set()
    for m in _FIELD_TYPE.finditer(text):
        t = m.group(1)
        if t in PRIMITIVE_TYPES:
            continue
        deps.add(t if "/" in t else f"{package}/{t}")
    return sorted(deps)


@cache
def _msg_text(type_name: str) -> str:
    return _find(type_name, "msg").read_text()


@cache
def message_definition(type_name: str) -> str:
    """The ``ros2msg`` schema text (type plus dependent definitions) for ``type_name``.

    Parameters
    ----------
    type_name : str
        ``pkg/msg/Type``.

    Returns
    -------
    str
        As rosbag2 writes it into an MCAP Schema record of encoding ``ros2msg``.
    """
    seen = set()

    def append(t, depth):
        if depth <= 0:
            raise SchemaError(f"definition of {type_name!r} nests too deeply")
        text = _msg_text(t)
        out = text
        for dep in _dependencies(text, split_type(t)[0]):
            if dep not in seen:
                seen.add(dep)
                out += "\n" + DELIMITER + "\nMSG: " + dep + "\n" + append(dep, depth - 1)
        return out

    return append(type_name, 50)


@cache
def type_hash(type_name: str) -> str:
    """The RIHS01 type-description hash of ``type_name`` (``'RIHS01_<64 hex>'``), or ``''`` if
    unknown."""
    try:
        path = _find(type_name, "json")
    except SchemaError:
        return ""
    pkg, ns, name = split_type(type_name)
    full = f"{pkg}/{ns}/{name}"
    for entry in json.loads(path.read_text()).get("type_hashes", []):
        if entry.get("type_name") == full:
            return entry["hash_string"]
    return ""


def _duration(ns: int) -> dict[str, int]:
    ns = int(ns)
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


@dataclass(frozen=True)
class QosProfile:
    """Offered QoS of one publisher (rmw policies, names as in rosbag2's version-9 metadata).

    Durations are in nanoseconds; :data:`DURATION_INFINITE_NS` means "infinite".
    """

    history: str = "keep_last"
    depth: int = 10
    reliability: str = "reliable"
    durability: str = "volatile"
    deadline_ns: int = DURATION_INFINITE_NS
    lifespan_ns: int = DURATION_INFINITE_NS
    liveliness: str = "automatic"
    liveliness_lease_duration_ns: int = DURATION_INFINITE_NS
    avoid_ros_namespace_conventions: bool = False

    _CHOICES = {
        "history": ("system_default", "keep_last", "keep_all", "unknown", "best_available"),
        "reliability": ("system_default", "reliable", "best_effort", "unknown", "best_available"),
        "durability": (
            "system_default",
            "transient_local",
            "volatile",
            "unknown",
            "best_available",
        ),
        "liveliness": (
            "system_default",
            "automatic",
            "manual_by_topic",
            "unknown",
            "best_available",
        ),
    }

    def __post_init__(self) -> None:
        for name, allowed in self._CHOICES.items():
            if getattr(self, name) not in allowed:
                raise ValueError(
                    f"QosProfile.{name}={getattr(self, name)!r} (allowed: {', '.join(allowed)})"
                )
        if self.depth < 0:
            raise ValueError(f"QosProfile.depth={self.depth} (allowed: >= 0)")
        for name in ("deadline_ns", "lifespan_ns", "liveliness_lease_duration_ns"):
            if not 0 <= getattr(self, name) <= DURATION_INFINITE_NS:
                raise ValueError(f"QosProfile.{name}={getattr(self, name)} (allowed: 0 .. 2^63-1)")

    def to_dict(self) -> dict[str, Any]:
        """The version-9 mapping rosbag2 writes under ``offered_qos_profiles``."""
        return {
            "history": self.history,
            "depth": int(self.depth),
            "reliability": self.reliability,
            "durability": self.durability,
            "deadline": _duration(self.deadline_ns),
            "lifespan": _duration(self.lifespan_ns),
            "liveliness": self.liveliness,
            "liveliness_lease_duration": _duration(self.liveliness_lease_duration_ns),
            "avoid_ros_namespace_conventions": bool(self.avoid_ros_namespace_conventions),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> QosProfile:
        """Inverse of :meth:`to_dict`; accepts the version-8 integer enums too."""
        v8 = {
            "history": {0: "system_default", 1: "keep_last", 2: "keep_all", 3: "unknown"},
            "reliability": {0: "system_default", 1: "reliable", 2: "best_effort", 3: "unknown"},
            "durability": {0: "system_default", 1: "transient_local", 2: "volatile", 3: "unknown"},
            "liveliness": {
                0: "system_default",
                1: "automatic",
                3: "manual_by_topic",
                4: "unknown",
            },
        }

        def enum(key):
            v = d.get(key, "unknown")
            return v8[key].get(v, "unknown") if isinstance(v, int) else str(v).lower()

        def dur(key):
            v = d.get(key) or {}
            return min(
                int(v.get("sec", 0)) * 1_000_000_000 + int(v.get("nsec", 0)), DURATION_INFINITE_NS
            )

        return cls(
            history=enum("history"),
            depth=int(d.get("depth", 0)),
            reliability=enum("reliability"),
            durability=enum("durability"),
            deadline_ns=dur("deadline"),
            lifespan_ns=dur("lifespan"),
            liveliness=enum("liveliness"),
            liveliness_lease_duration_ns=dur("liveliness_lease_duration"),
            avoid_ros_namespace_conventions=bool(d.get("avoid_ros_namespace_conventions", False)),
        )


def qos_yaml(profiles: Sequence[QosProfile]) -> str:
    """The ``offered_qos_profiles`` string of MCAP channel metadata (a YAML list of mappings)."""
    if not profiles:
        return ""
    return yaml.safe_dump(
        [p.to_dict() for p in profiles], sort_keys=False, default_flow_style=False
    ).strip()


def parse_qos_yaml(text: str) -> list[QosProfile]:
    """Inverse of :func:`qos_yaml`; ``''`` gives ``[]``."""
    if not text:
        return []
    data = load_text(text)
    if not isinstance(data, list):
        raise ValueError(f"offered_qos_profiles is not a YAML list: {text[:80]!r}")
    return [QosProfile.from_dict(d) for d in data]
