"""One ``.mcap`` file of a bag as :class:`flight_sim.bag.writer.BagWriter` writes it: the MCAP
writer over an in-memory stream that is committed to disk with ``pwrite`` together with a complete
interim summary, so that the file is a valid MCAP after every flush (crash safety: module docstring
of :mod:`flight_sim.bag.writer` and ``docs/bags.md``).
"""

from __future__ import annotations

import contextlib
import errno
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Protocol, cast

from mcap.writer import CompressionType, Writer

from flight_sim.bag import schema as schema_mod

ROS_DISTRO = "jazzy"
#: Per-chunk compression by option name (``WriterOptions.compression``).
COMPRESSION = {
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
    "none": CompressionType.NONE,
}


class FileOptions(Protocol):
    """What a file needs of :class:`flight_sim.bag.writer.WriterOptions`."""

    chunk_size_bytes: int
    compression: str


class BagWriteError(OSError):
    """Writing a bag failed; ``path`` names the file, ``reason`` the OS error text."""

    def __init__(self, path: str | os.PathLike[str], reason: str, errno_: int | None = None):
        self.path = str(path)
        self.reason = reason
        super().__init__(errno_ or errno.EIO, f"{self.path}: {reason}")


@dataclass
class TopicStats:
    """One connection of the bag: a topic with one of its types (a topic recorded with two types,
    as rosbag2 does when publishers disagree, has one TopicStats and one MCAP channel per type).
    ``late``: messages released after a later log time had been written (their log time was raised
    to keep the file in log-time order; :class:`flight_sim.bag.writer.BagWriter`)."""

    type_name: str
    qos: tuple
    type_hash: str
    count: int = 0
    late: int = 0


@dataclass
class FileStats:
    path: str
    start_ns: int = 0
    end_ns: int = 0
    count: int = 0
    topic_counts: dict = field(default_factory=dict)


class CommitStream:
    """The file-like object the MCAP writer writes into.

    Bytes accumulate in memory; :meth:`commit` writes them and a tail (interim or final summary)
    at the committed offset with ``pwrite``.  ``tell()`` is the logical offset in the file, so the
    MCAP writer's chunk and summary offsets are right.
    """

    def __init__(self, path: str):
        self.path = path
        self.fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_TRUNC, 0o644)
        self.committed = 0
        self.pending = bytearray()
        self.capture: bytearray | None = None
        self.tail = b""

    def write(self, data: bytes) -> int:
        if self.capture is not None:
            self.capture += data
        else:
            self.pending += data
        return len(data)

    def tell(self) -> int:
        n = self.committed + len(self.pending)
        return n + len(self.capture) if self.capture is not None else n

    def flush(self) -> None:
        """Nothing to do: data reach the file only in :meth:`commit`."""

    def _pwrite_all(self, data, offset):
        view = memoryview(data)
        while view:
            n = os.pwrite(self.fd, view, offset)
            if n <= 0:
                raise OSError(errno.EIO, "short write")
            view = view[n:]
            offset += n

    def commit(self, tail: bytes) -> None:
        """Write pending data + ``tail`` at the committed offset; on error restore the previous
        tail."""
        data = bytes(self.pending) + bytes(tail)
        try:
            self._pwrite_all(data, self.committed)
            os.ftruncate(self.fd, self.committed + len(data))
        except OSError as exc:
            # best effort on the error path: the original OSError is what the caller reports
            with contextlib.suppress(OSError):
                os.ftruncate(self.fd, self.committed)
                self._pwrite_all(self.tail, self.committed)
            raise BagWriteError(
                self.path,
                f"cannot write ({exc.strerror or exc}); the file stays "
                f"readable up to its last flush",
                exc.errno,
            ) from None
        self.committed += len(self.pending)
        self.pending.clear()
        self.tail = bytes(tail)

    def size(self) -> int:
        return self.committed + len(self.tail)

    def close(self) -> None:
        os.close(self.fd)


