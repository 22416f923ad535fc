"""What the identification node keeps of a run: the samples of its tagged segments (the stops'
averaging windows, the static pass, the excitation) and the checks on each finished segment (did the
arm reach its setpoint, was it at rest while a stop was averaged, did a held joint move), pure Python.
The stops become the averaged rows of thesis 4.2.2 (:func:`stops_from_windows`).
"""
from __future__ import annotations

import math

import numpy as np

from identification.motion import NS, Sample, Segment

DEG = math.pi / 180.0


class RunRecord:
    """The windows of one run and the checks of its finished segments. ``values`` are the node's
    parameters (a live mapping: the tolerances may change during the run), ``moving`` the indices of
    the joints the experiment moves, ``start`` where the arm was when the run began."""

    def __init__(self, joint_names, moving, values: dict, start: np.ndarray):
        self.names = list(joint_names)
        self.moving = list(moving)
        self.values = values
        self.start = np.asarray(start, float).copy()
        self.windows: dict[str, list] = {"stop": [], "static": [], "motion": []}
        self.first_move_checked = False

    @property
    def stops_done(self) -> int:
        """Stops (and static-pass stops) averaged so far."""
        return len(self.windows["stop"]) + len(self.windows["static"])

    def finish(self, seg: Segment, samples: list[Sample]) -> tuple[list[tuple[str, str]], str | None]:
        """Keep a finished segment's samples if it is tagged, check it: (log lines as (level, text)
        with level 'info' or 'warn', the reason the run must fail or None)."""
        if not seg.tag or not samples:
            return [], None
        kind = seg.tag[0]
        where = seg.label.split(":")[0]
        p, names = self.values, self.names
        log: list[tuple[str, str]] = []
        if kind == "settle":
            if seg.timed_out:
                log.append(("warn", f"{where}: the moving joints were not still (below {p['rest_speed']:g} rad/s "
                                    f"for {p['rest_time']:g} s) {p['settle_time'] + p['settle_timeout']:g} s after the "
                                    "move; using the stop anyway (settle_timeout, rest_speed)"))
            err = np.abs(samples[-1].position - seg.q0)
            j = int(np.argmax(err))
            if not self.first_move_checked:
                self.first_move_checked = True
                commanded = np.abs(seg.q0 - self.start)
                if commanded.max() > 2 * p["reach_tolerance"] and err[j] > 0.5 * commanded.max():
                    return log, (f"the arm did not follow joint_setpoint: {names[j]} is still {err[j]:.4g} rad from "
                                 f"its setpoint after the first move of {commanded.max():.4g} rad (is "
                                 "joint_controller running with trajectory.type:=setpoint?)")
            if err[j] > p["reach_tolerance"]:
                log.append(("warn", f"{where}: {names[j]} ended {err[j]:.4g} rad from its setpoint (reach_tolerance "
                                    f"{p['reach_tolerance']:g} rad)"))
            return log, None
        Q = np.array([s.position for s in samples])
        span = Q.max(axis=0) - Q.min(axis=0)
        if kind in ("stop", "static"):
            if span.max() > p["mass.stop_tolerance"]:
                j = int(np.argmax(span))
                log.append(("warn", f"{where}: {names[j]} moved {span[j]:.3g} rad while the stop was averaged: not "
                                    "at rest (increase settle_time?)"))
            self.windows[kind].append(samples)
            W = np.array([s.wrench for s in samples])
            log.append(("info", f"{where} at {np.round(Q.mean(axis=0) / DEG, 3).tolist()} deg: {len(samples)} "
                                f"samples, Mx {W[:, 3].mean():.4f} My {W[:, 4].mean():.4f} N·m (scatter "
                                f"{W[:, 3:5].std(axis=0).max():.2g})"))
        elif kind == "motion":
            self.windows["motion"] = samples
            stamps = np.array([s.stamp for s in samples])
            period = float(np.median(np.diff(stamps))) / NS if len(samples) > 1 else 0.0
            log.append(("info", f"excitation done: {len(samples)} samples over {len(samples) * period:.1f} s"))
            tol = p["inertial.fixed_tolerance"]
            for j in sorted(set(range(len(names))) - set(self.moving)):
                if span[j] > tol:
                    log.append(("warn", f"held joint {names[j]} moved {span[j]:.3g} rad during the excitation (more "
                                        f"than inertial.fixed_tolerance {tol:g} rad): the identification treats it "
                                        "as moving, with more base parameters and a worse condition number; hold it "
                                        "stiffer (its gains), excite more gently (excitation.velocity_margin) or "
                                        "raise inertial.fixed_tolerance"))
        return log, None


    def stops(self, source: str):
        """The averaged stops of the run (:func:`stops_from_windows`)."""
        return stops_from_windows(self.windows["stop"], self.names, source)

    def labelled(self, ds):
        """``ds`` (every sample of the run) with its ``stop`` column: the stop each sample was averaged
        in, -1 elsewhere, so that ``basesense identify mass`` on the CSV finds exactly these stops."""
        from identification.pipeline import STOP_COLUMN

        stamps = np.round(ds.time * NS).astype(np.int64)
        label = np.full(len(ds), -1.0)
        for k, window in enumerate(self.windows["stop"]):
            label[np.isin(stamps, [s.stamp for s in window])] = k
        ds.extra[STOP_COLUMN] = label
        return ds

    def motion(self, source: str):
        """The excitation's samples as a :class:`identification.data.Dataset`."""
        from identification.data import Dataset

        motion = self.windows["motion"]
        vel = np.array([s.velocity for s in motion]) if all(s.velocity is not None for s in motion) else None
        return Dataset(np.array([s.stamp for s in motion]) / NS, list(self.names),
                       np.array([s.position for s in motion]), np.array([s.wrench for s in motion]), vel,
                       source=source)

    def static_pass(self, model, ds, fixed_tolerance: float, source: str):
        """(the static wrench w_g + w_o at every motion sample, predicted from the mass parameters of
        the static pass's stops (eqs 4.29-4.30), a note for the file's data block)."""
        from identification.mass import identify_mass, predict_static

        stops = stops_from_windows(self.windows["static"], self.names, source + " (static pass)")
        result = identify_mass(model, stops, offsets=True, fixed_tolerance=fixed_tolerance, realise_links=False)
        return predict_static(result, ds.position), {
            "static_pass": f"{len(stops)} stops along the path; their mass parameters predict w_g + w_o at every "
                           "motion sample (eqs 4.29-4.30)"}

