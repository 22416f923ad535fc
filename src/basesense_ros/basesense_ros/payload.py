"""The accepted payload as node parameters, pure Python: the one spec the ft_estimator and joint_controller
nodes declare (and the offline twins read), and its application to the node's arm model.

A load held by the last link, as estimated by identification's payload node (``identification.payload``)
and accepted with its ``~/accept_payload`` service, or set by hand: ``payload.mass`` (kg, 0 = none) at
``payload.com`` (m, in ``payload.frame``, a frame fixed to the last link). It enters the model as a point
mass (``ArmModel.set_payload``): the gravity torque g(q) of the controllers' feed-forward and of the
estimator's gravity removal include it. Live: a new value replaces the previous payload.
"""
from __future__ import annotations

from basesense_ros.param_spec import Param

PREFIX = "payload."


def payload_params() -> list[Param]:
    """The payload parameters (live)."""
    return [
        Param("payload.mass", 0.0, "accepted payload mass held by the last link (0 = none); in the model's "
              "gravity torque (feed-forward, gravity removal)", 0.0, 1e4, unit="kg"),
        Param("payload.com", [0.0, 0.0, 0.0], "accepted payload centre of mass in payload.frame", -10.0, 10.0,
              length=3, unit="m"),
        Param("payload.frame", "tool0", "frame of payload.com (fixed to the last link)"),
    ]


def changed(changes: dict) -> bool:
    """Whether a parameter change touches the payload."""
    return any(k.startswith(PREFIX) for k in changes)


def apply_payload(model, values: dict) -> None:
    """Set the payload of ``values`` (the node's parameter values) on ``model``: ValueError with the reason."""
    model.set_payload(float(values["payload.mass"]), list(values["payload.com"]), str(values["payload.frame"]))
