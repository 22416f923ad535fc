# contact_estimator for puma550: the residual band fitted by experiments.contact_twin on its
# free-motion calibration run (the twin's sensor noise 0.5 N / 0.05 N·m, the twin's encoders and the
# parameters identified on the simulator, config/identified/puma550_contact.yaml: set parameters_file
# to it). Written by `python -m experiments.contact_twin --write-config`;
# on a real arm fit the band again on a free-motion recording with its own identified parameters.
contact_estimator:
  ros__parameters:
    robot: puma550
    filter:
      cutoff: 5.0
    residual:
      matched: true
      matched_cutoff: 10.0
    isolation:
      guard: 8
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
      - 0.385
      - 0.4767
      - 0.3961
      relative: 0.0891
