"""Property-based fuzzing of the commands that read files (hypothesis, profile ``ci`` of
tests/support/fuzz.py), in process: whatever the input, exit 0 with the output written, or exit 1
with one line ``basesense <command>: error: ...`` and no output file; never an exception out of
``basesense.cli.main`` (a traceback); the input byte-for-byte unchanged."""
from __future__ import annotations

import atexit
import contextlib
import io
import shutil
import tempfile
from pathlib import Path

from hypothesis import event, given, settings
from hypothesis import strategies as st

from basesense import cli
from support.fuzz import csv_text, examples, mutated, random_bytes
from support.io_data import killed_copy, mcap_bag

_TMP = Path(tempfile.mkdtemp(prefix="basesense_fuzz_cli_"))
atexit.register(shutil.rmtree, _TMP, True)


def _run(command: str, inputs: dict[str, bytes], args, outputs) -> int:
    """Write ``inputs`` (name -> bytes) to a fresh folder, run ``basesense <args>`` there (names in
    ``args`` made paths), check the contract, return the exit status."""
    folder = _TMP / "case"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    for name, data in inputs.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
    argv = [str(folder / a[1:]) if a.startswith("@") else a for a in args]
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(argv)
    text = err.getvalue()
    event(f"exit {code}")  # the share of accepted inputs: --hypothesis-show-statistics
    assert "Traceback" not in text
    for name, data in inputs.items():
        assert (folder / name).read_bytes() == data, f"{name} changed"
    if code == 0:
        assert all((folder / o).is_file() for o in outputs)
    else:
        assert code == 1
        errors = [line for line in text.splitlines() if line.startswith(f"basesense {command}: error: ")]
        assert len(errors) == 1, text
        assert not any((folder / o).exists() for o in outputs), "an output was left by a failed command"
        assert not [p.name for p in folder.iterdir() if p.name.startswith(".")], "a temporary was left"
    return code


@settings(max_examples=examples(400))
@given(data=st.one_of(csv_text(), random_bytes))
def test_estimate_on_any_csv(data):
    """Classes: csv_text, random_bytes as --input of `basesense estimate` (testarm, static mode)."""
    _run("estimate", {"in.csv": data}, ["estimate", "--urdf", "testarm", "--input", "@in.csv",
                                        "--output", "@out/t.csv"], ["out/t.csv"])


@settings(max_examples=examples(60))
@given(data=st.one_of(csv_text(), random_bytes))
def test_identify_mass_on_any_csv(data):
    """Classes: csv_text, random_bytes as --input of `basesense identify mass` (testarm)."""
    _run("identify", {"in.csv": data}, ["identify", "mass", "--urdf", "testarm", "--input", "@in.csv",
                                        "--output", "@p.yaml", "--plot", "@p.png"], ["p.yaml"])


_LOADS = ("axis,load,reading.fx,reading.fy,reading.fz,reading.mx,reading.my,reading.mz\n"
          + "".join(f"{a},{k + 1},{k},0.5,0,0,0.1,{k % 3}\n" for k, a in enumerate(["fx", "fy", "fz", "mx", "my", "mz",
                                                                                 "none"] * 8))).encode()


@settings(max_examples=examples(200))
@given(loads=st.one_of(mutated(_LOADS), random_bytes), true=st.one_of(st.none(), random_bytes,
                                                                     mutated(b"calibration_matrix: [" + b"1, " * 35 + b"1]\n")))
def test_calibrate_on_any_loads_and_true_matrix(loads, true):
    """Classes: mutated load CSV, random_bytes; --true-matrix absent, random_bytes or a mutated YAML."""
    inputs = {"loads.csv": loads}
    args = ["calibrate", "--input", "@loads.csv", "--output", "@c.yaml"]
    if true is not None:
        inputs["true.yaml"] = true
        args += ["--true-matrix", "@true.yaml"]
    _run("calibrate", inputs, args, ["c.yaml"])


_URDF = None


@settings(max_examples=examples(150))
@given(edit=st.data())
def test_estimate_with_any_urdf(edit):
    """Classes: mutated testarm URDF, random_bytes as --urdf of `basesense estimate`."""
    global _URDF
    if _URDF is None:
        from arm_description import urdf_path

        _URDF = urdf_path("testarm").read_bytes()
    urdf = edit.draw(st.one_of(mutated(_URDF), random_bytes))
    inputs = {"r.urdf": urdf, "in.csv": _samples()}
    _run("estimate", inputs, ["estimate", "--urdf", "@r.urdf", "--input", "@in.csv", "--output", "@t.csv"],
         ["t.csv"])


_CACHE = {}


def _samples() -> bytes:
    if "csv" not in _CACHE:
        from support.io_data import samples_csv

        _CACHE["csv"] = samples_csv(_TMP / "samples.csv").read_bytes()
    return _CACHE["csv"]


def _bag_files() -> dict:
    if "bag" not in _CACHE:
        root = Path(tempfile.mkdtemp(dir=_TMP))
        mcap_bag(root / "bag", n=20)
        writer = mcap_bag(root / "live", n=20, flush_every=5, keep_open=True)
        try:
            killed = killed_copy(root / "live", writer, root / "killed")
        finally:
            writer.close()
        _CACHE["bag"] = {"mcap": (root / "bag" / "bag.mcap").read_bytes(),
                         "metadata": (root / "bag" / "metadata.yaml").read_bytes(),
                         "killed": next(killed.glob("*.mcap")).read_bytes()}
    return _CACHE["bag"]


@settings(max_examples=examples(150))
@given(edit=st.data())
def test_bag_commands_on_any_bag(edit):
    """Classes: a bag with its MCAP or metadata.yaml mutated or cut, a killed recording (cut or
    mutated); through `bag info`, `estimate`, `identify inertial` and `bag reindex`."""
    files = _bag_files()
    kind = edit.draw(st.sampled_from(["mcap", "metadata", "killed"]))
    inputs = {"bag/bag.mcap": files["mcap"], "bag/metadata.yaml": files["metadata"]}
    if kind == "killed":
        inputs = {"bag/bag.mcap": edit.draw(mutated(files["killed"]))}
    else:
        inputs[f"bag/{'bag.mcap' if kind == 'mcap' else 'metadata.yaml'}"] = edit.draw(
            mutated(inputs[f"bag/{'bag.mcap' if kind == 'mcap' else 'metadata.yaml'}"]))
    command = edit.draw(st.sampled_from(["info", "estimate", "identify", "reindex"]))
    if command == "info":
        _run("bag", inputs, ["bag", "info", "@bag"], [])
    elif command == "reindex":
        _run("bag", inputs, ["bag", "reindex", "@bag", "-o", "@rec"], ["rec/metadata.yaml"])
    elif command == "estimate":
        _run("estimate", inputs, ["estimate", "--urdf", "testarm", "--input", "@bag", "--output", "@t.csv"],
             ["t.csv"])
    else:
        _run("identify", inputs, ["identify", "inertial", "--urdf", "testarm", "--input", "@bag", "--output",
                                  "@p.yaml", "--no-progress"], ["p.yaml"])
