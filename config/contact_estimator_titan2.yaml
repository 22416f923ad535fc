# contact_estimator for titan2: the residual band fitted by experiments.contact_twin on its
# free-motion calibration run (the twin's sensor noise 0.5 N / 0.05 N·m, the twin's encoders and the
# parameters identified on the simulator, config/identified/titan2_contact.yaml: set parameters_file
# to it). Written by `python -m experiments.contact_twin --write-config`;
# on a real arm fit the band again on a free-motion recording with its own identified parameters.
contact_estimator:
  ros__parameters:
    robot: titan2
    filter:
      cutoff: 2.0
    residual:
      matched: true
      matched_cutoff: 2.0
    isolation:
      guard: 46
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
      - 1.8381
      - 2.223
      - 0.8314
      - 2.9683
      - 2.343
      relative: 0.1872
