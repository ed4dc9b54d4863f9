# bluerov2_pose under ideal conditions (as bluerov2_ideal for the position task): the
# controller's model is exact, no sensor lag or noise, no disturbance, still water; the
# actuators' limits and the thrusters' lag stay. The check of docs/control.md 10.3: every
# law keeps the tool point within 1 cm after 5 s; the model-based laws also keep the tool's
# orientation within 0.01 rad.
#   auvms table2 --scenario bluerov2_pose_ideal
kind: vehicle3d
name: bluerov2_pose_ideal
current: !ConstantCurrent3D {velocity_W: [0.0, 0.0, 0.0]}
disturbance: {frame: none}
sensors: {dynamics_enabled: false, noise_enabled: false}
controller:
  uncertainty: 1.0
  task: pose
  Kc: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  Lambda: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
  Gamma: [2.0, 2.0, 2.0, 0.002, 0.002, 0.002]
  estimator: {s_coupling: 0.0}
  fuzzy:
    Ke: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]
    Kd: [3.3333333333333335, 3.3333333333333335, 3.3333333333333335, 3.3333333333333335, 3.3333333333333335, 3.3333333333333335]
    K1: [0.3, 0.3, 0.3, 0.3, 0.3, 0.3]
    K2: [0.9, 0.9, 0.9, 0.9, 0.9, 0.9]
  nlpid:
    KP: [3.4, 3.4, 3.4, 3.4, 3.4, 3.4]
    KI: [4.0, 4.0, 4.0, 4.0, 4.0, 4.0]
    KD: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  lpid:
    KP: [200.0, 200.0, 200.0, 0.05, 0.05, 0.05]
    KI: [200.0, 200.0, 200.0, 0.05, 0.05, 0.05]
    KD: [24.0, 24.0, 24.0, 0.006, 0.006, 0.006]
