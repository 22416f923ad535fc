"""The contact_estimator node's parameters (pure specs) and the typed configurations they give."""
from __future__ import annotations

import numpy as np

from arm_description.model import SENSOR_FRAME
from basesense_ros.param_spec import Param
from basesense_ros.robot import robot_description_params
from contact_sensing.detection import DetectorConfig
from contact_sensing.estimator import REACTIONS, ContactConfig
from contact_sensing.residual import Band
from ft_estimator.differentiation import FilterConfig

#: parameters a running node takes over from the next sample (the others are read-only)
LIVE = ("sensor.noise_sigma", "model.error", "model.relative", "detection.false_alarm_rate", "detection.alpha",
        "detection.release", "detection.release_samples", "isolation.window", "isolation.baseline", "isolation.guard",
        "isolation.max_miss", "reaction", "compliant.damping", "limits.links", "limits.force", "limits.default")


def params() -> list[Param]:
    """Every parameter of the contact_estimator node, with its range and unit."""
    c, d, f = ContactConfig(), DetectorConfig(), FilterConfig()
    return [
        *robot_description_params(needs="with <collision> geometry"),
        Param("sensor_frame", SENSOR_FRAME, "URDF link at the sensor centre (the wrench's frame)", read_only=True),
        Param("tool_frame", "tool0", "frame of the virtual wrist F/T sensor (contact on the end effector)",
              read_only=True),
        Param("parameters_file", "", "identified parameter YAML (ft_estimator layout: sensor offset and "
              "calibration, link inertias); empty: URDF values", read_only=True),
        Param("filter.cutoff", f.cutoff, "velocity/acceleration filter (the dynamic estimator's svf) natural "
              "frequency", 0.1, 500.0, unit="Hz", read_only=True),
        Param("filter.damping", f.damping, "svf damping ratio", 0.1, 10.0, read_only=True),
        Param("residual.matched", False, "test the lag-matched residual H(W_measured) - W_own(H q, s H q, s² H q) "
              "(H the filter's low pass): no filter-lag term at abrupt motion starts, the contact seen through H; "
              "false = the measured wrench minus the prediction (isolation and identification use it in both "
              "cases)", read_only=True),
        Param("residual.matched_cutoff", 0.0, "natural frequency of the matched residual's H (its own svf on the "
              "positions and the same low pass on the wrench); 0 = filter.cutoff", 0.0, 500.0, unit="Hz",
              read_only=True),
        Param("tare_samples", 10, "the mean residual of the first samples (arm at rest) is removed from all "
              "later ones; 0 = no tare", 0, 100000, unit="samples", read_only=True),
        Param("sensor.noise_sigma", [0.5, 0.5, 0.5, 0.05, 0.05, 0.05], "1-sigma noise of the base sensor "
              "(Fx, Fy, Fz, Mx, My, Mz)", 1e-9, 1e6, length=6, unit="N, N·m"),
        Param("model.error", [2.0, 2.0, 2.0, 1.0, 1.0, 1.0], "1-sigma static model error of the predicted "
              "own wrench (gravity part of the identified parameters)", 0.0, 1e6, length=6, unit="N, N·m"),
        Param("model.relative", 0.2, "1-sigma error of the predicted inertial wrench, relative", 0.0, 10.0),
        Param("detection.false_alarm_rate", d.false_alarm_rate, "nominal per-sample false-alarm probability "
              "(chi-square 6 threshold of the whitened residual)", 1e-15, 0.5),
        Param("detection.alpha", d.alpha, "low pass of the whitened residual (1 = none)", 1e-3, 1.0),
        Param("detection.release", d.release, "a contact ends when the statistic stays below this fraction "
              "of the threshold ...", 1e-3, 1.0),
        Param("detection.release_samples", d.release_samples, "... for this many samples", 1, 100000,
              unit="samples"),
        Param("isolation.window", c.window, "contact samples averaged for isolation and identification", 1,
              100000, unit="samples"),
        Param("isolation.baseline", c.baseline, "samples before the onset whose mean residual is subtracted "
              "(0 = none)", 0, 100000, unit="samples"),
        Param("isolation.guard", c.guard, "the newest samples before the onset left out of the baseline (a "
              "matched residual sees the contact late: about twice its filter's delay)", 0, 100000, unit="samples"),
        Param("isolation.max_miss", c.max_miss, "a line of action farther than this from every link is "
              "reported as no link", 0.0, 10.0, unit="m"),
        Param("reaction", c.reaction, "on a contact: stop = call the stop service on every detection; compliant = "
              "switch the controller (compliant_controller) to zero stiffness, gravity compensation only, on every "
              "detection; limit = stop only when the force exceeds the link's limit; none = report only",
              choices=REACTIONS),
        Param("compliant_controller", "", "node whose parameters the compliant reaction sets through its "
              "rcl_interfaces/srv/SetParameters service (e.g. /joint_controller): controller.<joint> = pd, "
              "gains.<joint>.kp = 0, gains.<joint>.kd = compliant.damping for every joint (with the "
              "controller's gravity feed-forward: gravity compensation); empty = none", read_only=True),
        Param("compliant.damping", 0.0, "joint damping of the compliant law (0 = gravity compensation only)", 0.0,
              1e5, unit="N·m·s/rad"),
        Param("limits.links", ["none"], "links with their own force limit (ISO/TS 15066 body regions they may "
              "strike), paired with limits.force; ['none'] = no per-link limit"),
        Param("limits.force", [0.0], "force limit of each of limits.links", 0.0, 1e6, unit="N"),
        Param("limits.default", c.default_limit, "force limit of every other link", 1e-3, 1e6, unit="N"),
        Param("stop_service", "", "std_srvs/Trigger service called to stop the arm (e.g. "
              "/joint_controller/emergency_stop or /arm_sim/emergency_stop); empty = no stop call", read_only=True),
        Param("stamp_tolerance", 0.001, "max stamp difference of a joint_states/base_wrench pair", 0.0, 1.0,
              unit="s"),
    ]


