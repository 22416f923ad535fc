"""support/shared_runs.py: a run is made once per cache folder however many processes ask for it, the
result read back equals the one computed, a failing run hands its exception to each test that needs it."""
from __future__ import annotations

import concurrent.futures
import os

import pytest

from support.shared_runs import Run, SharedRuns


def _made(folder: str, name: str, value: float = 1.0) -> dict:
    """A run that leaves a mark in ``folder`` each time it is made."""
    with open(os.path.join(folder, "made.log"), "a") as f:
        f.write(name + "\n")
    return {"name": name, "value": value / 3.0}


def _fails(name: str) -> dict:
    raise ValueError(f"run {name} failed")


def _ask(folder: str, names: list[str]) -> dict:
    runs = {n: Run(_made, (folder, n)) for n in names}
    return SharedRuns(os.path.join(folder, "cache")).run_all(runs)


def test_each_run_is_made_once_across_processes(tmp_path):
    names = [f"r{i}" for i in range(6)]
    with concurrent.futures.ProcessPoolExecutor(max_workers=3) as pool:  # three "workers" ask at once
        answers = list(pool.map(_ask, [str(tmp_path)] * 3, [names, names[::-1], names[2:]]))
    made = (tmp_path / "made.log").read_text().split()
    assert sorted(made) == names
    for a in answers:
        for n, r in a.items():
            assert r == {"name": n, "value": 1.0 / 3.0}
    # asked again: read back, not made again
    again = SharedRuns(tmp_path / "cache").run_all({n: Run(_made, (str(tmp_path), n)) for n in names})
    assert again == answers[0] and (tmp_path / "made.log").read_text().split() == made


def test_defaults_and_keywords_name_one_run(tmp_path):
    cache = SharedRuns(tmp_path / "cache")
    assert Run(_made, ("x", "a")).key() == Run(_made, ("x", "a", 1.0)).key() == Run(_made, ("x",), {"name": "a"}).key()
    assert Run(_made, ("x", "a")).key() != Run(_made, ("x", "a", 2.0)).key()
    cache.run(Run(_made, (str(tmp_path), "a")))
    cache.run(Run(_made, (str(tmp_path),), {"name": "a", "value": 1.0}))
    assert (tmp_path / "made.log").read_text().split() == ["a"]


def test_a_failing_run_hands_its_exception_to_each_caller(tmp_path):
    cache = SharedRuns(tmp_path / "cache")
    out = cache.run_all({"bad": Run(_fails, ("b",)), "good": Run(_made, (str(tmp_path), "g"))})
    assert isinstance(out["bad"], ValueError) and out["good"]["name"] == "g"
    with pytest.raises(ValueError, match="run b failed"):
        SharedRuns(tmp_path / "cache").run(Run(_fails, ("b",)))  # read back from the cache
