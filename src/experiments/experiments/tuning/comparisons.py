"""The comparisons the tuning runs: each controller under test (:class:`Candidate`) and the test
motion, the simulator overrides and the durations of each thesis comparison (:data:`EXPERIMENTS`)."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from joint_controllers.trajectories import TrajectorySpec


@dataclass(frozen=True)
class Candidate:
    """One controller of a comparison: its law, outer loop and the integral gain to sweep (or None)."""

    law: str
    outer: str = "pd"
    gain: str | None = None  # "ki" or "k_int"
    label: str = ""  # its name in the comparison (default: the law)
    fixed: tuple[tuple[str, float], ...] = ()  # gains fixed for this candidate, e.g. (("k_int", 0.0),)

    @property
    def name(self) -> str:
        """The candidate's name in the comparison: ``label``, or the law."""
        return self.label or self.law


@dataclass(frozen=True)
class Experiment:
    """One tuning comparison: the robot, the joints under test, the test motion, the candidates, the trial and
    evaluation durations (s), the arm_sim overrides, the gains file stem and the basesense experiments that load
    it."""

    name: str
    robot: str
    joints: tuple[str, ...]  # joints under test (the motion's joints)
    motion: TrajectorySpec  # rad, rad/s (torque_triangle: N·m)
    candidates: tuple[Candidate, ...]
    test_duration: float  # s, one tuning trial
    eval_duration: float  # s, the comparison run
    description: str = ""
    sim_overrides: tuple[tuple[str, object], ...] = ()  # arm_sim parameters the experiment changes
    out_name: str = ""  # file stem in config/controllers (default <robot>_<name>)
    used_by: tuple[str, ...] = ()  # basesense experiments that load the file
    sim_file: str = ""  # arm_sim params file relative to the config root (default config/<robot>.yaml)

    @property
    def sim_params(self) -> str:
        """The arm_sim params file the comparison runs on, relative to the config root."""
        return self.sim_file or f"config/{self.robot}.yaml"

    @property
    def joint(self) -> str:
        """The first joint under test (its sweep gives the gain unit of the others)."""
        return self.joints[0]

    @property
    def measure(self) -> str:
        """The controlled output: "torque" for torque tracking, "position" otherwise."""
        return "torque" if self.motion.type == "torque_triangle" else "position"

    @property
    def stem(self) -> str:
        """File stem of the gains file in config/controllers: ``out_name`` or <robot>_<name>."""
        return self.out_name or f"{self.robot}_{self.name}"


DEG = math.pi / 180.0


PUMA_CIRCLE_START = (-3.1416, 0.0, 0.0, 0.0, 0.0)  # elbow at 90 deg, forearm hanging (see puma-circle)


TITAN_CIRCLE_START = (0.0, -0.3, 0.0, 0.0, 0.0, 0.0)  # elbow at 90 deg (see titan-circle)


# joint 1 at -4.0 rad: under the torque loop it drifts +4.6 rad in 8 s (the wave starts at 0 and rises,
# so the velocity never reverses) and must not reach its +1.571 rad end stop; joint 1's dynamics and
# base-sensor torque do not depend on its own angle
PUMA_TORQUE_START = (-4.0, 0.0, -1.5708, 0.0, 0.0)


# The Titan comparisons' third controller (not in the thesis): the same base-sensor torque loop with
# the shared PD outer loop instead of the thesis' P (eq 2.21) -- its K_int swept like every other gain
TORQUE_PD = Candidate("torque", "pd", gain="k_int", label="torque_pd")


