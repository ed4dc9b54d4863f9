# A user-defined end-effector path built from segments (auvms_drake/control/trajectory.py),
# in the paper's uncertain condition. Each segment starts where the previous one ended.
extends: paper
name: custom_trajectory
duration: 60.0
controller:
  trajectory:
    start_W: [2.5, 0.5]
    offsets: false
    segments:
    - {kind: hold, duration: 5.0}
    - {kind: step, to: [2.0, 1.0], duration: 15.0, time_law: cubic}
    - {kind: arc, center: [2.0, 1.5], angle_deg: 180.0, duration: 20.0, time_law: cubic}
    - kind: spline
      duration: 20.0
      knots:
      - {time: 8.0, point: [2.4, 2.2]}
      - {time: 20.0, point: [2.5, 1.5]}
