"""Bags: an unfinished recording is pointed to reindex; reindex recovers every complete message of an
MCAP file cut anywhere, the original untouched; the recorder's flush leaves complete chunks."""
from __future__ import annotations

import pytest

from basesense_io import InputError
from basesense_io.bag import check_bag, messages, open_bag
from basesense_io.reindex import reindex
from support.io_data import killed_copy, mcap_bag


def _count(bag) -> dict:
    out = {}
    with open_bag(bag) as reader:
        for conn, _, _msg in messages(reader, reader.connections, bag):
            out[conn.topic] = out.get(conn.topic, 0) + 1
    return out


def test_bag_without_metadata_or_truncated_points_to_reindex(tmp_path):
    bag = tmp_path / "bag"
    mcap_bag(bag, n=10)
    no_meta = tmp_path / "no_meta"
    no_meta.mkdir()
    (no_meta / "no_meta.mcap").write_bytes((bag / "bag.mcap").read_bytes())
    with pytest.raises(InputError, match=r"no_meta: metadata.yaml: missing: the recording was not closed "
                                         r"\(killed\?\); recover its complete messages with "
                                         r"`basesense bag reindex .*no_meta`"):
        check_bag(no_meta)
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "metadata.yaml").write_bytes((bag / "metadata.yaml").read_bytes())
    (cut / "bag.mcap").write_bytes((bag / "bag.mcap").read_bytes()[:-100])
    with pytest.raises(InputError, match=r"cannot read the bag .*; if the recording was cut off, recover .* "
                                         r"`basesense bag reindex"):
        with open_bag(cut):
            pass


def test_reindex_recovers_every_flushed_message_wherever_the_file_is_cut(tmp_path):
    """A writer flushed after every 5 pairs, then 'killed' (file copied while open): reindex recovers
    exactly the flushed messages; a cut inside the last chunk loses that chunk only."""
    bag = tmp_path / "live"
    writer = mcap_bag(bag, n=23, flush_every=5, keep_open=True)
    try:
        killed = killed_copy(bag, writer, tmp_path / "killed")
    finally:
        writer.close()
    original = (next(killed.glob("*.mcap"))).read_bytes()
    result = reindex(killed, tmp_path / "rec")
    assert result.per_topic == {"/joint_states": 20, "/base_wrench": 20}  # 4 flushes of 5 pairs
    assert not result.complete
    assert _count(tmp_path / "rec") == result.per_topic
    assert next(killed.glob("*.mcap")).read_bytes() == original and not (killed / "metadata.yaml").exists()
    # cut anywhere: whole chunks only (5 pairs each), never fewer for a longer file, all 20 at the end
    recovered = []
    for k, cut in enumerate(list(range(0, len(original), 97)) + [len(original)]):
        part = tmp_path / f"cut{k}"
        part.mkdir()
        (part / "cut.mcap").write_bytes(original[:cut])
        got = reindex(part, tmp_path / f"rec{k}").per_topic
        assert got.get("/joint_states", 0) == got.get("/base_wrench", 0)
        recovered.append(got.get("/joint_states", 0))
    assert recovered == sorted(recovered) and set(recovered) == {0, 5, 10, 15, 20}
    # a complete bag reindexes to itself
    full = reindex(bag, tmp_path / "rec_full")
    assert full.complete and full.per_topic == {"/joint_states": 23, "/base_wrench": 23}


def test_reindex_refuses_existing_output_and_folders_without_mcap(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="no .mcap file to reindex"):
        reindex(tmp_path / "empty", tmp_path / "out")
    bag = tmp_path / "bag"
    mcap_bag(bag, n=2)
    with pytest.raises(InputError, match="already exists"):
        reindex(bag, tmp_path / "empty")


def test_reindex_reads_a_compressed_mcap_of_another_writer(tmp_path):
    """An MCAP written by the mcap library (as ros2 bag's storage plugin writes: zstd chunks with CRCs),
    never finished: reindex keeps the whole chunks, rosbags reads the result."""
    import io

    from mcap.writer import CompressionType, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    msgdef, _ = store.generate_msgdef("std_msgs/msg/Float64", ros_version=2)
    buf = io.BytesIO()
    writer = Writer(buf, chunk_size=512, compression=CompressionType.ZSTD)
    writer.start(profile="ros2", library="test")
    schema = writer.register_schema("std_msgs/msg/Float64", "ros2msg", msgdef.encode())
    channel = writer.register_channel("/value", "cdr", schema, metadata={"offered_qos_profiles": ""})
    Float64 = store.types["std_msgs/msg/Float64"]
    for k in range(200):
        data = store.serialize_cdr(Float64(data=float(k)), "std_msgs/msg/Float64")
        writer.add_message(channel, log_time=10**9 + k * 10**7, data=data, publish_time=10**9 + k * 10**7)
    unfinished = buf.getvalue()  # no finish(): the summary and footer never written
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "bag.mcap").write_bytes(unfinished)
    result = reindex(bag, tmp_path / "rec")
    assert not result.complete and 0 < result.messages < 200
    with open_bag(tmp_path / "rec") as reader:
        values = [msg.data for _, _, msg in messages(reader, reader.connections, tmp_path / "rec")]
    assert values == [float(k) for k in range(result.messages)]  # a prefix, in order, none lost inside
