controller:
- sac_astar_shield
episodes: 100
seed: 2000000
scenario: same_room
min_distance: 8.0
checkpoint: /work/main/results/navigator/bench_smooth_select_via05_mapped/seed4/actor.npz
out: /work/main/results/navigator/bench_smooth_select_shield_sample_via05_mapped/seed4
figures: false
figure_episodes: 2
workers: 2
only: null
navigator:
  resolution: 0.05
  map_size:
  - 24.0
  - 24.0
  via_spacing: 0.5
  reach_radius: 0.25
  check_every: 5
  margin: 0.05
  inflation_radius: 0.6
  cost_scaling: 5.0
  graded_cost: true
  cost_weight: 2.0
  retry_min_steps: 1
  retry_max_steps: 32
  lookahead: 0.0
  bounds:
  - 0.0
  - 0.0
  - 12.0
  - 6.0
  relaxed_margin: 0.0
  hit_probability: 0.7
  miss_probability: 0.45
dwa:
  max_speed: null
  min_speed: 0.0
  max_yaw_rate: null
  accel: 0.5
  yaw_accel: 3.0
  v_samples: 11
  omega_samples: 21
  horizon: 1.5
  sim_dt: 0.1
  footprint: circle
  safety_margin: 0.03
  lookahead: 1.0
  goal_tolerance: 0.1
  goal_weight: 1.0
  heading_weight: 0.4
  path_weight: 0.6
  clearance_weight: 0.5
  clearance_scale: 0.3
  speed_weight: 0.3
  local_resolution: 0.05
  local_size: 4.0
pure_pursuit:
  lookahead: 0.5
  max_speed: null
  min_speed: 0.03
  max_yaw_rate: null
  rotate_threshold: 1.0471975511965976
  rotate_gain: 2.0
  slow_radius: 0.6
  goal_tolerance: 0.05
shield:
  horizon: 1.0
  sim_dt: 0.1
  safety_margin: 0.03
  footprint: rectangle
  wheel_samples: 11
  predict_moving: false
  moving_horizon: null
  moving_margin: null
  tracking:
    gap: 0.15
    max_width: 0.6
    min_speed: 0.1
    max_speed: 2.0
    min_points: 3
    confirm: 1
    agree: 0.3
recovery:
  patience: 10.0
  min_progress: 0.5
  handover: 5.0
  fallback: sample
  seed: 0
selection:
  candidates: 0
  seed: 0
  critic: null
env:
  world: two_rooms
  control_hz: 5.0
  physics_hz: 60.0
  robot:
    length: 0.266
    width: 0.23
    wheel_radius: 0.055
    track_width: 0.23
    slip_factor: 1.5
    max_wheel_speed: 5.0
    mass: 3.0
    max_traction_force: 20.0
    max_traction_torque: 2.0
  lidar:
    n_rays: 360
    range_min: 0.15
    range_max: 8.0
    n_bins: 18
    noise_std: 0.0
    dropout_prob: 0.0
  observation:
    orientation: sincos
    encoders: previous_action
    goal_frame: robot
    lidar: true
    frame_stack: 4
    scale: false
    motion: false
  action:
    mode: coupled
    headroom: 1.0
    slow_clearance: 0.0
    slow_min_scale: 0.25
    slow_mode: both
  reward:
    mode: eq4_8
    distance_weight: 1.0
    terminal_reward: 10000.0
    action_weight: 1.0
    smoothness_weight: 1.0
    turn_weight: 0.0
    collision_weight: 1.0
    front_back_a: 5.0
    front_back_b: 4.0
    side_a: 2.0
    side_b: 8.0
    front_back_half_angle_deg: 30.0
    collision_reward: -1000.0
    collision_mode: fixed
    discount: 0.995
    via_point_reward: null
    contact_reward: -100.0
  pedestrians:
    count: null
    model: random_walk
    radius: 0.2
    speed_range:
    - 0.2
    - 0.8
    update_hz: 10.0
    mean_hold_time: 2.0
    relaxation_time: 0.5
    ped_strength: 2.1
    ped_range: 0.3
    obstacle_strength: 10.0
    obstacle_range: 0.2
    fov_weight: 0.5
    avoid_robot: true
  task:
    goal_tolerance: 0.3
    goal_distance:
    - 1.0
    - .inf
    start_clearance: 0.15
    max_episode_steps: 800
    terminate_on_collision: true
    via_point_spacing: 0.0
    via_point_reach: 0.5
    via_point_distance: target
  map:
    arena_size:
    - 8.0
    - 8.0
    two_rooms_size:
    - 12.0
    - 6.0
    door_width: 0.8
    door_width_range: null
    tight_fraction: 0.0
    tight_margin: 0.05
    tight_max_draws: 5000
    n_obstacles: 10
    restaurant_size:
    - 10.0
    - 8.0
    randomize_layout: true
    wall_thickness: 0.2
