"""Excitation trajectories (Fourier series) optimised for the filtered regressor's condition
number within position, velocity and torque limits; a rest start for the tracking controller."""
import numpy as np

from identification.base_params import find_base_parameters
from identification.excitation import (FourierTrajectory, filtered_condition, limits_violation,
                                       optimise_excitation, random_excitation)
from experiments.ident_thesis import thesis_setup
from identification.parameters import ParameterSpace


def test_optimised_excitation_is_better_and_within_limits(puma):
    moving, fixed, lo, hi = thesis_setup(puma)
    traj, info = optimise_excitation(puma, moving, fixed, lower=lo, upper=hi, period=5.0, harmonics=4,
                                     max_evals=150, seed=0)
    base = find_base_parameters(puma, ParameterSpace.from_model(puma, "inertial"), "dynamic", moving, fixed)
    start = random_excitation(puma, moving, fixed, amplitude=0.3, period=5.0, harmonics=4, seed=0)
    assert info["condition_number_scaled"] < filtered_condition(puma, base, start, 5.0, 0.04, 1.0, 50.0)
    assert info["condition_number_scaled"] < 20
    vmax = np.array([j.velocity for j in puma.joints])
    tmax = np.array([j.effort for j in puma.joints])
    excess, peak = limits_violation(puma, traj, traj.period, 0.005, lo, hi, vmax, tmax)
    assert excess < 1e-3 and peak["velocity_ratio"] <= 1.0 and peak["torque_ratio"] <= 1.0
    # held joints stay put, the motion starts at rest with zero acceleration and is periodic
    q, qd, qdd = traj(np.array([0.0, traj.period]))
    assert np.allclose(q[0, ~moving], fixed[~moving]) and np.allclose(qd[0], 0) and np.allclose(qdd[0], 0)
    assert np.allclose(q[0], q[1])
    assert np.array_equal(FourierTrajectory.from_dict(traj.to_dict())(1.3)[0], traj(1.3)[0])
