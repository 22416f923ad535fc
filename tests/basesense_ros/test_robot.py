"""The robot | robot_description parameters every model-loading node declares, and their one loader."""
import pytest

from arm_description import urdf_path
from arm_description.model import SENSOR_FRAME
from basesense_ros import robot


def test_the_shared_sensor_frame_is_the_models():
    assert robot.SENSOR_FRAME == SENSOR_FRAME


def test_robot_description_wins_over_robot_and_robot_names_a_bundled_arm_or_a_file(tmp_path):
    puma = robot.load_model({"robot": "puma550", "robot_description": ""})
    assert len(puma.joint_names) == 5 and puma.source.endswith("puma550.urdf")
    xml = urdf_path("titan2").read_text()
    titan = robot.load_model({"robot": "puma550", "robot_description": xml})
    assert titan.source == "robot_description" and titan.joint_names != puma.joint_names
    copy = tmp_path / "mine.urdf"
    copy.write_text(xml)
    assert robot.load_model({"robot": str(copy), "robot_description": ""}).joint_names == titan.joint_names


def test_a_bad_robot_gets_its_reason():
    with pytest.raises(ValueError, match="unknown robot 'puma'"):
        robot.load_model({"robot": "puma", "robot_description": ""})
    with pytest.raises(FileNotFoundError, match="URDF file not found"):
        robot.load_model({"robot": "/nowhere/arm.urdf", "robot_description": ""})


def test_every_model_loading_node_declares_both_parameters_read_only():
    from contact_sensing.config import params as contact_params
    from force_control.config import base_params as force_params
    from ft_estimator.node import base_params as estimator_params
    from identification.node_params import node_params
    from identification.payload_node import params as payload_params
    from joint_controllers.config import base_params as controller_params

    for specs in (contact_params(), force_params(), estimator_params(), node_params(), payload_params(),
                  controller_params()):
        by_name = {p.name: p for p in specs}
        assert by_name["robot"].read_only and by_name["robot_description"].read_only
