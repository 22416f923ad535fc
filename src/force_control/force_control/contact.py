"""The contact force seen by the base sensor (thesis eq 3.3), no ROS.

A frictionless point contact at the end-effector point r (sensor frame) with force F (N, applied BY
the environment ON the arm, sensor axes) adds the interaction wrench

    W_int = G(r) F,   G(r) = [ I_3 ; [r]x ]   (6 x 3),  i.e. (F, r x F) about the sensor centre

to the base wrench (eq 3.3; the simulator's ``Sample.wrench`` includes it). The estimator recovers F
from the measured base wrench W in two steps.

1. The interaction wrench: W_int = W - W_static, where the arm's own static wrench W_static is
   - ``"tare"``:       the wrench measured at rest before contact, W_tare (thesis ch. 2.2.3: needs
                       no model; exact while the arm stays at the tare configuration);
   - ``"model"``:      ``ArmModel.base_wrench(q, 0, 0)`` at the measured q (needs the mass model
                       and a sensor without offset);
   - ``"model_tare"``  (default): W_tare + [W_model(q) - W_model(q_tare)], the tare corrected by the
                       model for the configuration change since the tare (the tare absorbs sensor
                       offset and model error at q_tare, the model only supplies the small change).
   In every mode the arm's inertial wrench (motion) is neglected, as in the fine-motion torque
   estimate (eqs 2.10-2.11): it is small for the slow motions of force control and shows up as
   error in the estimate (``ContactEstimate.residual`` gives its size).
2. The force: weighted least squares of W_int = G(r) F with weights 1/sigma_i^2 (sigma: the sensor
   noise per axis, N and N·m), three ways (``solve``):
   - ``"force"``:  F = W_int[:3] (the force rows only; independent of the contact point);
   - ``"wrench"``: F = argmin ||W_int - G(r) F||_W (all six rows, contact point from the kinematics);
   - ``"normal"`` (``"auto"``, the default, picks it when a normal is given, else ``"wrench"``):
     F = f n with the scalar f fitted on all six rows,
     f = (g^T W g)^-1 g^T W W_int, g = G(r) n: the frictionless-contact model of eq 3.2 with a known
     surface normal n. With a tall arm the tipping moments (r x F) measure a horizontal contact
     force through a long lever, so this is the least noisy estimate.
``normal_force`` is n . F (N, > 0 when the surface pushes the arm), or |F| when no normal is set.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

STATIC_MODES = ("tare", "model", "model_tare")
SOLVES = ("auto", "force", "wrench", "normal")
#: N, N·m: per-axis noise of the base sensor the project simulates (0.5 N per force axis, 0.05 N·m per
#: moment axis; the thesis quotes about 0.5 N·m for its AMTI sensor, ch. 4.2.2): the noise of the
#: force-noise experiments and the default fit weights 1/sigma² (only their ratios matter to the fit)
DEFAULT_SIGMA = (0.5, 0.5, 0.5, 0.05, 0.05, 0.05)


def skew(r) -> np.ndarray:
    """The 3 x 3 cross-product matrix [r]x of ``r`` (3,): [r]x v = r x v."""
    r = np.asarray(r, dtype=float)
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def interaction_map(point) -> np.ndarray:
    """G(r) (6 x 3): the base wrench (F, r x F) of a force F applied at ``point`` (eq 3.3)."""
    return np.vstack([np.eye(3), skew(point)])


def interaction_wrench(point, force) -> np.ndarray:
    """(F, r x F) of a force F (3,) applied at ``point`` (3,), sensor frame (eq 3.3)."""
    return interaction_map(point) @ np.asarray(force, dtype=float)


@dataclass(frozen=True)
class ContactEstimatorConfig:
    """How the contact force is estimated (module docstring): the static-wrench removal (STATIC_MODES), the fit
    (SOLVES), the contact frame, the surface normal and the per-axis sensor noise sigma (N, N·m) that weights the
    fit."""

    static: str = "model_tare"  # how the arm's static wrench is removed, STATIC_MODES
    solve: str = "auto"  # how F is fitted, SOLVES ("normal" needs ``normal``; auto: normal if given, else wrench)
    frame: str = "tool0"  # the contact point is this frame's origin
    normal: tuple[float, float, float] | None = None  # surface normal (towards the arm), sensor frame
    sigma: tuple[float, ...] = DEFAULT_SIGMA  # per-axis sensor noise (weights 1/sigma²)

    def __post_init__(self):
        if self.static not in STATIC_MODES:
            raise ValueError(f"static = '{self.static}' is not one of {list(STATIC_MODES)}")
        if self.solve not in SOLVES:
            raise ValueError(f"solve = '{self.solve}' is not one of {list(SOLVES)}")
        if self.solve == "normal" and self.normal is None:
            raise ValueError("solve = 'normal' needs the surface normal")
        if self.normal is not None:
            n = np.asarray(self.normal, dtype=float)
            if n.shape != (3,) or not np.isfinite(n).all() or np.linalg.norm(n) == 0:
                raise ValueError(f"normal must be a nonzero 3-vector, got {self.normal}")
        s = np.asarray(self.sigma, dtype=float)
        if s.shape != (6,) or np.any(~np.isfinite(s)) or np.any(s <= 0):
            raise ValueError(f"sigma needs 6 positive values (Fx..Mz), got {self.sigma}")

    @property
    def method(self) -> str:
        """The fit actually used: ``solve``, with ``auto`` resolved to ``normal`` when a normal is given and to
        ``wrench`` otherwise."""
        if self.solve == "auto":
            return "wrench" if self.normal is None else "normal"
        return self.solve

    @property
    def unit_normal(self) -> np.ndarray | None:
        """The surface normal scaled to unit length (3,), or None when no normal is set."""
        if self.normal is None:
            return None
        n = np.asarray(self.normal, dtype=float)
        return n / np.linalg.norm(n)


@dataclass(frozen=True)
class ContactEstimate:
    """One contact estimate: the force F on the arm (N, sensor frame, (3,)), the normal force n . F (N), the
    interaction wrench W_int (6,), the contact point r (m, (3,)) and the residual W_int − G(r) F (6,) the contact
    model does not explain."""

    force: np.ndarray  # N, on the arm, sensor frame
    normal_force: float  # N, n . F (or |F| without a normal)
    interaction: np.ndarray  # (6,) W_int, the wrench attributed to contact
    point: np.ndarray  # m, contact point used
    residual: np.ndarray  # (6,) W_int - G(r) F: what the contact model does not explain


@dataclass
class ContactEstimator:
    """Contact force from the base wrench (see the module docstring). ``tare`` once at rest before
    contact (required for ``tare``/``model_tare``), then ``update`` every sample."""

    model: object  # arm_description.model.ArmModel
    config: ContactEstimatorConfig = field(default_factory=ContactEstimatorConfig)

    def __post_init__(self):
        self._w_tare: np.ndarray | None = None
        self._w_model_tare: np.ndarray | None = None
        self._weights = 1.0 / np.asarray(self.config.sigma, dtype=float) ** 2

    @property
    def tared(self) -> bool:
        """True once :meth:`tare` has stored the static wrench."""
        return self._w_tare is not None

    def tare(self, q, wrench) -> None:
        """Store the static wrench: the arm at rest at q, not in contact."""
        self._w_tare = np.asarray(wrench, dtype=float).copy()
        if self.config.static == "model_tare":
            self._w_model_tare = self.static_model(q)

    def static_model(self, q) -> np.ndarray:
        """The model's static base wrench W_model(q) = ``base_wrench(q, 0, 0)`` (6,), N and N·m (eq 2.6 gravity
        terms)."""
        n = self.model.nq
        return self.model.base_wrench(q, np.zeros(n), np.zeros(n))

    def static_wrench(self, q) -> np.ndarray:
        """The arm's own static wrench W_static (6,) at ``q`` in the configured mode (module docstring, step 1);
        RuntimeError in ``tare`` / ``model_tare`` mode before :meth:`tare`."""
        mode = self.config.static
        if mode == "model":
            return self.static_model(q)
        if self._w_tare is None:
            raise RuntimeError(f"contact estimator in '{mode}' mode needs tare(q, wrench) before contact")
        if mode == "tare":
            return self._w_tare
        return self._w_tare + self.static_model(q) - self._w_model_tare

    def solve(self, point, w_int) -> np.ndarray:
        """F (3,) from an interaction wrench, by the configured fit."""
        c = self.config
        method = c.method
        if method == "force":
            return np.asarray(w_int[:3], dtype=float).copy()
        G = interaction_map(point)
        W = self._weights
        if method == "wrench":
            return np.linalg.solve(G.T @ (W[:, None] * G), G.T @ (W * w_int))
        n = c.unit_normal
        g = G @ n
        return float(g @ (W * w_int) / (g @ (W * g))) * n

    def update(self, q, wrench) -> ContactEstimate:
        """The ContactEstimate of one sample: measured positions ``q`` (rad) and the raw base wrench (6,), N and N·m,
        sensor frame."""
        point = self.model.frame_placement(q, self.config.frame).translation.copy()
        w_int = np.asarray(wrench, dtype=float) - self.static_wrench(q)
        F = self.solve(point, w_int)
        n = self.config.unit_normal
        fn = float(np.linalg.norm(F)) if n is None else float(n @ F)
        return ContactEstimate(F, fn, w_int, point, w_int - interaction_wrench(point, F))
