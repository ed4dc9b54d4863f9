# The BlueROV2 Heavy + arm under ideal conditions (the tuning check of docs/control.md 10.2):
# the controller's model is exact, no sensor lag or noise, no disturbance, still water. The
# thrusters' and the arm's limits and the thrusters' lag stay. Every law must keep the
# tool's maximum error after 5 s below 1 cm here (the paper's criterion).
#   auvms table2 --scenario bluerov2_ideal
extends: bluerov2_heavy_alpha
name: bluerov2_ideal
current: !ConstantCurrent {velocity_W: [0.0, 0.0, 0.0]}
disturbances: []
sensors: {dynamics_enabled: false, noise_enabled: false}
controller: {uncertainty: 1.0}
