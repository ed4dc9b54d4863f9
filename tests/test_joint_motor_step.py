"""Joint motors: a step sampled over 0-3 time constants, with the 10 ms latch and the limit.

docs/modeling.md section 7: T tau' = sat(tau_cmd[k]) - tau, the limited command latched
every control period. A step arriving between two samples therefore acts from the next
sample t_k on: tau(t) = sat(c) (1 - exp(-(t - t_k) / T)) for t >= t_k, 0 before.
"""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from auvms_drake.physics.joint_motors import JointMotors, joint_selection
from auvms_drake.scenario import load_scenario
from auvms_drake.simulation.plant_model import motor_selection, scenario_plant

PAPER = load_scenario("paper")
PERIOD = PAPER.controller.period  # 10 ms, the latch of the motor drivers
T = PAPER.joints.motors.time_constant  # 20 ms
LIMIT = PAPER.joints.motors.max_torque  # [20, 10] N m
STEP_AT = 0.0234  # between the samples at 20 ms and 30 ms
COMMAND = [5.0, -25.0]  # the second is beyond its 10 N m limit


def _planar_plant():
    """The paper's plant and its layout (the motor joints found in the model)."""
    built = scenario_plant(PAPER)
    return built.plant, built.layout


def _planar_selection():
    plant, layout = _planar_plant()
    return joint_selection(plant, layout.motor_joints)


def test_the_papers_motor_numbers():
    assert (PERIOD, T, list(LIMIT)) == (0.01, 0.02, [20.0, 10.0])


def test_selection_puts_each_motor_on_its_joints_velocity():
    # q = [x, y, psi, th1, th2]: the arm's motors act on entries 3 and 4 only.
    plant, layout = _planar_plant()
    assert layout.motor_joints == ["th1", "th2"] and not layout.actuated  # no transmissions: a generalized force
    np.testing.assert_array_equal(_planar_selection(), [[0, 0], [0, 0], [0, 0], [1, 0], [0, 1]])
    np.testing.assert_array_equal(motor_selection(plant, layout), _planar_selection())  # what the station uses
    with pytest.raises(ValueError, match="no joint named 'elbow'"):
        joint_selection(plant, ["th1", "elbow"])


def _step_response(period, sample_times):
    motors = JointMotors(LIMIT, T, period, selection=_planar_selection())
    simulator = Simulator(motors)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    context = simulator.get_mutable_context()
    command = motors.GetInputPort("torque_command")
    command.FixValue(context, np.zeros(2))
    simulator.AdvanceTo(STEP_AT)
    command.FixValue(context, np.array(COMMAND))
    torque, generalized = [], []
    for t in sample_times:
        simulator.AdvanceTo(t)
        torque.append(motors.GetOutputPort("torque").Eval(context).copy())
        generalized.append(motors.GetOutputPort("generalized_force").Eval(context).copy())
    return np.array(torque), np.array(generalized)


def test_step_between_samples_acts_from_the_next_sample_as_a_first_order_lag():
    latched_at = math.ceil(STEP_AT / PERIOD) * PERIOD  # 0.03 s
    assert latched_at - STEP_AT > 0.005  # the latch delays the step by 6.6 ms = T / 3
    # 0 .. 3 T after the latch, every T / 10, and a few instants between the step and it.
    after = latched_at + np.linspace(0.0, 3.0 * T, 31)
    before = np.linspace(STEP_AT + 1e-4, latched_at - 1e-4, 4)
    torque, generalized = _step_response(PERIOD, np.r_[before, after])
    np.testing.assert_allclose(torque[: len(before)], 0.0, atol=1e-12)  # not yet latched
    limited = np.array([COMMAND[0], -LIMIT[1]])  # 5 passes, -25 is limited to -10
    expected = limited * (1.0 - np.exp(-(after - latched_at) / T))[:, None]
    np.testing.assert_allclose(torque[len(before):], expected, atol=1e-6)
    # After 1 and 3 time constants: 63.2 % and 95.0 % of the limited command.
    assert torque[len(before) + 10] == pytest.approx(limited * (1 - math.exp(-1)), abs=1e-6)
    assert torque[-1] == pytest.approx(limited * 0.950213, abs=1e-5)
    # The torques enter the generalized force on th1, th2 only.
    np.testing.assert_allclose(generalized[:, :3], 0.0, atol=0)
    np.testing.assert_array_equal(generalized[:, 3:], torque)


def test_settled_torque_is_the_limit_of_each_joint():
    torque, _ = _step_response(PERIOD, [1.0])  # 50 time constants
    np.testing.assert_allclose(torque[0], [COMMAND[0], -LIMIT[1]], atol=1e-9)
    assert abs(torque[0][1]) <= LIMIT[1] + 1e-12
