"""rosbag2-compatible bag writer: ``metadata.yaml`` plus chunked, compressed MCAP files.
Size: one writer class whose chunking, canonical rewrite and metadata share its open-file state;
MCAP records and schemas are already in mcap_file.py / schema.py.

What the files contain (so that ``ros2 bag info``/``play``, Foxglove, the ``mcap`` library and the
``rosbags`` library accept them):

* MCAP header profile ``ros2``; one Schema per message type, encoding ``ros2msg``, data from
  :func:`flight_sim.bag.schema.message_definition`; one Channel per topic and type (a topic whose
  publishers disagree on the type is recorded once per type, as rosbag2 does), message encoding
  ``cdr``, channel metadata ``offered_qos_profiles`` (version-9 YAML) and ``topic_type_hash``
  (RIHS01); Message records with ``log_time`` = receive time [ns] on the recorder's clock (the sim
  clock when the recorder runs with ``use_sim_time``).
* Schema and channel are written when a topic is declared (:meth:`BagWriter.add_topic`, as
  rosbag2's MCAP plugin does in ``create_topic``), and again at the start of every split file, so
  every topic of ``metadata.yaml`` has its schema and channel in the file even with no message
  (``rosbags-convert`` needs the type of every listed topic).
* Messages in log-time order in the file: they are held between two flushes and written sorted by
  log time; a message whose log time is older than one already written (a lagging topic) is
  written with the newest written log time instead (its own in ``publish_time``) and counted as
  *late* per topic (``custom_data`` ``flight_stack.late_messages`` in the metadata).  Deterministic
  bags are not clamped (that would depend on timing): their journal may be out of order, the
  canonical file written at close is sorted.
* Chunks compressed with zstd (or lz4, or none), each followed by its message indexes; a summary
  with schemas, channels, a Statistics record, chunk indexes, metadata indexes and summary offsets;
  a Metadata record named ``rosbag2`` holding the serialized bag metadata and ``ROS_DISTRO``, as
  ``rosbag2_storage_mcap`` writes at close.
* ``metadata.yaml``, rosbag2 version 9, storage ``mcap``, compression fields empty (MCAP
  compresses per chunk, inside the storage plugin, as rosbag2's ``zstd_fast`` preset does).

Crash safety (see ``docs/bags.md``): the MCAP library writes into an in-memory stream owned by this
module.  :meth:`BagWriter.flush` (called by the recorder on a timer) closes the open chunk and
writes everything since the previous flush *plus a complete interim summary, footer and closing
magic* with one ``pwrite`` at the offset where the previous interim summary began.  The file on
disk is therefore a complete, valid MCAP after every flush, and ``metadata.yaml`` is rewritten
(write-to-temporary then rename) right after.  A writer killed with SIGKILL loses only the messages
received since its last flush; neither reader needs a repair step.  (Power loss is not covered: no
fsync is made, by design, to keep the flush cheap.)

A write that fails (disk full, file size limit, I/O error) truncates the file back to its last
valid length, puts the previous summary back, and raises :class:`BagWriteError` naming the file and
the OS reason; the writer refuses further writes.

Deterministic bags (``WriterOptions(deterministic=True)``, the recorder's ``deterministic`` mode):
while recording, the files are written exactly as above (a *journal*: arrival order, chunks cut by
the flush timer, readable after every flush, so the kill -9 guarantee is unchanged).  A clean
:meth:`BagWriter.close` then rewrites the bag in canonical form, so that the same messages give the
same bytes whatever their arrival order and flush times:

* messages sorted by ``(log_time, topic, CDR bytes)``; a message identical in all three to one
  already written is dropped (the simulator re-offers its current frame while it waits for
  lockstep answers, and how often depends on wall time); so is a message whose type begins with a
  ``std_msgs/Header`` and whose bytes equal one written less than :data:`RESEND_WINDOW_NS` of log
  time before (same stamp, same content: a controller's answer to a re-offered frame that was sent
  after the next frame's clock, seen once at 23.38 s in the 747 bank turn);
* topics in metadata.yaml sorted by name, each one's offered QoS list sorted; schemas and channels
  registered up-front in that order (start of the first chunk, and in the summary);
* chunk boundaries and file splits decided by content only (``chunk_size_bytes`` of uncompressed
  records, ``commit_bytes``, ``max_file_bytes``/``max_file_duration_ns`` of log time);
* nothing taken from the wall clock (log time and publish time are the given log times).

The canonical files are written into ``<bag>/.canonical/`` and renamed over the journal files one
by one (``os.replace``), ``metadata.yaml`` last.  A killed recorder leaves the journal (readable,
not canonical); after a write error the journal is left as it was at its last flush.
"""

