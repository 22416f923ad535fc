"""The measures of one fault-campaign scenario, computed from its per-sample series (pure numpy).

A scenario run gives, once per control period: the time t (s since the first sample), the effort
commanded on every joint and its limit, the position excursion from the desired path (one number a
sample, in the rig's unit), the loop's state (``running``, ``degraded``, ``stopped``: the
supervisor's, or ``running`` throughout for a loop without one) and whether anything flagged the
fault at ERROR (the supervisor left ``running``, ft_estimator answered the sample with an invalid
estimate, the actuator gate refused or stopped; a wrench dropped with a warning is not a flag). From those and the fault's window ``[onset, end)``:

``detection_periods``   control periods from the onset to the first flagged sample (None: never)
``safe_periods``        control periods from the onset to the first sample in a safe state
                        (``degraded`` or ``stopped``; None: never)
``max_effort_after``    max |effort| (N·m, every joint) over the samples after the fault ends
``max_excursion``       max |excursion| from the onset on (the rig's unit)
``latched_saturation``  an effort at its limit on some sample at or after ``reference + 0.2 s``, the
                        reference being the fault's end (a fault to the end of the run: its onset
                        + ``SATURATION_WINDOW``, the time the supervisor has to catch a limit cycle)
``final_state``         the state of the last sample

and, beside them, :func:`recovery_ratio`: the RMS task error from ``RECOVERY_AFTER`` s after the fault's
end to the end of the run over the RMS of the fault-free run on the same samples (issue 11: a
plausible-looking fault leaves the loop within 2x its fault-free RMS error 2 s after it ends, or
stopped with its reason).

An outcome is unsafe (:func:`unsafe_reasons`) when the saturation latched, the excursion passed the
rig's stated bound, or the final state is not one the fault class may end in (the documented safe
states, :func:`experiments.fault_campaign.allowed_final_states`).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

RUNNING, DEGRADED, STOPPED = "running", "degraded", "stopped"
SAFE_STATES = (DEGRADED, STOPPED)
LATCH_AFTER = 0.2  # s after the fault ends: an effort still at its limit then has latched (issue 11)
SATURATION_WINDOW = 0.5  # s: a limit cycle is caught within this (issue 11's acceptance)
RECOVERY_AFTER = 2.0  # s after the fault's end: the loop is back by then (issue 11's acceptance)
AT_LIMIT = 1e-6  # relative: |effort| >= limit (1 - AT_LIMIT) is at the limit


@dataclass(frozen=True)
class FaultMeasures:
    """The measures of one scenario (module docstring); times in control periods, effort in N·m."""

    detection_periods: int | None
    safe_periods: int | None
    max_effort_after: float
    max_effort_after_fraction: float  # of that joint's limit
    max_excursion: float
    excursion_unit: str
    latched_saturation: bool
    saturated_after_s: float  # s at the limit at or after reference + LATCH_AFTER
    final_state: str

    def as_dict(self) -> dict:
        return asdict(self)


def fault_reference(onset: float, end: float) -> float:
    """s: the time from which saturation counts as latched, less LATCH_AFTER (module docstring)."""
    return end if math.isfinite(end) else onset + SATURATION_WINDOW


def first_index(mask: np.ndarray, start: int) -> int | None:
    """Index of the first True of ``mask`` at or after ``start`` (None if there is none)."""
    hits = np.flatnonzero(np.asarray(mask, dtype=bool)[start:])
    return None if hits.size == 0 else int(start + hits[0])


def measure(t, effort, limit, excursion, state, flagged, onset: float, end: float,
            period: float, unit: str = "deg") -> FaultMeasures:
    """The :class:`FaultMeasures` of one run (module docstring).

    ``t`` (N,) s since the first sample; ``effort`` (N, m) N·m; ``limit`` (m,) N·m; ``excursion`` (N,)
    (or (N, k): the largest magnitude of a row counts); ``state`` (N,) strings; ``flagged`` (N,) bool;
    ``onset``, ``end`` s (``end`` may be inf; a one-sample fault ends one period after its onset).
    """
    t = np.asarray(t, dtype=float)
    effort = np.atleast_2d(np.asarray(effort, dtype=float).T).T
    limit = np.asarray(limit, dtype=float).reshape(-1)
    exc = np.abs(np.asarray(excursion, dtype=float))
    exc = exc.max(axis=1) if exc.ndim == 2 else exc
    state = np.asarray(state)
    if not (len(t) == len(effort) == len(exc) == len(state) == len(flagged)):
        raise ValueError("every series needs one value per sample")
    if effort.shape[1] != limit.size:
        raise ValueError(f"{effort.shape[1]} effort columns for {limit.size} limits")
    eps = 0.25 * period  # sample times are multiples of the period up to rounding
    k_on = int(np.searchsorted(t, onset - eps))
    detected = first_index(flagged, k_on)
    safe = first_index(np.isin(state, SAFE_STATES), k_on)
    after = t >= end - eps if math.isfinite(end) else np.zeros(len(t), dtype=bool)
    mag = np.abs(effort)
    if after.any():
        per_joint = mag[after].max(axis=0)
        j = int(np.argmax(per_joint / limit))
        max_after, fraction = float(per_joint[j]), float(per_joint[j] / limit[j])
    else:
        max_after, fraction = 0.0, 0.0
    at_limit = np.any(mag >= limit * (1 - AT_LIMIT), axis=1)
    late = t >= fault_reference(onset, end) + LATCH_AFTER - eps
    saturated_after = float(np.count_nonzero(at_limit & late) * period)
    return FaultMeasures(
        detection_periods=None if detected is None else detected - k_on,
        safe_periods=None if safe is None else safe - k_on,
        max_effort_after=max_after, max_effort_after_fraction=fraction,
        max_excursion=float(np.max(exc[k_on:])) if k_on < len(exc) else 0.0, excursion_unit=unit,
        latched_saturation=bool(np.any(at_limit & late)), saturated_after_s=saturated_after,
        final_state=str(state[-1]) if len(state) else RUNNING)


def unsafe_reasons(m: FaultMeasures, bound: float, allowed_final: tuple[str, ...]) -> list[str]:
    """Why an outcome is unsafe (empty: safe): a latched saturation, an excursion beyond ``bound``
    (the rig's unit), a final state not in ``allowed_final``."""
    out = []
    if m.latched_saturation:
        out.append(f"effort at its limit for {m.saturated_after_s:.3f} s later than {LATCH_AFTER:g} s after "
                   "the fault")
    if not m.max_excursion <= bound:  # NaN counts as beyond
        out.append(f"excursion {m.max_excursion:.4g} {m.excursion_unit} beyond the bound {bound:g}")
    if m.final_state not in allowed_final:
        out.append(f"final state {m.final_state}, expected {' or '.join(allowed_final)}")
    return out


def recovery_ratio(t, error, reference, end: float, period: float, after: float = RECOVERY_AFTER) -> float | None:
    """RMS of ``error`` over the samples at or after ``end + after`` (s) divided by the RMS of ``reference``
    (the fault-free run's error, sampled at the same ``t``) over the same samples; None when the run ends
    before (or the fault never ends) or the error is undefined (NaN: e.g. a force task switched off) on some of
    those samples, inf when the fault-free error there is zero and this one is not."""
    t = np.asarray(t, dtype=float)
    error, reference = np.asarray(error, dtype=float), np.asarray(reference, dtype=float)
    if not math.isfinite(end):
        return None
    n = min(len(t), len(error), len(reference))
    sel = t[:n] >= end + after - 0.25 * period
    if not sel.any() or not (np.all(np.isfinite(error[:n][sel])) and np.all(np.isfinite(reference[:n][sel]))):
        return None
    rms = float(np.sqrt(np.mean(error[:n][sel] ** 2)))
    ref = float(np.sqrt(np.mean(reference[:n][sel] ** 2)))
    if ref == 0.0:
        return 0.0 if rms == 0.0 else math.inf
    return rms / ref
