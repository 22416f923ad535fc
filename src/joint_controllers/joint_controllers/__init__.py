"""joint_controllers: position and torque control with base-sensor torque feedback (Iagnemma 1997,
ch. 2.3.1, 2.5.1). Pure library (no ROS) plus the ``joint_controller`` node.

Modules::

    laws          PD / P / PID / PI, the torque loop (eqs 2.13-2.15, 2.20-2.21), torque tracking
                  (Fig 2.8, eqs 3.7-3.8); Gains, JointConfig, JointController, ArmController
    trajectories  Hold, Step, Triangle, Sine, TorqueTriangle, CartesianCircle (IK); TrajectorySpec, build
    outer_loop    the shared outer-loop rule (Kp, Kd from J_eff, the period and the delay)
    config        the node's parameter specs and their translation into configs
    node          the joint_controller node (lockstep contract, controller_state layout)

Example::

    from joint_controllers.laws import ArmController, Gains, JointConfig
    arm = ArmController([JointConfig("torque", Gains(kp=3495.0, kd=191.4, k_int=164.0), 0.008, 97.6,
                                     name="joint_1"), ...])
    outputs = arm.update(q, qdot, qd, qd_dot, tau_est=tau_est, tau_ff=gravity)
"""
