# The BlueROV2 Heavy + arm with the 6-axis pose task: the tool point follows the 3-D study's
# path (as bluerov2_heavy_alpha) while the tool frame holds its initial orientation, every
# effect on. Axes [x, y, z, rx, ry, rz]: the tool point (m) and the tool frame's orientation
# error, an SO(3) rotation vector in W (rad). A single gain value stands for every axis; the
# orientation axes' own values follow the rules of docs/control.md 10.3 (Gamma 0.002 N m
# s/rad: every estimator rate within h x rate <= 0.5 at the start; L-PID k = 0.05 N m/rad:
# its ladder's largest k whose double is still stable, a 6 dB gain margin). The estimator is
# the plain disturbance observer (s_coupling 0): eq. (22)'s S term through the 6-axis
# Lambda^-1 makes the pose loop diverge (docs/control.md 10.3).
#   auvms table2 --scenario bluerov2_pose
extends: bluerov2_heavy_alpha
name: bluerov2_pose
controller:
  task: pose
  Gamma: [2.0, 2.0, 2.0, 0.002, 0.002, 0.002]
  estimator: {s_coupling: 0.0}
  lpid:
    KP: [200.0, 200.0, 200.0, 0.05, 0.05, 0.05]
    KI: [200.0, 200.0, 200.0, 0.05, 0.05, 0.05]
    KD: [24.0, 24.0, 24.0, 0.006, 0.006, 0.006]
