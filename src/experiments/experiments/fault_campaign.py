"""The fault campaign's offline side: the simulator seen through the fault injector.

:class:`FaultySim` puts :class:`fault_injection.FaultInjector` between the simulator and the loop,
as the fault_injector node sits between arm_sim's ``base_wrench`` and ft_estimator in the DDS graph:
every sample the simulator makes is stepped through the injector in order (the same stamps, the
nodes' nanosecond rule) and the loop sees the relayed wrench. So an offline twin run with a
scenario of value faults computes what the lockstep DDS run with the injector computes
(tests/fault_injection/test_lockstep_twin.py).
"""
from __future__ import annotations

from dataclasses import replace

from basesense_ros.stamps import to_ns
from fault_injection import FaultInjector, Step


class FaultySim:
    """``sim`` (an :class:`arm_sim.simulator.ArmSimulator`) whose samples carry the wrench ``injector``
    relays; ``steps`` keeps the injector's :class:`~fault_injection.Step` of every sample, in order.

    A dropped sample, or one relayed with another stamp, is kept with its true wrench here: what its
    reader does without it (a missing estimate) is the loop's to model, from ``steps``.
    """

    def __init__(self, sim, injector: FaultInjector):
        self.sim, self.injector = sim, injector
        self.steps: list[Step] = []

    @property
    def config(self):
        return self.sim.config

    def _seen(self, sample):
        step = self.injector.step(to_ns(sample.time), sample.wrench)
        self.steps.append(step)
        if step.dropped or step.stamp != to_ns(sample.time):
            return sample
        return replace(sample, wrench=step.wrench)

    def reset(self, q0):
        """The simulator's reset; the injector starts its scenario again from this sample."""
        self.injector.reset()
        self.steps.clear()
        return self._seen(self.sim.reset(q0))

    def advance(self, command):
        return self._seen(self.sim.advance(command))
