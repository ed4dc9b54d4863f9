kind: vehicle3d
name: bluerov2_pose
seed: 0
duration: 60.0
log_period: 0.01
model:
  file: package://auvms_drake/bluerov2_heavy_alpha.urdf
  package_xmls: []
  vehicle_body: bluerov2
  tool_frame: alpha_tcp
  joint_effort_limits: [9.0, 9.0, 9.0, 9.0]
water:
  enabled: true
  density: 1000.0
  implementation: separate
  trim_float: true
  bodies:
  - body: bluerov2
    volume: 0.0134
    p_BoBc_B: [0.0, 0.0, 0.01]
    p_BoBr_B: [0.0, 0.0, 0.0]
    added_mass: [6.36, 7.12, 18.68, 0.189, 0.135, 0.222]
    linear_damping: [13.7, 0.0, 33.0, 0.0, 0.8, 0.0]
    quadratic_damping: [141.0, 217.0, 190.0, 1.19, 0.47, 1.5]
  - !Cylinder
    body: alpha_base
    radius: 0.02
    length: 0.15
    axis_B: [1.0, 0.0, 0.0]
    p_BoC_B: [-0.075, 0.0, 0.0]
    drag_coefficient: 1.1
    axial_drag_coefficient: 0.82
  - !Cylinder
    body: alpha_shoulder
    radius: 0.02
    length: 0.033
    axis_B: [0.0, 0.0, 1.0]
    p_BoC_B: [0.0, 0.0, 0.0165]
    drag_coefficient: 1.1
    axial_drag_coefficient: 0.82
  - !Cylinder
    body: alpha_upper_arm
    radius: 0.02
    length: 0.145
    axis_B: [0.0, 0.0, 1.0]
    p_BoC_B: [-0.02, 0.0, -0.0725]
    drag_coefficient: 1.1
    axial_drag_coefficient: 0.82
  - !Cylinder
    body: alpha_elbow
    radius: 0.02
    length: 0.033
    axis_B: [0.0, 0.0, 1.0]
    p_BoC_B: [0.02, 0.0, 0.0165]
    drag_coefficient: 1.1
    axial_drag_coefficient: 0.82
  - !Cylinder
    body: alpha_forearm
    radius: 0.02
    length: 0.14
    axis_B: [0.0, 0.0, 1.0]
    p_BoC_B: [0.0, 0.0, 0.07]
    drag_coefficient: 1.1
    axial_drag_coefficient: 0.82
