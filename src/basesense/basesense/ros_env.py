"""The ROS 2 environment the basesense tools work in.

* :class:`CommandError`: an error a person can act on; ``basesense`` prints it and exits 1.
* ROS domain ids: :func:`domain_id_from_env`, :func:`reserve_domain_id` (an flock per id, so
  concurrent launchers and tests on one machine pick different domains).
* :func:`ros_child_env`: the environment a node process gets (domain id, loopback discovery).
* :class:`RosSession`: a private rclpy context plus one hidden node on a chosen domain, used by the
  command-line tools to look at the graph and call services without touching rclpy's default
  context or installing signal handlers.
"""

from __future__ import annotations

import argparse
import fcntl
import os
import random
import tempfile
import time
from collections.abc import Callable, Mapping
from pathlib import Path

DOMAIN_ID_MIN = 1
DOMAIN_ID_MAX = 101
DOMAIN_ID_VAR = "ROS_DOMAIN_ID"
DISCOVERY_RANGE_VAR = "ROS_AUTOMATIC_DISCOVERY_RANGE"
LOCK_DIR = Path(tempfile.gettempdir()) / "basesense-domains"


class CommandError(Exception):
    """An error with a message a person can act on (printed by ``basesense``, exit status 1)."""


def domain_id_from_env(default: int = 0) -> int:
    """ROS_DOMAIN_ID from the environment (``default`` when unset or empty)."""
    text = os.environ.get(DOMAIN_ID_VAR, "").strip()
    if not text:
        return default
    try:
        return int(text)
    except ValueError:
        raise CommandError(f"{DOMAIN_ID_VAR}={text!r} is not an integer") from None


def resolve_domain_id(domain_id: int | None) -> int:
    """The explicit ``--domain-id`` if given, else ROS_DOMAIN_ID, else 0."""
    return domain_id_from_env() if domain_id is None else int(domain_id)


class DomainReservation:
    """A ROS domain id held by this process (released on :meth:`release` or exit).

    ``locked`` is False when the id was asked for explicitly but another process already holds it:
    the caller gets the id anyway (the user asked for it), just without exclusivity.
    """

    def __init__(self, domain_id: int, fd: int | None):
        self.domain_id = domain_id
        self._fd = fd

    @property
    def locked(self) -> bool:
        """True while this process holds the lock."""
        return self._fd is not None

    def release(self) -> None:
        """Release the lock (idempotent)."""
        if self._fd is not None:
            os.close(self._fd)  # closing drops the flock
            self._fd = None

    def __enter__(self) -> DomainReservation:
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    def __repr__(self) -> str:
        return f"DomainReservation({self.domain_id}, locked={self.locked})"


