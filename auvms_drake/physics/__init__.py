"""What acts on an AUVMS besides the water, one module per effect, for any MultibodyPlant.

Actuators: `thruster_layout` (thrusters from their poses: allocation, limits; pure NumPy),
`thrusters` (allocation -> limits -> lag -> Drake's Propeller), `joint_motors` (limits, the
command latch, lag). Environment: `current` (constant or Gauss-Markov, `gauss_markov` its
exact step), `disturbance` (wrenches fixed in the body or the world, joint torques),
`joint_friction`. Measurement: `sensors` (lag and seeded noise sized from the plant;
`attitude_noise` for quaternions). Plumbing: `spatial_forces` (one list for the plant),
`symbolic_block` (a C++ SymbolicVectorSystem from a Python law). The water is its own
package, `auvms_drake.water`.

Importing this package does not import Drake.
"""
