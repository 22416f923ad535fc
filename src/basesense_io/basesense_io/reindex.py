"""Recovering a rosbag2 MCAP bag whose recording never closed (``basesense bag reindex``).

An MCAP file is written front to back: a header, then data records (schemas, channels, messages,
mostly inside chunks), and only on close the summary (indexes, statistics) and the footer; rosbag2
writes ``metadata.yaml`` on close as well. A recorder killed by SIGKILL, a power loss or the OOM
killer leaves the data records written so far, the last one possibly cut off, and no summary or
metadata, so readers that seek to the summary (rosbags, ``ros2 bag info``) refuse the file.

:func:`reindex` reads such a file with the mcap library's :class:`mcap.stream_reader.StreamReader`,
which reads records one after the other and never seeks; every complete record is kept (a chunk is
complete when its whole record is there and its CRC, if it has one, matches), reading stops at the
first record that is cut off or corrupt. The messages are written to a new bag (rosbags writer, rosbag2
version 9, MCAP) with a proper summary and ``metadata.yaml``, topics, types, message definitions and
offered QoS as recorded. The original is only read.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from basesense_io.errors import InputError


@dataclass
class ReindexResult:
    """What :func:`reindex` recovered."""

    source: Path
    output: Path
    messages: int = 0
    per_topic: dict[str, int] = field(default_factory=dict)
    bytes_total: int = 0  # size of the MCAP files read
    bytes_used: int = 0  # bytes up to the end of the last complete record
    complete: bool = False  # every file ended with its footer (nothing was cut off)
    stopped: str = ""  # why reading stopped early, if it did

    @property
    def bytes_lost(self) -> int:
        return self.bytes_total - self.bytes_used


def _mcap_files(source: Path) -> list[Path]:
    if source.is_file() and source.suffix == ".mcap":
        return [source]
    if not source.is_dir():
        raise InputError(source, "", "no such bag (expected a bag folder or an .mcap file)")
    files = sorted(source.glob("*.mcap"))
    if not files:
        raise InputError(source, "", "no .mcap file to reindex (sqlite3 bags keep their data without an index)")
    return files


def _connection(writer, schema, channel):
    from rosbags.rosbag2.metadata import parse_qos
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from basesense_io.bag import jazzy_typestore

    msgtype = schema.name if schema is not None else ""
    msgdef = schema.data.decode("utf-8", "replace") if schema is not None else ""
    try:
        typestore = jazzy_typestore()
        if msgtype not in typestore.fielddefs:  # a type of its own: hashed from the file's definition
            typestore = get_typestore(Stores.EMPTY)
            typestore.register(get_types_from_msg(msgdef, msgtype))
        rihs01 = typestore.hash_rihs01(msgtype)
    except Exception:  # a definition rosbags cannot parse: the data are still worth keeping
        rihs01 = "RIHS01_" + "0" * 64
    try:
        qos = parse_qos(channel.metadata.get("offered_qos_profiles", ""))
    except Exception:
        qos = []
    return writer.add_connection(channel.topic, msgtype, msgdef=msgdef, rihs01=rihs01,
                                 serialization_format=channel.message_encoding or "cdr",
                                 offered_qos_profiles=qos)


def reindex(source: str | Path, output: str | Path) -> ReindexResult:
    """Every complete message of the MCAP file(s) of the bag ``source`` (a folder or an .mcap file)
    into the new bag folder ``output`` (must not exist). InputError if there is nothing to read."""
    from mcap.records import Channel, Footer, Message, Schema
    from mcap.stream_reader import StreamReader
    from rosbags.rosbag2 import StoragePlugin, Writer

    source, output = Path(source), Path(output)
    files = _mcap_files(source)
    if output.exists():
        raise InputError(output, "", "already exists; choose another output bag folder")
    result = ReindexResult(source, output, bytes_total=sum(f.stat().st_size for f in files))
    writer = Writer(output, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    try:
        complete = True
        for path in files:
            schemas, channels, connections = {}, {}, {}
            with open(path, "rb") as f:
                reader = StreamReader(f, validate_crcs=True)
                records = reader.records
                used = 0
                ended = False
                while True:
                    try:
                        record = next(records)
                    except StopIteration:
                        ended = True
                        break
                    except Exception as err:  # cut off or corrupt: everything before it is kept
                        result.stopped = f"{path.name}: {type(err).__name__} after byte {used}"
                        break
                    used = reader._stream.count  # bytes consumed: the end of the last whole record
                    if isinstance(record, Schema):
                        schemas[record.id] = record
                    elif isinstance(record, Channel):
                        channels[record.id] = record
                    elif isinstance(record, Message):
                        channel = channels.get(record.channel_id)
                        if channel is None:
                            continue  # a message before its channel: not a valid MCAP record order
                        if record.channel_id not in connections:
                            connections[record.channel_id] = _connection(
                                writer, schemas.get(channel.schema_id), channel)
                        writer.write(connections[record.channel_id], record.log_time, record.data)
                        result.messages += 1
                        result.per_topic[channel.topic] = result.per_topic.get(channel.topic, 0) + 1
                    elif isinstance(record, Footer):
                        ended = True
                result.bytes_used += used
                complete = complete and ended
        result.complete = complete
    except BaseException:
        import shutil

        try:
            writer.close()
        finally:
            shutil.rmtree(output, ignore_errors=True)  # no half-written bag under the final name
        raise
    writer.close()
    if result.messages == 0 and not result.per_topic:
        # an empty recovered bag is still a valid bag; say so rather than fail
        result.stopped = result.stopped or "no messages in the file"
    return result
