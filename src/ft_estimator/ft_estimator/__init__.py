"""ft_estimator: joint torques from a six-axis F/T sensor under the arm's base (Iagnemma 1997,
ch. 2.2, eqs 2.5-2.11). Pure library (no ROS) plus the ``ft_estimator`` node (:mod:`ft_estimator.node`).

Public API::

    from ft_estimator import TorqueEstimator, EstimatorConfig, FilterConfig, Calibration
    est = TorqueEstimator(ArmModel.from_urdf(path), EstimatorConfig(mode="dynamic"),
                          parameters=load_parameters("identified.yaml"))   # parameters optional
    tau = est.output(est.update(t, q, reading))

Modules: torque_map (A(q), eqs 2.10-2.11), modes (static / tare / dynamic, eqs 2.6-2.11, each written
once for both paths), differentiation (velocity/acceleration filter, per step and over a whole run),
calibration (C (reading - offset)), identified (parameter file), config (typed
configuration), estimator (stateful, per sample), batch (the same modes over N samples at
once, the model evaluated by ArmModel's vectorised chain: ``ft_estimator.batch.estimate_batch``),
plausibility (the checks of each wrench sample before it is used: sensor range, rate, the arm
model's envelope, effort limits; ``Plausibility``, ``Monitor``, ``screen``).
The node pairs joint states and wrenches by stamp with :mod:`basesense_ros.stamp_join`.
"""
from ft_estimator.calibration import Calibration
from ft_estimator.config import EstimatorConfig
from ft_estimator.differentiation import Differentiator, FilterConfig
from ft_estimator.estimator import Estimate, TorqueEstimator
from ft_estimator.identified import IdentifiedParameters, load_parameters
from ft_estimator.modes import (MODES, SampleTerms, Terms, dynamic_torques, mode_torques, proximal_form_torques,
                                proximal_loads, static_torques, tare_torques)
from ft_estimator.torque_map import project, torque_map, torque_map_from_frames

__all__ = [
    "Calibration", "Differentiator", "Estimate", "EstimatorConfig", "FilterConfig", "IdentifiedParameters",
    "MODES", "SampleTerms", "Terms", "TorqueEstimator", "dynamic_torques", "load_parameters", "mode_torques",
    "project", "proximal_form_torques", "proximal_loads", "static_torques", "tare_torques", "torque_map",
    "torque_map_from_frames",
]
