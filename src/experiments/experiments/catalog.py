"""The named experiments of ``basesense experiment``: set-ups of thesis chapter 2, their analysis, and
the thesis' own numbers to compare with.

A tracking experiment runs the same trajectory under several controllers, each from the tuned gains
in ``config/controllers/`` (one automated procedure for all, see experiments.tuning), with the
shared outer loop, in lockstep over DDS. The tracking error is desired minus TRUE joint position
(sim/joint_states) at each control period: the thesis' simulated error (Table 2.1's 0.0013 deg RMS
is below the 0.0058 deg encoder resolution, so it cannot be an encoder reading); the error the
controller saw through the encoder is reported beside it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from experiments.tuning import EXPERIMENTS as TUNING
from experiments.tuning.comparisons import VALVE_CALIBRATED_SIM as CALIBRATED_SIM

from . import metrics, plots
from .force_catalog import FORCE_EXPERIMENTS
from .payload_estimation import EXPERIMENT as PAYLOAD_ESTIMATION
from .plan import RunPlan, load_params, merge
from .series import read

RECORDED = ["/clock", "joint_states", "base_wrench", "estimated_joint_torque", "effort_command",
            "controller_state", "sim/joint_states", "sim/base_wrench", "sim/contact_force"]
FIELDS = ("desired", "actual", "error", "command", "tau_des", "tau_est")


def in_duration(stamps: np.ndarray, duration: float) -> np.ndarray:
    """The samples of a run of ``duration`` s: the first round(duration / T) control periods,
    t = 0, T, ..., as the offline twin (:mod:`experiments.twin`) runs them (T from the stamps)."""
    if stamps.size < 2:
        return np.ones(stamps.shape, dtype=bool)
    period = float(np.median(np.diff(stamps)))
    return stamps - stamps[0] < (round(duration / period) - 0.5) * period


def controller_state(series, joint_order: list[str], joint: str, field_name: str) -> tuple[np.ndarray, np.ndarray]:
    """(stamps, values) of one field of one joint from controller_state (layout: joint_controllers.node)."""
    data = series["data"]
    col = 1 + len(FIELDS) * joint_order.index(joint) + FIELDS.index(field_name)
    return data[:, 0], data[:, col]


@dataclass
class TrackingExperiment:
    """One position experiment of ``basesense experiment`` (thesis ch. 2, module docstring): the controllers
    compared, their gains file and per-controller overrides, the trajectory, the sim time (s), the joints
    measured, the arm_sim and ft_estimator settings, the thesis' numbers and the comparisons to report."""

    name: str
    description: str
    robot: str
    controllers: list[str]
    gains_file: str  # relative to the checkout
    # controller -> joint_controller parameter overrides ("arm_sim": {...} for the sim; "gains_section":
    # the node section of the gains file to start from, default joint_controller: see
    # experiments.tuning.sections)
    laws: dict[str, dict]
    trajectory: dict  # joint_controller parameter overrides (dotted names)
    duration: float  # s of sim time
    joints: list[str]  # joints whose tracking is measured
    sim: dict = field(default_factory=dict)  # arm_sim overrides
    estimator: dict = field(default_factory=lambda: {"mode": "tare", "remove_gravity": True})
    thesis: dict = field(default_factory=dict)  # {"source":..., "controllers": {ctrl: {metric: value}}}
    comparisons: list[tuple[str, str, str, str]] = field(default_factory=list)  # (name, kind, a, b)
    cartesian: dict | None = None  # {"frame": "tool0", "radius": m} for circle experiments
    topics: list[str] = field(default_factory=lambda: list(RECORDED))
    measure_from: float = 0.0  # s of sim time: the tracking measures count from here (a settling hold before)
    sim_file: str = ""  # arm_sim params file relative to the checkout (default config/<robot>.yaml)

    def skip(self, t: np.ndarray) -> int:
        """Samples of ``t`` (s from the first sample) before ``measure_from``: left out of the measures."""
        return int(np.searchsorted(np.asarray(t), self.measure_from - 1e-9))

    def plan(self, controller: str, robot: str, seed: int, root: Path) -> RunPlan:
        """The RunPlan of ``controller``: arm_sim (lockstep, ``seed``, the experiment's and the controller's
        overrides), ft_estimator and joint_controller (the gains file section plus the trajectory and the
        controller's overrides), all read from the checkout at ``root``."""
        variant = dict(self.laws[controller])
        sim_file = self.sim_file if self.sim_file and robot == self.robot else f"config/{robot}.yaml"
        sim = merge(load_params(root / sim_file, "arm_sim"),
                    {"mode": "lockstep", "autostart": False, "seed": seed, **self.sim, **variant.pop("arm_sim", {})})
        accepted = accepted_payload(root / variant.pop("payload_file")) if "payload_file" in variant else {}
        est = merge({"robot": robot}, {**self.estimator, **accepted})
        variant.update(accepted)
        section = variant.pop("gains_section", "joint_controller")
        ctrl = merge(load_params(root / self.gains_file, section), {**self.trajectory, **variant})
        return RunPlan(controller, self.duration, {"arm_sim": sim, "ft_estimator": est, "joint_controller": ctrl})

    def _series(self, run_dir: Path, run: dict) -> dict:
        data = read(run_dir / run["bag"], ["controller_state", "sim/joint_states", "joint_states"])
        state, truth = data["controller_state"], data["sim/joint_states"]
        order = truth.names
        # The loop runs on while the graph is stopped: keep the samples of the experiment's duration,
        # t = 0, T, ... (round(duration / T) samples, as offline), that every recorded series holds.
        stamps = state["data"][:, 0]
        known = set(np.round(truth.time * 1e9).astype(np.int64))
        keep = np.array([int(round(t * 1e9)) in known for t in stamps]) & in_duration(stamps, self.duration)
        stamps = stamps[keep]
        out = {"order": order}
        for joint in self.joints:
            desired = controller_state(state, order, joint, "desired")[1][keep]
            measured = controller_state(state, order, joint, "actual")[1][keep]
            true = truth.at(stamps, "position")[:, order.index(joint)]
            out[joint] = {"t": stamps - stamps[0], "desired": desired, "actual": true, "measured": measured}
        out["q_true"] = truth.at(stamps, "position")
        out["samples"] = int(keep.sum())
        return out

    def analyse(self, run_dir: Path, runs: dict) -> dict:
        """results.json's experiment part from the recorded runs: per controller the tracking error desired − true
        position (deg, and through the encoder), the radial and path errors (mm) for circles, the plots and the
        comparisons. ``runs``: controller -> {"bag": rosbag2 folder, "params_files": [...]}, both relative to
        ``run_dir``."""
        series = {ctrl: self._series(run_dir, run) for ctrl, run in runs.items()}
        controllers, plot_files = {}, []
        for ctrl, s in series.items():
            m = {}
            for joint in self.joints:
                j = s[joint]
                suffix = "" if len(self.joints) == 1 else f"_{joint}"
                skip = self.skip(j["t"])
                for key, value in metrics.tracking(j["desired"], j["actual"], skip).items():
                    m[key + suffix] = value
                for key, value in metrics.tracking(j["desired"], j["measured"], skip).items():
                    m[key + "_encoder" + suffix] = value
            if self.cartesian:
                m.update(self._cartesian(s))
            controllers[ctrl] = {"metrics": m, "samples": int(s["samples"]), "bag": runs[ctrl]["bag"],
                                 "params_files": runs[ctrl]["params_files"]}
        for joint in self.joints:
            plot_files.append(plots.tracking(run_dir / f"tracking_{joint}.png",
                                             f"{self.name}: {joint} ({self.robot})",
                                             {c: s[joint] for c, s in series.items()}))
        if self.cartesian:
            plot_files.append(self._path_plot(run_dir, series))
        comparisons = {}
        for name, kind, a, b in self.comparisons:
            metric = "radial_rms_error" if self.cartesian else "rms_error"
            if a in controllers and b in controllers:
                ma, mb = controllers[a]["metrics"][metric], controllers[b]["metrics"][metric]
                comparisons[name] = metrics.ratio(ma, mb) if kind == "ratio" else metrics.improvement(ma, mb)
        return {"controllers": controllers, "thesis": self.thesis, "comparisons": comparisons,
                "plots": plot_files,
                "parameters": {"duration_s": self.duration, "measured_from_s": self.measure_from,
                               "joints": self.joints, "trajectory": self.trajectory,
                               "laws": self.laws, "gains_file": self.gains_file,
                               "sim_file": self.sim_file or f"config/{self.robot}.yaml", "sim_overrides": self.sim,
                               "estimator": self.estimator}}

    # ---------------------------------------------------------------- cartesian
    def _points(self, q: np.ndarray) -> np.ndarray:
        from arm_description import urdf_path
        from arm_description.model import ArmModel

        model = ArmModel.from_urdf(urdf_path(self.robot))
        frame = self.cartesian["frame"]
        return np.array([model.frame_placement(row, frame).translation for row in q])

    def _desired_q(self, s: dict) -> np.ndarray:
        q = s["q_true"].copy()
        for joint in self.joints:
            q[:, s["order"].index(joint)] = s[joint]["desired"]
        return q

    def _cartesian(self, s: dict) -> dict:
        desired = self._points(self._desired_q(s))
        actual = self._points(s["q_true"])
        centre, normal, basis = metrics.circle_fit(desired)
        skip = self.skip(s[self.joints[0]]["t"])
        out = metrics.radial(actual, centre, self.cartesian["radius"], normal, skip)
        out.update(metrics.path_error(desired, actual, skip))
        s["points"] = (desired, actual, centre, basis)
        return out

    def _path_plot(self, run_dir: Path, series: dict) -> str:
        first = next(iter(series.values()))
        desired, _, centre, basis = first["points"]
        to2d = lambda pts: (pts - centre) @ basis.T  # noqa: E731
        return plots.path_xy(run_dir / "path.png", f"{self.name}: end-effector path (plane of the circle)",
                             to2d(desired), {c: to2d(s["points"][1]) for c, s in series.items()})


