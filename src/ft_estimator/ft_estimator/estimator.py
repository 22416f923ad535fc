"""The stateful estimator: one (time, joint positions, sensor reading) sample in, joint torques out.

Per sample: the reading is calibrated (:mod:`ft_estimator.calibration`), the differentiator is
advanced (:mod:`ft_estimator.differentiation`, always, so that a live switch to ``dynamic`` starts
from a settled filter) and the configured mode is applied (:func:`ft_estimator.modes.mode_torques`,
the model evaluated at the sample by :class:`ft_estimator.modes.SampleTerms`: A(q) from the URDF,
Pinocchio's RNEA). The first sample is the tare (ch. 2.2.3: the arm at rest
just before the motion) whatever the mode; :meth:`TorqueEstimator.tare` re-tares on request, and
``EstimatorConfig.retare_after`` once, on the first sample that long after the first one.
No ROS here.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from arm_description.model import ArmModel
from ft_estimator.calibration import Calibration
from ft_estimator.config import EstimatorConfig
from ft_estimator.differentiation import Differentiator
from ft_estimator.identified import IdentifiedParameters
from ft_estimator.modes import SampleTerms, mode_torques, static_torques


@dataclass(frozen=True)
class Estimate:
    """One sample's estimate and the inputs it was computed from (what :meth:`TorqueEstimator.update` returns)."""

    time: float  # s
    position: np.ndarray  # rad, all joints (URDF order)
    wrench: np.ndarray  # calibrated base wrench used
    velocity: np.ndarray  # rad/s, as used by the dynamic mode (filter or measured)
    acceleration: np.ndarray  # rad/s², filter
    torque: np.ndarray  # N·m, all joints (URDF order)
    mode: str


@dataclass(frozen=True)
class Tare:
    """The tare of ch. 2.2.3: the sample at rest just before the motion that ``tare`` mode subtracts."""

    time: float
    position: np.ndarray
    wrench: np.ndarray  # W_tare
    torque: np.ndarray  # static torque at the tare (added back when gravity is not removed)


def _vector(values, n: int, what: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.shape != (n,):
        raise ValueError(f"{what} has {arr.size} values, expected {n}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{what} holds non-finite values at indices {bad.tolist()}: {arr[bad].tolist()}")
    return arr


class TorqueEstimator:
    """Joint torques from the base wrench for ``model`` (see :mod:`ft_estimator.modes`).

    ``parameters`` (an identified parameter file) replaces link inertias in ``model`` itself and
    supplies the sensor calibration unless ``calibration`` is given.
    """

    def __init__(self, model: ArmModel, config: EstimatorConfig | None = None,
                 calibration: Calibration | None = None, parameters: IdentifiedParameters | None = None):
        self.model = model
        self.joint_names = list(model.joint_names)
        self.n = len(self.joint_names)
        if parameters is not None:
            parameters.apply(model)
            if calibration is None:
                calibration = parameters.calibration
        self.calibration = calibration or Calibration()
        self.config = config or EstimatorConfig()
        self.config.validate(self.joint_names)
        self.differentiator = Differentiator(self.config.filter, self.n)
        self._set_output()
        self.reset()

    # ------------------------------------------------------------------ configuration
    def _set_output(self) -> None:
        names = self.config.joints or tuple(self.joint_names)
        self.output_names = list(names)
        self.output_index = np.array([self.joint_names.index(j) for j in names])

    def configure(self, **changes) -> None:
        """Change settings live (mode, remove_gravity, filter, ...); ValueError if invalid."""
        config = replace(self.config, **changes)
        config.validate(self.joint_names)
        if config.filter != self.config.filter:
            self.differentiator = Differentiator(config.filter, self.n)
        self.config = config
        self._set_output()

    def reset(self) -> None:
        """Forget the history: filter at rest, tare on the next sample."""
        self.differentiator.reset()
        self.tare_state: Tare | None = None
        self._tare_pending = True
        self._retare_at: float | None = None  # s: when the retare_after tare is due (None: done / off)
        self.last: Estimate | None = None

    def tare(self) -> Tare | None:
        """Re-tare on the most recent sample (the arm should be at rest); without one, on the next."""
        if self.last is None:
            self._tare_pending = True
            return None
        q = self.last.position
        self.tare_state = self._make_tare(self.last.time, q, self.last.wrench, SampleTerms(self.model, q))
        return self.tare_state

    def _make_tare(self, t, q, wrench, terms: SampleTerms) -> Tare:
        self._tare_pending = False
        return Tare(t, q.copy(), wrench.copy(), static_torques(terms, wrench))

    # ------------------------------------------------------------------ per sample
    def update(self, t: float, q, reading, velocity=None, terms: SampleTerms | None = None) -> Estimate:
        """Estimate for one sample: time (s), joint positions (rad, URDF order), raw sensor reading.

        ``velocity`` (rad/s) is used only with ``use_measured_velocity``. ``terms``: the model at these
        q already evaluated (e.g. by the plausibility check of the same sample), else built here. Raises ValueError (the
        estimator's state is untouched) if an input has the wrong length or is not finite.
        """
        q = _vector(q, self.n, "joint positions")
        reading = _vector(reading, 6, "wrench")
        if self.config.use_measured_velocity and velocity is not None:
            velocity = _vector(velocity, self.n, "joint velocities")
        else:
            velocity = None
        wrench = self.calibration.apply(reading)
        v, a = self.differentiator.update(float(t), q)
        if velocity is not None:
            v = velocity
        if self.last is None and self.config.retare_after > 0.0:
            self._retare_at = float(t) + self.config.retare_after
        due = self._retare_at is not None and float(t) >= self._retare_at - 1e-9
        if due:
            self._retare_at = None
        if terms is None:
            terms = SampleTerms(self.model, q)
        if self._tare_pending or due:
            self.tare_state = self._make_tare(float(t), q, wrench, terms)
        tare = self.tare_state
        tau = mode_torques(terms, self.config.mode, self.config.remove_gravity, wrench, v, a,
                           tare.wrench, tare.torque)
        self.last = Estimate(float(t), q, wrench, np.array(v), np.array(a), tau, self.config.mode)
        return self.last

    def output(self, estimate: Estimate) -> np.ndarray:
        """The torques of the configured output joints."""
        return estimate.torque[self.output_index]

