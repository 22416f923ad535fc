"""Isolation and identification of a single contact from the residual wrench.

A single contact force F at a point p adds (F, M) = (F, p x F) to the base wrench
(:mod:`contact_sensing.residual`). From (F, M) alone the point is known up to its line of action,

    p(s) = p0 + s u,   p0 = F x M / |F|²,   u = F / |F|,

(the moment of F about any point of the line equals M). The contact is where that line meets the
arm's surface (:mod:`contact_sensing.geometry`). A contact force pushes (the environment cannot pull
on the arm's surface), so it points into the link at the contact point: the point is where the line
enters a shape going along u, s_in of :func:`geometry.line_interval`. Every link the line enters is
a candidate, in the order they are entered (the first one, the most exposed, is reported first),
unless another link lies on the line within ``clearance`` before it: an object that pushes there
has to come from outside, and there is no room for one between two links closer than that. When
the line still enters several links the contact is ``ambiguous`` and every candidate is reported:
from the base wrench alone they are indistinguishable. When noise makes the line miss every shape,
the nearest shape (within ``max_miss``) is taken, at its point closest to the line.

Identification: the contact force is F itself; the moment residual is used only for the line. When
the isolated link is on the end effector (carried by the last joint), the whole residual is also
returned as the wrench at ``tool0`` in tool axes, about its origin: a virtual wrist F/T sensor that
holds for any wrench on the end effector, not only a point force.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from contact_sensing.geometry import ArmGeometry, closest_point, distance_to_point, line_interval


@dataclass(frozen=True)
class Candidate:
    """A link the line of action meets: the contact point (3,) in the sensor frame, ``s`` its position
    along the line, ``miss`` its distance to the line (0 when the line enters the link)."""

    link: str
    point: np.ndarray
    s: float
    miss: float = 0.0


@dataclass(frozen=True)
class Isolation:
    """The contact of one residual wrench: ``force`` (3,) N in the sensor frame, the line (``p0``,
    ``direction``), the ``candidates`` (first = reported), ``ambiguous`` when the line enters more
    than one link, ``wrist_wrench`` (6,) the residual at tool0 in tool axes when the contact is on the
    end effector (else None), ``residual_distance`` (m) the moment mismatch |M - p x F| / |F| at the
    reported point (0 for a point exactly on the line)."""

    force: np.ndarray
    p0: np.ndarray
    direction: np.ndarray
    candidates: list = field(default_factory=list)
    ambiguous: bool = False
    wrist_wrench: np.ndarray | None = None
    residual_distance: float = 0.0

    @property
    def link(self) -> str | None:
        """The reported link, or None when no link is near the line."""
        return self.candidates[0].link if self.candidates else None

    @property
    def point(self) -> np.ndarray | None:
        """The reported contact point (3,) in the sensor frame, or None."""
        return self.candidates[0].point if self.candidates else None


def moved(isolation: Isolation, geometry: ArmGeometry, q_from, q_to) -> Isolation:
    """``isolation`` (found at configuration q_from) with its candidate points carried by their links
    to configuration q_to (the force stays in the sensor frame)."""
    from dataclasses import replace

    Ra, pa = geometry.body_frames(q_from)
    Rb, pb = geometry.body_frames(q_to)
    out = []
    for cand in isolation.candidates:
        j = geometry.link_body(cand.link) - 1
        local = Ra[j].T @ (cand.point - pa[j])
        out.append(replace(cand, point=pb[j] + Rb[j] @ local))
    return replace(isolation, candidates=out)


def line_of_action(wrench) -> tuple[np.ndarray, np.ndarray, float]:
    """(p0, u, |F|) of the wrench (F, M) about the sensor centre: the point of the line nearest the
    centre, the unit direction of F and its magnitude."""
    w = np.asarray(wrench, dtype=float)
    F, M = w[:3], w[3:]
    f = float(np.linalg.norm(F))
    if f == 0.0:
        return np.zeros(3), np.zeros(3), 0.0
    return np.cross(F, M) / (f * f), F / f, f


def isolate(geometry: ArmGeometry, q, wrench, max_miss: float = 0.05, tool_frame: str = "tool0",
            clearance: float = 0.03) -> Isolation:
    """The contact of the residual ``wrench`` (6,) at configuration q (module docstring)."""
    w = np.asarray(wrench, dtype=float)
    p0, u, f = line_of_action(w)
    if f == 0.0:
        return Isolation(np.zeros(3), p0, u)
    placed = geometry.place(q)
    entries: dict[str, Candidate] = {}
    intervals = []
    for shape, R, c in placed:
        hit = line_interval(shape, R, c, p0, u)
        if hit is None:
            continue
        intervals.append((shape.link, hit))
        s = hit[0]
        best = entries.get(shape.link)
        if best is None or s < best.s:
            entries[shape.link] = Candidate(shape.link, p0 + s * u, float(s))
    candidates = [cand for cand in sorted(entries.values(), key=lambda cand: cand.s)
                  if not blocked(intervals, cand.link, cand.s, clearance)]
    if not candidates:
        near = _nearest(placed, p0, u, max_miss)
        if near is not None:
            candidates = [near]
    F = w[:3]
    wrist = None
    residual_distance = 0.0
    if candidates:
        point = candidates[0].point
        residual_distance = float(np.linalg.norm(w[3:] - np.cross(point, F)) / f)
        if candidates[0].link in geometry.end_effector:
            wrist = wrist_wrench(geometry.model, q, w, tool_frame)
    return Isolation(F.copy(), p0, u, candidates, len(candidates) > 1, wrist, residual_distance)


def blocked(intervals, link: str, s: float, clearance: float) -> bool:
    """Whether a shape of another link than ``link`` is on the line within ``clearance`` before the
    entry point s: ``intervals`` [(link, (s_in, s_out))] of the line's crossings."""
    return any(other != link and lo < s and hi > s - clearance for other, (lo, hi) in intervals)


