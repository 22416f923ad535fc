"""The reading layer, kind by kind: each bad input gives one InputError naming the file, the place and
what was expected (the command tests in tests/basesense/test_bad_input.py show the same through the CLI)."""
from __future__ import annotations

import pytest

from basesense_io import InputError
from basesense_io.samples import read_samples_csv
from basesense_io.table import read_table
from basesense_io.text import read_text
from basesense_io.urdf import read_urdf
from basesense_io.yamldoc import key, load_yaml, numbers
from support.io_data import TESTARM_JOINTS, samples_csv


def test_text_binary_non_utf8_and_bom(tmp_path):
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"time,a\n0,1\n\x00\x01\x02")
    with pytest.raises(InputError, match=r"b\.csv: line 3, column 1: a NUL byte: a binary file"):
        read_text(binary, "samples CSV")
    latin = tmp_path / "l.csv"
    latin.write_bytes("time,a\n0,\xe9\n".encode("latin-1"))
    with pytest.raises(InputError, match=r"l\.csv: line 2, column 3: byte 0xe9 is not UTF-8"):
        read_text(latin)
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbftime,a\n")
    assert read_text(bom) == "time,a\n"
    with pytest.raises(InputError, match="is a folder"):
        read_text(tmp_path)
    with pytest.raises(InputError, match="no such file"):
        read_text(tmp_path / "none")


def test_table_duplicate_column_and_ragged_rows(tmp_path):
    dup = tmp_path / "dup.csv"
    dup.write_text("time,force.x,force.y,force.x\n0,1,2,3\n")
    with pytest.raises(InputError, match=r"dup\.csv: line 1: column 'force\.x' appears twice \(columns 2 and 4\)"):
        read_table(dup)
    ragged = tmp_path / "r.csv"
    ragged.write_text("time,a\n0,1\n1,2,3\n")
    with pytest.raises(InputError, match=r"line 3: 3 values, expected 2"):
        read_table(ragged)
    empty = tmp_path / "e.csv"
    empty.write_text("\n\n")
    with pytest.raises(InputError, match="empty file, expected a header row"):
        read_table(empty)


def test_samples_bom_unknown_joint_and_order(tmp_path):
    good = samples_csv(tmp_path / "g.csv")
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + good.read_bytes())
    a, b = read_samples_csv(good, TESTARM_JOINTS), read_samples_csv(bom, TESTARM_JOINTS)
    assert (a.position == b.position).all() and a.time_text == b.time_text
    extra = samples_csv(tmp_path / "j9.csv", extra="joint_9.position")
    with pytest.raises(InputError, match=r"column 'joint_9\.position': unknown joint 'joint_9'"):
        read_samples_csv(extra, TESTARM_JOINTS)
    header_only = tmp_path / "h.csv"
    header_only.write_text(good.read_text().splitlines()[0] + "\n")
    with pytest.raises(InputError, match="a header but no data rows"):
        read_samples_csv(header_only, TESTARM_JOINTS)


def test_yaml_syntax_keys_and_numbers(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("sensor:\n  offset: [1, 2\n")
    with pytest.raises(InputError, match=r"bad\.yaml: line \d+, column \d+: not valid YAML"):
        load_yaml(bad)
    other = tmp_path / "other.yaml"
    other.write_text("matrix: [1, 2]\n")
    doc = load_yaml(other)
    with pytest.raises(InputError, match=r"key 'calibration_matrix': missing: expected 36 numbers; the keys there are \['matrix'\]"):
        key(doc, "calibration_matrix", other, "36 numbers")
    with pytest.raises(InputError, match=r"key 'matrix': expected a list of 36 finite numbers, found \[1, 2\]"):
        numbers(doc["matrix"], other, "matrix", 36)
    with pytest.raises(InputError, match=r"key 'matrix': expected a mapping with key 'x', found list"):
        key(doc, "matrix.x", other)


def test_urdf_malformed_and_not_a_robot(tmp_path):
    bad = tmp_path / "b.urdf"
    bad.write_text("x\n")
    with pytest.raises(InputError, match=r"b\.urdf: line 1, column 1: not well-formed XML \(syntax error\), expected a URDF"):
        read_urdf(bad)
    unclosed = tmp_path / "u.urdf"
    unclosed.write_text('<robot name="r">\n  <link name="a">\n</robot>\n')
    with pytest.raises(InputError, match=r"u\.urdf: line 3, column 3: not well-formed XML \(mismatched tag\)"):
        read_urdf(unclosed)
    other = tmp_path / "o.urdf"
    other.write_text("<sdf/>")
    with pytest.raises(InputError, match=r"root element: <sdf>, expected a URDF's <robot>"):
        read_urdf(other)


def test_model_from_a_urdf_pinocchio_cannot_build(tmp_path):
    from arm_description.model import ArmModel

    bad = tmp_path / "j.urdf"
    bad.write_text('<robot name="r"><link name="base_ft_sensor"/><joint name="j" type="revolute">'
                   '<parent link="base_ft_sensor"/><child link="nothere"/></joint></robot>')
    with pytest.raises(InputError, match=r"j\.urdf: not a URDF pinocchio can build"):
        ArmModel.from_urdf(bad)
