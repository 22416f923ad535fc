"""Streaming least squares per wrench axis (thesis eqs 4.15, 4.18, 4.28, 4.34), with ridge or
truncated SVD when the data do not determine every parameter.

Rows arrive in chunks as (Y (m, axes, r), w (m, axes)); per axis the Gram matrix of [Y w] is
accumulated (O(r^2) memory whatever the number of samples, one matrix product per chunk). The
solve equilibrates the columns, weights each axis by the inverse of its residual variance (a few
re-solves on the accumulated matrices, no pass over the data), so forces in N and moments in N·m
with different noise levels combine properly. The covariance of the estimate is
(sum_a Y_a^T Y_a / (sigma_a^2 tau_a))^-1, tau_a an optional inflation for serially correlated
residuals (filtered data). Residual sums of squares are taken from an explicit residual pass when
the caller provides one (``residuals``), since the Gram form loses precision when the fit is
nearly exact.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

#: unit-norm-column condition number above which the data are taken as rank deficient
RANK_COND = 1e7


class RankDeficientError(ValueError):
    """The data do not determine every base parameter (reported with the unexcited direction)."""


@dataclass
class LsqResult:
    """The least-squares estimate of the base parameters with its covariance and fit statistics (eqs 4.15, 4.34)."""
    x: np.ndarray
    cov: np.ndarray
    std: np.ndarray
    sigma: np.ndarray  # residual standard deviation per axis (per unit row weight)
    rss: np.ndarray  # residual sum of squares per axis (weighted rows)
    rows: np.ndarray  # rows per axis
    rank: int
    singular_values: np.ndarray  # of the weighted regressor with unit-norm columns
    condition_number: float  # of the unweighted regressor (eq 4.11)
    condition_number_scaled: float  # of the unweighted regressor with unit-norm columns
    solver: str
    information: np.ndarray | None = None  # inverse covariance of x (the weighted normal matrix)
    noise: np.ndarray | None = None  # per-axis noise of a unit-weight row, when given (else sigma weights)

    @property
    def dof(self) -> int:
        """Degrees of freedom of the residuals (rows minus parameters)."""
        return int(self.rows.sum() - len(self.x))


class AxisLeastSquares:
    """Accumulates rows of w = Y x for several axes separately (Gram matrices of [Y w])."""

    def __init__(self, r: int, axes: int = 6):
        self.r = r
        self.axes = axes
        self.M = np.zeros((axes, r + 1, r + 1))
        self.rows = np.zeros(axes, dtype=int)

    def add(self, Y: np.ndarray, w: np.ndarray, weights: np.ndarray | None = None) -> None:
        """Rows Y (m, axes, r), w (m, axes); ``weights`` (m,) scale row variance as 1/weight."""
        Y = np.asarray(Y, float)
        w = np.asarray(w, float)
        if Y.ndim != 3 or Y.shape[1] != self.axes or Y.shape[2] != self.r:
            raise ValueError(f"regressor rows must be (m, {self.axes}, {self.r}), got {Y.shape}")
        B = np.concatenate([Y, w[:, :, None]], axis=2)  # (m, axes, r + 1)
        if weights is not None:
            B = B * np.sqrt(np.asarray(weights, float))[:, None, None]
        self.M += np.einsum("mai,maj->aij", B, B, optimize=True)
        self.rows += Y.shape[0]

    def rss(self, x: np.ndarray) -> np.ndarray:
        """Residual sum of squares per axis of the estimate ``x``, from the accumulated Gram matrices."""
        v = np.concatenate([x, [-1.0]])
        return np.maximum(np.einsum("i,aij,j->a", v, self.M, v), 0.0)

    @staticmethod
    def _scaled(A):
        """Equilibrated A (unit diagonal); columns at rounding level (unexcited) are not blown up."""
        d = np.sqrt(np.maximum(np.diag(A), 0.0))
        top = d.max() if d.size and d.max() > 0 else 1.0
        d = np.where(d < 1e-9 * top, top, d)
        return A / np.outer(d, d), d

    def _solve(self, A, b, solver, ridge, rcond):
        As, d = self._scaled(A)
        lam, V = np.linalg.eigh(As)
        lam = np.maximum(lam, 0.0)
        top = lam[-1] if lam[-1] > 0 else 1.0
        cond = np.sqrt(top / lam[0]) if lam[0] > 0 else np.inf
        rank = int((lam > top / RANK_COND**2).sum())
        bs = b / d
        if solver == "qr":
            if cond > RANK_COND:
                weak = V[:, 0] / d
                weak /= np.abs(weak).max()
                raise RankDeficientError(
                    f"the data determine only {rank} of {self.r} base parameters (condition number "
                    f"{cond:.3g} with unit-norm columns); least excited combination: "
                    f"{np.round(weak, 3).tolist()}. Use more varied poses/trajectories, or --solver svd / ridge")
            x = scipy.linalg.cho_solve(scipy.linalg.cho_factor(As), bs) / d
        elif solver == "svd":
            keep = lam > max(rcond, 1.0 / RANK_COND) ** 2 * top
            x = (V[:, keep] @ ((V[:, keep].T @ bs) / lam[keep])) / d
        else:
            mu = ridge if ridge > 0 else 1e-10
            x = (V @ ((V.T @ bs) / (lam + mu))) / d
        return x, np.sqrt(lam[::-1]), rank

    def solve(self, axis_weighting: bool = True, solver: str = "qr", ridge: float = 0.0,
              rcond: float = 1e-7, use_axes=None, inflation=None, residuals=None, noise=None) -> LsqResult:
        """Solve; ``solver`` 'qr' (Cholesky; error if rank deficient), 'svd' (truncated) or 'ridge'
        (``ridge`` is relative to the equilibrated normal matrix). ``residuals(x) -> rss per axis``
        replaces the Gram-based residual sums of squares (precision on near-exact fits). ``noise``
        (per axis, the standard deviation of a unit-weight row) weights the axes and gives the
        covariance from the noise itself instead of the residuals (which also hold model errors)."""
        if solver not in ("qr", "svd", "ridge"):
            raise ValueError(f"solver must be qr, svd or ridge, got {solver!r}")
        r = self.r
        use = np.ones(self.axes, bool) if use_axes is None else np.asarray(use_axes, bool)
        use = use & (self.rows > 0)
        total_rows = int(self.rows[use].sum())
        if total_rows < r:
            raise RankDeficientError(f"{total_rows} equations for {r} base parameters: too few data")
        M0 = self.M[use].sum(axis=0)
        A0 = M0[:r, :r]
        ev = np.linalg.eigvalsh(A0)
        cond = float(np.sqrt(ev[-1] / ev[0])) if ev[0] > 0 else float("inf")
        evs = np.linalg.eigvalsh(self._scaled(A0)[0])
        cond_scaled = float(np.sqrt(evs[-1] / evs[0])) if evs[0] > 0 else float("inf")
        rss_of = residuals if residuals is not None else self.rss
        scale = np.ones(self.axes)
        dof_axis = np.maximum(self.rows - r * self.rows / max(total_rows, 1), 1.0)
        known = None
        if noise is not None:
            known = np.asarray(noise, float).reshape(self.axes)
            if np.any(~np.isfinite(known[use])) or not np.any(known[use] > 0):
                raise ValueError(f"noise must be finite and > 0 on some axis used, got {known.tolist()}")
            # an axis without measurable noise (rounding level) is weighted as the residuals' exact fits are
            known = np.maximum(known, known[use].max() * 1e-6)
            scale = np.where(use, known, 1.0)
            axis_weighting = False
        for it in range(4 if axis_weighting else 1):
            Mw = np.einsum("a,aij->ij", use / scale**2, self.M)
            x, sv, rank = self._solve(Mw[:r, :r], Mw[:r, r], solver, ridge, rcond)
            rss = rss_of(x)
            sigma = np.sqrt(rss / dof_axis)
            if known is not None:
                break
            if not axis_weighting:
                pooled = np.sqrt(rss[use].sum() / max(total_rows - r, 1))
                sigma = np.where(use, pooled, sigma)
                break
            top = sigma[use].max()
            if not np.isfinite(top) or top <= 0:  # an exact fit: nothing to weight by
                break
            scale = np.maximum(sigma, top * 1e-6)
        top = sigma[use].max()
        sigma_eff = np.maximum(sigma, top * 1e-6) if np.isfinite(top) and top > 0 else np.ones(self.axes)
        if known is not None:
            sigma_eff = scale
        infl = np.ones(self.axes) if inflation is None else np.asarray(inflation, float)
        Mc = np.einsum("a,aij->ij", use / (sigma_eff**2 * infl), self.M)[:r, :r]
        Ms, d = self._scaled(Mc)
        lam, V = np.linalg.eigh(Ms)
        keep = lam > max(lam[-1], 1e-300) / RANK_COND**2
        cov = ((V[:, keep] / lam[keep]) @ V[:, keep].T) / np.outer(d, d)
        std = np.sqrt(np.maximum(np.diag(cov), 0.0))
        if keep.sum() < r:
            std[np.abs(V[:, ~keep]).max(axis=1) > 1e-6] = np.inf
        return LsqResult(x=x, cov=cov, std=std, sigma=sigma, rss=rss, rows=self.rows.copy(), rank=rank,
                         singular_values=sv, condition_number=cond, condition_number_scaled=cond_scaled,
                         solver=solver, information=Mc, noise=known)
