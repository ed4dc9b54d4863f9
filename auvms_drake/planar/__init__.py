"""The paper's planar AUVMS (Fig. 1): its plant, hydrodynamics, thrusters, joints, sensors, environment and nominal task model."""
