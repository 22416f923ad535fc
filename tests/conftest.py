"""Fixtures shared by every test package, and the order CI runs the tests in."""
import os

import pytest

from basesense.ros_env import reserve_domain_id
from support.shared_runs import SharedRuns


@pytest.fixture
def domain():
    """A free ROS domain id, locked for the test (fixed ids collide with concurrent test runs)."""
    with reserve_domain_id() as reservation:
        yield reservation.domain_id


@pytest.fixture(scope="session")
def shared_runs(tmp_path_factory):
    """Long deterministic runs made once per session and shared by every test (and xdist worker) that
    asserts on them (support/shared_runs.py); in the controller's base temp directory, which holds each
    worker's own."""
    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent
    return SharedRuns(base / "shared-runs")


# The files that take longest in ``make test`` (minutes each), the longest first; every other file holding slow
# tests follows, then the fast ones. Only the order of the files changes, never a test.
LONGEST = ("experiments/test_targets_offline.py", "experiments/test_force_experiments_offline.py")


def pytest_collection_modifyitems(session, config, items):
    """Files holding slow (end-to-end) tests first, the LONGEST of them before the others, each file's tests
    in their own order. ``make test`` spreads whole files over two workers (pytest-xdist ``--dist loadfile``
    with ``--no-loadscope-reorder``, which keeps this order instead of sorting the files by their number of
    tests): the long files then start at once instead of leaving one worker alone with them at the end."""
    root = config.rootpath / "tests"
    slow_files = {item.path for item in items if item.get_closest_marker("slow")}

    def rank(item) -> int:
        rel = item.path.relative_to(root).as_posix() if item.path.is_relative_to(root) else ""
        if rel in LONGEST:
            return LONGEST.index(rel)
        return len(LONGEST) + (item.path not in slow_files)

    items.sort(key=rank)  # stable: file order kept within each group
