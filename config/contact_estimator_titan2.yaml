# contact_estimator for titan2: the residual band fitted by experiments.contact_twin on its
# free-motion calibration run (the twin's sensor noise 0.5 N / 0.05 N·m, the twin's encoders and
# perturbed 'identified' parameters). Written by `python -m experiments.contact_twin --write-config`;
# on a real arm fit the band again on a free-motion recording with its own identified parameters.
contact_estimator:
  ros__parameters:
    robot: titan2
    filter:
      cutoff: 2.0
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
      - 1.2594
      - 8.726
      - 14.054
      - 3.7175
      - 17.2855
      - 10.7166
      relative: 0.6139
