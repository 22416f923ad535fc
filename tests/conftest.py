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


def pytest_collection_modifyitems(session, config, items):
    """Files holding slow (end-to-end) tests first, each file's tests in their own order: with the
    tests spread over two workers by file (``make test``: pytest-xdist ``--dist loadfile``), the long
    files then start at once instead of leaving one worker alone with them at the end."""
    slow_files = {item.path for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.path not in slow_files)  # stable: file order kept within each group
