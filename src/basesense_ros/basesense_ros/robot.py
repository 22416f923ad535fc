"""Which arm a node models, as node parameters, pure Python: the one spec every model-loading node
declares (``robot`` | ``robot_description``) and the one loader of the model from their values.

``robot_description`` is the URDF XML itself, as robot_state_publisher takes it (a launch file passes the
same string to every node); when it is empty, ``robot`` names a bundled description (puma550, titan2,
testarm) or gives the path of a ``.urdf`` file. Both are read-only: a node's model is fixed for its life.
"""
from __future__ import annotations

from basesense_ros.param_spec import Param

SENSOR_FRAME = "base_ft_sensor"  # arm_description.model's; not imported here: Pinocchio loads only with a model


def robot_description_params(default: str = "puma550", needs: str = "") -> list[Param]:
    """The ``robot`` and ``robot_description`` parameters; ``needs`` says what the URDF must hold beyond
    a serial chain (for example its <collision> geometry)."""
    extra = f" ({needs})" if needs else ""
    return [
        Param("robot", default, f"robot name (puma550, titan2, testarm) or path to a URDF file{extra}; "
              "ignored if robot_description is set", read_only=True),
        Param("robot_description", "", f"URDF XML of the robot{extra}, as robot_state_publisher takes it; "
              "empty: use robot", read_only=True),
    ]


def load_model(values: dict, sensor_frame: str = SENSOR_FRAME):
    """The arm model (:class:`arm_description.model.ArmModel`) of a node's parameter ``values``
    (``robot_description`` when set, else ``robot``); FileNotFoundError, ValueError or
    :class:`basesense_io.InputError` with the reason."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel

    if values.get("robot_description"):
        return ArmModel(values["robot_description"], sensor_frame, source="robot_description")
    return ArmModel.from_urdf(urdf_path(values["robot"]), sensor_frame)
