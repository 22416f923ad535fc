"""Property-based fuzzing of the readers (hypothesis, profile ``ci`` of tests/support/fuzz.py):
whatever the bytes, a reader returns a well-formed result or raises InputError naming the file,
never anything else, and never changes the file. Example counts and input classes: see each test;
``tests/basesense/test_fuzz_commands.py`` does the same through the commands."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from basesense_io import InputError
from support.fuzz import csv_text, examples, mutated, random_bytes, yaml_docs
from support.io_data import TESTARM_JOINTS, killed_copy, mcap_bag

JOINTS = TESTARM_JOINTS


_TMP = tempfile.TemporaryDirectory(prefix="basesense_fuzz_")  # one folder for the module: a file per reader


def _file(folder, name: str, data: bytes) -> Path:
    path = Path(folder) / name
    path.write_bytes(data)
    return path


def _check(reader, path: Path):
    """``reader(path)``: its result, or None after an InputError naming ``path``; the file unchanged."""
    before = path.read_bytes() if path.is_file() else None
    try:
        return reader(path)
    except InputError as err:
        assert str(err).startswith(str(path)) and "\n" not in err.expected
        return None
    finally:
        if before is not None:
            assert path.read_bytes() == before


@settings(max_examples=examples(1200))
@given(data=st.one_of(csv_text(), random_bytes))
def test_samples_csv_reader(data):
    """Classes: csv_text (mutated samples CSVs), random_bytes."""
    from basesense_io.samples import read_samples_csv

    got = _check(lambda p: read_samples_csv(p, JOINTS, ("stop",)), _file(_TMP.name, "s.csv", data))
    if got is not None:
        n = len(got.time)
        assert n > 0 and got.position.shape == (n, 4) and got.wrench.shape == (n, 6)
        assert np.all(np.isfinite(got.position)) and np.all(np.isfinite(got.wrench)) and np.all(np.diff(got.time) > 0)


@settings(max_examples=examples(500))
@given(data=st.one_of(yaml_docs.map(lambda d: __import__("yaml").safe_dump(d).encode()),
                      st.text(alphabet=" :-[]{},#&*!|>'\"%@`\n\tab01.", max_size=200).map(str.encode),
                      random_bytes))
def test_yaml_readers(data):
    """Classes: yaml_docs (any document), YAML punctuation soup, random_bytes; through load_yaml, the
    calibration reader of identify (--calibration), ft_estimator's parameter file (--params) and
    calibrate --true-matrix."""
    from basesense.calibrate import read_true_matrix
    from basesense_io.yamldoc import load_yaml
    from ft_estimator import load_parameters
    from identification.pipeline import load_calibration

    path = _file(_TMP.name, "p.yaml", data)
    _check(load_yaml, path)
    cal = _check(load_calibration, path)
    if cal is not None:
        assert np.asarray(cal["calibration_matrix"]).shape == (36,) and np.all(np.isfinite(cal["offset"]))
    true = _check(read_true_matrix, path)
    assert true is None or (len(true) == 36 and np.all(np.isfinite(true)))
    try:
        load_parameters(path)
    except ValueError:  # its documented error (InputError is one); the command prints it
        pass
    assert path.read_bytes() == data


_URDF = None


def _good_urdf() -> bytes:
    global _URDF
    if _URDF is None:
        from arm_description import urdf_path

        _URDF = urdf_path("testarm").read_bytes()
    return _URDF


@settings(max_examples=examples(300))
@given(edit=st.data())
def test_urdf_reader_and_model(edit):
    """Classes: mutated testarm URDF (cut, slices deleted/duplicated/overwritten), random_bytes; read
    and built into the model (the path every command takes)."""
    from arm_description.model import ArmModel

    data = edit.draw(st.one_of(mutated(_good_urdf()), random_bytes))
    model = _check(ArmModel.from_urdf, _file(_TMP.name, "r.urdf", data))
    assert model is None or len(model.joint_names) >= 1


_BAG = {}


def _good_bag() -> dict:
    """The files of a closed bag and of a killed one (20 pairs, flushed every 5)."""
    if not _BAG:
        with tempfile.TemporaryDirectory() as folder:
            root = Path(folder)
            mcap_bag(root / "bag", n=20)
            _BAG["mcap"] = (root / "bag" / "bag.mcap").read_bytes()
            _BAG["metadata"] = (root / "bag" / "metadata.yaml").read_bytes()
            writer = mcap_bag(root / "live", n=20, flush_every=5, keep_open=True)
            try:
                killed = killed_copy(root / "live", writer, root / "killed")
            finally:
                writer.close()
            _BAG["killed"] = next(killed.glob("*.mcap")).read_bytes()
    return _BAG


@settings(max_examples=examples(300))
@given(edit=st.data())
def test_bag_reader_and_reindex(edit):
    """Classes: a closed bag with its MCAP file and/or metadata.yaml mutated or cut (or metadata
    removed), a killed recording's MCAP mutated or cut, random_bytes as the MCAP. Both the reader
    (every message deserialized) and reindex either succeed or raise InputError; reindex of a cut
    killed file recovers whole chunks only (a multiple of 5 pairs) and leaves the source unchanged."""
    from basesense_io.bag import messages, open_bag
    from basesense_io.reindex import reindex

    good = _good_bag()
    kind = edit.draw(st.sampled_from(["mcap", "metadata", "no_metadata", "killed_cut", "killed", "random"]))
    mcap, meta = good["mcap"], good["metadata"]
    if kind == "mcap":
        mcap = edit.draw(mutated(mcap))
    elif kind == "metadata":
        meta = edit.draw(mutated(meta))
    elif kind in ("killed", "killed_cut"):
        mcap, meta = edit.draw(mutated(good["killed"], cuts_only=kind == "killed_cut")), None
    elif kind == "random":
        mcap = edit.draw(random_bytes)
    else:
        meta = None
    with tempfile.TemporaryDirectory() as folder:
        bag = Path(folder) / "bag"
        bag.mkdir()
        _file(bag, "bag.mcap", mcap)
        if meta is not None:
            _file(bag, "metadata.yaml", meta)

        def read_all(path):
            with open_bag(path) as reader:
                return sum(1 for _ in messages(reader, reader.connections, path))

        _check(read_all, bag)
        result = _check(lambda p: reindex(p, Path(folder) / "out"), bag)
        assert (bag / "bag.mcap").read_bytes() == mcap
        if result is not None:  # every complete record is kept; a corrupt message in one is the reader's to report
            assert _check(read_all, Path(folder) / "out") in (None, result.messages)
            if kind == "killed_cut":
                assert result.messages % 10 == 0 and result.messages <= 40
        else:
            assert not (Path(folder) / "out").exists()
