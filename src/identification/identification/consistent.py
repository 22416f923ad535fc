"""Physically consistent identification by construction: the least squares of thesis eqs 4.15 / 4.34
constrained so that every link is a physical body, solved as a semidefinite program.

A link's 10 standard parameters (m, h = m c, rotational inertia I about the link origin) belong to a
physical mass distribution iff its pseudo-inertia (Wensing, Kim and Slotine 2017, "Linear matrix
inequalities for physically consistent inertial parameter identification")::

    J = [[Sigma, h], [h^T, m]],     Sigma = tr(I)/2 * 1 - I

is positive definite: a linear matrix inequality in the parameters (it implies m > 0, an inertia
about the centre of mass that is positive definite and the triangle inequalities). Mass
identification (4 parameters per link) keeps each link's rotational inertia about its centre of
mass from the URDF, so there the constraint is m > 0.

The data determine only the base parameters x = K phi (:mod:`identification.base_params`). The
unconstrained weighted least squares gives x_ls with information matrix A (its inverse covariance),
so the data's loss of any x is, up to a constant, the chi-square distance (x - x_ls)^T A (x - x_ls).
Two convex programs (cvxpy, solver Clarabel, SCS as fallback):

1. the fit: minimise (K phi - x_ls)^T A (K phi - x_ls) + w ||(phi - phi_urdf) / s||^2 over phi with
   every link's J >= eps 1 (w = ``prior_weight``, 0 by default: the URDF as a weighted prior
   otherwise, s its uncertainty scales);
2. the links: among the consistent phi with K phi = x_c (the fit's base parameters), the one
   nearest the URDF (weighted by s): the same rule as :func:`identification.realize.realise`.

When the least squares themselves admit consistent links (the constraints inactive: the usual case
with good data) and there is no prior, program 2 alone with x_c = x_ls answers, and the fit loses
nothing; program 1 runs only when it is infeasible.

The written links therefore reproduce x_c exactly, and x_c is what the file reports; the loss
against the unconstrained fit (delta chi-square, and per axis the residual RMS) is reported.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from identification.parameters import body_links, body_parameters, body_to_link_params

#: a link's pseudo-inertia must exceed this fraction of its URDF pseudo-inertia's trace (strictly inside
#: the cone, so that rounding in the file never makes a written link inconsistent)
MARGIN = 1e-5


class ConsistencyError(RuntimeError):
    """The constrained problem could not be solved (solver failure or no consistent links)."""


def _pseudo_basis() -> np.ndarray:
    """(10, 4, 4): J = sum_k p_k B_k for p = [m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]."""
    B = np.zeros((10, 4, 4))
    B[0, 3, 3] = 1.0
    for k, i in ((1, 0), (2, 1), (3, 2)):
        B[k, i, 3] = B[k, 3, i] = 1.0
    # Sigma = tr(I)/2 - I: diagonal entries, then the products of inertia with a minus sign
    for k, i in ((4, 0), (6, 1), (9, 2)):
        B[k, 0, 0] = B[k, 1, 1] = B[k, 2, 2] = 0.5
        B[k, i, i] = -0.5
    for k, (i, j) in ((5, (0, 1)), (7, (0, 2)), (8, (1, 2))):
        B[k, i, j] = B[k, j, i] = -1.0
    return B


PSEUDO_BASIS = _pseudo_basis()


def pseudo_inertia(p: np.ndarray) -> np.ndarray:
    """The 4x4 pseudo-inertia of one link's 10 parameters (Wensing et al. 2017, eq 11)."""
    return np.tensordot(np.asarray(p, float), PSEUDO_BASIS, axes=1)


@dataclass
class ConsistentFit:
    """The outcome: standard parameters ``phi`` (consistent), their base parameters ``x``, the loss
    ``delta_chi2`` = (x - x_ls)^T A (x - x_ls) against the unconstrained fit, and the solver used."""

    phi: np.ndarray
    x: np.ndarray
    delta_chi2: float
    solver: str
    min_eigenvalue: float  # smallest eigenvalue of any link's pseudo-inertia / its URDF trace
    constrained: bool  # the constraints were active (program 1 ran); else x = x_ls


def _children(model, space, prior_full: np.ndarray) -> np.ndarray:
    """(n_bodies, per_body) share of each body's parameters that belongs to fixed child links (URDF)."""
    links = body_links(model)
    k = space.per_body
    return np.array([(prior_full[b] - body_to_link_params(model, links[b], prior_full[b]))[:k]
                     for b in range(space.n_bodies)])