class TorqueExperiment(TrackingExperiment):
    """Torque tracking (thesis Fig 2.8): the desired torque against the torque the joint really
    transmitted (sim/joint_states effort), the base-sensor estimate and the command sent."""

    def _series(self, run_dir: Path, run: dict) -> dict:
        data = read(run_dir / run["bag"], ["controller_state", "sim/joint_states"])
        state, truth = data["controller_state"], data["sim/joint_states"]
        order = truth.names
        stamps = state["data"][:, 0]
        known = set(np.round(truth.time * 1e9).astype(np.int64))
        keep = np.array([int(round(t * 1e9)) in known for t in stamps]) & in_duration(stamps, self.duration)
        out = {"order": order, "samples": int(keep.sum())}
        for joint in self.joints:
            get = lambda name: controller_state(state, order, joint, name)[1][keep]  # noqa: E731
            out[joint] = {"t": stamps[keep] - stamps[keep][0], "desired": get("tau_des"),
                          "actual": truth.at(stamps[keep], "effort")[:, order.index(joint)],
                          "estimate": get("tau_est"), "command": get("command")}
        return out

    def analyse(self, run_dir: Path, runs: dict) -> dict:
        """results.json's experiment part from the recorded runs: per controller the torque tracking error desired −
        transmitted (N·m), a torque plot and the comparisons. ``runs``: controller -> {"bag": rosbag2 folder,
        "params_files": [...]}, both relative to ``run_dir``."""
        series = {ctrl: self._series(run_dir, run) for ctrl, run in runs.items()}
        controllers, plot_files = {}, []
        for ctrl, s in series.items():
            j = s[self.joints[0]]
            controllers[ctrl] = {"metrics": metrics.torque_tracking(j["desired"], j["actual"]),
                                 "samples": s["samples"], "bag": runs[ctrl]["bag"],
                                 "params_files": runs[ctrl]["params_files"]}
            curves = {"desired": j["desired"], "transmitted (true)": j["actual"], "command": j["command"]}
            if np.isfinite(j["estimate"]).any():
                curves["base-sensor estimate"] = j["estimate"]
            plot_files.append(plots.torque(run_dir / f"torque_{ctrl}.png",
                                           f"{self.name}: {self.joints[0]} under {ctrl}", j["t"], curves))
        comparisons = {name: metrics.ratio(controllers[a]["metrics"]["rms_torque_error"],
                                           controllers[b]["metrics"]["rms_torque_error"])
                       for name, _, a, b in self.comparisons if a in controllers and b in controllers}
        return {"controllers": controllers, "thesis": self.thesis, "comparisons": comparisons,
                "plots": plot_files,
                "parameters": {"duration_s": self.duration, "joints": self.joints, "trajectory": self.trajectory,
                               "laws": self.laws, "gains_file": self.gains_file,
                               "sim_file": self.sim_file or f"config/{self.robot}.yaml", "sim_overrides": self.sim,
                               "estimator": self.estimator}}


