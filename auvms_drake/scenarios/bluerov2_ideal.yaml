# The BlueROV2 Heavy + arm under ideal conditions (issue 11's tuning check): the controller's
# model is exact (uncertainty 1), no sensor lag or noise, no disturbance, still water. The
# thrusters' and the arm's actuator limits and the thrusters' lag stay as they are.
# Every law must keep the tool's maximum error after 5 s below 1 cm here (the paper's
# criterion), with the gains fixed by the rule in docs/control.md section 9 before the
# uncertain comparison (`auvms table2 --scenario bluerov2_heavy_alpha`).
#   auvms table2 --scenario bluerov2_ideal
kind: vehicle3d
name: bluerov2_ideal
current: !ConstantCurrent3D {velocity_W: [0.0, 0.0, 0.0]}
disturbance: {frame: none}
sensors: {dynamics_enabled: false, noise_enabled: false}
controller: {uncertainty: 1.0}
