"""Fair, automated tuning of the controllers of one comparison (one procedure for all of them).

One procedure, the same for every controller, run in the simulator (arm_sim, offline):

1. Outer loop, shared by every position controller of the comparison (and by the hold of the other
   joints): Kp = J_eff·ω², Kd = 2ζ·J_eff·ω, J_eff = M_ii(q0) + rotor inertia, ζ = 0.7 and ω the
   largest frequency keeping phase margin >= 30 deg and gain margin >= 2 on the frictionless
   discrete model with the control period, the computation delay and backward-difference velocity
   (see :mod:`joint_controllers.outer_loop`). It is designed at ``design_period`` (the position-loop
   rate; default the control period) and at the experiment's start configuration q0.
2. Each integral gain (PID's and PI's Ki, the torque loop's K_int) is set to 75 % of its own
   instability limit (thesis ch. 2.3.1: "75 % of the level causing structural oscillation"), found
   by a sweep with a fixed budget of simulated trials on the same test motion for every controller:
   - start at a dimensionless gain of 0.01 (K_int·T = 0.01; Ki·T/Kp = 0.01), multiply by 4 until a
     trial is unstable (divide by 4 while the first is unstable), then bisect geometrically between
     the highest stable and the lowest unstable value for the rest of the budget;
   - limit = the lowest unstable value found; tuned = 0.75·limit; one more trial at the tuned value
     verifies it is stable (``budget`` counts the sweep trials, every controller gets budget + 1).
     If that trial is unstable (a friction limit cycle's stable/unstable boundary need not be
     monotone in the gain), the tuned value is then the lowest unstable value found: it becomes the
     limit and 75 % of it is verified in turn, at most ``MAX_REVERIFY`` = 4 more times.
   - Several joints under test (the circles: joints 2 and 3 under one law): ONE dimensionless
     sweep per controller, shared by its joints (Ki_j = g·Kp_j/T, K_int_j = g/T: the same integral
     time constant relative to each joint's own outer loop), a trial being unstable when any of
     those joints is. One controller = one gain setting, found with the same budget as a one-joint
     comparison.
3. Instability criterion of a trial (each joint under test, measured signals only, never the
   tracking targets). The trial is unstable if any of:
   (a) a non-finite command;
   (b) divergence: the tracking error the controller sees (encoder θ_d − θ; for torque tracking
       τ_des − τ_est) exceeds 5x the test motion's amplitude (a stable loop stays within about one
       amplitude even when friction keeps the joint from moving at all);
   (c) oscillation grown to the actuator: the command is at the effort limit on >= 1 % of the
       samples (a single transient kick is not counted);
   (d) STRUCTURAL OSCILLATION (hunting / limit cycle): over the second half of the test motion the
       joint's controlled output -- its encoder position for position control, its base-sensor
       torque τ_est for torque tracking -- reverses direction at least ``OSC_MIN_REVERSALS`` = 6
       times (3 full cycles) AND at least ``OSC_FACTOR`` = 3 times as often as the test motion
       itself does in that window (a triangle, sine or circle reverses each joint twice per period:
       reversals >= 3 · 2·f_motion·W, W = half the test motion; i.e. an oscillation at >= 3x the
       motion's frequency). A reversal is counted with a hysteresis of ``OSC_COUNTS`` = 3
       encoder counts (the output must come back >= 3 counts from its last extreme; one-count
       quantization flicker never counts); for a torque output the hysteresis is the torque of 3
       counts through the shared outer-loop stiffness, Kp·3 counts.
       Why the output and not the error or the command: friction makes a stable fine-motion loop
       stick and slip in one direction (the error is a sawtooth, the joint never moves back), and
       the derivative of a quantized encoder makes the command chatter (Kd·count/T per count
       step) -- neither is an oscillation of the structure, and counting error or command
       reversals would call every gain unstable (PUMA PID at Ki = 7e4: 14 error reversals, 60
       command reversals, 2 joint reversals in 5 s). A joint that hunts moves back and forth about
       the path: that is what (d) counts. The second half is used so that the start-up transient
       does not count, and the test motion covers two periods of the motion (at most 120 s: the
       loops' own oscillations are far faster) so the window holds a whole period.
   The test motion is the comparison's own motion for ``test_duration``.

The tuned gains go to ``config/controllers/<file>.yaml`` as ros__parameters of the
``joint_controller`` node (kp/kd shared, ki for PID/PI, k_int for the torque loops: choose the
controller with ``controller.<joint>``), with the sweep record in YAML comments there and in full in
``<same name>.sweep.yaml`` (ROS params files cannot hold other top-level keys). A candidate whose
swept gain is already held by an earlier candidate of the section (e.g. ``torque_pd``, the torque
loop with the PD outer loop, beside the thesis' ``torque`` with the P outer loop: both sweep k_int)
gets its own node section ``joint_controller_<label>`` in the same file: the complete parameter set
with that candidate selected and its own tuned gain (run the node with ``-r __node:=<section>``, or
load the section, as ``basesense experiment`` does; see :func:`sections`). Overrides of the
simulator the tuning used (e.g. the circle's start configuration) are written in the header: the
DDS experiment must run arm_sim with the same.

Run: ``python -m experiments.tuning --experiment NAME`` (one of EXPERIMENTS; the exact command
of each committed file is in its header). ``--evaluate FILE`` runs the comparison with the gains of
FILE and prints the error per controller.
"""
from experiments.tuning.comparisons import (DEFAULT_EXPERIMENT, EXPERIMENTS, TORQUE_PD, Candidate, Experiment,
                                            motion_frequency)
from experiments.tuning.criterion import judge, oscillation, oscillation_threshold, reversals
from experiments.tuning.evaluate import Result, evaluate, format_results, run_candidate, setup_from_file
from experiments.tuning.gains_file import (MAIN_SECTION, experiment_of, load_gains, params_tree, sections,
                                           sweep_tree, write)
from experiments.tuning.sweep import Setup, Sweep, Trial, Tuning, make_setup, merge, sweep, trial, tune

__all__ = ["DEFAULT_EXPERIMENT", "EXPERIMENTS", "TORQUE_PD", "Candidate", "Experiment", "motion_frequency", "judge",
           "oscillation", "oscillation_threshold", "reversals", "Result", "evaluate", "format_results",
           "run_candidate", "setup_from_file", "MAIN_SECTION", "experiment_of", "load_gains", "params_tree",
           "sections", "sweep_tree", "write", "Setup", "Sweep", "Trial", "Tuning", "make_setup", "merge", "sweep",
           "trial", "tune"]
