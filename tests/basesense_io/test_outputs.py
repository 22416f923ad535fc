"""Outputs: the input under any name is refused; a write that fails or is killed leaves no partial file."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest

from basesense_io import InputError
from basesense_io.outputs import atomic_output, check_outputs, write_text


def test_output_that_is_the_input_is_refused(tmp_path):
    data = tmp_path / "in.csv"
    data.write_text("x\n")
    (tmp_path / "link.csv").symlink_to(data)
    os.link(data, tmp_path / "hard.csv")
    for name in ("in.csv", "link.csv", "hard.csv", "./sub/../in.csv"):
        (tmp_path / "sub").mkdir(exist_ok=True)
        with pytest.raises(InputError, match=r"--output: is the input .*in\.csv: refusing to overwrite an input"):
            check_outputs({"--output": tmp_path / name}, [data])
    bag = tmp_path / "bag"
    bag.mkdir()
    with pytest.raises(InputError, match="lies inside the input folder"):
        check_outputs({"--output": bag / "t.csv"}, [bag])
    with pytest.raises(InputError, match="is also --plot"):
        check_outputs({"--output": tmp_path / "o", "--plot": tmp_path / "o"}, [data])
    check_outputs({"--output": tmp_path / "other.csv", "--plot": None}, [data, None])
    assert data.read_text() == "x\n"


def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    out = tmp_path / "new" / "deeper" / "o.csv"  # a missing folder is created
    write_text(out, "first\n")
    with pytest.raises(RuntimeError):
        with atomic_output(out) as f:
            f.write("half")
            raise RuntimeError("interrupted")
    assert out.read_text() == "first\n"
    assert sorted(p.name for p in out.parent.iterdir()) == ["o.csv"]
    mode = out.stat().st_mode & 0o777
    umask = os.umask(0)
    os.umask(umask)
    assert mode == 0o666 & ~umask


def test_sigkill_while_writing_leaves_nothing_under_the_final_name(tmp_path):
    out = tmp_path / "o.csv"
    code = textwrap.dedent(f"""
        import sys, time
        from basesense_io.outputs import atomic_output
        with atomic_output({str(out)!r}) as f:
            f.write("row\\n" * 100000)
            f.flush()
            print("writing", flush=True)
            time.sleep(60)
    """)
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "writing"
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
    assert not out.exists()
    (tmp,) = tmp_path.iterdir()  # the temporary, named as one
    assert tmp.name.startswith(".o.csv.") and tmp.name.endswith(".tmp.csv")


def test_unwritable_folder_is_an_input_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(InputError, match=r"cannot write here"):
        write_text(blocker / "o.csv", "x")