def band(values: dict) -> Band:
    """The residual band of the parameter ``values``."""
    return Band(np.asarray(values["sensor.noise_sigma"], float), np.asarray(values["model.error"], float),
                float(values["model.relative"]))


def contact_config(values: dict) -> ContactConfig:
    """The typed estimator configuration of the parameter ``values`` (ValueError with the reason)."""
    links, forces = list(values["limits.links"]), list(values["limits.force"])
    limits = {}
    if links != ["none"]:
        if len(links) != len(forces):
            raise ValueError(f"limits.links has {len(links)} links but limits.force {len(forces)} values")
        limits = {link: float(f) for link, f in zip(links, forces)}
    config = ContactConfig(
        detector=DetectorConfig(float(values["detection.false_alarm_rate"]), float(values["detection.alpha"]),
                                float(values["detection.release"]), int(values["detection.release_samples"])),
        window=int(values["isolation.window"]), baseline=int(values["isolation.baseline"]),
        guard=int(values["isolation.guard"]),
        max_miss=float(values["isolation.max_miss"]), reaction=values["reaction"], limits=limits,
        default_limit=float(values["limits.default"]))
    config.validate()
    return config


def filter_config(values: dict) -> FilterConfig:
    """The derivative filter of the parameter ``values``."""
    return FilterConfig(cutoff=float(values["filter.cutoff"]), damping=float(values["filter.damping"]))


def matched_config(values: dict) -> FilterConfig | None:
    """The matched residual's H of the parameter ``values`` (None: no matched residual)."""
    if not values["residual.matched"]:
        return None
    cutoff = float(values["residual.matched_cutoff"]) or float(values["filter.cutoff"])
    return FilterConfig(cutoff=cutoff, damping=float(values["filter.damping"]))


def compliant_parameters(joint_names, damping: float) -> dict:
    """The controller parameters of the compliant reaction (name -> value): every joint on ``pd`` with
    zero stiffness and ``damping`` (N·m·s/rad); with the controller's gravity feed-forward the command
    is g(q) - damping q̇, gravity compensation: the arm yields to what pushes it."""
    out: dict = {}
    for name in joint_names:
        out[f"controller.{name}"] = "pd"
        out[f"gains.{name}.kp"] = 0.0
        out[f"gains.{name}.kd"] = float(damping)
    return out