class McapFile:
    """One ``.mcap`` file of the bag."""

    def __init__(self, path: str, options: FileOptions):
        self.path = path
        self.stream = CommitStream(path)
        self.writer = Writer(
            # a file-like object (write, tell, flush), which is all the writer uses of an IO
            cast("IO[bytes]", self.stream),
            chunk_size=options.chunk_size_bytes,
            compression=COMPRESSION[options.compression],
        )
        self.writer.start(profile="ros2", library="flight_stack/flight_sim.bag")
        self.schema_ids: dict[str, int] = {}
        # keyed by (topic, type name): one channel per type seen on a topic
        self.channel_ids: dict[tuple[str, str], int] = {}
        self.sequence: dict[tuple[str, str], int] = {}
        self.stats = FileStats(path=Path(path).name)
        self.closed = False

    def channel(self, topic: str, info: TopicStats) -> int:
        """The channel id of ``topic`` with ``info.type_name``, its schema and channel registered
        (written with the next commit) on first use."""
        key = (topic, info.type_name)
        cid = self.channel_ids.get(key)
        if cid is None:
            sid = self.schema_ids.get(info.type_name)
            if sid is None:
                sid = self.writer.register_schema(
                    name=info.type_name,
                    encoding="ros2msg",
                    data=schema_mod.message_definition(info.type_name).encode(),
                )
                self.schema_ids[info.type_name] = sid
            cid = self.writer.register_channel(
                topic=topic,
                message_encoding="cdr",
                schema_id=sid,
                metadata={
                    "offered_qos_profiles": schema_mod.qos_yaml(info.qos),
                    "topic_type_hash": info.type_hash,
                },
            )
            self.channel_ids[key] = cid
            self.sequence[key] = 0
        return cid

    def register_all(self, connections: dict[tuple[str, str], TopicStats]) -> None:
        """Register the schemas and channels of ``connections`` ({(topic, type): TopicStats}) in
        sorted (topic, type) order."""
        for key in sorted(connections):
            self.channel(key[0], connections[key])

    def add(
        self, topic: str, info: TopicStats, data: bytes, log_time_ns: int, publish_time_ns: int
    ) -> None:
        cid = self.channel(topic, info)
        key = (topic, info.type_name)
        self.sequence[key] += 1
        self.writer.add_message(
            channel_id=cid,
            log_time=log_time_ns,
            data=data,
            publish_time=publish_time_ns,
            sequence=self.sequence[key],
        )
        st = self.stats
        if st.count == 0:
            st.start_ns = st.end_ns = log_time_ns
        st.start_ns = min(st.start_ns, log_time_ns)
        st.end_ns = max(st.end_ns, log_time_ns)
        st.count += 1
        st.topic_counts[key] = st.topic_counts.get(key, 0) + 1

    def interim_commit(self) -> None:
        """Close the open chunk and write data + a complete interim summary (see module doc)."""
        self.writer.flush()
        self.stream.capture = bytearray()
        # mcap 1.6.0 appends the summary offsets of every finish() to one list; start it empty so
        # this interim summary lists only its own groups.  (The pinned version's private field.)
        self.writer._Writer__summary_offsets = []  # type: ignore[attr-defined]
        try:
            self.writer.finish()
            tail = bytes(self.stream.capture)
        finally:
            self.stream.capture = None
        self.stream.commit(tail)

    def final_close(self, metadata_yaml: str) -> None:
        self.writer.add_metadata(
            "rosbag2", {"serialized_metadata": metadata_yaml, "ROS_DISTRO": ROS_DISTRO}
        )
        self.writer._Writer__summary_offsets = []  # type: ignore[attr-defined]
        self.writer.finish()
        self.stream.commit(b"")
        self.stream.close()
        self.closed = True

    def abandon(self) -> None:
        if not self.closed:
            self.stream.close()
            self.closed = True
