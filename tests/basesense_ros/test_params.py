"""Start-up parameters a node does not declare are refused, naming the nearest declared name
(rclpy itself ignores them: the node would run on its defaults)."""
from __future__ import annotations

import subprocess
import sys

import pytest
import rclpy
from rclpy.parameter import Parameter

from basesense.ros_env import reserve_domain_id, ros_child_env
from basesense_ros.param_spec import Param
from basesense_ros.params import (ParamSet, UnknownParameterError, nearest, refuse_undeclared,
                                  undeclared_overrides, unknown_parameters_message)


@pytest.fixture
def context():
    with reserve_domain_id() as reservation:
        ctx = rclpy.Context()
        rclpy.init(context=ctx, domain_id=reservation.domain_id)
        try:
            yield ctx
        finally:
            rclpy.try_shutdown(context=ctx)


SPECS = [Param("mode", "lockstep", "how the simulation advances", choices=("lockstep", "free")),
         Param("controller.joint_1", "pd", "law of joint_1"), Param("controller.joint_2", "pd", "law of joint_2")]


def _node(context, overrides: dict):
    node = rclpy.create_node("sim", context=context, enable_rosout=False,
                             parameter_overrides=[Parameter(k, value=v) for k, v in overrides.items()])
    ParamSet(node, SPECS)
    return node


def test_nearest_declared_name():
    names = ["mode", "controller.joint_1", "controller.joint_2", "use_sim_time"]
    assert nearest("mdoe", names) == "mode"
    assert nearest("controller.joint_9", names) == "controller.joint_1"
    assert nearest("completely_else", names) is None
    assert unknown_parameters_message(["mdoe"], names) == "unknown parameter 'mdoe' (did you mean 'mode'?)"


def test_undeclared_overrides_are_refused_with_the_nearest_name(context):
    node = _node(context, {"mdoe": "free", "controller.joint_9": "pid", "mode": "free"})
    try:
        assert undeclared_overrides(node) == ["controller.joint_9", "mdoe"]
        with pytest.raises(UnknownParameterError) as err:
            refuse_undeclared(node)
        assert str(err.value) == ("/sim: unknown parameters 'controller.joint_9' (did you mean "
                                  "'controller.joint_1'?), 'mdoe' (did you mean 'mode'?)")
    finally:
        node.destroy_node()


def test_declared_overrides_pass(context):
    node = _node(context, {"mode": "free", "controller.joint_2": "pid", "use_sim_time": True})
    try:
        assert undeclared_overrides(node) == []
        refuse_undeclared(node)  # nothing raised
        assert node.get_parameter("mode").value == "free"
    finally:
        node.destroy_node()


@pytest.mark.slow
def test_a_node_started_with_a_misspelt_parameter_exits_naming_it(tmp_path):
    """``basesense run`` (the ``ros2 run`` equivalent) of a real node: exit status 2, one ERROR line
    with the misspelt names and the nearest declared ones, no traceback; a params file too."""
    params = tmp_path / "est.yaml"
    params.write_text("ft_estimator:\n  ros__parameters:\n    remove_gravty: true\n")
    with reserve_domain_id() as reservation:
        result = subprocess.run(
            [sys.executable, "-m", "basesense.cli", "run", "ft_estimator", "ft_estimator", "--ros-args",
             "--params-file", str(params), "-p", "mdoe:=tare", "-p", "mode:=tare"],
            capture_output=True, text=True, timeout=120, env=ros_child_env(reservation.domain_id),
            stdin=subprocess.DEVNULL)
    out = result.stdout + result.stderr
    assert result.returncode == 2, out
    errors = [line for line in out.splitlines() if "[ERROR]" in line]
    assert len(errors) == 1, out
    assert errors[0].endswith("[ft_estimator]: unknown parameters 'mdoe' (did you mean 'mode'?), "
                              "'remove_gravty' (did you mean 'remove_gravity'?)"), out
    assert "Traceback" not in out
