"""What reaches the actuators: the latest valid command, or the safe effort (no ROS here).

The actuator side of the safety contract, the same for arm_sim and for a hardware bridge (README,
"Actuator safety"). A :class:`CommandGate` decides, per control period, whether the held command
is applied or the safe effort, from four inputs:

* valid commands (:meth:`CommandGate.command`; a malformed one never gets here);
* the command watchdog (:meth:`CommandGate.tick`): in ``free`` and ``realtime`` modes, no valid
  command for longer than ``command_timeout`` s of the arm's clock after the first one stops the
  arm. Lockstep has no watchdog: the simulation waits for each command, the arm cannot move
  uncommanded;
* the number of publishers on ``effort_command`` (:meth:`CommandGate.publishers`): more than one is
  an ERROR (two programs commanding one arm); with ``refuse_multiple`` every command is refused until
  one publisher is left;
* the emergency stop (:meth:`CommandGate.emergency_stop`) and its re-arm (:meth:`CommandGate.rearm`).

States (:class:`SafetyStatus`; the level is diagnostic_msgs/DiagnosticStatus')::

    waiting  --valid command-->  running  --watchdog / emergency stop-->  stopped (latched)
       ^                           |                                         |
       |  <-- one publisher left -- refusing <-- a second publisher --        |
       +------------------------------ ~/rearm ------------------------------+

``waiting`` (OK): no valid command yet (at start, after a re-arm, after a refusal); the safe effort
is applied. ``running`` (OK; ERROR while several publishers are tolerated): the held command is
applied. ``refusing`` (ERROR): several publishers, commands refused, safe effort. ``stopped``
(ERROR): latched by the watchdog or the emergency stop until :meth:`CommandGate.rearm`; a fault
never clears by itself. Every state but ``running`` applies the safe effort.

The safe effort itself (IEC 60204-1 stop category 0: power off the actuators, the holding brakes
on) is modelled by :class:`Braked`: a joint brake is a friction element in the joint that holds up
to its rated torque and slows a moving joint with it.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

RUNNING, WAITING, REFUSING, STOPPED = "running", "waiting", "refusing", "stopped"
OK, WARN, ERROR = 0, 1, 2  # diagnostic_msgs/DiagnosticStatus levels
SAFE_EFFORTS = ("brake", "zero")


@dataclass(frozen=True)
class SafetyStatus:
    """The gate's state, its diagnostic ``level`` (0 OK, 1 WARN, 2 ERROR), the ``reason`` in words and
    ``since`` (s on the arm's clock) when the state or reason last changed (not a publisher's name
    told late)."""

    state: str
    level: int
    reason: str
    since: float


@dataclass(frozen=True)
class Braked:
    """A joint with its holding brake engaged: the brake adds ``torque`` (N·m, static and sliding alike)
    to the joint's own friction ``friction`` (any :mod:`arm_sim.friction` model). The simulator applies
    friction magnitudes with true stiction, so a braked joint stays at rest while the torque needed to
    hold it is below friction + brake, and a moving one is slowed by both."""

    friction: object
    torque: float

    def magnitude(self, speed: float) -> float:
        return self.friction.magnitude(speed) + self.torque


#: PyBullet solver iterations while the brakes are on. Its default 50 lets a braked Titan II creep by
#: 7 mrad in 1.75 s (a brake's large torque bound converges slowly in the sequential-impulse solver) and
#: a braked PUMA by 0.4 mrad/s once a payload is attached; 500 hold both to 1e-8 rad, at twice the
#: cost of a period (Titan 2.6 -> 5.2 ms), paid only while the arm is stopped.
BRAKE_SOLVER_ITERATIONS = 500


def braked(friction: list, torques) -> list:
    """Each joint's friction model with its brake of holding torque ``torques[i]`` engaged."""
    return [Braked(model, float(t)) for model, t in zip(friction, torques)]