thrusters:
  units:
  - name: t1_front_right
    body: bluerov2
    p_BoT_B: [0.156, -0.111, -0.085]
    axis_B: [-0.7071067811865475, -0.7071067811865475, 0.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
  - name: t2_front_left
    body: bluerov2
    p_BoT_B: [0.156, 0.111, -0.085]
    axis_B: [-0.7071067811865475, 0.7071067811865475, 0.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
  - name: t3_rear_right
    body: bluerov2
    p_BoT_B: [-0.156, -0.111, -0.085]
    axis_B: [0.7071067811865475, -0.7071067811865475, 0.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
  - name: t4_rear_left
    body: bluerov2
    p_BoT_B: [-0.156, 0.111, -0.085]
    axis_B: [0.7071067811865475, 0.7071067811865475, 0.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
  - name: t5_front_right_vertical
    body: bluerov2
    p_BoT_B: [0.12, -0.218, 0.0]
    axis_B: [0.0, 0.0, -1.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
  - name: t6_front_left_vertical
    body: bluerov2
    p_BoT_B: [0.12, 0.218, 0.0]
    axis_B: [0.0, 0.0, -1.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
  - name: t7_rear_right_vertical
    body: bluerov2
    p_BoT_B: [-0.12, -0.218, 0.0]
    axis_B: [0.0, 0.0, -1.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
  - name: t8_rear_left_vertical
    body: bluerov2
    p_BoT_B: [-0.12, 0.218, 0.0]
    axis_B: [0.0, 0.0, -1.0]
    max_forward: 51.44
    max_reverse: 39.91
    time_constant: 0.1
    moment_ratio: 0.0
current:
  mean_W: [0.2, 0.1, 0.0]
  time_constant: 20.0
  stddev: [0.03, 0.03, 0.0]
  max_deviation: [.inf, .inf, .inf]
  sample_period: 0.1
disturbance:
  frame: world
  body: bluerov2
  p_BoQ_B: [0.0, 0.0, 0.0]
  wrench: [2.0, 1.0, 0.0, 0.0, 0.0, 0.05]
sensors:
  dynamics_enabled: true
  noise_enabled: true
  time_constant_q: 0.01
  time_constant_v: 0.01
  attitude_std: 0.001
  position_std: 0.001
  joint_angle_std: 0.0001
  angular_rate_std: 0.002
  linear_rate_std: 0.002
  joint_rate_std: 0.001
  noise_std_q: []
  noise_std_v: []
  sample_period: 0.01
  time_constants_q: []
  time_constants_v: []
open_loop:
  thruster_command: wrench
  wrench_B: [20.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  thrust: []
  joint_torques: []
initial:
  p_WBo: [0.0, 0.0, 0.0]
  rpy_WB: [0.0, 0.0, 0.0]
  twist_B: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  joint_positions: [3.141592653589793, 2.87275742, 2.60310237, 0.0]
  joint_velocities: []
controller:
  period: 0.01
  task: pose
  Kc: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  Lambda: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
  Gamma: [2.0, 2.0, 2.0, 0.002, 0.002, 0.002]
  uncertainty: 0.8
  uncertainty_factors: {}
  fuzzy:
    Ke: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]
    Kd: [3.3333333333333335, 3.3333333333333335, 3.3333333333333335, 3.3333333333333335,
      3.3333333333333335, 3.3333333333333335]
    K1: [0.3, 0.3, 0.3, 0.3, 0.3, 0.3]
    K2: [0.9, 0.9, 0.9, 0.9, 0.9, 0.9]
    integral_limit: 20.0
  lpid:
    KP: [200.0, 200.0, 200.0, 0.05, 0.05, 0.05]
    KI: [200.0, 200.0, 200.0, 0.05, 0.05, 0.05]
    KD: [24.0, 24.0, 24.0, 0.006, 0.006, 0.006]
    integral_limit: 1.0
  nlpid:
    KP: [3.4, 3.4, 3.4, 3.4, 3.4, 3.4]
    KI: [4.0, 4.0, 4.0, 4.0, 4.0, 4.0]
    KD: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    integral_limit: 1.0
  estimator:
    enabled: true
    s_coupling: 0.0
    initial_range: 1.0
    orientation_initial_range: 0.0001
  posture:
    attitude_kp: [4.0, 4.0, 4.0]
    attitude_kd: [4.0, 4.0, 4.0]
    attitude_ki: [2.0, 2.0, 2.0]
    joint_kp: [4.0]
    joint_kd: [4.0]
    joint_ki: [2.0]
    integral_limit: 1.0
  trajectory:
    start_W: []
    segments:
    - kind: hold
      duration: 2.0
      to: []
      center: []
      normal: [0.0, 0.0, 1.0]
      angle_deg: 90.0
      rise: 0.0
      time_law: quintic
    - kind: step
      duration: 10.0
      to: [0.6, 0.0, 0.0]
      center: []
      normal: [0.0, 0.0, 1.0]
      angle_deg: 90.0
      rise: 0.0
      time_law: quintic
    - kind: arc
      duration: 10.0
      to: []
      center: [0.6, 0.3, 0.0]
      normal: [0.0, 0.0, 1.0]
      angle_deg: 90.0
      rise: 0.0
      time_law: quintic
    - kind: arc
      duration: 12.0
      to: []
      center: [1.2, 0.3, 0.0]
      normal: [0.0, 0.0, 1.0]
      angle_deg: -90.0
      rise: -0.3
      time_law: quintic
    - kind: step
      duration: 14.0
      to: [0.0, 0.6, -0.3]
      center: []
      normal: [0.0, 0.0, 1.0]
      angle_deg: 90.0
      rise: 0.0
      time_law: quintic
    - kind: step
      duration: 12.0
      to: [0.0, 0.0, 0.0]
      center: []
      normal: [0.0, 0.0, 1.0]
      angle_deg: 90.0
      rise: 0.0
      time_law: quintic
  implementation: fused
simulator:
  integration_scheme: runge_kutta3
  max_step_size: 0.01
  accuracy: 0.0001
  use_error_control: false
  start_time: 0.0
  target_realtime_rate: 0.0
  publish_every_time_step: false
montecarlo:
  runs: 100
  uncertainty_factor:
    low: 0.7
    high: 1.3
  current_speed:
    low: 0.0
    high: 0.4
  current_direction_deg:
    low: 0.0
    high: 360.0
  disturbance_scale:
    low: 0.5
    high: 1.5
  randomize_seed: true
  tie_restoring_to_mass: true
batch:
  workers: 0
  scheduler: ''
