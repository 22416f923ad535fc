"""SIGKILL during ``basesense record`` over DDS, then ``basesense bag reindex``: rosbags and the mcap
library read the recovered bag, and the messages lost are within the recorder's documented bound
(:data:`basesense_io.bag.FLUSH_PERIOD` of messages, plus DDS delivery). One run for every assertion."""
from __future__ import annotations

import os
import re
import signal
import time

import pytest

pytestmark = pytest.mark.slow

RATE_HZ = 50.0
#: DDS delivery and scheduling of the recorder on a loaded 2-core CI machine (the other end-to-end
#: bounds of this suite allow 1 s for a process to react, see test_launch.py)
DELIVERY_SLACK = 1.0


def _sequence(bag) -> list[tuple[int, int]]:
    """(header stamp ns, sequence number) of every /joint_states message, read with rosbags."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    out = []
    with Reader(bag) as reader:
        for conn, _, raw in reader.messages():
            if conn.topic == "/joint_states":
                msg = store.deserialize_cdr(raw, conn.msgtype)
                out.append((msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec, int(msg.velocity[0])))
    return out


def test_sigkill_then_reindex_loses_at_most_the_flush_period(ros_env, processes, cli, wait_for, tmp_path):
    from mcap.reader import make_reader

    from basesense_io.bag import FLUSH_PERIOD

    processes.fixture_node("talker", "-p", f"rate_hz:={RATE_HZ}")
    wait_for(lambda: cli("topic", "echo", "/joint_states", "--once", "--timeout", "5").returncode == 0,
             60, what="talker publishing")
    reference = processes.basesense("record", "/joint_states", "-o", str(tmp_path / "reference"), name="reference")
    victim = processes.basesense("record", "/joint_states", "-o", str(tmp_path / "victim"), name="victim")
    for proc in (reference, victim):
        wait_for(lambda: "subscribed to /joint_states" in proc.log.read_text(), 60, what="recorder subscribed")
    time.sleep(3.0)
    killed_at = time.time_ns()
    os.kill(victim.pid, signal.SIGKILL)
    victim.wait(10)
    time.sleep(1.0)
    assert processes.stop(reference, signal.SIGINT) == 0

    bag = tmp_path / "victim"
    assert not (bag / "metadata.yaml").exists()
    info = cli("bag", "info", str(bag))
    assert info.returncode == 1 and f"`basesense bag reindex {bag}`" in info.stderr
    before = {p.name: p.read_bytes() for p in bag.iterdir()}
    out = cli("bag", "reindex", str(bag))
    assert out.returncode == 0, out.stderr
    recovered_count = int(re.search(r"recovered (\d+) messages", out.stderr).group(1))
    assert {p.name: p.read_bytes() for p in bag.iterdir()} == before  # the original untouched

    recovered = _sequence(tmp_path / "victim_reindexed")
    (mcap,) = (tmp_path / "victim_reindexed").glob("*.mcap")
    with open(mcap, "rb") as f:
        assert sum(1 for _ in make_reader(f).iter_messages()) == len(recovered) == recovered_count
    seqs = [s for _, s in recovered]
    assert seqs == list(range(seqs[0], seqs[0] + len(seqs))), "a hole in the recovered messages"

    # the talker numbers its messages: the last one it had published before the kill (from the
    # reference recording, by header stamp: same machine, same clock) against the last recovered one
    last_published = max(s for stamp, s in _sequence(tmp_path / "reference") if stamp <= killed_at)
    lost = last_published - seqs[-1]
    bound = RATE_HZ * (FLUSH_PERIOD + DELIVERY_SLACK)
    print(f"recovered {len(seqs)} messages (seq {seqs[0]}..{seqs[-1]}), last published before the SIGKILL "
          f"{last_published}: lost {lost} (bound {bound:.0f})")
    assert len(seqs) >= RATE_HZ * 1.0  # most of the 3 s recorded
    assert 0 <= lost <= bound
