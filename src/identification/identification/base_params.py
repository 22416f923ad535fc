"""Identifiable (base, grouped) parameters, found numerically from a stack of random regressors.

For the regressor Y of a set of motions (which joints move, the others held at fixed angles),
the columns of Y that are linear combinations of earlier columns are folded into them
(Gautier's numerical method, with a fixed column order instead of pivoting so that the leading
parameter of each group is the most proximal one, as in thesis eq 4.14)::

    Y phi = Y_1 (phi_1 + beta phi_2) = Y_1 phi_b,        phi_b = K phi

Y_1 are the independent columns (one "leading" standard parameter per base parameter), beta is
found by least squares on the random stack and is exact up to rounding. Columns that never
influence the wrench (e.g. the pedestal's inertia) get zero coefficients: they are unidentifiable.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from identification.parameters import ParameterSpace
from identification.regressor import WrenchRegressor

#: |R_jj| of a unit-norm column below this (relative to the span of the earlier columns) = dependent
DEPENDENCE_TOL = 1e-7


@dataclass
class BaseParameters:
    """phi_b = K phi: the identifiable combinations of one :class:`ParameterSpace`.

    ``moving`` flags the joints that move in the experiment; ``fixed`` holds the angles of the
    others (the grouping depends on them). ``structure`` is 'static' (G only), 'dynamic' (momentum
    only: gravity and offset removed by a static pass) or 'full' (gravity, offsets and momentum).
    """

    space: ParameterSpace
    structure: str
    moving: np.ndarray
    fixed: np.ndarray
    independent: np.ndarray
    K: np.ndarray
    unidentifiable: list[str] = field(default_factory=list)

    @property
    def size(self) -> int:
        """Number of base parameters (identifiable combinations), the rows of ``K``."""
        return len(self.independent)

    @property
    def names(self) -> list[str]:
        """The standard parameter each base parameter is named after (its independent column)."""
        std = self.space.names
        return [std[i] for i in self.independent]

    def map(self, phi: np.ndarray) -> np.ndarray:
        """Base parameters of a standard parameter vector: ``K @ phi`` (eq 4.14's grouping)."""
        return self.K @ np.asarray(phi, float)

    def coefficients(self, i: int, digits: int = 12) -> dict[str, float]:
        """Base parameter ``i`` as {standard parameter name: coefficient}, rounded to ``digits``."""
        names = self.space.names
        return {names[j]: float(round(c, digits)) for j, c in enumerate(self.K[i]) if c != 0.0}

    def expression(self, i: int, sig: int = 5) -> str:
        """Base parameter ``i`` as a readable sum, e.g. ``m_link_2*cx_link_2 - 0.4318*m_link_3``."""
        return format_expression(self.K[i], self.space.names, self.independent[i], sig)

    @property
    def expressions(self) -> list[str]:
        """Every base parameter as a readable sum, in order."""
        return [self.expression(i) for i in range(self.size)]

    def fixed_joints(self, joint_names) -> dict[str, float]:
        """The joints held still in the data, with their angle [rad]."""
        return {name: float(self.fixed[k]) for k, name in enumerate(joint_names) if not self.moving[k]}


def _fmt(c: float, sig: int) -> str:
    s = f"{c:.{sig}g}"
    if "e" in s:
        mant, exp = s.split("e")
        s = f"{mant}e{int(exp)}"
    return s


def format_expression(row: np.ndarray, names: list[str], lead: int, sig: int = 5) -> str:
    """Readable combination, leading parameter first, equal coefficients grouped:
    ``m_link_2*cx_link_2 - 0.4318*(m_link_3 + m_link_4 + m_link_5)``."""
    terms: dict[str, list[str]] = {}
    order: list[str] = []
    scale = max(abs(row).max(), 1e-300)
    for j in [lead] + [k for k in range(len(row)) if k != lead]:
        c = row[j]
        if c == 0.0 or abs(c) < 1e-10 * scale:
            continue
        key = _fmt(c, sig)
        if key not in terms:
            terms[key] = []
            order.append(key)
        terms[key].append(names[j])
    out = ""
    for key in order:
        group = terms[key]
        neg = key.startswith("-")
        mag = key[1:] if neg else key
        body = group[0] if len(group) == 1 else "(" + " + ".join(group) + ")"
        text = body if mag == "1" else f"{mag}*{body}"
        if not out:
            out = ("-" if neg else "") + text
        else:
            out += (" - " if neg else " + ") + text
    return out or "0"


def fold_columns(Y: np.ndarray, tol: float = DEPENDENCE_TOL) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(independent indices, K, zero-column indices) for a regressor stack Y (rows, P), in column order."""
    Y = np.asarray(Y, float)
    norms = np.linalg.norm(Y, axis=0)
    zero = norms <= 1e-12 * max(norms.max(), 1e-300)
    Yn = np.where(zero, 0.0, Y / np.where(zero, 1.0, norms))
    R = scipy.linalg.qr(Yn, mode="r", pivoting=False)[0]
    diag = np.abs(np.diag(R)) if R.shape[0] >= R.shape[1] else np.abs(np.concatenate(
        [np.diag(R), np.zeros(R.shape[1] - R.shape[0])]))
    indep = np.flatnonzero((diag > tol) & ~zero)
    dep = np.flatnonzero((diag <= tol) & ~zero)
    P = Y.shape[1]
    K = np.zeros((len(indep), P))
    K[np.arange(len(indep)), indep] = 1.0
    if dep.size:
        beta = np.linalg.lstsq(Yn[:, indep], Yn[:, dep], rcond=None)[0]
        # back to unnormalised columns: Y_dep = Y_ind (diag(n_ind) beta diag(1/n_dep))
        beta = beta * norms[dep][None, :] / norms[indep][:, None]
        # exact zeros where the contribution is at rounding level
        contrib = np.abs(beta) * norms[indep][:, None] / norms[dep][None, :]
        beta[contrib < 1e-9] = 0.0
        K[:, dep] = beta
    return indep, K, np.flatnonzero(zero)


def random_motion(model, moving: np.ndarray, fixed: np.ndarray, count: int, rng) -> tuple[np.ndarray, np.ndarray]:
    """Random configurations (moving joints uniform within their limits, capped at +-pi) and velocities."""
    n = model.nq
    lo = np.array([max(j.lower, -np.pi) for j in model.joints])
    hi = np.array([min(j.upper, np.pi) for j in model.joints])
    Q = np.where(moving, rng.uniform(lo, hi, (count, n)), fixed)
    QD = np.where(moving, rng.uniform(-1.0, 1.0, (count, n)), 0.0)
    return Q, QD


def find_base_parameters(model, space: ParameterSpace, structure: str, moving=None, fixed=None,
                         samples: int = 120, seed: int = 0) -> BaseParameters:
    """Base parameters of ``space`` for motions of the ``moving`` joints (others at ``fixed``).

    structure: 'static' (w = G phi, mass identification), 'dynamic' (w_m = -dh/dt, gravity and
    offset removed by a static pass, eqs 4.29-4.31) or 'full' (w = G phi - dh/dt, gravity and
    offsets in the regression).
    """
    n = model.nq
    moving = np.ones(n, bool) if moving is None else np.asarray(moving, bool)
    fixed = np.zeros(n) if fixed is None else np.asarray(fixed, float)
    if structure not in ("static", "dynamic", "full"):
        raise ValueError(f"structure must be static, dynamic or full, got {structure!r}")
    if structure != "static" and space.kind != "inertial":
        raise ValueError("dynamic base parameters need the inertial parameter space")
    rng = np.random.default_rng(seed)
    reg = WrenchRegressor(model, space)
    Q, QD = random_motion(model, moving, fixed, samples, rng)
    blocks = []
    if structure in ("static", "full"):
        blocks.append(reg.gravity_regressor(Q).reshape(-1, space.size))
    if structure in ("dynamic", "full"):
        H = reg.momentum_regressor(Q, QD)
        if structure == "dynamic" and space.offsets:
            raise ValueError("offset columns make no sense with the dynamic structure (static pass)")
        blocks.append(H.reshape(-1, space.size))
    Y = np.vstack(blocks)
    indep, K, zero = fold_columns(Y)
    names = space.names
    return BaseParameters(space, structure, moving, fixed, indep, K, [names[j] for j in zero])
