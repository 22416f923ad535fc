# A second program publishes 2-element commands on effort_command at 50 Hz for 2 s.
description: stray 2-element effort_command publisher at 50 Hz for 2 s
seed: 0
faults:
  - class: stray_command
    onset: 2.0
    duration: 2.0
    size: 20.0             # N·m in command[joint]
    joint: 0
    rate: 50.0             # commands per second of sample time
    length: 2              # entries (omit: as long as the commands on the topic)