def stops_from_windows(windows: list[list[Sample]], joint_names, source: str):
    """:class:`identification.mass.Stops` from the samples of each stop (mean, count, scatter): the
    oversampled, averaged static wrench of thesis 4.2.2."""
    from identification.mass import Stops

    pos, wr, cnt, sc, tm = [], [], [], [], []
    for w in windows:
        Q = np.array([s.position for s in w])
        W = np.array([s.wrench for s in w])
        pos.append(Q.mean(axis=0))
        wr.append(W.mean(axis=0))
        cnt.append(len(w))
        sc.append(W.std(axis=0, ddof=1) if len(w) > 1 else np.zeros(6))
        tm.append((w[0].stamp / NS, w[-1].stamp / NS))
    return Stops(np.array(pos), np.array(wr), np.array(cnt), np.array(sc), np.array(tm), list(joint_names), source)


def rest_report(windows: list[list[Sample]], joint_names) -> dict:
    """How still the arm was while each stop was averaged: per stop and joint, the largest
    |velocity| (rad/s, from joint_states) and the position span (rad)."""
    n = len(joint_names)
    speed, span = [], []
    for w in windows:
        Q = np.array([s.position for s in w])
        span.append(Q.max(axis=0) - Q.min(axis=0))
        V = [s.velocity for s in w if s.velocity is not None]
        speed.append(np.abs(np.array(V)).max(axis=0) if V else np.full(n, np.nan))
    speed, span = np.array(speed), np.array(span)
    return {"joints": list(joint_names),
            "max_speed": {j: float(x) for j, x in zip(joint_names, speed.max(axis=0))},
            "max_span": {j: float(x) for j, x in zip(joint_names, span.max(axis=0))},
            "per_stop_max_speed": speed.max(axis=1)}
