"""rosbag2 bags (MCAP or sqlite3), read with rosbags: every failure an :class:`InputError`.

A bag whose recording was killed (SIGKILL, power loss, out of memory) has an MCAP file without its
summary and no ``metadata.yaml``; the error then says to recover it with ``basesense bag reindex``
(:mod:`basesense_io.reindex`).
"""
from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

from basesense_io.errors import InputError
from basesense_io.yamldoc import key, load_yaml, mapping

NS = 1_000_000_000


@lru_cache(maxsize=1)
def jazzy_typestore():
    """The rosbags ROS 2 Jazzy typestore (built once: it takes tens of ms). Do not register types in it."""
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY)


def reindex_hint(path: str | Path) -> str:
    return f"recover its complete messages with `basesense bag reindex {path}`"


def bag_folder(path: str | Path) -> Path:
    """The bag folder of ``path`` (a folder, or a .mcap/.db3 file in one)."""
    path = Path(path)
    return path.parent if path.is_file() and path.suffix in (".mcap", ".db3") else path


def check_bag(path: str | Path) -> dict:
    """The ``rosbag2_bagfile_information`` of the bag folder ``path``; InputError if it is not a
    readable bag: missing, not a folder, no ``metadata.yaml`` (an unfinished recording if it holds an
    MCAP file: reindex), a ``metadata.yaml`` that is not one, or a storage file it lists missing."""
    path = Path(path)
    if not path.exists():
        raise InputError(path, "", "no such bag (expected a rosbag2 bag folder)")
    if not path.is_dir():
        raise InputError(path, "", "not a folder, expected a rosbag2 bag folder")
    meta_path = path / "metadata.yaml"
    if not meta_path.is_file():
        if any(path.glob("*.mcap")):
            raise InputError(path, "metadata.yaml", "missing: the recording was not closed (killed?); "
                                                    + reindex_hint(path))
        raise InputError(path, "metadata.yaml", "missing: not a rosbag2 bag folder")
    doc = load_yaml(meta_path, "bag metadata.yaml")
    info = mapping(key(doc, "rosbag2_bagfile_information", meta_path, "the bag's description"),
                   meta_path, "rosbag2_bagfile_information")
    files = info.get("relative_file_paths")
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        raise InputError(meta_path, "key 'rosbag2_bagfile_information.relative_file_paths'",
                         f"expected a list of file names, found {files!r}")
    for name in files:
        if not (path / name).is_file():
            raise InputError(path / name, "", f"missing: listed in {meta_path} but not in the bag")
    return info


def _reader_error(path: Path, err: Exception) -> InputError:
    hint = (f"; if the recording was cut off, {reindex_hint(path)}"
            if any(path.glob("*.mcap")) else "")
    return InputError(path, "", f"cannot read the bag ({err}){hint}")


@contextmanager
def open_bag(path: str | Path):
    """A rosbags ``Reader`` open on the bag ``path`` (see :func:`check_bag`)."""
    from rosbags.rosbag2 import Reader

    path = bag_folder(path)
    check_bag(path)
    try:
        reader = Reader(path)
        reader.open()
    except Exception as err:  # rosbags raises ReaderError, but also KeyError/ValueError on odd metadata
        raise _reader_error(path, err) from None
    try:
        yield reader
    finally:
        reader.close()


def messages(reader, connections, path: str | Path, typestore=None) -> Iterator[tuple[object, int, object]]:
    """``(connection, receive time ns, message)`` of ``connections`` in time order; a message that
    does not deserialize, or a storage file that breaks off, is an InputError naming the topic."""
    if typestore is None:
        typestore = jazzy_typestore()
    path = Path(path)
    counts: dict[str, int] = {}
    it = reader.messages(connections=connections)
    while True:
        try:
            conn, t, raw = next(it)
        except StopIteration:
            return
        except Exception as err:  # a storage file that is cut off or corrupt
            raise _reader_error(path, err) from None
        counts[conn.topic] = counts.get(conn.topic, 0) + 1
        try:
            msg = typestore.deserialize_cdr(raw, conn.msgtype)
        except Exception as err:  # untrusted bytes into the CDR decoder: any failure is bad input
            raise InputError(path, f"topic {conn.topic}, message {counts[conn.topic]}",
                             f"not a valid {conn.msgtype} ({type(err).__name__}: {err})") from None
        yield conn, t, msg


def stamp_ns(msg) -> int:
    """A stamped message's header stamp in integer ns."""
    return msg.header.stamp.sec * NS + msg.header.stamp.nanosec


#: A recorder using :func:`flush_mcap_writer` closes its MCAP chunk this often (s): what a SIGKILL loses.
FLUSH_PERIOD = 0.25


def flush_mcap_writer(writer) -> bool:
    """Close the open MCAP chunk of a rosbags ``Writer`` and hand it to the operating system, so that a
    process killed afterwards (SIGKILL, OOM) leaves every message written so far on disk as complete
    records that :func:`basesense_io.reindex.reindex` recovers. rosbags keeps up to 1 MiB of messages
    (its chunk size) in memory otherwise. Returns False if the writer is not an MCAP writer of the
    layout this relies on (rosbags 0.11's ``McapWriter``: ``chunk.bio``, ``close_chunk``, ``bio``),
    which ``tests/basesense_io/test_bag.py`` checks against the pinned version. No fsync: after a
    power loss the operating system may lose what it had not yet written."""
    storage = getattr(writer, "storage", None)
    chunk, close_chunk, bio = (getattr(storage, name, None) for name in ("chunk", "close_chunk", "bio"))
    if chunk is None or close_chunk is None or bio is None:
        return False
    if chunk.bio.tell():
        close_chunk()
    bio.flush()
    return True
