seed: 14
total_steps: 24000
device: cpu
threads: 1
resume: auto
init_from: ${hydra:sweep.dir}/navigator/smooth_select/nav_smooth/seed${seed}/weights.pt
deterministic: false
matmul_precision: highest
checkpoint_every: 5000
eval:
  every: 3000
  episodes: 100
  seed: 1000000
  goal_distance: null
  keep_weights: true
logging:
  tensorboard: true
  progress: false
  log_every: 1000
curriculum:
  goal_distance_max: []
  n_obstacles: []
  promote_at: 0.8
  window: 50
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
  enabled: false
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
    mode: eq4_8_smooth
    distance_weight: 1.0
    terminal_reward: 10000.0
    action_weight: 0.0
    smoothness_weight: 0.02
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
    tight_fraction: 0.25
    tight_margin: 0.05
    tight_max_draws: 5000
    n_obstacles: 10
    restaurant_size:
    - 10.0
    - 8.0
    randomize_layout: true
    wall_thickness: 0.2
agent:
  hidden:
  - 512
  - 256
  - 128
  actor_lr: 3.0e-05
  critic_lr: 3.0e-05
  alpha_lr: 3.0e-05
  gamma: 0.995
  tau: 0.005
  reward_scale: 1.0
  batch_size: 128
  buffer_size: 50000
  learning_starts: 1000
  train_freq: 1
  gradient_steps: 1
  init_alpha: 1.0
  target_entropy: null
  autotune_alpha: true
  n_critics: 2
  actor_average: 0.0