def accepted_payload(path: Path) -> dict:
    """The payload parameters (basesense_ros.payload) of an estimated payload file (``payload:`` mass, com,
    frame; written by ``python -m experiments.payload_estimation``), as the payload node's
    ``~/accept_payload`` sets them on ft_estimator and joint_controller."""
    import yaml

    try:
        p = yaml.safe_load(path.read_text())["payload"]
        return {"payload.mass": float(p["mass"]), "payload.com": [float(x) for x in p["com"]],
                "payload.frame": str(p["frame"])}
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as exc:
        raise ValueError(f"{path}: a payload file with payload.mass, payload.com (3 values) and payload.frame "
                         f"expected ({type(exc).__name__}: {exc})") from None


DEG = np.pi / 180.0
PUMA_GAINS = "config/controllers/puma550_table2_1.yaml"
TITAN_GAINS = "config/controllers/titan2_table2_3.yaml"
TITAN_CALIBRATED_GAINS = "config/controllers/titan2_calibrated_valve_table2_3.yaml"
PUMA_LAWS = {"pd": {"controller.joint_1": "pd"}, "pid": {"controller.joint_1": "pid"},
             "torque": {"controller.joint_1": "torque", "outer_loop.joint_1": "pd"}}
# torque_pd (not in the thesis): the same base-sensor torque loop with the shared PD outer loop, its
# own K_int tuned by the same procedure (node section joint_controller_torque_pd of the gains file)
TORQUE_PD_SECTION = "joint_controller_torque_pd"
TITAN_LAWS = {"pi": {"controller.joint_3": "pi"},
              "torque": {"controller.joint_3": "torque", "outer_loop.joint_3": "p"},
              "torque_pd": {"gains_section": TORQUE_PD_SECTION, "controller.joint_3": "torque",
                            "outer_loop.joint_3": "pd"}}
