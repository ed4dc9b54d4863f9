# The paper's ideal condition (section 4.3 tuning): no current, no disturbance, no noise, no
# actuator or sensor lag. Drag, added mass and friction stay: they are the plant.
extends: paper
name: ideal
current: !ConstantCurrent {velocity_W: [0.0, 0.0, 0.0]}
disturbances: []
sensors: {dynamics_enabled: false, noise_enabled: false}
joints: {motors: {time_constant: 0.0}}
thrusters:
  units:
  - {name: t1, body: hull, p_BoT_B: [-0.4, 0.1, 0.0], axis_B: [1.0, 0.0, 0.0], max_forward: 100.0, max_reverse: 100.0}
  - {name: t2, body: hull, p_BoT_B: [-0.4, -0.1, 0.0], axis_B: [1.0, 0.0, 0.0], max_forward: 100.0, max_reverse: 100.0}
  - {name: t3, body: hull, p_BoT_B: [0.3, 0.0, 0.0], axis_B: [0.0, 1.0, 0.0], max_forward: 100.0, max_reverse: 100.0}
  - {name: t4, body: hull, p_BoT_B: [-0.3, 0.0, 0.0], axis_B: [0.0, 1.0, 0.0], max_forward: 100.0, max_reverse: 100.0}