from __future__ import annotations

import collections
import errno
import heapq
import itertools
import os
import shutil
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import astuple, dataclass, replace
from pathlib import Path
from typing import Any, Literal

import yaml
from mcap.reader import make_reader

from flight_sim.bag import schema as schema_mod
from flight_sim.bag.mcap_file import (
    COMPRESSION,
    ROS_DISTRO,
    BagWriteError,
    McapFile,
    TopicStats,
)
from flight_sim.bag.simclock import starts_with_header

METADATA_VERSION = 9
#: Log time [ns] within which a canonical bag writes a stamped message sent again only once.
RESEND_WINDOW_NS = 2_000_000_000
_YAML_DUMPER = getattr(
    yaml, "CSafeDumper", yaml.SafeDumper
)  # libyaml when PyYAML was built with it


@dataclass(frozen=True)
class WriterOptions:
    """Options of :class:`BagWriter`.

    Attributes
    ----------
    compression : str
        ``zstd`` (default), ``lz4`` or ``none``: per-chunk compression.
    chunk_size_bytes : int
        Uncompressed size at which a chunk is closed [B] (also closed on every flush).
    max_file_bytes : int
        Split to a new ``<name>_<n>.mcap`` once a file reaches this size [B]; 0 = no size split.
    max_file_duration_ns : int
        Split once a file spans this much log time [ns]; 0 = no duration split.
    commit_bytes : int
        Pending bytes that trigger an automatic flush between timer flushes [B] (bounds memory).
    deterministic : bool
        Rewrite the bag in canonical form at a clean close (module docstring): same messages, same
        bytes.
    """

    compression: str = "zstd"
    chunk_size_bytes: int = 1 << 20
    max_file_bytes: int = 0
    max_file_duration_ns: int = 0
    commit_bytes: int = 8 << 20
    deterministic: bool = False

    def __post_init__(self) -> None:
        if self.compression not in COMPRESSION:
            raise ValueError(
                f"compression={self.compression!r} (allowed: {', '.join(COMPRESSION)})"
            )
        if self.chunk_size_bytes < 1024:
            raise ValueError(f"chunk_size_bytes={self.chunk_size_bytes} (allowed: >= 1024)")
        if self.max_file_bytes < 0 or (0 < self.max_file_bytes < 4096):
            raise ValueError(
                f"max_file_bytes={self.max_file_bytes} (allowed: 0 = no split, or >= 4096)"
            )
        if self.max_file_duration_ns < 0:
            raise ValueError(f"max_file_duration_ns={self.max_file_duration_ns} (allowed: >= 0)")
        if self.commit_bytes < self.chunk_size_bytes:
            raise ValueError(f"commit_bytes={self.commit_bytes} (allowed: >= chunk_size_bytes)")


