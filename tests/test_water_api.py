"""The water API's helpers for a user's own model (issue 17, item 6): joint torques by name and
the note that a continuous plant ignores joint limits."""

import logging

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from auvms_drake.water import joint_torques, note_ignored_joint_limits

ARM = """<?xml version="1.0"?>
<robot name="arm">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="upper"><inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="slider"><inertial><mass value="0.2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>%(limit)s</joint>
  <joint name="extend" type="prismatic"><parent link="upper"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-1e30" upper="1e30" effort="10" velocity="1"/></joint>
</robot>
"""


def _plant(limit=""):
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModelsFromString(ARM % {"limit": limit}, "urdf")
    plant.Finalize()
    return plant


def test_joint_torques_by_name_land_on_each_joints_velocity_index():
    plant = _plant()  # a free base (6 velocities), then shoulder and extend
    tau = joint_torques(plant, {"shoulder": 0.3, "extend": -2.0})
    expected = np.zeros(plant.num_velocities())
    expected[plant.GetJointByName("shoulder").velocity_start()] = 0.3
    expected[plant.GetJointByName("extend").velocity_start()] = -2.0
    np.testing.assert_array_equal(tau, expected)
    assert plant.num_velocities() == 8 and np.count_nonzero(tau) == 2
    with pytest.raises(ValueError, match="no joint 'elbow'.*shoulder"):
        joint_torques(plant, {"elbow": 1.0})


def test_joint_limits_are_said_once_and_only_when_a_model_has_them(caplog):
    with caplog.at_level(logging.WARNING, logger="auvms_drake"):
        assert note_ignored_joint_limits(_plant()) == []  # infinite (absent) limits: nothing said
        assert not caplog.records
        limited = _plant('<limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>')
        assert note_ignored_joint_limits(limited) == ["shoulder"]
        assert note_ignored_joint_limits(limited) == ["shoulder"]
    said = [r.getMessage() for r in caplog.records]
    assert len(said) == 1 and "shoulder" in said[0] and "\n" not in said[0], said
