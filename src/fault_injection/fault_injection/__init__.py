"""Seeded, scriptable faults for a base F/T sensor set-up: the scenarios (:mod:`.scenario`, YAML), the
pure injector applying them to a wrench stream (:mod:`.injector`) and the ``fault_injector`` node
(:mod:`.node`, the thin ROS wrapper)."""
from .injector import FaultInjector, Step
from .scenario import AXES, FAULT_CLASSES, Fault, Scenario, ScenarioError, load_scenario, scenario_from_dict

__all__ = ["AXES", "FAULT_CLASSES", "Fault", "FaultInjector", "Scenario", "ScenarioError", "Step",
           "load_scenario", "scenario_from_dict"]
