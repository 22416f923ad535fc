"""Mass and inertial parameter identification from a base F/T sensor (thesis chapter 4) and
on-site sensor calibration (Appendix B). A library without rclpy: a node (or the offline
``basesense identify`` / ``basesense calibrate`` commands) feeds it samples.

Modules:
  parameters   standard parameters of the bodies the sensor carries (names, URDF values, links)
  regressor    base-wrench regressors G(q) (static) and H(q, qdot) (momentum), vectorised
  base_params  identifiable (grouped) parameters found numerically, readable expressions
  lsq          streaming per-axis weighted least squares (QR), SVD / ridge when rank deficient
  filters      the l/(s+l) filters of eqs 4.19-4.28 (zero-order-hold or Tustin discretisation)
  mass         stops, pose design on joint-space lines, mass identification, validation (4.2)
  inertial     filtered inertial identification, static pass, validation (4.3)
  excitation   Fourier excitation trajectories optimised for the filtered condition number
  realize      a physically consistent per-link realisation; what the base parameters determine
  calibration  calibration matrix by rows (B.10) and the standard method (B.4)
  conventional identification from actuator torques, for comparison
  data         Dataset, CSV and rosbag2 input/output, a SampleLog that collects a node's samples
  motion       the node's motion program: quintic moves, segments on sample time, the two modes' runs
  node_params  the node's parameter specs and start-up checks (pure)
  pipeline     identify -> validate -> write the YAML -> plot -> report, shared by node and CLI
  result       Identification result and its YAML parameter file
  plots        PNG plots (Figs 4.2-4.3, 4.9)
"""
from identification.base_params import BaseParameters, find_base_parameters
from identification.data import Dataset, DataError, SampleLog, read_bag, read_csv, read_input, write_bag, write_csv
from identification.inertial import identify_inertial, validate_inertial
from identification.lsq import RankDeficientError
from identification.mass import Stops, group_stops, identify_mass, line_poses, thesis_poses, validate_mass
from identification.parameters import ParameterSpace
from identification.realize import apply_links, determined_torques, realise
from identification.result import Identification, load

__all__ = [
    "BaseParameters", "find_base_parameters", "Dataset", "DataError", "SampleLog", "read_bag", "read_csv",
    "read_input", "write_bag", "write_csv", "identify_inertial", "validate_inertial", "RankDeficientError",
    "Stops", "group_stops", "identify_mass", "line_poses", "thesis_poses", "validate_mass", "ParameterSpace",
    "apply_links", "determined_torques", "realise", "Identification", "load",
]
