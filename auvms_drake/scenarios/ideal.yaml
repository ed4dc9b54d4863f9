# The paper's ideal condition (section 4.3 tuning): no current, no disturbance, no noise,
# no actuator or sensor lag. Drag, added mass and friction stay: they are the plant.
name: ideal
current: !ConstantCurrent {velocity_W: [0.0, 0.0]}
disturbance: {enabled: false}
sensors: {dynamics_enabled: false, noise_enabled: false}
thrusters: {time_constant: 0.0}
joint_motors: {time_constant: 0.0}