TITAN_CONTROLLERS = ["pi", "torque", "torque_pd"]
TITAN_COMPARISONS = [("rms_improvement", "improvement", "pi", "torque"),
                     ("rms_improvement_torque_pd", "improvement", "pi", "torque_pd")]


def _sim(tuning_experiment: str) -> dict:
    """The arm_sim overrides the gains were tuned with (experiments.tuning.EXPERIMENTS)."""
    return dict(TUNING[tuning_experiment].sim_overrides)


def _triangle(joint: str, amplitude_deg: float, speed_deg_s: float = 0.0, frequency: float = 0.0) -> dict:
    return {"trajectory.type": "triangle", "trajectory.joints": [joint],
            "trajectory.amplitude": [amplitude_deg * DEG], "trajectory.speed": [speed_deg_s * DEG],
            "trajectory.frequency": [frequency]}


def _titan_triangle(amplitude_deg: float, table: str, pi: tuple, torque: tuple,
                    calibrated: bool = False) -> TrackingExperiment:
    """Thesis Table 2.3 or 2.4 on the stand-in (config/titan2.yaml) or, ``calibrated``, on the calibrated
    stand-in (config/titan2_calibrated_valve.yaml, experiments.titan_calibration --valve) with its own tuned
    gains."""
    where = (" -- on the calibrated stand-in (PI fitted to the thesis' PI rows; the base-sensor rows predicted)"
             if calibrated else "")
    return TrackingExperiment(
        name=f"titan-{'calibrated-' if calibrated else ''}triangle-{amplitude_deg:g}",
        description=f"Titan II joint 3 tracks a {amplitude_deg:g} deg triangular wave at 0.1 Hz: PI vs P + "
                    f"base-sensor torque loop (thesis {table}), and PD + base-sensor torque loop (torque_pd)" + where,
        robot="titan2", controllers=TITAN_CONTROLLERS, gains_file=TITAN_CALIBRATED_GAINS if calibrated else TITAN_GAINS,
        laws=TITAN_LAWS, sim=_sim("table2_3"), sim_file=CALIBRATED_SIM if calibrated else "",
        trajectory=_triangle("joint_3", amplitude_deg, frequency=0.1), duration=20.0, joints=["joint_3"],
        thesis={"source": f"{table} (experiment)", "controllers": {
            "pi": {"rms_error": pi[0], "max_error": pi[1]}, "torque": {"rms_error": torque[0], "max_error": torque[1]}},
            "comparisons": {"rms_improvement": round(100 * (1 - torque[0] / pi[0]), 1)}},
        comparisons=TITAN_COMPARISONS)


