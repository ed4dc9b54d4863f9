# bluerov2_pose under ideal conditions (as bluerov2_ideal for the position task): the
# controller's model is exact, no sensor lag or noise, no disturbance, still water; the
# actuators' limits and the thrusters' lag stay. The check of docs/control.md 10.3: every law
# keeps the tool point within 1 cm after 5 s; the model-based laws also keep the tool's
# orientation within 0.01 rad.
#   auvms table2 --scenario bluerov2_pose_ideal
extends: bluerov2_pose
name: bluerov2_pose_ideal
current: !ConstantCurrent {velocity_W: [0.0, 0.0, 0.0]}
disturbances: []
sensors: {dynamics_enabled: false, noise_enabled: false}
controller: {uncertainty: 1.0}