def _nearest(placed, p0, u, max_miss: float) -> Candidate | None:
    """The shape nearest to the line within ``max_miss`` and its point nearest the line (a coarse
    scan of the line over the arm's extent, then a local refinement)."""
    centres = np.array([c for _, _, c in placed])
    s_c = (centres - p0) @ u
    s_grid = np.linspace(s_c.min() - 1.0, s_c.max() + 1.0, 401)
    pts = p0 + s_grid[:, None] * u
    best = None
    for shape, R, c in placed:
        d = distance_to_point(shape, R, c, pts)
        k = int(np.argmin(d))
        fine = np.linspace(s_grid[max(k - 1, 0)], s_grid[min(k + 1, len(s_grid) - 1)], 201)
        dp = distance_to_point(shape, R, c, p0 + fine[:, None] * u)
        j = int(np.argmin(dp))
        if dp[j] <= max_miss and (best is None or dp[j] < best[0]):
            x = p0 + fine[j] * u
            best = (float(dp[j]), shape, R, c, x, float(fine[j]))
    if best is None:
        return None
    dist, shape, R, c, x, s = best
    # the surface point nearest x: move x onto the shape along the local gradient of the distance
    point = closest_point(shape, R, c, x)
    return Candidate(shape.link, point, s, dist)


def wrist_wrench(model, q, wrench, tool_frame: str = "tool0") -> np.ndarray:
    """The residual wrench (6,) about the sensor centre moved to ``tool_frame``'s origin and expressed in
    its axes: (R^T F, R^T (M - p x F)), the reading of a virtual F/T sensor at the wrist."""
    w = np.asarray(wrench, dtype=float)
    X = model.frame_placement(np.asarray(q, dtype=float), tool_frame)
    R, p = np.asarray(X.rotation), np.asarray(X.translation)
    F, M = w[:3], w[3:]
    return np.concatenate([R.T @ F, R.T @ (M - np.cross(p, F))])
