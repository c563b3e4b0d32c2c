"""Reading bags written by :mod:`flight_sim.bag.writer` (or by rosbag2 with the MCAP storage).

:class:`BagReader` accepts a bag directory (with or without ``metadata.yaml``) or a single
``.mcap`` file.  It reads each file as a stream of records, so a file that was truncated or
damaged (a writer killed mid-flush, a partial copy) yields every message before the damage; what
went wrong is collected in :attr:`BagReader.problems` as ``<file>: <reason>`` lines rather than
raised, so that replay can play what is readable and say what it skipped.

Messages are raw CDR bytes; decoding is the caller's business (rclpy in the nodes, ``rosbags`` or
``mcap_ros2`` offline, :mod:`flight_sim.bag.cdr` for the few simple types the core needs).
"""

from __future__ import annotations

import heapq
import os
import re
from collections.abc import Callable, Collection, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader

from flight_sim.bag import schema as schema_mod
from flight_sim.safe_yaml import load_text, read_text


class BagReadError(OSError):
    """A bag cannot be opened at all (no such path, no MCAP file in it, not an MCAP file)."""


@dataclass(frozen=True)
class TopicInfo:
    """One recorded topic: name, type ``pkg/msg/Type``, message count, offered QoS, RIHS01 hash."""

    name: str
    type_name: str
    count: int
    qos: tuple[Any, ...]
    type_hash: str


