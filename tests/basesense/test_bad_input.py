"""Every bad-input case of issue 12 (reading and outputs) through the commands, in process: one line
``basesense <command>: error: <file>: <place>: <expected>``, exit 1, no traceback, no output left,
the input unchanged."""
from __future__ import annotations

import os

import pytest

from basesense import cli
from support.io_data import killed_copy, mcap_bag, samples_csv


def run(capsys, *args) -> tuple[int, str]:
    code = cli.main(list(args))
    return code, capsys.readouterr().err


def estimate(inp, out, urdf="testarm"):
    return ("estimate", "--urdf", str(urdf), "--input", str(inp), "--output", str(out))


def identify(inp, out, urdf="testarm"):
    return ("identify", "mass", "--urdf", str(urdf), "--input", str(inp), "--output", str(out))


def test_binary_input(tmp_path, capsys):
    binary = tmp_path / "data.bin"
    binary.write_bytes(bytes(range(256)) * 4)
    for command in (estimate, identify):
        code, err = run(capsys, *command(binary, tmp_path / "o"))
        assert code == 1 and "data.bin: line 1, column 1: a NUL byte: a binary file, expected a samples CSV" in err
        assert not (tmp_path / "o").exists()


def test_malformed_urdf(tmp_path, capsys):
    urdf = tmp_path / "b.urdf"
    urdf.write_text("x\n")
    data = samples_csv(tmp_path / "s.csv")
    for command in (estimate, identify):
        code, err = run(capsys, *command(data, tmp_path / "o", urdf))
        assert code == 1 and "b.urdf: line 1, column 1: not well-formed XML (syntax error), expected a URDF" in err


def test_killed_and_truncated_bags_point_to_reindex(tmp_path, capsys):
    bag = tmp_path / "bag"
    writer = mcap_bag(bag, n=20, flush_every=5, keep_open=True)
    try:
        killed = killed_copy(bag, writer, tmp_path / "killed")
    finally:
        writer.close()
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "metadata.yaml").write_bytes((bag / "metadata.yaml").read_bytes())
    (cut / "bag.mcap").write_bytes((bag / "bag.mcap").read_bytes()[:-200])
    for args in (("bag", "info", str(killed)), estimate(killed, tmp_path / "o"), identify(killed, tmp_path / "o")):
        code, err = run(capsys, *args)
        assert code == 1 and "metadata.yaml: missing: the recording was not closed (killed?)" in err, err
        assert f"`basesense bag reindex {killed}`" in err
    for args in (("bag", "info", str(cut)), estimate(cut, tmp_path / "o"), identify(cut, tmp_path / "o")):
        code, err = run(capsys, *args)
        assert code == 1 and "cannot read the bag" in err and f"`basesense bag reindex {cut}`" in err, err
    # the way out: reindex, then the commands read the recovered bag
    code, err = run(capsys, "bag", "reindex", str(killed))
    assert code == 0 and "recovered 40 messages (/base_wrench: 20, /joint_states: 20)" in err
    assert "is unchanged" in err and not (killed / "metadata.yaml").exists()
    recovered = tmp_path / "killed_reindexed"
    assert run(capsys, "bag", "info", str(recovered))[0] == 0
    assert run(capsys, *estimate(recovered, tmp_path / "t.csv"))[0] == 0
    assert len((tmp_path / "t.csv").read_text().splitlines()) == 21


def test_calibrate_true_matrix_with_another_key(tmp_path, capsys):
    loads = tmp_path / "loads.csv"
    loads.write_text("axis,load,reading.fx,reading.fy,reading.fz,reading.mx,reading.my,reading.mz\n"
                     "fx,1,1,0,0,0,0,0\n")
    true = tmp_path / "true.yaml"
    true.write_text("matrix: [1, 2, 3]\n")
    code, err = run(capsys, "calibrate", "--input", str(loads), "--output", str(tmp_path / "c.yaml"),
                    "--true-matrix", str(true))
    assert code == 1 and ("true.yaml: key 'calibration_matrix': missing: expected 36 numbers (C row-major); "
                          "the keys there are ['matrix']") in err
    assert not (tmp_path / "c.yaml").exists()


def test_duplicate_wrench_column(tmp_path, capsys):
    data = samples_csv(tmp_path / "s.csv", extra="force.x")
    for command in (estimate, identify):
        code, err = run(capsys, *command(data, tmp_path / "o"))
        assert code == 1 and "s.csv: line 1: column 'force.x' appears twice (columns 6 and 12)" in err


def test_identify_refuses_a_joint_the_urdf_lacks(tmp_path, capsys):
    data = samples_csv(tmp_path / "s.csv", extra="joint_9.position")
    code, err = run(capsys, *identify(data, tmp_path / "o.yaml"))
    assert code == 1 and "column 'joint_9.position': unknown joint 'joint_9'; the URDF's joints are" in err


def test_bom_csv_reads_like_the_same_file_without(tmp_path, capsys):
    plain = samples_csv(tmp_path / "s.csv")
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    assert run(capsys, *estimate(plain, tmp_path / "a.csv"))[0] == 0
    assert run(capsys, *estimate(bom, tmp_path / "b.csv"))[0] == 0
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()


def test_output_into_a_missing_folder_is_created(tmp_path, capsys):
    """The rule of every command (as ``record`` and ``identify`` already did): missing folders of an
    output are created."""
    data = samples_csv(tmp_path / "s.csv")
    out = tmp_path / "new" / "folder" / "t.csv"
    assert run(capsys, *estimate(data, out))[0] == 0
    assert out.read_text().startswith("time,joint_1.effort")


@pytest.mark.parametrize("how", ["same", "symlink", "hardlink"])
def test_output_that_is_the_input_is_refused(tmp_path, capsys, how):
    data = samples_csv(tmp_path / "s.csv")
    before = data.read_bytes()
    out = tmp_path / "out.csv"
    if how == "same":
        out = data
    elif how == "symlink":
        out.symlink_to(data)
    else:
        os.link(data, out)
    for command in (estimate, identify):
        code, err = run(capsys, *command(data, out))
        assert code == 1 and "--output: is the input" in err and "refusing to overwrite an input" in err
        assert data.read_bytes() == before
    code, err = run(capsys, "calibrate", "--input", str(data), "--output", str(out))
    assert code == 1 and "refusing to overwrite an input" in err and data.read_bytes() == before
