"""Reading recorded flights: numeric series of message fields from a bag (no ROS needed), for
``flight-analyze bag`` (:mod:`flight_control.analysis.bag_tools`).

Messages are decoded from the schemas stored in the bag (``mcap_ros2``).  Times are log times
(receive time on the recorder's clock, the sim clock in a scenario) in seconds from the first
message of the bag.

Field paths
-----------
Dotted attribute paths with indices: ``pose.pose.position.x``, ``vector.z``, ``position[2]``; an
index that is not a number looks the name up in the message's ``name`` list, so
``position[elevator]`` is the elevator entry of a sensor_msgs/JointState.
"""

import contextlib
import io
import os
import re
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_sim.bag.reader import BagReader, BagReadError

_INDEX = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[([^\]]+)\])?$")


class BagToolError(ValueError):
    """A user error with its reason (exit status 2: bad input or usage)."""


class BagAnalysisError(RuntimeError):
    """The input is valid but the analysis cannot give a trustworthy answer (exit status 1); the
    message says why and what data would do."""


def decoded(reader: BagReader, topics: Sequence[str]) -> Iterator[tuple[Any, Any]]:
    """``(BagMessage, decoded message)`` of ``topics`` in log-time order.

    A bag is untrusted input: a schema that cannot be turned into a decoder ends in one
    BagToolError naming the topic and type; a payload that does not decode is skipped and
    counted, and the count goes into ``reader.problems`` (printed by the CLI) so that nothing is
    dropped silently.  When no message of a topic decodes, BagToolError.
    """
    failed: dict[str, list[Any]] = {}
    good: dict[str, int] = {}
    for m in reader.messages(list(topics), log_time_order=True):
        try:
            # the vendored rosidl parser prints its own line to stderr before raising: the one
            # line below says it all
            with contextlib.redirect_stderr(io.StringIO()):
                dec = reader.decoder(m.type_name)
        except Exception as exc:  # noqa: BLE001 - any schema text from the file may fail to build
            raise BagToolError(
                f"topic {m.topic}: the bag's schema of {m.type_name} cannot be used "
                f"({type(exc).__name__}: {_short(exc)})"
            ) from None
        try:
            msg = dec(m.data)
        except Exception as exc:  # noqa: BLE001 - any payload byte pattern may fail to decode
            entry = failed.setdefault(m.topic, [0, f"{type(exc).__name__}: {_short(exc)}"])
            entry[0] += 1
            continue
        good[m.topic] = good.get(m.topic, 0) + 1
        yield m, msg
    for topic, (count, reason) in failed.items():
        if not good.get(topic):
            raise BagToolError(f"topic {topic}: none of its {count} messages decodes ({reason})")
        reader.problems.append(
            f"topic {topic}: {count} of {count + good[topic]} messages do not decode and were "
            f"skipped (first: {reason})"
        )


def _short(exc: BaseException, limit: int = 100) -> str:
    text = str(exc).replace("\n", " ")
    return text if len(text) <= limit else text[: limit - 3] + "..."


# --------------------------------------------------------------------------------------- fields
def field_value(msg: Any, path: str) -> float:
    """Value of dotted ``path`` in a decoded message (see module docstring); float."""
    obj = msg
    for part in path.split("."):
        m = _INDEX.match(part)
        if not m:
            raise BagToolError(f"field path {path!r}: {part!r} is not name or name[index]")
        name, index = m.groups()
        if not hasattr(obj, name):
            fields = [f for f in dir(obj) if not f.startswith("_")]
            raise BagToolError(
                f"field path {path!r}: no field {name!r} (has: {', '.join(fields)})"
            )
        parent, obj = obj, getattr(obj, name)
        if index is not None:
            if re.fullmatch(r"-?\d+", index):
                i = int(index)
            else:
                names = list(getattr(parent, "name", []) or [])
                if index not in names:
                    raise BagToolError(f"field path {path!r}: {index!r} not in name list {names}")
                i = names.index(index)
            try:
                obj = obj[i]
            except (IndexError, TypeError):
                raise BagToolError(f"field path {path!r}: index {i} out of range") from None
    if isinstance(obj, bool):
        return float(obj)
    try:
        return float(obj)
    except (TypeError, ValueError):
        raise BagToolError(
            f"field path {path!r} is not a number (got {type(obj).__name__})"
        ) from None


def open_bag(path: str | os.PathLike[str]) -> BagReader:
    """A :class:`BagReader` of ``path`` (BagToolError with the reason when it cannot be read)."""
    try:
        r = BagReader(path)
        r.topics()
        return r
    except BagReadError as exc:
        raise BagToolError(str(exc)) from None


def first_log_time_ns(reader: BagReader) -> int:
    """Log time [ns] of the bag's first message (BagToolError when it has none)."""
    t0 = min((m.log_time_ns for m in reader.messages()), default=None)
    if t0 is None:
        raise BagToolError(f"{reader.path}: the bag has no messages")
    return t0


def series(
    reader: BagReader, topic: str, fields: Sequence[str], t0_ns: int | None = None
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """``(t [s], values (N, len(fields)))`` of ``fields`` on ``topic``."""
    if topic not in reader.topics():
        raise BagToolError(
            f"topic {topic} not in the bag (has: {', '.join(sorted(reader.topics()))})"
        )
    t0_ns = first_log_time_ns(reader) if t0_ns is None else t0_ns
    ts: list[float] = []
    rows: list[list[float]] = []
    for m, msg in decoded(reader, [topic]):
        ts.append((m.log_time_ns - t0_ns) / 1e9)
        rows.append([field_value(msg, f) for f in fields])
    if not ts:
        raise BagToolError(f"topic {topic} has no readable message")
    return np.asarray(ts), np.asarray(rows, dtype=float).reshape(len(ts), len(fields))