class CommandGate:
    """The command gate of one arm (see the module docstring).

    Args:
        command_timeout: s without a valid command after which the arm stops (None or 0: no watchdog,
            as in lockstep).
        refuse_multiple: refuse every command while more than one publisher is on the command topic.
        now: the arm's clock at start (s).
    """

    def __init__(self, command_timeout: float | None, refuse_multiple: bool = True, now: float = 0.0):
        self.timeout = command_timeout if command_timeout and command_timeout > 0 else None
        self.refuse_multiple = refuse_multiple
        self.count = 0
        self.names: list[str] = []
        self._state = WAITING
        self._stop_reason = ""
        self._last_valid: float | None = None
        self._since = now
        self._status = self._make_status(now)

    # ------------------------------------------------------------ queries
    @property
    def status(self) -> SafetyStatus:
        return self._status

    @property
    def state(self) -> str:
        return self._state

    @property
    def safe(self) -> bool:
        """True when the safe effort is to be applied instead of the held command."""
        return self._state != RUNNING

    # ------------------------------------------------------------ inputs
    def command(self, now: float) -> bool:
        """A valid command arrived at ``now``: True if it is to be applied, False if refused
        (stopped or refusing)."""
        if self._state in (STOPPED, REFUSING):
            return False
        self._last_valid = now
        if self._state == WAITING:
            self._enter(RUNNING, now)
        return True

    def tick(self, now: float) -> bool:
        """The watchdog, before each control period; True if the status changed."""
        if self.timeout is None or self._state != RUNNING or self._last_valid is None:
            return False
        silent = now - self._last_valid
        if silent <= self.timeout:
            return False
        self._stop(f"watchdog: no valid effort_command for {silent:.3f} s (command_timeout "
                   f"{self.timeout:g} s, last at t = {self._last_valid:.3f} s)", now)
        return True

    def publishers(self, count: int, names: list[str], now: float) -> bool:
        """``count`` publishers (named ``names`` where known) on the command topic; True if the status
        changed."""
        if count == self.count:  # names only (DDS tells a node's name after its match at times): the
            self.names = list(names)  # status' words change, not when it began
            since, changed = self._status.since, self._update(now)
            self._since, self._status = since, replace(self._status, since=since)
            return changed
        self.count, self.names = count, list(names)
        if count > 1 and self.refuse_multiple and self._state in (RUNNING, WAITING):
            self._state = REFUSING
        elif count <= 1 and self._state == REFUSING:
            self._state = WAITING
        return self._update(now)

    def emergency_stop(self, now: float, reason: str = "emergency stop") -> str:
        """Stop and latch; what happened, in words."""
        if self._state == STOPPED:
            return f"already stopped: {self._stop_reason}"
        self._stop(f"{reason}; latched until ~/rearm", now)
        return f"stopped at t = {now:.3f} s: safe effort on"

    def rearm(self, now: float) -> tuple[bool, str]:
        """Clear a latched stop; the arm then waits for a fresh valid command (or refuses while several
        publishers are on the topic). (success, what happened)."""
        if self._state != STOPPED:
            return False, f"nothing to re-arm: state {self._state}"
        cleared = self._stop_reason
        self._stop_reason = ""
        self._last_valid = None
        self._state = REFUSING if self.count > 1 and self.refuse_multiple else WAITING
        self._update(now)
        return True, f"re-armed ({cleared} cleared); {self._status.reason}"

    def clock_restarted(self, now: float) -> None:
        """The arm's clock jumped to ``now`` (a simulator reset): the watchdog's window restarts there."""
        if self._last_valid is not None:
            self._last_valid = now

    # ------------------------------------------------------------ internals
    def _stop(self, reason: str, now: float) -> None:
        self._stop_reason = reason
        self._state = STOPPED
        self._update(now)

    def _enter(self, state: str, now: float) -> None:
        self._state = state
        self._update(now)

    def _update(self, now: float) -> bool:
        new = self._make_status(now)
        if (new.state, new.level, new.reason) == (self._status.state, self._status.level, self._status.reason):
            return False
        self._since = now
        self._status = SafetyStatus(new.state, new.level, new.reason, now)
        return True

    def _publishers_text(self) -> str:
        names = f" ({', '.join(self.names)})" if self.names else ""
        return f"{self.count} publishers on effort_command{names}"

    def _make_status(self, now: float) -> SafetyStatus:
        state = self._state
        if state == STOPPED:
            return SafetyStatus(state, ERROR, self._stop_reason, self._since)
        if state == REFUSING:
            return SafetyStatus(state, ERROR, f"{self._publishers_text()}: every command refused until one "
                                "is left; safe effort on", self._since)
        if self.count > 1:  # tolerated (refuse_multiple off): still an error
            return SafetyStatus(state, ERROR, f"{self._publishers_text()}: commands of several programs "
                                "reach the arm (refuse_multiple_publishers is off)", self._since)
        if state == WAITING:
            return SafetyStatus(state, OK, "waiting for a valid effort_command; safe effort on", self._since)
        return SafetyStatus(state, OK, "commands applied", self._since)