@dataclass(frozen=True)
class BagMessage:
    """One recorded message: ``log_time_ns`` is the receive time [ns] on the recorder's clock."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes


def _file_index(path: Path) -> int:
    m = re.search(r"_(\d+)\.mcap$", path.name)
    return int(m.group(1)) if m else 0


class BagReader:
    """Read a bag directory or ``.mcap`` file; see the module docstring.

    :meth:`decoder` gives a CDR decoder built from the schema stored in the bag (``mcap_ros2``'s
    dynamic decoder), so offline tools need no ROS installation.

    Parameters
    ----------
    path : str or Path
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.problems: list[str] = []
        if not self.path.exists():
            raise BagReadError(f"{self.path}: no such bag")
        self.files = self._files()
        if not self.files:
            raise BagReadError(f"{self.path}: no .mcap file in the bag")
        self._topics: dict[str, TopicInfo] | None = None
        #: ``{type name: (schema encoding, schema text)}`` seen so far while reading messages
        self.definitions: dict[str, tuple[str, str]] = {}

    def _files(self):
        if self.path.is_file():
            return [self.path]
        meta = self.path / "metadata.yaml"
        if meta.is_file():
            try:
                info = load_text(read_text(meta))["rosbag2_bagfile_information"]
                files = [self.path / Path(p).name for p in info["relative_file_paths"]]
                missing = [f.name for f in files if not f.is_file()]
                if missing:
                    self.problems.append(f"{meta}: lists missing files {', '.join(missing)}")
                files = [f for f in files if f.is_file()]
                if files:
                    return files
            except (yaml.YAMLError, KeyError, TypeError, OSError, UnicodeDecodeError) as exc:
                self.problems.append(
                    f"{meta}: unreadable ({exc!s:.80}); using the .mcap files found"
                )
        return sorted(self.path.glob("*.mcap"), key=_file_index)

    # -- topics ---------------------------------------------------------------------------------
    def topics(self, include_empty: bool = False) -> dict[str, TopicInfo]:
        """``{topic: TopicInfo}`` over all files (from the summary where valid, else by
        scanning), of the topics with at least one message unless ``include_empty``: the writer
        declares a topic's channel before its first message (``/analysis/linear_model`` of a
        recording in which ``~/linearize`` was never called has none).  A topic recorded with two
        types (the recorder switched, docs/bags.md "Type clashes") is given with the type of its
        most messages and its total count."""
        if self._topics is None:
            acc: dict[str, tuple[str, int, tuple[Any, ...], str]] = {}
            for f in self.files:
                for name, (type_name, count, qos, hsh) in self._file_topics(f).items():
                    if name in acc:
                        t = acc[name]
                        acc[name] = (t[0], t[1] + count, t[2] or qos, t[3] or hsh)
                    else:
                        acc[name] = (type_name, count, qos, hsh)
            self._topics = {n: TopicInfo(n, *v) for n, v in acc.items()}
        if include_empty:
            return dict(self._topics)
        return {n: t for n, t in self._topics.items() if t.count}

    @staticmethod
    def _channel_info(
        channel: Channel, schemas: Mapping[int, Schema]
    ) -> tuple[str, tuple[Any, ...], str]:
        s = schemas.get(channel.schema_id)
        qos: tuple[Any, ...]
        try:
            qos = tuple(
                schema_mod.parse_qos_yaml(channel.metadata.get("offered_qos_profiles", ""))
            )
        except (ValueError, yaml.YAMLError):
            qos = ()
        return (s.name if s else "", qos, channel.metadata.get("topic_type_hash", ""))

    def _file_topics(self, f):
        try:
            with open(f, "rb") as fh:
                summary = make_reader(fh).get_summary()
        except (McapError, OSError, ValueError, EOFError, KeyError, AssertionError):
            summary = None
        if summary is not None and summary.statistics is not None:
            out = {}
            for cid, ch in summary.channels.items():
                type_name, qos, hsh = self._channel_info(ch, summary.schemas)
                n = summary.statistics.channel_message_counts.get(cid, 0)
                if ch.topic in out:  # a second type on the topic: the busier one names it
                    other = out[ch.topic]
                    if n > other[1]:
                        out[ch.topic] = (type_name, n + other[1], qos, hsh)
                    else:
                        out[ch.topic] = (other[0], n + other[1], other[2], other[3])
                else:
                    out[ch.topic] = (type_name, n, qos, hsh)
            return out
        out = {}
        for kind, item in self._records(f, collect_problems=False):
            if kind == "channel":
                out.setdefault(item[0], [item[1], 0, item[2], item[3]])
            elif kind == "message":
                out[item.topic][1] += 1
        return {k: tuple(v) for k, v in out.items()}

    # -- messages -------------------------------------------------------------------------------
    def _records(self, f, collect_problems=True):
        """Yield ``('channel', (topic, type, qos, hash))`` and ``('message', BagMessage)`` in file
        order."""
        schemas, channels = {}, {}
        count = 0
        try:
            with open(f, "rb") as fh:
                for rec in StreamReader(fh, skip_magic=False).records:
                    if isinstance(rec, Schema):
                        schemas[rec.id] = rec
                        self.definitions.setdefault(
                            rec.name, (rec.encoding, rec.data.decode(errors="replace"))
                        )
                    elif isinstance(rec, Channel):
                        if rec.id not in channels:
                            type_name, qos, hsh = self._channel_info(rec, schemas)
                            channels[rec.id] = (rec.topic, type_name)
                            yield "channel", (rec.topic, type_name, qos, hsh)
                    elif isinstance(rec, Message):
                        ch = channels.get(rec.channel_id)
                        if ch is None:
                            continue
                        count += 1
                        yield (
                            "message",
                            BagMessage(ch[0], ch[1], rec.log_time, rec.publish_time, rec.data),
                        )
        except Exception as exc:  # noqa: BLE001 - any damage ends the file; report, keep what was read
            if collect_problems:
                self.problems.append(
                    f"{f}: damaged or truncated after {count} messages "
                    f"({type(exc).__name__}: {exc!s:.120}); the rest of this file is skipped"
                )

    def decoder(self, type_name: str) -> Callable[[bytes], Any]:
        """``bytes -> message object`` for ``type_name`` from its ``ros2msg`` schema in the bag.

        Call after the first message of that type was read (schemas precede their messages).
        """
        cache = self.__dict__.setdefault("_decoders", {})
        if type_name not in cache:
            from mcap_ros2._dynamic import generate_dynamic

            if type_name not in self.definitions:
                raise KeyError(f"{self.path}: no schema for {type_name}")
            encoding, text = self.definitions[type_name]
            if encoding != "ros2msg":
                raise KeyError(f"{self.path}: schema of {type_name} is {encoding!r}, not ros2msg")
            cache[type_name] = generate_dynamic(type_name, text)[type_name]
        return cache[type_name]

    def messages(
        self,
        topics: Collection[str] | None = None,
        start_ns: int | None = None,
        stop_ns: int | None = None,
        log_time_order: bool = False,
        reorder_window_ns: int = 10_000_000_000,
    ) -> Iterator[BagMessage]:
        """Iterate :class:`BagMessage`, optionally filtered, in file order or in log-time order.

        Parameters
        ----------
        topics : iterable of str, optional
            Only these topics.
        start_ns, stop_ns : int, optional
            Only messages with ``start_ns <= log_time_ns < stop_ns`` [ns].
        log_time_order : bool
            Sort by log time (stable: equal times keep file order).  A recorder writes in the order
            it releases messages, which can differ from log-time order (with sim time, a message is
            stamped with the sim time it was sent at, see :mod:`flight_sim.bag.simclock`); the
            sort uses a heap over ``reorder_window_ns`` of log time, so memory stays bounded and a
            disorder longer than the window is passed through as it is.
        """
        if not log_time_order:
            yield from self._messages(topics, start_ns, stop_ns)
            return
        heap: list[tuple[int, int, BagMessage]] = []
        newest: int | None = None
        for k, m in enumerate(self._messages(topics, start_ns, None)):
            heapq.heappush(heap, (m.log_time_ns, k, m))
            newest = m.log_time_ns if newest is None else max(newest, m.log_time_ns)
            while heap and heap[0][0] <= newest - reorder_window_ns:
                out = heapq.heappop(heap)[2]
                if stop_ns is not None and out.log_time_ns >= stop_ns:
                    return
                yield out
        while heap:
            out = heapq.heappop(heap)[2]
            if stop_ns is not None and out.log_time_ns >= stop_ns:
                return
            yield out

    def _messages(self, topics, start_ns, stop_ns):
        wanted = set(topics) if topics is not None else None
        for f in self.files:
            for kind, item in self._records(f):
                if kind != "message":
                    continue
                if wanted is not None and item.topic not in wanted:
                    continue
                if start_ns is not None and item.log_time_ns < start_ns:
                    continue
                if stop_ns is not None and item.log_time_ns >= stop_ns:
                    continue
                yield item
