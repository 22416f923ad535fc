"""Hypothesis set-up and input generators for the fuzz tests of the readers and the commands.

Profile ``ci`` (loaded here): derandomized (the same examples on every run, so a run is repeatable
and CI never flakes on a new example), no example database, no deadline (a loaded 2-core machine).
``HYPOTHESIS_PROFILE=explore`` runs random examples (10x as many) to look for new failures.

Input classes generated (each test names the ones it uses):

- ``random_bytes``: any bytes (binary files, NUL bytes, invalid UTF-8);
- ``csv_text``: CSV files built from the samples convention, with any combination of: a column
  dropped; an extra one (unknown joint, duplicate, empty name, quoted); columns reordered; time
  not increasing; bad cells ('nan', 'inf', '', words, quotes, unicode digits, multi-line); ragged
  rows; a BOM; random bytes inserted; cut off anywhere; 0 to 12 rows;
- ``mutated``: a good file (URDF, YAML, bag) with a slice deleted, duplicated or replaced by random
  bytes, or cut off;
- ``yaml_docs``: any YAML document (nested mappings and lists of numbers, strings, null, bools).
"""
from __future__ import annotations

import os

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

settings.register_profile("ci", derandomize=True, database=None, deadline=None, print_blob=False,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile("explore", parent=settings.get_profile("ci"), derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def examples(n: int) -> int:
    """``n`` examples (``ci``), 10 n when exploring."""
    return n * (10 if os.environ.get("HYPOTHESIS_PROFILE") == "explore" else 1)


random_bytes = st.binary(max_size=2000)

_BAD_CELLS = ["nan", "inf", "-inf", "", " ", "abc", "1e999", "0x10", '"1"', '"a,b"', "1,5", "é", "\t", "1.0.0",
              "--1", "+1", "1_0", "True", '"multi\nline"', '"unterminated', "1e-320", "-0", "٣"]
_EXTRA_COLUMNS = ["joint_9.position", "force.x", "time", "note", "", " stop ", "joint_1.velocity", "x.position",
                  '"force.y"', "force.x "]


@st.composite
def csv_text(draw, joints=("joint_1", "joint_2", "joint_3", "joint_4")) -> bytes:
    """A samples CSV for ``joints``, possibly broken in several ways at once (see the module doc).
    Hypothesis draws a seed and a damage mask (few draws: fast); a generator seeded with it builds the
    file, so every example is reproducible from the two numbers hypothesis reports."""
    seed = draw(st.integers(0, 2**32 - 1))
    mask = draw(st.integers(0, 2**10 - 1))  # which kinds of damage, one bit each
    n = draw(st.integers(0, 12))
    rng = np.random.default_rng(seed)
    cols = ["time"] + [f"{j}.position" for j in joints] + \
        ["force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"]
    if mask & 1:
        cols += [f"{j}.velocity" for j in joints]
    if mask & 2:  # a column dropped
        cols.pop(int(rng.integers(len(cols))))
    if mask & 4:  # an extra column: unknown joint, duplicate, empty name, ...
        cols.append(_EXTRA_COLUMNS[int(rng.integers(len(_EXTRA_COLUMNS)))])
    if mask & 8:
        cols = [cols[i] for i in rng.permutation(len(cols))]
    lines = [",".join(cols)]
    for k in range(n):
        cells = [repr(0.008 * k) if c == "time" and not mask & 16 else repr(float(rng.uniform(-10, 10)))
                 for c in cols]
        if mask & 32 and rng.random() < 0.3 and cells:  # a bad cell
            cells[int(rng.integers(len(cells)))] = _BAD_CELLS[int(rng.integers(len(_BAD_CELLS)))]
        if mask & 64 and rng.random() < 0.2:  # a ragged row
            cells = cells[:-1] if cells and rng.random() < 0.5 else cells + ["1"]
        lines.append(",".join(cells))
    text = "\n".join(lines) + ["\n", "", "\r\n", "\n\n"][int(rng.integers(4))]
    data = text.encode("utf-8")
    if mask & 128:
        data = b"\xef\xbb\xbf" + data
    if mask & 256:  # random bytes inserted (invalid UTF-8, NUL, control characters)
        at = int(rng.integers(len(data) + 1))
        data = data[:at] + rng.bytes(int(rng.integers(1, 5))) + data[at:]
    if mask & 512:  # cut off anywhere
        data = data[:int(rng.integers(len(data) + 1))]
    return data


@st.composite
def mutated(draw, good: bytes, cuts_only: bool = False) -> bytes:
    """``good`` with a few edits: cut off; or slices deleted, duplicated or overwritten with random bytes."""
    data = bytearray(good)
    if cuts_only or draw(st.integers(0, 3)) == 0:
        return bytes(data[:draw(st.integers(0, len(data)))])
    for _ in range(draw(st.integers(1, 3))):
        if not data:
            break
        a = draw(st.integers(0, len(data) - 1))
        b = draw(st.integers(a, min(len(data), a + 64)))
        kind = draw(st.sampled_from(["delete", "duplicate", "overwrite", "insert"]))
        if kind == "delete":
            del data[a:b]
        elif kind == "duplicate":
            data[a:a] = data[a:b]
        elif kind == "overwrite":
            data[a:b] = draw(st.binary(min_size=b - a, max_size=b - a))
        else:
            data[a:a] = draw(st.binary(min_size=1, max_size=16))
    return bytes(data)


_leaf = st.one_of(st.none(), st.booleans(), st.integers(-5, 5), st.floats(allow_nan=True, allow_infinity=True),
                  st.text(max_size=8))
yaml_docs = st.recursive(_leaf, lambda inner: st.one_of(
    st.lists(inner, max_size=40),
    st.dictionaries(st.sampled_from(["sensor", "offset", "calibration_matrix", "links", "link_1", "mass",
                                     "com", "inertia", "matrix", "x"]), inner, max_size=4)), max_leaves=60)
