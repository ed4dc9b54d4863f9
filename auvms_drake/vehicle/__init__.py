"""Vehicles in 3-D on any MultibodyPlant: thrusters, current, disturbance, sensors, a model.

Pure (NumPy only, no Drake): `thruster_layout` (Thruster, allocation matrix from the poses,
direction-keeping saturation), `gauss_markov` (the exact OU step), `attitude_noise`
(quaternion noise as a small body rotation), `bluerov2_heavy` (the shipped vehicle's
thrusters and hydrodynamic parameters, every number cited).

Drake systems: `thrusters.Thrusters` (allocation -> limits -> lag -> C++ Propeller),
`current.OceanCurrent3D`, `disturbance.BodyWrench` / `WorldWrench` /
`constant_world_wrench`, `sensors.StateSensors`, `spatial_forces.sum_spatial_forces`,
`model.add_bluerov2_heavy_alpha` (models/bluerov2_heavy_alpha.urdf). docs/vehicles.md has
the frames, formulas and sources; scripts/example_bluerov2_open_loop.py shows the wiring.

Importing this package does not import Drake.
"""

from auvms_drake.physics.thruster_layout import Thruster, allocate, allocation_matrix

__all__ = ["Thruster", "allocate", "allocation_matrix"]
