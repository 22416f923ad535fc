"""Starting a lockstep loop once it is connected (rclpy glue).

arm_sim in lockstep publishes its first sample when ``~/start`` is called and then one sample per
command. A reader that has not matched its writer by then misses the first samples for good: the
estimator tares on a later sample, the controller answers the first ones without their estimate,
and the run is not the experiment. So the caller names the links of the loop -- for each topic the
publishers and subscribers it must have at least -- and :func:`start_when_connected` waits until
the ROS graph shows them all (and the caller's own endpoints have matched), lets the writers match
the readers the graph already shows (:data:`SETTLE`: discovery shows an endpoint before the
writer-reader matching completes), and only then calls the start service (std_srvs/Trigger).

:func:`missing_links` is the same check without waiting, for a node that polls from a timer.
"""
from __future__ import annotations

from typing import Callable, Iterable, Mapping

from rclpy.node import Node

START_SERVICE = "/arm_sim/start"
#: s (wall clock) between "every link visible in the graph" and the start: the writers finish
#: matching the readers the graph already shows.
SETTLE = 2.0

#: {topic: (publishers, subscribers)}, each at least.
Links = Mapping[str, tuple[int, int]]
SpinUntil = Callable[[Callable[[], bool], float], bool]


class StartError(RuntimeError):
    """The loop could not be started; the message says why (which topic, which service)."""


class Stopped(StartError):
    """The caller's ``stop()`` became true while waiting."""


def missing_links(node: Node, links: Links) -> list[str]:
    """The links the graph does not show yet, e.g. ``'joint_states: 2 of 3 subscribers'`` ([] = connected)."""
    out = []
    for topic, (pubs, subs) in links.items():
        have_p, have_s = node.count_publishers(topic), node.count_subscribers(topic)
        if have_p < pubs:
            out.append(f"{topic}: {have_p} of {pubs} publishers")
        if have_s < subs:
            out.append(f"{topic}: {have_s} of {subs} subscribers")
    return out


def _matched(endpoint) -> bool:
    """A subscription that has matched a publisher, or a publisher that has matched a subscription."""
    if hasattr(endpoint, "get_publisher_count"):
        return endpoint.get_publisher_count() > 0
    return endpoint.get_subscription_count() > 0


def start_when_connected(node: Node, spin_until: SpinUntil, links: Links, *, matched: Iterable = (),
                         poll: Callable[[], object] | None = None, ready: Callable[[], bool] | None = None,
                         ready_timeout: float = 10.0, stop: Callable[[], bool] | None = None,
                         settle: float = SETTLE, service: str = START_SERVICE, timeout: float = 60.0,
                         service_timeout: float = 20.0) -> None:
    """Wait for the loop's ``links`` (at most ``timeout`` s), settle, then call ``service``.

    ``spin_until(predicate, seconds) -> bool`` spins the caller's executor (``node`` is on it).
    ``matched``: the caller's own subscriptions / publishers, each to have matched a peer.
    ``poll()`` runs before every check (e.g. a recorder subscribing the topics that appeared).
    ``ready()``: a further condition waited for after the links, best effort: at most ``ready_timeout``
    s, then the start goes on (a recorded topic the graph never publishes must not block the run).
    ``stop()``: raise :class:`Stopped` as soon as it is true. Raises :class:`StartError` with the reason.
    """
    endpoints = list(matched)
    stop = stop or (lambda: False)
    poll = poll or (lambda: None)

    def connected() -> bool:
        poll()
        return not missing_links(node, links) and all(_matched(e) for e in endpoints)

    def check_stop() -> None:
        if stop():
            raise Stopped(f"stopped before {service} was called")

    if not spin_until(lambda: stop() or connected(), timeout):
        unmatched = sum(not _matched(e) for e in endpoints)
        missing = missing_links(node, links) + ([f"{unmatched} of our endpoints unmatched"] if unmatched else [])
        raise StartError(f"the lockstep loop did not connect within {timeout:g} s (missing: {', '.join(missing)})")
    check_stop()
    if ready is not None:
        spin_until(lambda: stop() or (poll(), ready())[1], ready_timeout)
        check_stop()
    spin_until(stop, settle)
    check_stop()
    from std_srvs.srv import Trigger

    client = node.create_client(Trigger, service)
    try:
        if not client.wait_for_service(timeout_sec=service_timeout):
            raise StartError(f"the start service {service} did not appear within {service_timeout:g} s")
        future = client.call_async(Trigger.Request())
        if not spin_until(future.done, service_timeout):
            future.cancel()
            raise StartError(f"no reply from {service} within {service_timeout:g} s")
        if future.exception() is not None:
            raise StartError(f"{service} failed: {future.exception()}")
        reply = future.result()
        if not reply.success:
            raise StartError(f"{service} refused to start: {reply.message}")
    finally:
        node.destroy_client(client)
