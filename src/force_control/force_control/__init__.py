"""force_control: force control of one joint against a surface with base-sensor torque feedback
(Iagnemma 1997, ch. 3). Pure library (no ROS) plus the ``force_controller`` node.

Modules::

    laws        torque control of the contact force (eq 3.6 with eqs 2.13, 3.7, 3.8), explicit force control
    implicit    implicit (position-based) force control: the setpoint of eqs 3.9-3.12
    contact     the contact force seen by the base sensor (eq 3.3)
    safety      torque and force limits, contact loss, a latched stop
    schedules   desired-force schedules f_des(t)
    cycle       one control period: contact estimate -> law -> safety (ForceCycle)
    session     what the node does with one sample: tare phase, schedule, cycle, hold of the other joints
    config      the node's parameter specs and their translation into a SessionConfig
    node        the force_controller node
"""