class BagWriter:
    """Write a rosbag2 bag directory (``metadata.yaml`` + ``<name>_<n>.mcap``).

    Parameters
    ----------
    path : str or Path
        Bag directory to create; it must not exist yet (or be empty).  Its name is the file stem.
    options : WriterOptions, optional

    Examples
    --------
    >>> w = BagWriter("/tmp/flight")                                    # doctest: +SKIP
    >>> w.add_topic("/state", "nav_msgs/msg/Odometry", [QosProfile()])  # doctest: +SKIP
    >>> w.write("/state", cdr_bytes, log_time_ns=1_000_000)             # doctest: +SKIP
    >>> w.close()                                                       # doctest: +SKIP
    """

    def __init__(self, path: str | os.PathLike[str], options: WriterOptions | None = None) -> None:
        self.options = options or WriterOptions()
        self.path = Path(path)
        self.name = self.path.name
        try:
            if self.path.exists() and (not self.path.is_dir() or any(self.path.iterdir())):
                raise BagWriteError(
                    self.path,
                    "bag directory exists and is not empty (choose a new name)",
                    errno.EEXIST,
                )
            self.path.mkdir(parents=True, exist_ok=True)
        except BagWriteError:
            raise
        except OSError as exc:
            raise BagWriteError(
                self.path, f"cannot create bag directory ({exc.strerror or exc})", exc.errno
            ) from None
        # (topic, type name) -> its stats, in declaration order
        self.connections: dict[tuple[str, str], TopicStats] = {}
        #: extra ``custom_data`` entries of the metadata (rosbag2: a string -> string map)
        self.custom_data: dict[str, str] = {}
        self.files: list[McapFile] = []
        # messages since the last flush, released sorted at the next: (log, seq, key, data, pub)
        self._pending: list[tuple[int, int, tuple[str, str], bytes, int]] = []
        self._pending_bytes = 0
        self._seq = itertools.count()
        self._written_ns: int | None = None  # newest log time handed to the file
        # every message handed to the files so far came at or after the one before (then the
        # canonical rewrite reads the journal in file order, without the reader's merge heap)
        self._in_order = True
        self._failed: BagWriteError | None = None
        self._closed = False
        # topic -> longest offered QoS list seen (update_topic_qos)
        self._longest_qos: dict[tuple[str, str], tuple[Any, ...]] = {}
        self._open_next_file()
        self._write_metadata()

    # -- public API -----------------------------------------------------------------------------
    @property
    def topics(self) -> dict[str, TopicStats]:
        """``{topic: TopicStats}`` of each topic's first declared type."""
        out: dict[str, TopicStats] = {}
        for (topic, _type), info in self.connections.items():
            out.setdefault(topic, info)
        return out

    def types_of(self, topic: str) -> list[str]:
        """The types declared for ``topic``, in declaration order."""
        return [t for (name, t) in self.connections if name == topic]

    def add_topic(
        self, topic: str, type_name: str, qos_profiles: Iterable[schema_mod.QosProfile] = ()
    ) -> None:
        """Declare a topic with its type ``pkg/msg/Type`` and offered QoS list (once per type: a
        second type on the same topic is a second connection, with its own channel).  The schema
        and channel go into the file now (with the next flush), messages or not.

        Raises :class:`flight_sim.bag.schema.SchemaError` when the type's definition is not
        installed.
        """
        key = (topic, type_name)
        if key in self.connections:
            return
        schema_mod.message_definition(type_name)  # fail now, not at the first message
        info = TopicStats(type_name, self._qos_list(qos_profiles), schema_mod.type_hash(type_name))
        self.connections[key] = info
        if not self._closed and self._failed is None:
            self.files[-1].channel(topic, info)

    def update_topic_qos(
        self,
        topic: str,
        qos_profiles: Sequence[schema_mod.QosProfile],
        type_name: str | None = None,
    ) -> bool:
        """Keep the longest offered QoS list seen for a declared topic (one entry per publisher):
        the list the recorder saw at subscription time depends on discovery timing.  Returns True
        when replaced. It goes into the canonical bag (deterministic mode); the journal keeps the
        list of ``add_topic`` (its channels and ``metadata.yaml`` must agree for a reader of a
        killed recorder's bag)."""
        key = self._key(topic, type_name)
        info = self.connections[key]
        if len(qos_profiles) <= len(self._longest_qos.get(key, info.qos)):
            return False
        self._longest_qos[key] = self._qos_list(qos_profiles)
        return True

    def _key(self, topic, type_name):
        if type_name is not None:
            return (topic, type_name)
        for key in self.connections:
            if key[0] == topic:
                return key
        raise KeyError(f"topic {topic!r} not declared with add_topic()")

    def _qos_list(self, qos_profiles):
        """The offered QoS list as stored; sorted in deterministic mode (graph order is discovery
        order)."""
        q = tuple(qos_profiles)
        return tuple(sorted(q, key=astuple)) if self.options.deterministic else q

    def write(
        self,
        topic: str,
        data: bytes | bytearray | memoryview,
        log_time_ns: int,
        publish_time_ns: int | None = None,
        type_name: str | None = None,
    ) -> None:
        """Append one CDR-serialized message ``data`` received at ``log_time_ns`` [ns] (on the
        channel of ``type_name``; None = the topic's first declared type).  Held until the next
        flush, then written in log-time order (module docstring)."""
        self._check_usable()
        key = self._key(topic, type_name)
        log_time_ns = int(log_time_ns)
        publish = log_time_ns if publish_time_ns is None else int(publish_time_ns)
        if (
            not self.options.deterministic
            and self._written_ns is not None
            and log_time_ns < self._written_ns
        ):
            # older than what the file already holds: written now, at the newest written time
            self.connections[key].late += 1
            log_time_ns = self._written_ns
        self._pending.append((log_time_ns, next(self._seq), key, bytes(data), publish))
        self._pending_bytes += len(data) + 64
        if self._pending_bytes + len(self.files[-1].stream.pending) >= self.options.commit_bytes:
            self.flush()

    def _release(self):
        """Hand the held messages to the file in (log time, arrival) order."""
        pending, self._pending, self._pending_bytes = self._pending, [], 0
        pending.sort(key=lambda item: (item[0], item[1]))
        for log_time_ns, _seq, key, data, publish in pending:
            self._add(key, data, log_time_ns, publish)

    def _add(self, key, data, log_time_ns, publish_time_ns):
        info = self.connections[key]
        current = self.files[-1]
        o = self.options
        if current.stats.count and (
            (
                o.max_file_bytes
                and current.stream.tell() + len(current.stream.tail) >= o.max_file_bytes
            )
            or (
                o.max_file_duration_ns
                and log_time_ns - current.stats.start_ns >= o.max_file_duration_ns
            )
        ):
            self._guard(self._split)
            current = self.files[-1]
        current.add(key[0], info, data, log_time_ns, publish_time_ns)
        info.count += 1
        if self._written_ns is None or log_time_ns > self._written_ns:
            self._written_ns = log_time_ns
        elif log_time_ns < self._written_ns:
            self._in_order = False

    def flush(self) -> None:
        """Make everything written so far durable against a killed process (see module doc)."""
        self._check_usable()
        self._guard(self._release)
        self._guard(self.files[-1].interim_commit)
        self._guard(self._write_metadata)

    def close(self) -> None:
        """Write the final summary and ``metadata.yaml``; idempotent.  After a write error only
        ``metadata.yaml`` is refreshed (the MCAP file is left at its last valid flush)."""
        if self._closed:
            return
        self._closed = True
        if self._failed is None:
            try:
                self._release()
                current = self.files[-1]
                current.final_close(self._metadata_text(inner=True))
                self._write_metadata()
            except OSError as exc:
                self.files[-1].abandon()
                self._failed = (
                    exc
                    if isinstance(exc, BagWriteError)
                    else BagWriteError(self.files[-1].path, str(exc))
                )
                raise self._failed from None
            if self.options.deterministic:
                self._canonicalize()
        else:
            self.files[-1].abandon()

    @property
    def message_count(self) -> int:
        """Messages written so far, held ones included."""
        return sum(t.count for t in self.connections.values()) + len(self._pending)

    @property
    def late_counts(self) -> dict[str, int]:
        """``{topic: late messages}`` (module docstring), topics with any."""
        out: dict[str, int] = {}
        for (topic, _type), info in self.connections.items():
            if info.late:
                out[topic] = out.get(topic, 0) + info.late
        return out

    @property
    def failed(self) -> BagWriteError | None:
        """The :class:`BagWriteError` that stopped this writer, or None."""
        return self._failed

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        self.close()
        return False

    # -- internals ------------------------------------------------------------------------------
    def _check_usable(self):
        if self._failed is not None:
            raise self._failed
        if self._closed:
            raise BagWriteError(self.path, "bag already closed")

    def _guard(self, fn):
        try:
            fn()
        except BagWriteError as exc:
            self._failed = exc
            raise
        except OSError as exc:
            self._failed = BagWriteError(
                self.path, f"cannot write ({exc.strerror or exc})", exc.errno
            )
            raise self._failed from None

    def _canonicalize(self):
        """Rewrite the closed journal files in canonical form (module docstring) and put them in
        place."""
        tmp_root = self.path / ".canonical"
        journal = [Path(f.path) for f in self.files]
        try:
            shutil.rmtree(tmp_root, ignore_errors=True)
            out = BagWriter(tmp_root / self.name, replace(self.options, deterministic=False))
            out.custom_data = dict(self.custom_data)
            for key in sorted(self.connections):
                t = self.connections[key]
                out.add_topic(key[0], key[1], self._longest_qos.get(key, t.qos))
            # sorted input: nothing is late, and none of the clamping applies
            for log_time_ns, topic, type_name, data in canonical_messages(
                journal, in_file_order=self._in_order
            ):
                out.write(topic, data, log_time_ns, type_name=type_name)
            out.close()
            names = [Path(f.path).name for f in out.files]
            for name in names:
                os.replace(tmp_root / self.name / name, self.path / name)
            for path in journal:
                if path.name not in names:
                    path.unlink()
            os.replace(tmp_root / self.name / "metadata.yaml", self.path / "metadata.yaml")
            shutil.rmtree(tmp_root)
        except OSError as exc:
            self._failed = (
                exc
                if isinstance(exc, BagWriteError)
                else BagWriteError(
                    tmp_root,
                    f"canonical rewrite failed ({exc.strerror or exc}); the recorded (journal) "
                    "files are "
                    "kept",
                    exc.errno,
                )
            )
            raise self._failed from None
        self.files, self.connections = out.files, out.connections

    def _open_next_file(self):
        path = self.path / f"{self.name}_{len(self.files)}.mcap"
        try:
            self.files.append(McapFile(str(path), self.options))
            # every declared topic's schema and channel in every file, as rosbag2 re-creates its
            # topics in a split file
            self.files[-1].register_all(self.connections)
            self.files[-1].interim_commit()  # a valid (empty) MCAP from the start
        except BagWriteError:
            raise
        except OSError as exc:
            raise BagWriteError(
                path, f"cannot create ({exc.strerror or exc})", exc.errno
            ) from None

    def _split(self):
        self.files[-1].final_close(self._metadata_text(inner=True))
        self._open_next_file()
        self._write_metadata()

    def _metadata(self):
        files = [f.stats for f in self.files]
        counted = [f for f in files if f.count]
        start = min((f.start_ns for f in counted), default=0)
        end = max((f.end_ns for f in counted), default=0)
        return {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": end - start},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": sum(f.count for f in files),
            "topics_with_message_count": [
                {
                    "topic_metadata": {
                        "name": topic,
                        "type": t.type_name,
                        "serialization_format": "cdr",
                        "offered_qos_profiles": [q.to_dict() for q in t.qos],
                        "type_description_hash": t.type_hash,
                    },
                    "message_count": t.count,
                }
                for (topic, _type), t in self._sorted_connections()
            ],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [f.path for f in files],
            "files": [
                {
                    "path": f.path,
                    "starting_time": {"nanoseconds_since_epoch": f.start_ns},
                    "duration": {"nanoseconds": f.end_ns - f.start_ns},
                    "message_count": f.count,
                }
                for f in files
            ],
            "custom_data": self._custom_data(),
            "ros_distro": ROS_DISTRO,
        }

    def _sorted_connections(self):
        items = list(self.connections.items())
        return sorted(items) if self.options.deterministic else items

    def _custom_data(self):
        data = dict(self.custom_data)
        late = self.late_counts
        if late:
            data["flight_stack.late_messages"] = ", ".join(
                f"{t}={n}" for t, n in sorted(late.items())
            )
        return data or None

    def _metadata_text(self, inner=False):
        data = self._metadata() if inner else {"rosbag2_bagfile_information": self._metadata()}
        # libyaml's emitter (same text as the pure-Python SafeDumper, ~5x faster: this runs at
        # every flush)
        return yaml.dump(data, Dumper=_YAML_DUMPER, sort_keys=False, default_flow_style=False)

    def _write_metadata(self):
        tmp = self.path / ".metadata.yaml.tmp"
        try:
            tmp.write_text(self._metadata_text())
            os.replace(tmp, self.path / "metadata.yaml")
        except OSError as exc:
            raise BagWriteError(
                self.path / "metadata.yaml", f"cannot write ({exc.strerror or exc})", exc.errno
            ) from None


