"""From identified base parameters to per-link inertials an estimator can load, and what they fix.

The base parameters phi_b = K phi fix only combinations of the standard parameters. One standard
realisation consistent with them is the URDF prior moved the least onto the identified manifold
(weighted by prior uncertainty scales s; a Bayesian MAP with a flat likelihood on the manifold)::

    phi = phi_prior + S K^T (K S K^T)^-1 (phi_b - K phi_prior),     S = diag(s^2)

For mass identification the rotational inertia about each centre of mass is kept from the prior.
If the result is not physically consistent (mass > 0, inertia about the COM positive definite,
triangle inequalities), alternating projections between the identified manifold and the cone of
consistent links (pseudo-inertia positive semidefinite) follow; if the identified values admit no
consistent realisation, the remaining mismatch is reported.
Every realisation reproduces the base wrench exactly and every joint torque whose regressor rows
lie in the row space of K (checked numerically: :func:`determined_torques`); other quantities
(e.g. wrist torques from an experiment with the wrist held) stay at the prior's values.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from identification.base_params import BaseParameters, random_motion
from identification.parameters import (body_parameters, body_to_link_params, consistency,
                                       from_link_inertial, to_link_inertial, _inertia_about_com)


def _full_from_space(model, space, phi: np.ndarray, prior_full: np.ndarray) -> np.ndarray:
    """(n_bodies, 10) body parameters from a vector of the space (mass kind keeps prior I_com)."""
    nb, k = space.n_bodies, space.per_body
    body = phi[: nb * k].reshape(nb, k)
    if k == 10:
        return body.copy()
    out = np.zeros((nb, 10))
    for b in range(nb):
        m = body[b, 0]
        c = body[b, 1:4] / m if m != 0 else np.zeros(3)
        Ic = _inertia_about_com(prior_full[b])
        out[b] = pin.Inertia(float(m), c, Ic).toDynamicParameters() if m > 0 else \
            np.concatenate([body[b], np.zeros(6)])
    return out


def _pseudo_min_eig(p: np.ndarray) -> float:
    m, h = p[0], p[1:4]
    I = np.array([[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]])
    Sigma = 0.5 * np.trace(I) * np.eye(3) - I
    J = np.zeros((4, 4))
    J[:3, :3], J[:3, 3], J[3, :3], J[3, 3] = Sigma, h, h, m
    return float(np.linalg.eigvalsh(J).min())


def realise(model, base: BaseParameters, values: np.ndarray, prior_offset=None) -> dict:
    """Standard parameters consistent with ``values`` of ``base``: dict with 'phi' (space vector),
    'bodies' (n_bodies, 10), 'links' {link: {mass, com, inertia}}, 'offset' (6,) or None,
    'consistency' {link: {...}}, 'method'."""
    space = base.space
    prior = space.true_vector(model, prior_offset)
    prior_full = body_parameters(model)
    s2 = space.scales(model) ** 2
    K = base.K
    A = (K * s2) @ K.T
    delta = np.linalg.solve(A, np.asarray(values, float) - K @ prior)
    phi = prior + s2 * (K.T @ delta)
    method = "URDF prior projected onto the identified base-parameter manifold (min weighted change)"
    bodies = _full_from_space(model, space, phi, prior_full)
    from identification.parameters import body_links as _links

    own = [body_to_link_params(model, n, bodies[b]) for b, n in enumerate(_links(model))]
    if space.kind == "inertial" and min(_pseudo_min_eig(p) for p in own[1:]) < 0:
        phi = _refine(model, base, values, prior, s2, prior_full)
        method = ("URDF prior projected onto the identified base-parameter manifold, then alternating "
                  "projections with the physically consistent links (pseudo-inertia >= 0)")
        bodies = _full_from_space(model, space, phi, prior_full)
    return describe(model, base, phi, values, method)


def describe(model, base: BaseParameters, phi: np.ndarray, values: np.ndarray, method: str) -> dict:
    """The realisation dict of standard parameters ``phi`` (space vector) for base ``values``:
    'phi', 'bodies' (n_bodies, 10), 'links' {link: {mass, com, inertia}} (the URDF <inertial> form),
    'offset' (6,) or None, 'consistency' {link: {...}}, 'method', 'residual' (max |K phi - values|)."""
    from identification.parameters import body_links

    space = base.space
    bodies = _full_from_space(model, space, phi, body_parameters(model))
    links, report = {}, {}
    for b, name in enumerate(body_links(model)):
        own = body_to_link_params(model, name, bodies[b])
        m, c, inertia = to_link_inertial(own)
        links[name] = {"mass": float(m), "com": [float(x) for x in c], "inertia": [float(x) for x in inertia]}
        report[name] = consistency(own)
    offset = phi[space.n_physical:] if space.offsets else None
    return {"phi": phi, "bodies": bodies, "links": links, "offset": offset, "consistency": report,
            "method": method, "residual": float(np.abs(base.K @ phi - values).max())}


def _pseudo(p: np.ndarray) -> np.ndarray:
    m, h = p[0], p[1:4]
    I = np.array([[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]])
    J = np.zeros((4, 4))
    J[:3, :3], J[:3, 3], J[3, :3], J[3, 3] = 0.5 * np.trace(I) * np.eye(3) - I, h, h, m
    return J


def _from_pseudo(J: np.ndarray) -> np.ndarray:
    S, h, m = J[:3, :3], J[:3, 3], J[3, 3]
    I = np.trace(S) * np.eye(3) - S
    return np.array([m, *h, I[0, 0], I[0, 1], I[1, 1], I[0, 2], I[1, 2], I[2, 2]])


def _refine(model, base, values, prior, s2, prior_full, iterations: int = 500, eps: float = 1e-9):
    """Alternating projections between the identified manifold K phi = values (S-weighted) and the
    cone of physically consistent links (each URDF link's own pseudo-inertia positive semidefinite,
    Wensing et al. 2017): both convex, so the iteration converges to a consistent realisation if
    one exists (starting from the plain projection)."""
    from identification.parameters import body_links, body_to_link_params

    space, K = base.space, base.K
    nb, k = space.n_bodies, space.per_body
    A = (K * s2) @ K.T
    Ainv_K = np.linalg.solve(A, K)
    links = body_links(model)
    # fixed children's share of every body (constant): own = body - children
    children = [prior_full[b] - body_to_link_params(model, links[b], prior_full[b]) for b in range(nb)]

    def affine(phi):
        return phi - s2 * (Ainv_K.T @ (K @ phi - values))

    phi = affine(prior.copy())
    for _ in range(iterations):
        worst = 0.0
        for b in range(1, nb):
            own = phi[b * k:(b + 1) * k] - children[b][:k]
            J = _pseudo(own)
            w, V = np.linalg.eigh(J)
            worst = min(worst, w[0])
            if w[0] < eps:
                own = _from_pseudo((V * np.maximum(w, eps)) @ V.T)
                phi[b * k:(b + 1) * k] = own + children[b][:k]
        if worst >= 0.0 and np.abs(K @ phi - values).max() <= 1e-9 * max(np.abs(values).max(), 1.0):
            break
        phi = affine(phi)
    return phi


def determined_torques(model, base: BaseParameters, samples: int = 40, seed: int = 1) -> dict:
    """Per joint: does the base-parameter set fix its torque over the experiment's motions?

    Static bases: the gravity torque; 'dynamic' bases (static pass removed): the motion-induced
    torque; 'full' bases: the whole inverse dynamics. True when the joint's torque-regressor rows
    (random samples of the experiment's motion subspace) lie in the row space of K."""
    space = base.space
    rng = np.random.default_rng(seed)
    Q, QD = random_motion(model, base.moving, base.fixed, samples, rng)
    QDD = np.where(base.moving, rng.uniform(-1, 1, QD.shape), 0.0)
    data = model.model.createData()
    n, per = model.nq, space.per_body
    zero = np.zeros(n)
    rows = []
    for q, v, a in zip(Q, QD, QDD):
        if base.structure == "static":
            Y = pin.computeJointTorqueRegressor(model.model, data, q, zero, zero)
        elif base.structure == "dynamic":
            Y = pin.computeJointTorqueRegressor(model.model, data, q, v, a) - \
                pin.computeJointTorqueRegressor(model.model, data, q, zero, zero)
        else:
            Y = pin.computeJointTorqueRegressor(model.model, data, q, v, a)
        full = np.zeros((n, space.size))  # the space holds the pedestal first (no torque)
        for b in range(1, space.n_bodies):
            full[:, b * per:(b + 1) * per] = np.asarray(Y)[:, (b - 1) * 10:(b - 1) * 10 + per]
        rows.append(full)
    rows = np.array(rows)  # (samples, n, P)
    out = {}
    overall = max(np.abs(rows).max(), 1e-300)
    for j, name in enumerate(model.joint_names):
        T = rows[:, j, :]
        norm = np.abs(T).max()
        if norm <= 1e-9 * overall:  # structurally zero (e.g. gravity about a vertical axis)
            out[name] = True
            continue
        proj = np.linalg.lstsq(base.K.T, T.T, rcond=None)[0].T @ base.K
        out[name] = bool(np.abs(proj - T).max() <= 1e-7 * norm)
    return out


def apply_links(model, links: dict) -> None:
    """Load a ``links`` mapping (the YAML format) into an ArmModel, per URDF link."""
    if hasattr(model, "set_link_inertia"):
        for name, entry in links.items():
            model.set_link_inertia(name, entry["mass"], entry["com"], entry["inertia"])
        return
    # fallback: rebuild each body from its links (own entry + URDF fixed children)
    from identification.parameters import body_links, fixed_children, urdf_link_parameters

    urdf = urdf_link_parameters(model)
    children = fixed_children(model)
    for b, name in enumerate(body_links(model)):
        if name not in links:
            continue
        e = links[name]
        body = from_link_inertial(e["mass"], e["com"], e["inertia"])
        for child, placement in children.get(name, []):
            src = links.get(child)
            p = from_link_inertial(src["mass"], src["com"], src["inertia"]) if src else urdf[child]
            body = body + placement.act(pin.Inertia.FromDynamicParameters(p)).toDynamicParameters()
        inertia = pin.Inertia.FromDynamicParameters(body)
        if b == 0:
            model.floating.inertias[1] = inertia
        else:
            model.set_body_inertia(b - 1, inertia)
