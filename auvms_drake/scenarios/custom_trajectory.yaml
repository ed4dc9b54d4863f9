# A user-defined end-effector trajectory built from segments (auvms_drake/control/trajectory.py),
# in the paper's uncertain condition. Each segment starts where the previous one ended.
name: custom_trajectory
duration: 60.0
controller:
  trajectory:
    start_W: [2.5, 0.5]
    segments:
    - !Hold {duration: 5.0}
    - !SmoothStep {to: [2.0, 1.0], duration: 15.0}
    - !Arc {center: [2.0, 1.5], sweep_deg: 180.0, duration: 20.0, profile: smooth}
    - !Waypoints
      knots:
      - {time: 0.0, position_W: [2.0, 2.0]}
      - {time: 8.0, position_W: [2.4, 2.2]}
      - {time: 20.0, position_W: [2.5, 1.5]}