def _try_lock(domain_id: int) -> int | None:
    LOCK_DIR.mkdir(parents=True, exist_ok=True)
    fd = os.open(LOCK_DIR / f"{domain_id}.lock", os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return None
    return fd


def reserve_domain_id(domain_id: int | None = None) -> DomainReservation:
    """Hold a ROS domain id: ``domain_id`` if given, else a random free one in 1..101.

    "Free" means no other basesense launcher or test on this machine holds it (an flock on
    ``<tmp>/basesense-domains/<id>.lock``); processes that do not use this helper are not seen.
    """
    if domain_id is not None:
        if not 0 <= int(domain_id) <= 232:
            raise CommandError(f"ROS domain id {domain_id} is outside 0..232")
        return DomainReservation(int(domain_id), _try_lock(int(domain_id)))
    candidates = list(range(DOMAIN_ID_MIN, DOMAIN_ID_MAX + 1))
    random.SystemRandom().shuffle(candidates)
    for candidate in candidates:
        fd = _try_lock(candidate)
        if fd is not None:
            return DomainReservation(candidate, fd)
    raise CommandError(
        f"every ROS domain id {DOMAIN_ID_MIN}..{DOMAIN_ID_MAX} is held by another basesense "
        f"process (locks in {LOCK_DIR}); pass --domain-id explicitly")


def ros_child_env(domain_id: int, extra: Mapping[str, object] | None = None,
                  base: Mapping[str, str] | None = None) -> dict[str, str]:
    """Environment for a ROS process on ``domain_id`` with loopback-only discovery.

    ``extra`` entries (stringified) override everything else.
    """
    env = dict(os.environ if base is None else base)
    env[DOMAIN_ID_VAR] = str(domain_id)
    env[DISCOVERY_RANGE_VAR] = "LOCALHOST"
    env.setdefault("PYTHONUNBUFFERED", "1")  # so "[name] ..." lines stream as they are printed
    for key, value in (extra or {}).items():
        env[str(key)] = str(value)
    return env


def full_node_name(name: str, namespace: str = "") -> str:
    """``'talker'`` -> ``'/talker'``; ``('talker', '/arm')`` -> ``'/arm/talker'``."""
    if name.startswith("/"):
        return name
    namespace = namespace.strip("/")
    return f"/{namespace}/{name}" if namespace else f"/{name}"


def full_topic_name(topic: str) -> str:
    """``topic`` with its leading slash."""
    return topic if topic.startswith("/") else "/" + topic


def add_ros_arguments(parser: argparse.ArgumentParser, timeout: float = 5.0,
                      timeout_help: str = "seconds to wait for the ROS graph") -> None:
    """The ``--domain-id`` and ``--timeout`` options every graph-talking command takes."""
    parser.add_argument("--domain-id", type=int, default=None,
                        help="ROS domain id (default: $ROS_DOMAIN_ID, else 0)")
    parser.add_argument("--timeout", type=float, default=timeout,
                        help=f"{timeout_help} (default {timeout:g})")


class RosSession:
    """A private rclpy context with one hidden node (``_basesense_<tool>_<pid>``) on one domain.

    Use as a context manager. No signal handlers are installed, and the hidden name keeps the
    tool's node out of node listings.
    """

    def __init__(self, tool: str, domain_id: int | None = None):
        self.tool = tool
        self.domain_id = resolve_domain_id(domain_id)
        self.context = None
        self.node = None
        self.executor = None

    def __enter__(self) -> RosSession:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=self.domain_id)
        try:
            self.node = rclpy.create_node(
                f"_basesense_{self.tool}_{os.getpid()}", context=self.context,
                enable_rosout=False, start_parameter_services=False)
            self.executor = SingleThreadedExecutor(context=self.context)
            self.executor.add_node(self.node)
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Shut the session's executor, node and context down."""
        import rclpy

        if self.executor is not None:
            self.executor.shutdown(timeout_sec=1.0)
            self.executor = None
        if self.node is not None:
            self.node.destroy_node()
            self.node = None
        if self.context is not None:
            rclpy.try_shutdown(context=self.context)
            self.context = None

    # -- spinning ---------------------------------------------------------------------------
    def spin_once(self, timeout: float = 0.05) -> None:
        """One executor turn, waiting up to ``timeout`` s."""
        self.executor.spin_once(timeout_sec=timeout)

    def spin_for(self, seconds: float) -> None:
        """Spin the executor for ``seconds`` s."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            self.executor.spin_once(timeout_sec=min(left, 0.05))

    def spin_until(self, predicate: Callable[[], bool], timeout: float | None) -> bool:
        """Spin until ``predicate()`` is true (True) or ``timeout`` seconds pass (False)."""
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            if predicate():
                return True
            if end is not None and time.monotonic() >= end:
                return False
            self.executor.spin_once(timeout_sec=0.05)

    def call(self, future, timeout: float, what: str):
        """Spin until ``future`` completes; :class:`CommandError` naming ``what`` on timeout."""
        if not self.spin_until(future.done, timeout):
            future.cancel()
            raise CommandError(f"no reply to {what} within {timeout:g} s")
        if future.exception() is not None:
            raise CommandError(f"{what} failed: {future.exception()}")
        return future.result()

    # -- graph ------------------------------------------------------------------------------
    def node_names(self) -> list[str]:
        """Full names of the nodes in the graph, hidden ones (``_name``) left out."""
        names = {full_node_name(n, ns) for n, ns in self.node.get_node_names_and_namespaces()
                 if not n.startswith("_")}
        return sorted(names)

    def wait_for_nodes(self, names, timeout: float) -> list[str]:
        """Wait until every full node name in ``names`` is in the graph; return those missing."""
        wanted = {full_node_name(n) for n in names}
        self.spin_until(lambda: wanted <= set(self.node_names()), timeout)
        return sorted(wanted - set(self.node_names()))

    def require_node(self, name: str, timeout: float) -> str:
        """The full name of ``name`` once it is in the graph; else a :class:`CommandError`."""
        full = full_node_name(name)
        if self.wait_for_nodes([full], timeout):
            present = self.node_names()
            raise CommandError(
                f"node {full!r} not found in ROS domain {self.domain_id} within {timeout:g} s; "
                f"nodes: {', '.join(present) if present else '(none)'}")
        return full

    def settle(self, max_seconds: float, quiet: float = 0.5) -> None:
        """Spin until discovery looks complete: another node has been seen and the node and
        topic lists have not changed for ``quiet`` seconds (at most ``max_seconds``).

        Fast DDS discovery of an existing graph takes anywhere from ~0.05 to ~3 s here.
        """
        end = time.monotonic() + max_seconds
        seen, changed = None, time.monotonic()
        while time.monotonic() < end:
            now_seen = (tuple(self.node_names()), tuple(sorted(self.topic_types())))
            if now_seen != seen:
                seen, changed = now_seen, time.monotonic()
            elif seen[0] and time.monotonic() - changed >= quiet:
                return
            self.executor.spin_once(timeout_sec=0.05)

    def topic_types(self) -> dict[str, list[str]]:
        """Every topic of the graph with its types."""
        return dict(self.node.get_topic_names_and_types())
