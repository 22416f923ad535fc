# ft_estimator is killed (SIGKILL) at t = 2 s. The kill is carried out by the launcher side
# (`basesense fault run`, or the fault campaign), when the injector announces it on
# /fault_injector/faults; the dropout cuts the injector's output (the estimator's input) at the same
# sample, so the samples it still answers do not depend on how fast the kill lands (repeatable in
# lockstep). A force_controller reading base_wrench loses it too: drop the dropout there.
description: ft_estimator killed at 2 s
seed: 0
faults:
  - class: kill_node
    onset: 2.0
    node: ft_estimator
  - class: dropout
    name: estimator-input-cut
    onset: 2.0
    duration: .inf
