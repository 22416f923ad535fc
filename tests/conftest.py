"""Fixtures shared by every test package, and the order CI runs the tests in."""
import pytest

from basesense.ros_env import reserve_domain_id


@pytest.fixture
def domain():
    """A free ROS domain id, locked for the test (fixed ids collide with concurrent test runs)."""
    with reserve_domain_id() as reservation:
        yield reservation.domain_id


def pytest_collection_modifyitems(session, config, items):
    """Files holding slow (end-to-end) tests first, each file's tests in their own order: with the
    tests spread over two workers by file (``make test``: pytest-xdist ``--dist loadfile``), the long
    files then start at once instead of leaving one worker alone with them at the end."""
    slow_files = {item.path for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.path not in slow_files)  # stable: file order kept within each group
