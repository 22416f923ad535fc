"""Safe contact for force control: torque and force limits and a latched stop, no ROS.

Every cycle the supervisor sees the measured contact force (N, along the task normal, e.g.
``ContactEstimate.normal_force``) and the force law's command (N·m, task joints) and returns the
command to send:

- torque limit: each command is clipped at ±torque_limit (N·m); ``limited`` flags it (no stop);
- force limit: a force above ``force_limit`` for at least ``over_time`` s stops the task
  (reason ``"force_limit"``);
- contact loss: once contact has been established (force >= ``contact_threshold`` at least once;
  or from the start with ``in_contact_at_start``), a force below the threshold for longer than
  ``loss_time`` s stops it (reason ``"contact_lost"``);
- no contact: if contact is not established within ``acquire_time`` s of the first update
  (default never), it stops (reason ``"no_contact"``).

The stop is latched until :meth:`reset`. While stopped the command is ``stop_action``:
``"zero"`` sends the feed-forward alone (``tau_ff``, e.g. gravity; zero if not given), so the force
law no longer pushes and friction brings the joint to rest; ``"hold"`` repeats the last command sent
before the stop (for a task whose contact must not be released; it keeps pushing into free space
if contact was lost, so ``zero`` is the default).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

STOP_ACTIONS = ("zero", "hold")


@dataclass(frozen=True)
class SafetyLimits:
    """The supervisor's limits (module docstring): force limit (N), torque limit per task joint (N·m), contact
    threshold (N), contact-loss, over-force and acquisition times (s), whether contact counts as established from
    the start, and the stop action (STOP_ACTIONS)."""

    force_limit: float = 50.0  # N
    torque_limit: float | tuple[float, ...] = math.inf  # N·m per task joint
    contact_threshold: float = 0.5  # N
    loss_time: float = 0.2  # s
    over_time: float = 0.0  # s
    acquire_time: float = math.inf  # s
    in_contact_at_start: bool = False
    stop_action: str = "zero"

    def __post_init__(self):
        if self.stop_action not in STOP_ACTIONS:
            raise ValueError(f"stop_action = '{self.stop_action}' is not one of {list(STOP_ACTIONS)}")
        if not self.force_limit > 0:
            raise ValueError(f"force_limit must be > 0 N, got {self.force_limit}")
        if self.contact_threshold < 0 or self.loss_time < 0 or self.over_time < 0:
            raise ValueError("contact_threshold, loss_time and over_time must be >= 0")
        if np.any(np.asarray(self.torque_limit, dtype=float) <= 0):
            raise ValueError(f"torque_limit must be > 0 N·m, got {self.torque_limit}")


@dataclass(frozen=True)
class SafetyOutput:
    """One supervisor step: the command to send (N·m, task joints), whether the task is stopped and why, which joints
    were clipped at the torque limit, and whether the force counts as contact."""

    command: np.ndarray  # N·m, what to send
    stopped: bool
    reason: str  # "" while running
    limited: np.ndarray  # bool per joint: clipped at the torque limit
    in_contact: bool


class ContactSupervisor:
    """Torque and force limits, contact loss and no-contact checks with a latched stop (module docstring);
    :meth:`update` once per control period."""

    def __init__(self, limits: SafetyLimits = SafetyLimits()):
        self.limits = limits
        self.reset()

    def reset(self) -> None:
        """Clear the stop and the timers: contact counts as not yet established (unless ``in_contact_at_start``), the
        first update starts the clock."""
        self.stopped = False
        self.reason = ""
        self.established = self.limits.in_contact_at_start
        self._t0: float | None = None
        self._below_since: float | None = None
        self._over_since: float | None = None
        self._last_sent: np.ndarray | None = None

    def _stop(self, reason: str) -> None:
        self.stopped, self.reason = True, reason

    def update(self, t: float, force: float, command, tau_ff=None) -> SafetyOutput:
        """One period at time ``t`` (s): the measured contact force (N, along the task normal), the force law's
        ``command`` (N·m, task joints) and the feed-forward ``tau_ff`` (N·m) sent while stopped with ``zero``;
        returns the SafetyOutput."""
        lim = self.limits
        command = np.asarray(command, dtype=float)
        if self._t0 is None:
            self._t0 = t
        in_contact = bool(force >= lim.contact_threshold)
        if not self.stopped:
            if in_contact:
                self.established = True
                self._below_since = None
            elif self.established:
                self._below_since = t if self._below_since is None else self._below_since
                if t - self._below_since > lim.loss_time:
                    self._stop("contact_lost")
            if not self.established and t - self._t0 > lim.acquire_time:
                self._stop("no_contact")
            if abs(force) > lim.force_limit or not math.isfinite(force):
                self._over_since = t if self._over_since is None else self._over_since
                if t - self._over_since >= lim.over_time:
                    self._stop("force_limit")
            else:
                self._over_since = None
        if self.stopped:
            if lim.stop_action == "hold" and self._last_sent is not None:
                out = self._last_sent.copy()
            else:
                out = np.zeros_like(command) if tau_ff is None else np.asarray(tau_ff, dtype=float).copy()
        else:
            out = command
        tl = np.broadcast_to(np.asarray(lim.torque_limit, dtype=float), out.shape)
        clipped = np.clip(out, -tl, tl)
        limited = clipped != out
        if not self.stopped:
            self._last_sent = clipped.copy()
        return SafetyOutput(clipped, self.stopped, self.reason, limited, in_contact)
