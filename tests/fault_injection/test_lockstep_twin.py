"""The injector keeps a lockstep run deterministic: the PUMA base-sensor torque loop (puma-fine-triangle's
torque controller) over DDS with the fault_injector between arm_sim and ft_estimator, under the +50 N·m Mz
offset of config/faults/offset_mz.yaml (moved to 0.5-1.0 s), sends exactly the commands of its offline twin
with the same pure injector between the simulator and the loop (experiments.fault_campaign.FaultySim).

The fault makes the supervisor switch the loop twice (degraded at the offset's step, which ft_estimator's
plausibility rejects; stopped on the fallback's error), where any lost, repeated, reordered or wall-clock-timed
sample would show at once: the commands are compared bit for bit, every one of them."""
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from std_msgs.msg import Float64MultiArray

from experiments.paths import config_root
from support.dds import Probe

pytestmark = pytest.mark.slow
DURATION = 2.0  # s of sim time: 0.5 s before the fault, 0.5 s of it, 1 s after
ONSET, LENGTH = 0.5, 0.5


def _plan():
    from experiments.catalog import CATALOG

    return CATALOG["puma-fine-triangle"].plan("torque", "puma550", 1, config_root())


def _scenario(folder: Path) -> Path:
    doc = yaml.safe_load((config_root() / "config" / "faults" / "offset_mz.yaml").read_text())
    doc["faults"][0].update(onset=ONSET, duration=LENGTH)
    path = folder / "scenario.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def _twin(plan, scenario: Path, steps: int) -> np.ndarray:
    """The commands of the offline twin with the injector (simulator joint order)."""
    from arm_sim.config import offline_config
    from arm_sim.simulator import ArmSimulator
    from experiments import twin
    from experiments.fault_campaign import FaultySim
    from experiments.plan import write_params
    from fault_injection import FaultInjector, load_scenario
    from joint_controllers.config import joint_configs, offline_values, supervisor, trajectory_spec
    from joint_controllers.laws import ArmController
    from joint_controllers.trajectories import build

    with tempfile.TemporaryDirectory() as tmp:
        files = write_params(Path(tmp), plan)
        cfg, model = offline_config(str(files["arm_sim"]))
        values, _ = offline_values(str(files["joint_controller"]))
    sim = FaultySim(ArmSimulator(cfg), FaultInjector(load_scenario(scenario)))
    traj = build(trajectory_spec(values), sim.sim.reset(cfg.initial_positions).position, model.joint_names, model)
    from ft_estimator.plausibility import Plausibility, plausibility_config, plausibility_params

    defaults = {p.name: p.default for p in plausibility_params(model)}  # the ft_estimator node's, as in the plan
    rec = twin.run(sim, model, ArmController(joint_configs(values, model)), traj, steps * cfg.control_period,
                   gravity_ff=bool(values["gravity_feedforward"]), supervisor=supervisor(values, model),
                   plausibility=Plausibility(model, plausibility_config(defaults)))
    print(f"\ntwin: the supervisor's transitions {rec.detections}")
    assert not any(s.dropped for s in sim.steps) and any(s.active for s in sim.steps)
    return rec.command, rec.detections


def test_lockstep_dds_run_with_the_injector_equals_its_twin(tmp_path, domain):
    from basesense.graph import Graph
    from basesense.launch import LaunchedGraph
    from experiments.plan import write_params

    plan = _plan()
    period = plan.params["arm_sim"]["control_period"]
    steps = int(round(DURATION / period))
    scenario = _scenario(tmp_path)
    files = write_params(tmp_path / "params", plan)
    graph = Graph.from_dict({"env": {"RCUTILS_COLORIZED_OUTPUT": "0"}, "nodes": [
        {"package": "arm_sim", "executable": "arm_sim", "name": "arm_sim", "params_files": [str(files["arm_sim"])],
         "remappings": {"base_wrench": "base_wrench_raw"}},
        {"package": "fault_injection", "executable": "fault_injector", "name": "fault_injector",
         "parameters": {"scenario_file": str(scenario)}},
        # the ft_estimator node with its default plausibility checks, as the twin applies them
        {"package": "ft_estimator", "executable": "ft_estimator", "name": "ft_estimator",
         "params_files": [str(files["ft_estimator"])]},
        {"package": "joint_controllers", "executable": "joint_controller", "name": "joint_controller",
         "params_files": [str(files["joint_controller"])]}]})
    commands = []
    with LaunchedGraph(graph, run_dir=tmp_path / "logs", domain_id=domain):
        probe = Probe(domain)
        try:
            from basesense_ros.qos import loop_qos

            sub = probe.node.create_subscription(Float64MultiArray, "effort_command",
                                                 lambda msg: commands.append(np.array(msg.data)), loop_qos())
            probe.start_lockstep([sub], {"joint_states": (1, 2), "base_wrench_raw": (1, 1), "base_wrench": (1, 1),
                                         "estimated_joint_torque": (1, 1), "effort_command": (1, 2)})
            assert probe.spin_until(lambda: len(commands) >= steps, 300), f"{len(commands)} of {steps} commands"
        finally:
            probe.close()
    dds = np.array(commands[:steps])
    offline, detections = _twin(plan, scenario, steps)
    # the fault acts: ft_estimator rejects the offset's step, the loop degrades there and stops on its fallback's
    # error (supervisor.degraded_tracking): the comparison covers both switches
    assert [d[1:] for d in detections] == [("estimate", "degraded"), ("tracking", "stopped")], detections
    assert detections[0][0] >= ONSET
    differ = np.flatnonzero(np.any(dds != offline, axis=1))
    assert differ.size == 0, (f"{differ.size} of {steps} commands differ, the first at sample {differ[0]}: "
                              f"DDS {dds[differ[0]]} vs twin {offline[differ[0]]}")
