# A burst of electrical noise: sigma 5 N on the forces and 2 N·m on the moments for 1 s (seeded).
description: noise burst for 1 s
seed: 7
faults:
  - class: noise
    name: force-noise
    onset: 2.0
    duration: 1.0
    axis: [force.x, force.y, force.z]
    size: 5.0              # N, standard deviation
  - class: noise
    name: moment-noise
    onset: 2.0
    duration: 1.0
    axis: [torque.x, torque.y, torque.z]
    size: 2.0              # N·m, standard deviation