def _solve(problem, cp, feasible: bool = False):
    """Clarabel, then SCS; the name of the one that solved it. ``feasible``: the problem is known to
    be feasible, so a report of infeasibility is numerical and the next solver is tried."""
    errors = []
    for name in ("CLARABEL", "SCS"):
        if name not in cp.installed_solvers():
            continue
        try:
            with warnings.catch_warnings():  # "may be inaccurate": the solution is checked by the caller
                warnings.simplefilter("ignore", UserWarning)
                problem.solve(solver=name)
        except cp.error.SolverError as err:
            errors.append(f"{name}: {err}")
            continue
        if problem.status in ("optimal", "optimal_inaccurate"):
            return name.lower()
        errors.append(f"{name}: {problem.status}")
        if problem.status.startswith("infeasible") and not feasible:
            break
    raise ConsistencyError("the consistent fit found no solution (" + "; ".join(errors or ["no SDP solver"]) + ")")


def _polish(phi: np.ndarray, K: np.ndarray, s: np.ndarray, x_target: np.ndarray) -> np.ndarray:
    """phi moved (weighted by s, the least) onto K phi = x_target to rounding: the solver meets the
    equality only to its tolerance, and the margin of the LMIs is far larger than this step. A step
    that is not small (an ill-conditioned direction) is not taken: phi is returned as it is."""
    A = (K * s**2) @ K.T
    step = s**2 * (K.T @ np.linalg.lstsq(A, x_target - K @ phi, rcond=1e-14)[0])
    return phi + step if np.all(np.isfinite(step)) and np.abs(step / s).max() < 1e-6 else phi


def consistent_fit(model, base, x_ls: np.ndarray, information: np.ndarray, prior_weight: float = 0.0,
                   prior_offset=None) -> ConsistentFit:
    """The physically consistent fit of ``base`` parameters to an unconstrained estimate ``x_ls``
    with ``information`` (its inverse covariance): the two programs of the module docstring."""
    try:
        import cvxpy as cp
    except ImportError as err:  # pragma: no cover - cvxpy is a pinned requirement
        raise ConsistencyError(f"cvxpy is needed for the consistent fit ({err})") from None
    space, K = base.space, base.K
    nb, k = space.n_bodies, space.per_body
    prior = space.true_vector(model, prior_offset)
    s = space.scales(model)
    prior_full = body_parameters(model)
    children = _children(model, space, prior_full)
    x_ls = np.asarray(x_ls, float)
    # equilibrate the information matrix (unit diagonal) for the solver; the loss is unchanged
    A = 0.5 * (information + information.T)
    d = np.sqrt(np.maximum(np.diag(A), 1e-300))
    As = A / np.outer(d, d)
    w, V = np.linalg.eigh(As)
    R = (V * np.sqrt(np.maximum(w, 0.0))).T * d[None, :]  # R^T R = D As D = A
    z = cp.Variable(space.size)  # phi = prior + s * z: dimensionless, of order one
    phi = prior + cp.multiply(s, z)
    scale = []
    lmis = []
    for b in range(nb):
        own = phi[b * k:(b + 1) * k] - children[b]
        own_prior = prior[b * k:(b + 1) * k] - children[b]
        if k == 10:
            tr = max(float(np.trace(pseudo_inertia(own_prior))), 1e-9)
            J = cp.reshape(PSEUDO_BASIS.reshape(10, 16).T @ own, (4, 4), order="C")
            lmis.append((J, tr))
        else:
            tr = max(float(own_prior[0]), 1e-6)
            lmis.append((own[0], tr))
        scale.append(tr)

    def constraints(margin):
        out = []
        for J, tr in lmis:
            if k == 10:
                out.append(0.5 * (J + J.T) / tr >> margin * np.eye(4))
            else:
                out.append(J / tr >= margin)
        return out

    def links_for(x_target, required: bool):
        """Stage 2: the consistent phi nearest the URDF with K phi = x_target (None if there is none)."""
        xs = np.maximum(np.abs(x_target), 1e-12 * max(np.abs(x_target).max(), 1.0))
        problem = cp.Problem(cp.Minimize(cp.sum_squares(z)),
                             [(K @ phi - x_target) / xs == 0] + constraints(0.5 * MARGIN))
        try:
            name = _solve(problem, cp)
        except ConsistencyError:
            if required or problem.status not in ("infeasible", "infeasible_inaccurate"):
                raise
            return None, None
        return _polish(prior + s * z.value, K, s, x_target), name

    phi_c, solver = (None, None) if prior_weight > 0 else links_for(x_ls, False)
    constrained = phi_c is None
    if constrained:  # the least squares admit no physical links (or a prior pulls): stage 1, the fit
        # the norm, not its square: the same minimiser, numbers of the size of the standard deviations
        fit = cp.norm(R @ K @ phi - R @ x_ls)
        if prior_weight > 0:
            objective = cp.norm(cp.hstack([R @ K @ phi - R @ x_ls, np.sqrt(prior_weight) * z]))
        else:
            objective = fit
        solver = _solve(cp.Problem(cp.Minimize(objective), constraints(MARGIN)), cp, feasible=True)
        phi_c, _ = links_for(K @ (prior + s * z.value), True)
    if not np.all(np.isfinite(phi_c)):
        raise ConsistencyError("the consistent fit's solver returned no finite solution")
    x = K @ phi_c
    worst = np.inf
    for b in range(nb):
        own = phi_c[b * k:(b + 1) * k] - children[b]
        value = np.linalg.eigvalsh(pseudo_inertia(own)).min() if k == 10 else own[0]
        worst = min(worst, value / scale[b])
    if not worst > 0:
        raise ConsistencyError(f"the consistent fit's solution is not physical to its accuracy (smallest "
                               f"pseudo-inertia eigenvalue {worst:.3g} of the URDF trace)")
    e = x - x_ls
    return ConsistentFit(phi_c, x, float(e @ A @ e), solver, float(worst), constrained)