PAYLOAD = {"arm_sim": {"payload.attached": True}}
# the payload as estimated from the base wrench at rest and accepted (experiment payload-estimation writes it)
PAYLOAD_FILE = "config/payloads/titan2.yaml"
PAYLOAD_HOLD = 10.0  # s at rest before the payload sine (titan-payload): the loops take the load up
PUMA_CIRCLE_GAINS = "config/controllers/puma550_circle.yaml"
TITAN_CIRCLE_GAINS = "config/controllers/titan2_circle.yaml"


def _circle(joints: list[str], radius: float, speed: float) -> dict:
    return {"trajectory.type": "circle", "trajectory.joints": joints, "trajectory.circle.radius": radius,
            "trajectory.circle.speed": speed, "trajectory.circle.start_on_circle": True}


def _laws(joints: list[str], law: str, outer: str | None = None) -> dict:
    out = {f"controller.{j}": law for j in joints}
    if outer:
        out.update({f"outer_loop.{j}": outer for j in joints})
    return out


CATALOG: dict[str, TrackingExperiment] = {
    e.name: e for e in [
        TrackingExperiment(
            name="puma-fine-triangle",
            description="PUMA joint 1 tracks a 0.10 deg triangular wave at 0.08 deg/s: PD, PID, base-sensor "
                        "torque loop (thesis Table 2.1)",
            robot="puma550", controllers=["pd", "pid", "torque"], gains_file=PUMA_GAINS, laws=PUMA_LAWS,
            trajectory=_triangle("joint_1", 0.10, 0.08), duration=TUNING["table2_1"].eval_duration,
            joints=["joint_1"], sim=_sim("table2_1"),
            thesis={"source": "Table 2.1 (simulation)", "controllers": {
                "pd": {"rms_error": 0.0483, "max_error": 0.0891},
                "pid": {"rms_error": 0.0193, "max_error": 0.0485},
                "torque": {"rms_error": 0.0013, "max_error": 0.0062}},
                "comparisons": {"pid_over_torque_rms": 14.8, "pd_over_torque_rms": 37.2}},
            comparisons=[("pid_over_torque_rms", "ratio", "pid", "torque"),
                         ("pd_over_torque_rms", "ratio", "pd", "torque")]),
        TorqueExperiment(
            name="puma-torque-tracking",
            description="PUMA joint 1 tracks a triangular torque wave whose 5 N·m peak is below the 6.8 N·m "
                        "static friction: feed-forward alone vs the base-sensor torque loop (thesis Fig 2.8)",
            robot="puma550", controllers=["feedforward", "torque"],
            gains_file="config/controllers/puma550_torque_tracking.yaml",
            laws={"feedforward": {"controller.joint_1": "torque_tracking", "gains.joint_1.k_int": 0.0},
                  "torque": {"controller.joint_1": "torque_tracking"}},
            trajectory={"trajectory.type": "torque_triangle", "trajectory.joints": ["joint_1"],
                        "trajectory.amplitude": [5.0], "trajectory.frequency": [0.25],
                        "trajectory.speed": [0.0], "trajectory.offset": [0.0]},
            duration=TUNING["puma-torque-tracking"].eval_duration, joints=["joint_1"],
            sim=_sim("puma-torque-tracking"),
            thesis={"source": "Fig 2.8 (simulation; no table: the torque is tracked accurately, with "
                              "transient errors at velocity sign changes)", "controllers": {}},
            comparisons=[("feedforward_over_torque_rms", "ratio", "feedforward", "torque")]),
        TrackingExperiment(
            name="puma-circle",
            description="PUMA joints 2-3 draw a 2 mm radius circle at 1 mm/s with the tool: PID vs base-sensor "
                        "torque loop (thesis Fig 2.13)",
            robot="puma550", controllers=["pid", "torque"], gains_file=PUMA_CIRCLE_GAINS,
            laws={"pid": _laws(["joint_2", "joint_3"], "pid"),
                  "torque": _laws(["joint_2", "joint_3"], "torque", "pd")},
            trajectory=_circle(["joint_2", "joint_3"], 0.002, 0.001), duration=TUNING["puma-circle"].eval_duration,
            sim=_sim("puma-circle"),
            joints=["joint_2", "joint_3"], cartesian={"frame": "tool0", "radius": 0.002},
            thesis={"source": "Fig 2.13 (simulation; no table: PID 'squares' the circle at velocity "
                              "reversals, the base-sensor loop does not)", "controllers": {}},
            comparisons=[("pid_over_torque_radial_rms", "ratio", "pid", "torque")]),
        _titan_triangle(1.5, "Table 2.3", (0.3671, 0.7860), (0.0861, 0.3460)),
        _titan_triangle(0.5, "Table 2.4", (0.1863, 0.4480), (0.0845, 0.2520)),
        _titan_triangle(1.5, "Table 2.3", (0.3671, 0.7860), (0.0861, 0.3460), calibrated=True),
        _titan_triangle(0.5, "Table 2.4", (0.1863, 0.4480), (0.0845, 0.2520), calibrated=True),
        TrackingExperiment(
            name="titan-circle",
            description="Titan II joints 2-3 draw a 15 mm radius circle at 0.166 rev/min: PI vs P + base-sensor "
                        "torque loop (thesis Table 2.5, read in mm), and PD + base-sensor torque loop (torque_pd)",
            robot="titan2", controllers=TITAN_CONTROLLERS, gains_file=TITAN_CIRCLE_GAINS,
            laws={"pi": _laws(["joint_2", "joint_3"], "pi"), "torque": _laws(["joint_2", "joint_3"], "torque", "p"),
                  "torque_pd": {"gains_section": TORQUE_PD_SECTION,
                                **_laws(["joint_2", "joint_3"], "torque", "pd")}},
            trajectory=_circle(["joint_2", "joint_3"], 0.015, 2 * np.pi * 0.015 * 0.166 / 60.0),
            duration=TUNING["titan-circle"].eval_duration, sim=_sim("titan-circle"),
            joints=["joint_2", "joint_3"], cartesian={"frame": "tool0", "radius": 0.015},
            thesis={"source": "Table 2.5 (experiment). Its header says degrees, but 3 deg of joint error on a "
                              "1.9 m arm is about 60-100 mm, far more than the 15 mm circle Fig 2.22 shows "
                              "tracked: we read the values as mm of radial error",
                    "controllers": {"pi": {"radial_rms_error": 3.033, "radial_max_error": 4.643},
                                    "torque": {"radial_rms_error": 0.776, "radial_max_error": 1.365}},
                    "comparisons": {"rms_improvement": 74.4}},
            comparisons=TITAN_COMPARISONS),
        TrackingExperiment(
            name="titan-payload",
            description="Titan II joint 3 holds the 210 N payload for 10 s, then tracks a 1 deg sine at 0.1 Hz "
                        "(measured over the 20 s of motion), PI vs P + base-sensor torque loop (and PD + "
                        "base-sensor torque loop, torque_pd), against the same runs without payload (thesis "
                        "Fig 2.23)",
            robot="titan2", controllers=[*TITAN_CONTROLLERS, *(f"{c}_payload" for c in TITAN_CONTROLLERS),
                                         *(f"{c}_payload_accepted" for c in TITAN_CONTROLLERS)],
            gains_file=TITAN_GAINS, sim=_sim("table2_3"),
            laws={**TITAN_LAWS, **{f"{c}_payload": {**TITAN_LAWS[c], **PAYLOAD} for c in TITAN_CONTROLLERS},
                  **{f"{c}_payload_accepted": {**TITAN_LAWS[c], **PAYLOAD, "payload_file": PAYLOAD_FILE}
                     for c in TITAN_CONTROLLERS}},
            trajectory={"trajectory.type": "sine", "trajectory.joints": ["joint_3"],
                        "trajectory.amplitude": [1.0 * DEG], "trajectory.frequency": [0.1],
                        "trajectory.speed": [0.0], "trajectory.start_time": PAYLOAD_HOLD},
            # the thesis switches the control on with the arm already supporting the payload (Fig 2.23,
            # "initial control switching (at time = 0)"); here every loop starts from rest with the unloaded
            # gravity feed-forward and takes the load up during the hold, which is left out of the measures;
            # the estimator tares again half-way through the hold, at rest with the load taken up (ch.
            # 2.2.3: "the static wrench measured by the base sensor immediately before motion")
            estimator={"mode": "tare", "remove_gravity": True, "retare_after": PAYLOAD_HOLD / 2},
            duration=PAYLOAD_HOLD + 20.0, measure_from=PAYLOAD_HOLD, joints=["joint_3"],
            thesis={"source": "Fig 2.23 (experiment; no table: PI degrades with the payload, the base-sensor "
                              "loop reaches zero-error tracking)", "controllers": {}},
            comparisons=[("pi_payload_over_pi_rms", "ratio", "pi_payload", "pi"),
                         ("torque_payload_over_torque_rms", "ratio", "torque_payload", "torque"),
                         ("torque_pd_payload_over_torque_pd_rms", "ratio", "torque_pd_payload", "torque_pd"),
                         ("rms_improvement", "improvement", "pi", "torque"),
                         ("rms_improvement_torque_pd", "improvement", "pi", "torque_pd"),
                         ("rms_improvement_payload", "improvement", "pi_payload", "torque_payload"),
                         ("rms_improvement_torque_pd_payload", "improvement", "pi_payload", "torque_pd_payload"),
                         # the payload estimated and accepted (Fig 2.23's claim: loaded within 1.2x unloaded)
                         *((f"{c}_payload_accepted_over_{c}_rms", "ratio", f"{c}_payload_accepted", c)
                           for c in TITAN_CONTROLLERS)]),
    ]
}

CATALOG.update({e.name: e for e in FORCE_EXPERIMENTS})
CATALOG[PAYLOAD_ESTIMATION.name] = PAYLOAD_ESTIMATION  # offline (experiments.payload_estimation)
