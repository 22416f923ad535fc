# basesense identification defaults (thesis chapter 4, Appendix B): the options of
# `basesense identify mass|inertial` and of the live `identification` node, by the same names
# (the node's own parameters are marked "node"; it ignores the offline-only ones). Angles in rad.
# The node: src/identification/identification/node.py; a graph running it: config/identify_mass.graph.yaml.
identification:
  ros__parameters:
    robot: puma550                 # robot name or URDF path
    sensor_frame: base_ft_sensor
    # --- node: the run
    mode: mass                     # node: mass (stops, 4.2) | inertial (excitation, 4.3)
    output: identification_{mode}.yaml   # node: parameter YAML ({mode} replaced)
    plot: auto                     # node: validation PNG; auto = next to output, "" = none
    record: auto                   # node: CSV of the samples (basesense identify --input); auto | "" | path
    autostart: true                # node: start when samples arrive (false: call ~/start)
    exit_when_done: true           # node: exit 0 when done (1 if failed); false: stay idle
    start_service: ""              # node: Trigger to call once the loop is connected (/arm_sim/start with autostart:=false)
    connect_timeout: 60.0          # node: s (wall) to wait for joint_states + base_wrench + a joint_setpoint subscriber
    max_speed: 0.5                 # node: rad/s, peak speed of the quintic moves between poses
    max_acceleration: 2.0          # node: rad/s^2, peak acceleration of the moves
    min_move_time: 1.0             # node: s, shortest move
    settle_time: 1.0               # node: s at rest after each move before the sensor is used
    settle_timeout: 5.0            # node: s more, at most, for the moved and held joints to be still (then a warning)
    rest_speed: 1.0e-4             # node: rad/s, "still" (0.0058 deg encoders at 8 ms: no count change)
    rest_time: 0.1                 # node: s the moving joints must be still before a stop is averaged
    reach_tolerance: 0.05          # node: rad, warn when a move ends farther than this from its setpoint
    fit: consistent                # consistent (physical links by construction, an SDP) | lsq (unconstrained)
    prior_weight: 0.0              # the URDF's nominal values as a weighted prior in the fit (0 = none)
    noise: auto                    # auto | rest (measured at rest) | residual | given (noise_sigma)
    noise_sigma: [0.5, 0.5, 0.5, 0.05, 0.05, 0.05]   # N, N·m per sample, with noise: given
    robust: none                   # none | huber (outlying stops / samples downweighted)
    strict: false                  # a warning fails the run (the file is still written)
    mass:
      # node: the thesis' poses (4.2.2): joints 1-3 within -270..-90, -35..85, -90..0 deg, wrist held at 0
      joints: [joint_1, joint_2, joint_3]
      lower: [-4.712389, -0.610865, -1.570796]
      upper: [-1.570796, 1.483530, 0.0]
      held_joints: [joint_4, joint_5]
      held_positions: [0.0, 0.0]
      average_time: 0.5            # node: s of samples averaged per stop
      candidates: 32               # node: candidate paths of the pose design (line_poses)
      seed: 0
      solver: qr                   # qr | svd | ridge
      stop_tolerance: 1.0e-3       # rad: samples within this of a stop's first sample belong to it
      min_stop_samples: 5          # shorter groups are motion
      settle: 0                    # samples dropped at the start of each stop
      fixed_tolerance: 1.0e-3      # rad: joints whose stops span less are held (grouping follows)
      axes: all                    # all | moments (Mx, My as eq 4.12) | list, e.g. mx,my,fz
      offset: estimate             # estimate | none
      stops: 50                    # pose design: equally spaced stops on joint-space lines (4.2.2)
    inertial:
      # node: the thesis' set-up (4.3.2): joints 1-2 move within -270..-90, -35..85 deg; 3, 4, 5 held at -142.1, 0, 0 deg
      joints: [joint_1, joint_2]
      lower: [-4.712389, -0.610865]
      upper: [-1.570796, 1.483530]
      held_joints: [joint_3, joint_4, joint_5]
      held_positions: [-2.480113, 0.0, 0.0]
      periods: 12                  # node: excitation periods streamed (12 x 5 s = 60 s)
      static_pass: none            # node: none (gravity + offset in the regression) | stops (eqs 4.29-4.30)
      static_stops: 30             # node: stops of the static pass
      l: 1.0                       # rad/s, first filter (thesis: 1)
      d: 50.0                      # rad/s, second filter (thesis: 50)
      sampling: point              # point (the wrench at the sample instants) | zoh | sensor (with sensor_bandwidth)
      sensor_bandwidth: 0.0        # Hz, the sensor's first-order anti-aliasing filter (0 = none/unknown)
      wrench_delay: 0.0            # s, latency of the wrench reading behind the positions
      velocity: positions          # positions (central differences) | columns (the data's own)
      fixed_tolerance: 1.0e-2      # rad: joints moving less are held
      offset: estimate             # without a static pass: estimate offsets in the regression
      solver: qr                   # qr | svd | ridge
    excitation:
      period: 5.0                  # s, base period of the Fourier series
      harmonics: 4
      velocity_margin: 0.8         # of the URDF velocity limits
      torque_margin: 0.7           # of the URDF effort limits (rotor inertia included)
      max_evals: 400
      budget: 120.0                # node: s (wall) limit of the optimisation
      seed: 0                      # node
      file: ""                     # node: use this excitation (a previous output's method.excitation) instead