FITS = ("consistent", "lsq")


def apply_fit(result, fit: str = "consistent", prior_weight: float = 0.0, rss_of=None) -> None:
    """The written links of ``result`` (an :class:`identification.result.Identification` after its
    least squares): ``fit`` 'consistent' (default) solves :func:`consistent_fit` and makes its base
    parameters the result's values, with the loss against the least squares in ``result.fit``;
    'lsq' keeps the unconstrained values and realises links from them
    (:func:`identification.realize.realise`, consistent only where the values allow). ``rss_of(x)``
    gives the residual sums of squares per axis of any base-parameter vector (the loss per axis)."""
    from identification.realize import describe, realise
    from identification.result import axis_dict

    if fit not in FITS:
        raise ValueError(f"fit must be one of {FITS}, got {fit!r}")
    model, base, lsq = result.model, result.base, result.lsq
    rows = np.maximum(lsq.rows, 1)
    if fit == "lsq" or lsq.information is None:
        result.realisation = realise(model, base, lsq.x)
        result.fit = {"method": "weighted least squares, unconstrained (links realised from its values)"}
        return
    try:
        cf = consistent_fit(model, base, lsq.x, lsq.information, prior_weight)
    except ConsistencyError as err:
        result.warnings.append(f"{err}; the links are realised from the unconstrained least squares instead")
        result.realisation = realise(model, base, lsq.x)
        result.fit = {"method": "weighted least squares, unconstrained (the consistent fit failed)"}
        return
    result.estimate = cf.x
    kind = ("every link's pseudo-inertia positive definite (LMI, Wensing, Kim and Slotine 2017)"
            if base.space.kind == "inertial" else "every link's mass positive (its inertia about the COM from the URDF)")
    prior = f"URDF prior weight {prior_weight:g}" if prior_weight > 0 else "no prior in the fit"
    result.realisation = describe(model, base, cf.phi, cf.x,
                                  f"physically consistent fit ({kind}; {prior}), the links nearest the URDF among "
                                  "those with its base parameters")
    fit_rss = rss_of(cf.x) if rss_of is not None else None
    out = {"method": f"weighted least squares constrained to physical links: {kind}; {prior}",
           "solver": f"cvxpy {cf.solver} (semidefinite program)" if base.space.kind == "inertial" else f"cvxpy {cf.solver}",
           "constraints_active": cf.constrained,
           "delta_chi2": cf.delta_chi2,
           "delta_chi2_per_parameter": cf.delta_chi2 / max(len(cf.x), 1),
           "least_squares_values": lsq.x,
           "min_pseudo_inertia_eigenvalue": cf.min_eigenvalue}
    if fit_rss is not None:
        weights = 1.0 / np.maximum(lsq.sigma if lsq.noise is None else lsq.noise, 1e-300) ** 2
        used = lsq.rows > 0
        ls, c = (weights * lsq.rss)[used].sum(), (weights * fit_rss)[used].sum()
        out["residual_rms"] = {"least_squares": axis_dict(np.sqrt(lsq.rss / rows)),
                               "consistent": axis_dict(np.sqrt(fit_rss / rows))}
        out["loss_increase"] = float((c - ls) / ls) if ls > 0 else float(c > 0)
    result.fit = out