def canonical_messages(
    paths: Iterable[str | os.PathLike[str]], in_file_order: bool = False
) -> Iterator[tuple[int, str, str, bytes]]:
    """Messages of the MCAP files ``paths`` as ``(log_time_ns, topic, type_name, data)`` in
    canonical order.

    Sorted by log time [ns] (the files' chunk indexes give it exactly,
    ``iter_messages(log_time_order=True)``), then by topic, type and CDR bytes; a message equal in
    all four to the one before it is dropped. Memory: the chunks overlapping in log time plus one
    log time's messages.  ``in_file_order``: the files are known to be in log-time order already
    (the writer's own journal), so they are read in file order (no merge heap: ~3x faster).
    """

    def one(path):
        with open(path, "rb") as fh:
            reader = make_reader(fh)
            for schema, channel, m in reader.iter_messages(log_time_order=not in_file_order):
                yield m.log_time, channel.topic, schema.name if schema else "", bytes(m.data)

    merged = heapq.merge(*(one(p) for p in paths), key=lambda item: item[0])
    recent: collections.deque[tuple[int, tuple[str, str, bytes]]] = collections.deque()
    recent_keys: set[tuple[str, str, bytes]] = set()
    for log_time_ns, group in itertools.groupby(merged, key=lambda item: item[0]):
        while recent and recent[0][0] < log_time_ns - RESEND_WINDOW_NS:
            recent_keys.discard(recent.popleft()[1])
        for item in sorted({item[1:] for item in group}):
            if item in recent_keys:
                continue  # a stamped message sent again (module docstring)
            if starts_with_header(item[1]):
                recent.append((log_time_ns, item))
                recent_keys.add(item)
            yield log_time_ns, *item
