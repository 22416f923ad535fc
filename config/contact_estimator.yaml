# contact_estimator for puma550: the residual band fitted by experiments.contact_twin on its
# free-motion calibration run (the twin's sensor noise 0.5 N / 0.05 N·m, the twin's encoders and
# perturbed 'identified' parameters). Written by `python -m experiments.contact_twin --write-config`;
# on a real arm fit the band again on a free-motion recording with its own identified parameters.
contact_estimator:
  ros__parameters:
    robot: puma550
    filter:
      cutoff: 5.0
    tare_samples: 10
    sensor:
      noise_sigma:
      - 0.5
      - 0.5
      - 0.5
      - 0.05
      - 0.05
      - 0.05
    model:
      error:
      - 0.0
      - 0.0
      - 0.0
      - 0.3596
      - 0.3782
      - 0.3579
      relative: 0.524