EXPERIMENTS: dict[str, Experiment] = {e.name: e for e in [
    Experiment(
        "table2_1", "puma550", ("joint_1",),
        TrajectorySpec("triangle", ("joint_1",), amplitude=(0.10 * DEG,), speed=(0.08 * DEG,)),
        (Candidate("pd"), Candidate("pid", gain="ki"), Candidate("torque", "pd", gain="k_int")),
        test_duration=10.0, eval_duration=10.0,
        description="thesis Table 2.1: PUMA joint 1, 0.10 deg triangular wave at 0.08 deg/s; PD, PID, "
                    "PD + base-sensor torque loop",
        used_by=("puma-fine-triangle",)),
    Experiment(
        "table2_3", "titan2", ("joint_3",),
        TrajectorySpec("triangle", ("joint_3",), amplitude=(1.5 * DEG,), frequency=(0.1,)),
        (Candidate("pi", gain="ki"), Candidate("torque", "p", gain="k_int"), TORQUE_PD),
        test_duration=20.0, eval_duration=20.0,
        description="thesis Table 2.3: Titan II joint 3, 1.5 deg triangular wave at 0.1 Hz; PI, "
                    "P + base-sensor torque loop (and torque_pd: PD + base-sensor torque loop)",
        used_by=("titan-triangle-1.5", "titan-triangle-0.5", "titan-payload")),
    Experiment(
        "puma-circle", "puma550", ("joint_2", "joint_3"),
        TrajectorySpec("circle", ("joint_2", "joint_3"), circle_radius=0.002, circle_speed=0.001),
        (Candidate("pid", gain="ki"), Candidate("torque", "pd", gain="k_int")),
        test_duration=2 * 2 * math.pi * 0.002 / 0.001, eval_duration=12.6,
        description="thesis Fig 2.13: PUMA joints 2-3 draw a 2 mm radius circle at 1 mm/s with tool0 "
                    "(start on the circle, elbow at 90 deg); PID vs PD + base-sensor torque loop",
        # config/puma550.yaml starts with the arm stretched out (joint_3 = -90 deg: joints 2-3 singular
        # at the tool, a 2 mm circle then needs 11 deg of joint 3); bend the elbow to 90 deg
        sim_overrides=(("initial_positions", list(PUMA_CIRCLE_START)),),
        out_name="puma550_circle", used_by=("puma-circle",)),
    Experiment(
        "titan-circle", "titan2", ("joint_2", "joint_3"),
        TrajectorySpec("circle", ("joint_2", "joint_3"), circle_radius=0.015,
                       circle_speed=2 * math.pi * 0.015 * 0.166 / 60.0),
        (Candidate("pi", gain="ki"), Candidate("torque", "p", gain="k_int"), TORQUE_PD),
        test_duration=120.0, eval_duration=60.0 / 0.166,
        description="thesis Table 2.5: Titan II joints 2-3 draw a 15 mm radius circle at 0.166 rev/min "
                    "with tool0 (start on the circle, elbow at 90 deg); PI vs P + base-sensor torque loop (and "
                    "torque_pd: PD + base-sensor torque loop)",
        # config/titan2.yaml's start (joint_3 = -1.2 rad, elbow bent 21 deg) puts the circle, centred
        # 15 mm further out, beyond the 1.90 m reach (inverse kinematics fails after 140 s); bend the
        # elbow to 90 deg as for the PUMA circle
        sim_overrides=(("initial_positions", list(TITAN_CIRCLE_START)),),
        out_name="titan2_circle", used_by=("titan-circle",)),
    Experiment(
        "puma-torque-tracking", "puma550", ("joint_1",),
        TrajectorySpec("torque_triangle", ("joint_1",), amplitude=(5.0,), frequency=(0.25,)),
        (Candidate("torque_tracking", label="feedforward", fixed=(("k_int", 0.0),)),
         Candidate("torque_tracking", gain="k_int", label="torque")),
        test_duration=8.0, eval_duration=8.0, sim_overrides=(("initial_positions", list(PUMA_TORQUE_START)),),
        description="thesis Fig 2.8: PUMA joint 1 tracks a 5 N·m triangular torque wave at 0.25 Hz (below "
                    "the 6.8 N·m static friction), the arm otherwise free; feed-forward alone vs the "
                    "base-sensor torque loop",
        out_name="puma550_torque_tracking", used_by=("puma-torque-tracking",)),
]}


# The calibrated Titan stand-in (config/titan2_calibrated.yaml, experiments.titan_calibration): the same
# comparison on it, its gains in their own file
CALIBRATED_SIM = "config/titan2_calibrated.yaml"
EXPERIMENTS["table2_3_calibrated"] = replace(
    EXPERIMENTS["table2_3"], name="table2_3_calibrated", sim_file=CALIBRATED_SIM,
    description=EXPERIMENTS["table2_3"].description + " -- on the calibrated stand-in (" + CALIBRATED_SIM + ")",
    out_name="titan2_calibrated_table2_3", used_by=())  # the first fit, kept with its gains file (no experiment
# runs it since the valve fit)
# The valve-calibrated stand-in (config/titan2_calibrated_valve.yaml, titan_calibration --valve: the first fit's
# parameters plus the servovalve's pressure-flow damping), the one the titan-calibrated-* experiments run on
VALVE_CALIBRATED_SIM = "config/titan2_calibrated_valve.yaml"
EXPERIMENTS["table2_3_calibrated_valve"] = replace(
    EXPERIMENTS["table2_3"], name="table2_3_calibrated_valve", sim_file=VALVE_CALIBRATED_SIM,
    description=EXPERIMENTS["table2_3"].description + " -- on the valve-calibrated stand-in (" +
    VALVE_CALIBRATED_SIM + ")",
    out_name="titan2_calibrated_valve_table2_3",
    used_by=("titan-calibrated-triangle-1.5", "titan-calibrated-triangle-0.5"))


DEFAULT_EXPERIMENT = {"puma550": "table2_1", "titan2": "table2_3"}


def motion_frequency(spec: TrajectorySpec) -> float:
    """Fundamental frequency of a periodic motion (Hz): triangle speed/(4A) or its frequency, sine
    frequency, circle speed/(2πr); 0 for a motion that does not repeat."""
    if spec.type in ("triangle", "torque_triangle"):
        if any(v != 0.0 for v in spec.speed):
            amp, speed = np.broadcast_arrays(np.abs(spec.amplitude), np.abs(spec.speed))
            return float(np.max(speed / (4.0 * amp)))
        return float(max(spec.frequency))
    if spec.type == "sine":
        return float(max(spec.frequency))
    if spec.type == "circle":
        return abs(spec.circle_speed) / (2.0 * math.pi * spec.circle_radius)
    return 0.0
