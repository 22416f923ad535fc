"""Time accounting for a node process, loaded only by bench/lockstep_profile.py (it puts this folder
on the PYTHONPATH of the graph's processes and sets BASESENSE_PROFILE to an output file).

The main thread's CPU time (``time.thread_time``: on a loaded machine wall time would charge other
processes' turns to whatever was running) is split into: inside subscription/timer callbacks (by
topic), inside ``Publisher.publish`` (by topic, nested in the callbacks' time), inside
``ArmSimulator.advance`` (nested too) and in the executor's wait for work; what is left of the
spinning time is the executor's own bookkeeping (building wait sets, taking messages). The process's
whole CPU time (DDS threads included) and the window's wall time are written beside it.
"""
import json
import os
import time

OUT = os.environ.get("BASESENSE_PROFILE")

if OUT:
    clock = time.thread_time
    totals: dict[str, list] = {}  # key -> [seconds, calls]

    def add(key: str, dt: float) -> None:
        slot = totals.setdefault(key, [0.0, 0])
        slot[0] += dt
        slot[1] += 1

    def timed(key: str, fn):
        def wrapper(*args, **kwargs):
            t = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                add(key, clock() - t)
        return wrapper

    import rclpy.executors as _ex
    import rclpy.node as _node
    import rclpy.publisher as _pub

    _create_subscription = _node.Node.create_subscription

    def create_subscription(self, msg_type, topic, callback, *args, **kwargs):
        return _create_subscription(self, msg_type, topic, timed(f"callback {topic}", callback), *args, **kwargs)

    _node.Node.create_subscription = create_subscription
    _create_timer = _node.Node.create_timer

    def create_timer(self, period, callback, *args, **kwargs):
        return _create_timer(self, period, timed("callback timers", callback), *args, **kwargs)

    _node.Node.create_timer = create_timer
    _publish = _pub.Publisher.publish

    def publish(self, msg):
        t = clock()
        try:
            return _publish(self, msg)
        finally:
            add(f"publish {self.topic_name}", clock() - t)

    _pub.Publisher.publish = publish

    class WaitSet:
        """The executor's wait set with its blocking ``wait`` timed (idle time)."""

        def __init__(self, *args, **kwargs):
            self._ws = _WaitSet(*args, **kwargs)

        def wait(self, timeout):
            t = clock()
            try:
                return self._ws.wait(timeout)
            finally:
                add("idle (executor wait)", clock() - t)

        def __getattr__(self, name):
            return getattr(self._ws, name)

        def __enter__(self):
            self._ws.__enter__()
            return self

        def __exit__(self, *exc):
            return self._ws.__exit__(*exc)

    _WaitSet = _ex._rclpy.WaitSet
    _ex._rclpy.WaitSet = WaitSet
    _spin_once = _ex.SingleThreadedExecutor.spin_once

    def spin_once(self, timeout_sec=None):
        t = clock()
        try:
            return _spin_once(self, timeout_sec)
        finally:
            add("spinning (all)", clock() - t)

    _ex.SingleThreadedExecutor.spin_once = spin_once

    def patch_sim():
        try:
            import arm_sim.simulator as sim
        except ImportError:
            return
        sim.ArmSimulator.advance = timed("ArmSimulator.advance", sim.ArmSimulator.advance)

    patch_sim()

    import signal

    window = [time.perf_counter(), time.process_time(), time.thread_time()]

    def start(*_):  # SIGUSR1 (handled by the main thread): the measured window starts now
        totals.clear()
        window[:] = [time.perf_counter(), time.process_time(), time.thread_time()]

    def dump(*_) -> None:  # SIGUSR2: write what the window holds
        with open(OUT, "w") as f:
            json.dump({"pid": os.getpid(), "wall": time.perf_counter() - window[0],
                       "process_cpu": time.process_time() - window[1],
                       "main_thread_cpu": time.thread_time() - window[2], "totals": totals}, f)

    signal.signal(signal.SIGUSR1, start)
    signal.signal(signal.SIGUSR2, dump)
