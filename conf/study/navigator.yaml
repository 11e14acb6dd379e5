# The navigator study (issue "a learned navigator that beats the classic baselines"): each lever
# of docs/training.md against the thesis's 5 Hz policy over 3 seeds, then every policy on the
# navigation benchmark (sac and sac_astar against dwa_astar and pure_pursuit_astar, same episodes).
#   python -m sacnav.study navigator --dry-run
#   python -m sacnav.study navigator --claims collision_discounted,bench_collision_discounted
# The baseline arm is the thesis study's (results/thesis/claim3/action_freq_5hz): it is
# read, never trained here. Budgets: the thesis's 80,000 steps, fixed before any result.
name: navigator
report: docs/navigator.md   # written by every run of the study and by --report-only
title: "The learned navigator: each lever against the thesis policy"
# Training levers run seeds 0-2 (each claim says so); the thesis's own policies exist for seeds
# 0-4 (results/thesis), so their benchmark claims at the best deployment settings use all five.
# Seeds 5-6 exist for the claims that name them (the weight average against the online actor),
# 7-8 for the smooth runs whose chosen policies make the third three-policy ensemble, 9-14 for
# the fourth and fifth (and more groups of three for benchmarks/best_of_runs.py).
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
default_seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 100
  seed: 1000000
# Levers in the order the failure analysis ranks them (docs/benchmarks.md: sac_astar's long-range
# failures are collisions at short range and hovering), so a study run over several sittings
# answers the likeliest first.
order: [planner_in_loop, goal_4m, budget_500k, planner_in_loop_path, planner_in_loop_path_1m, planner_in_loop_1m, smooth, collision_discounted, curriculum, frame_stack1, obs_scaled, smooth_scaled,
        bench_thesis, bench_planner_in_loop, bench_planner_in_loop_path, bench_thesis_via1m, bench_thesis_via05, bench_goal_4m_via1m,
        bench_planner_in_loop_path_via1m, bench_planner_in_loop_path_1m, bench_planner_in_loop_1m, bench_smooth_via05, bench_smooth, bench_goal_4m, bench_collision_discounted, bench_curriculum_via05,
        bench_frame_stack1_via05, bench_obs_scaled_via05, restaurant_social,
        bench_restaurant_thesis, bench_restaurant_thesis_sf, bench_restaurant_social, bench_restaurant_social_sf,
        bench_restaurant_thesis_via05, bench_restaurant_thesis_sf_via05, bench_planner_in_loop_1m_via05,
        bench_collision_discounted_via05, bench_goal_4m_via05, bench_budget_500k_select_via05_mapped, bench_budget_500k_confirm_via05_mapped, bench_budget_500k_held_out_via05_mapped,
        restaurant_goal_4m, bench_restaurant_goal_4m_via05, bench_restaurant_goal_4m_sf_via05,
        bench_thesis_shield_via05, bench_restaurant_thesis_shield_via05, bench_restaurant_thesis_shield_sf_via05,
        bench_thesis_shield_recovery_via05, bench_restaurant_thesis_predict_via05, bench_restaurant_thesis_predict_sf_via05,
        bench_restaurant_thesis_hybrid_via05, bench_restaurant_thesis_hybrid_sf_via05, bench_thesis_hybrid_via05, bench_smooth_hybrid_via05,
        bench_obs_scaled_hybrid_via05, bench_obs_scaled, bench_smooth_scaled_via05, bench_smooth_scaled_hybrid_via05,
        bench_restaurant_social_hybrid_via05, bench_restaurant_social_hybrid_sf_via05,
        headroom, restaurant_headroom, bench_headroom_via05,
        bench_restaurant_headroom_hybrid_via05, bench_restaurant_headroom_hybrid_sf_via05,
        motion, restaurant_motion, bench_restaurant_motion_hybrid_via05, bench_restaurant_motion_hybrid_sf_via05,
        restaurant_smooth, bench_restaurant_smooth_hybrid_via05, bench_restaurant_smooth_hybrid_sf_via05,
        restaurant_turn, bench_restaurant_turn_hybrid_via05, bench_restaurant_turn_hybrid_sf_via05,
        bench_restaurant_thesis_berth_via05, bench_restaurant_thesis_berth_sf_via05, bench_thesis_berth_via05,
        bench_restaurant_thesis_hybrid_dwa_shield_via05, bench_restaurant_thesis_hybrid_dwa_shield_sf_via05,
        bench_restaurant_thesis_berth_400, bench_restaurant_thesis_hybrid_400,
        restaurant_shielded, bench_restaurant_shielded_hybrid_via05, bench_restaurant_shielded_hybrid_sf_via05,
        restaurant_obs_scaled, bench_restaurant_obs_scaled_hybrid_via05, bench_restaurant_obs_scaled_hybrid_sf_via05,
        bench_obs_scaled_via05_sample, bench_smooth_via05_sample, bench_thesis_via05_sample,
        bench_restaurant_social_via05, bench_restaurant_social_sf_via05,
        bench_smooth_via05_critic, bench_obs_scaled_via05_critic,
        bench_restaurant_social_via05_critic, bench_restaurant_social_sf_via05_critic,
        curriculum_smooth, bench_curriculum_smooth_via05,
        bench_smooth_via05_critic_bounded, bench_smooth_via05_bounded, bench_curriculum_smooth_via05_bounded,
        bench_curriculum_via05_bounded, bench_obs_scaled_via05_bounded,
        smooth_narrow_door, bench_smooth_narrow_door_via05_bounded, bench_smooth_narrow_door_via05,
        smooth_finetune, bench_smooth_finetune_via05_bounded, bench_smooth_finetune_narrow_door_via05_bounded,
        smooth_finetune_via05, bench_smooth_finetune_via05_via05_bounded,
        smooth_select, bench_smooth_select_via05_bounded, bench_smooth_select_held_out_via05_bounded,
        restaurant_social_select, bench_restaurant_social_select, bench_restaurant_social_select_held_out,
        bench_restaurant_social_select_sf, bench_restaurant_social_select_held_out_sf,
        bench_smooth_select_via05_mapped, smooth_slow, bench_smooth_slow_select_via05_mapped,
        bench_obs_scaled_via05_mapped, bench_curriculum_via05_mapped, bench_thesis_via05_mapped,
        bench_smooth_select_held_out_via05_mapped, smooth_average, bench_smooth_average_select_via05_mapped,
        bench_smooth_average_held_out_via05_mapped, smooth_bins36, bench_smooth_bins36_select_via05_mapped,
        bench_smooth_bins36_confirm_via05_mapped, smooth_slow_forward, bench_smooth_slow_forward_select_via05_mapped,
        bench_smooth_ensemble_via05_mapped, smooth_tight, bench_smooth_tight_select_via05_mapped,
        bench_smooth_tight_snapshot_via05_mapped, bench_smooth_snapshot_via05_mapped,
        bench_smooth_tight_ensemble_via05_mapped, smooth_finetune_tight, bench_smooth_start_via05_mapped,
        bench_smooth_finetune_low_lr_select_via05_mapped, bench_smooth_finetune_tight_select_via05_mapped,
        smooth_finetune_clearance, bench_smooth_finetune_clearance_select_via05_mapped,
        bench_smooth_select_hybrid_via05_mapped, bench_smooth_select_shield_via05_mapped,
        bench_smooth_select_shield_sample_via05_mapped, smooth_select_finetune_tight,
        bench_smooth_select_finetune_tight_select_via05_mapped]
# What every benchmark claim shares (a claim's `template:`; its own keys win): the controllers,
# the test sets and the target's contrast.
templates:
  two_rooms_bench:
    thesis: sac_astar at or above dwa_astar (the target)
    kind: evaluate
    seeds: [0, 1, 2]
    controllers: [sac, sac_astar]
    scenarios: [long_range, standard, same_room]
    contrasts:
      - &plain_vs_dwa {better: sac_astar, worse: dwa_astar, label: sac_astar - dwa_astar,
                       metrics: [success_rate, collision_rate]}
  # The deployment setting that did most for the thesis policy (docs/benchmarks.md): levers are
  # benchmarked there, against the references of bench_thesis_via05.
  two_rooms_bench_via05:
    template: two_rooms_bench
    world: two_rooms, via-points 0.5 m apart
    references_from: bench_thesis_via05
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  # A lever's policies at the thesis's 4 m via-points: against dwa_astar and the thesis's policies
  # on the references and episodes of bench_thesis.
  two_rooms_lever_bench:
    template: two_rooms_bench
    world: two_rooms
    references_from: bench_thesis
    overrides: [env=two_rooms, episodes=100]
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_thesis/sac_astar, label: lever - thesis policies (sac_astar),
         metrics: [success_rate, collision_rate, spl]}
  # A lever's policies there: against dwa_astar, and against the thesis's five policies on the same
  # episodes, with A* via-points and alone (Welch over the policies).
  two_rooms_lever_bench_via05:
    template: two_rooms_bench_via05
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_thesis_via05/sac_astar, label: lever - thesis policies (sac_astar),
         metrics: [success_rate, collision_rate, spl]}
      - {better: sac, worse: bench_thesis_via05/sac, label: lever - thesis policies (alone),
         metrics: [success_rate, collision_rate]}
  # The hybrid in two_rooms: the filter predicting people over 2 s and the DWA recovery, with the
  # settings conf/deploy/hybrid.yaml ships.
  two_rooms_hybrid_bench:
    template: two_rooms_bench_via05
    thesis: "the hybrid (filter predicting people, DWA recovery) at or above dwa_astar (the target, by a hybrid)"
    world: two_rooms, via-points 0.5 m apart, hybrid
    controllers: [sac_astar_shield]
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0, recovery.patience=10.0,
                           recovery.min_progress=0.5, recovery.handover=5.0]
    contrasts:
      # SPL too: where the hybrids are level in success, path efficiency is what tells them apart.
      - &two_rooms_hybrid_vs_dwa {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
                                  metrics: [success_rate, collision_rate, spl]}
  # A lever's two_rooms policies in the hybrid: against dwa_astar, and against the thesis's five
  # policies in the same hybrid on the same episodes (Welch over the policies). The hybrid is where
  # a lever has to beat the thesis's policy to be the one deployed.
  two_rooms_lever_hybrid_bench:
    template: two_rooms_hybrid_bench
    contrasts:
      - *two_rooms_hybrid_vs_dwa
      - &hybrid_lever_vs_thesis {better: sac_astar_shield, worse: bench_thesis_hybrid_via05/sac_astar_shield,
                                 label: lever - thesis policies in the hybrid, metrics: [success_rate, collision_rate, spl]}
  # sac_astar with the policy's own recovery (docs/benchmarks.md, "where the obs_scaled policies
  # fail"): when the A* path left has not shrunk by 0.5 m in 10 s, 5 s of actions drawn from the
  # policy's Gaussian, as in training, instead of its mean; the hybrid's monitor settings, fixed
  # before any run. No classic controller drives, no filter.
  two_rooms_sample_recovery_bench:
    template: two_rooms_bench_via05
    thesis: "sac_astar with sampled actions when stuck at or above dwa_astar (the target)"
    world: two_rooms, via-points 0.5 m apart, sampled when stuck
    controllers: [sac_astar]
    controller_overrides: [recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0,
                           recovery.fallback=sample]
  # The policy proposes, its critics choose (selection.*: the mean and 16 draws from its Gaussian,
  # the best by min Q); the critics are read from each run's weights.pt. 16 was the pilot's count
  # (docs/benchmarks.md), fixed before these runs.
  restaurant_critic_selection_bench:
    template: restaurant_bench
    thesis: "sac_astar with its critics choosing its command ahead of dwa_astar in success and in pedestrian collisions (the target)"
    controllers: [sac_astar]
    controller_overrides: [selection.candidates=16]
    critic: weights.pt
  two_rooms_critic_selection_bench:
    template: two_rooms_bench_via05
    thesis: "sac_astar with its critics choosing its command at or above dwa_astar (the target)"
    world: two_rooms, via-points 0.5 m apart, the critics choosing
    controllers: [sac_astar]
    controller_overrides: [selection.candidates=16]
    critic: weights.pt
  # The navigator's own failures closed (docs/evaluation.md): the map bounded by the building's
  # walls, so A* cannot route outside through a stretch of wall not yet seen, and a second A*
  # call at the bare circumscribed radius where the 5 cm margin shuts the only way. Every
  # controller runs on this navigator, the references too; the policy alone is not re-run.
  two_rooms_bench_via05_bounded:
    template: two_rooms_bench
    world: two_rooms, via-points 0.5 m apart, A* bounded by the walls, relaxed margin
    controllers: [sac_astar]
    references_from: bench_smooth_via05_critic_bounded
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25,
                "navigator.bounds=[0,0,12,6]", navigator.relaxed_margin=0.0]
  # The bounded navigator whose grid a grazing ray no longer erases: p_miss 0.45 instead of 0.4
  # (navigator.miss_probability; one crossing no longer clears a cell one ray hit), chosen on 100
  # long-range validation episodes (seed 3,000,000 on) among 0.40 / 0.45 / 0.47 before the test sets.
  two_rooms_bench_via05_mapped:
    template: two_rooms_bench_via05_bounded
    world: two_rooms, via-points 0.5 m apart, A* bounded by the walls, relaxed margin, grid miss probability 0.45
    references_from: bench_smooth_select_via05_mapped
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25,
                "navigator.bounds=[0,0,12,6]", navigator.relaxed_margin=0.0, navigator.miss_probability=0.45]
  two_rooms_critic_selection_bench_bounded:
    template: two_rooms_bench_via05_bounded
    thesis: "sac_astar with its critics choosing its command at or above dwa_astar (the target)"
    world: two_rooms, via-points 0.5 m apart, A* bounded by the walls, relaxed margin, the critics choosing
    controller_overrides: [selection.candidates=16]
    critic: weights.pt
  restaurant_bench:
    thesis: sac_astar ahead of dwa_astar in success and in pedestrian collisions (the target)
    kind: evaluate
    seeds: [0, 1, 2]
    controllers: [sac, sac_astar]
    scenarios: [standard]
    contrasts:
      - &restaurant_plain_vs_dwa {better: sac_astar, worse: dwa_astar, label: sac_astar - dwa_astar,
                                  metrics: [success_rate, collision_pedestrian_rate, collision_rate]}
  # The hybrid (+deploy=hybrid: the filter predicting people over 2 s, the DWA recovery, 0.5 m
  # via-points) in the restaurant, against the references of bench_restaurant_thesis(_sf)_via05.
  restaurant_hybrid_bench:
    template: restaurant_bench
    thesis: the hybrid (filter predicting people, DWA recovery) ahead of dwa_astar in success and in pedestrian collisions
    controllers: [sac_astar_shield]
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0, recovery.patience=10.0,
                           recovery.min_progress=0.5, recovery.handover=5.0]
    contrasts:
      - &hybrid_vs_dwa {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
    references_from: bench_restaurant_thesis_via05
    overrides: [env=restaurant, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  restaurant_hybrid_bench_sf:
    template: restaurant_hybrid_bench
    references_from: bench_restaurant_thesis_sf_via05
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100, navigator.via_spacing=0.5,
                navigator.reach_radius=0.25]
  # A lever's restaurant policies in the hybrid: against dwa_astar, and against the thesis's five
  # policies in the same hybrid on the same episodes (Welch over the policies).
  restaurant_lever_hybrid_bench:
    template: restaurant_hybrid_bench
    contrasts:
      - *hybrid_vs_dwa
      - {better: sac_astar_shield, worse: bench_restaurant_thesis_hybrid_via05/sac_astar_shield,
         label: lever - thesis policies in the hybrid, metrics: [success_rate, collision_pedestrian_rate, spl]}
  restaurant_lever_hybrid_bench_sf:
    template: restaurant_hybrid_bench_sf
    contrasts:
      - *hybrid_vs_dwa
      - {better: sac_astar_shield, worse: bench_restaurant_thesis_hybrid_sf_via05/sac_astar_shield,
         label: lever - thesis policies in the hybrid, metrics: [success_rate, collision_pedestrian_rate, spl]}
claims:
  collision_discounted:
    title: a crash costs at least hovering for ever
    thesis: ours (the collision penalty consistent with the discount; docs/training.md)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_collision_discounted]
    contrasts:
      - {better: nav_collision_discounted, worse: thesis:claim3/action_freq_5hz, label: discounted - fixed penalty}
  goal_4m:
    title: training goals 1 to 4 m away, as the via-points
    thesis: ours (train on what it is deployed on)
    world: two_rooms, 5 Hz
    budget: 80000
    # Seeds 3-4 added on 2026-12-17, after seeds 0-2 gave the most even benchmark at 0.5 m
    # via-points (bench_goal_4m_via05): they test that out of sample. The verdicts over all five
    # still include the three that prompted them; read seeds 3-4 on their own as well.
    seeds: [0, 1, 2, 3, 4]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_goal_4m]
    contrasts:
      - {better: nav_goal_4m, worse: thesis:claim3/action_freq_5hz, label: goals <= 4 m - anywhere}
  planner_in_loop:
    title: the planner in the loop during training
    thesis: ours (true-map A* via-points as the training goals)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_planner_in_loop]
    contrasts:
      - {better: nav_planner_in_loop, worse: thesis:claim3/action_freq_5hz, label: via-points - goals}
  planner_in_loop_path:
    title: the planner in the loop, rewarded on the distance left along the plan
    thesis: >-
      ours (planner_in_loop pays the terminal reward at every via-point; its first seed learned to
      crash: 0.58 collisions alone and 19 of 20 under sac_astar on long-range episodes)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_planner_in_loop_path]
    contrasts:
      - {better: nav_planner_in_loop_path, worse: thesis:claim3/action_freq_5hz, label: path distance - goals}
  planner_in_loop_path_1m:
    title: the planner in the loop with via-points 1 m apart, as deployed with navigator.via_spacing=1.0
    thesis: >-
      ours (sac_astar's long-range timeouts vanish with via-points 1 m apart instead of 4 m; train on
      that spacing, rewarded on the distance left along the plan)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_planner_in_loop_path_1m]
    contrasts:
      - {better: nav_planner_in_loop_path_1m, worse: thesis:claim3/action_freq_5hz, label: 1 m via-points - goals}
  planner_in_loop_1m:
    title: the planner in the loop with via-points 1 m apart, each paying the value its distance jump costs
    thesis: >-
      ours (charged on the distance to the current via-point, which the policy observes; a switch
      pays distance_weight * spacing / (1 - gamma) = 200, neither the terminal reward nor nothing)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_planner_in_loop_1m]
    contrasts:
      - {better: nav_planner_in_loop_1m, worse: thesis:claim3/action_freq_5hz, label: 1 m via-points paid - goals}
  smooth:
    title: a smoothness penalty against bang-bang wheel commands
    thesis: ours (eq. 4.8 leaves flipping the wheel speeds free; conf/reward/eq4_8_smooth.yaml)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_smooth]
    contrasts:
      - {better: nav_smooth, worse: thesis:claim3/action_freq_5hz, label: smoothness penalty - none}
  curriculum:
    title: staged training, easy goals and few obstacles first
    thesis: ours (arena-rosnav's staged training; the evaluation measures the full task)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_curriculum]
    contrasts:
      - {better: nav_curriculum, worse: thesis:claim3/action_freq_5hz, label: stages - full task}
  frame_stack1:
    title: one frame instead of four
    thesis: ours (a Jackal benchmark found stacking hurt a static-world MLP)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_frame_stack1]
    contrasts:
      - {better: nav_frame_stack1, worse: thesis:claim3/action_freq_5hz, label: 1 frame - 4 frames, direction: none}
  obs_scaled:
    title: observations of order one
    thesis: ours (goal and bins in lidar ranges, wheel speeds in limits)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_obs_scaled]
    contrasts:
      - {better: nav_obs_scaled, worse: thesis:claim3/action_freq_5hz, label: scaled - metres}
  # The two levers measured alone first (3 seeds each), then together: smooth is the first to beat
  # the thesis's policies where they are deployed (SPL in the hybrid), obs_scaled the most even
  # alone and the earliest learner (docs/training.md).
  smooth_scaled:
    title: the smoothness penalty and observations of order one together
    thesis: ours (the two levers that did best alone, combined)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, smooth/nav_smooth, obs_scaled/nav_obs_scaled, nav_smooth_scaled]
    contrasts:
      - {better: nav_smooth_scaled, worse: thesis:claim3/action_freq_5hz, label: both - neither}
      - {better: nav_smooth_scaled, worse: smooth/nav_smooth, label: both - smooth alone}
      - {better: nav_smooth_scaled, worse: obs_scaled/nav_obs_scaled, label: both - scaled alone}
  # The curriculum (the one lever ahead of the thesis on held-out layouts, but colliding more) with
  # the smoothness penalty (the closest to dwa_astar under sac_astar), each measured alone first.
  curriculum_smooth:
    title: staged training with the smoothness penalty
    thesis: ours (the held-out winner and the deployment winner, combined)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, curriculum/nav_curriculum, smooth/nav_smooth, nav_curriculum_smooth]
    contrasts:
      - {better: nav_curriculum_smooth, worse: thesis:claim3/action_freq_5hz, label: both - neither}
      - {better: nav_curriculum_smooth, worse: curriculum/nav_curriculum, label: both - curriculum alone}
      - {better: nav_curriculum_smooth, worse: smooth/nav_smooth, label: both - smooth alone}
  # The learned policies' last failures on the bounded navigator are tight gaps by the door,
  # which training layouts almost never make (benchmarks/shut_gaps.py: 0.6 % of resets; 9 % with
  # doors of 0.4-0.8 m). On the smooth policies, the deployment winner so far.
  smooth_narrow_door:
    title: training doors 0.4 to 0.8 m wide, with the smoothness penalty
    thesis: ours (the policy learns the tight passages it fails at when deployed)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [smooth/nav_smooth, nav_smooth_narrow_door]
    contrasts:
      - {better: nav_smooth_narrow_door, worse: smooth/nav_smooth, label: narrow doors - fixed door}
  # Narrow doors from scratch hurt (smooth_narrow_door); the same layouts as a fine-tune of the
  # smooth policies, against the same fine-tune on the fixed door (so extra steps are not the lever).
  smooth_finetune:
    title: the smooth policies fine-tuned 24,000 steps on doors 0.4 to 0.8 m wide, against the fixed door
    thesis: ours (a policy that drives the fixed door learns the tight passages it fails at when deployed)
    world: two_rooms, 5 Hz
    budget: 24000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [nav_smooth_finetune, nav_smooth_finetune_narrow_door]
    starts_from: {nav_smooth_finetune: smooth/nav_smooth, nav_smooth_finetune_narrow_door: smooth/nav_smooth}
    contrasts:
      - {better: nav_smooth_finetune_narrow_door, worse: nav_smooth_finetune, label: narrow doors - fixed door (fine-tune)}
  # Train on what it is deployed on, as a fine-tune: the planner in the loop at the 0.5 m
  # via-points of the deployment benches, against the same steps on goals alone.
  smooth_finetune_via05:
    title: the smooth policies fine-tuned 24,000 steps on A* via-points 0.5 m apart, against goals alone
    thesis: ours (the policy learns to follow the via-points it is deployed on, tight gaps included)
    world: two_rooms, 5 Hz
    budget: 24000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [smooth_finetune/nav_smooth_finetune, nav_smooth_finetune_via05]
    starts_from: {nav_smooth_finetune_via05: smooth/nav_smooth}
    contrasts:
      - {better: nav_smooth_finetune_via05, worse: smooth_finetune/nav_smooth_finetune, label: via-points 0.5 m - goals (fine-tune)}
  # The held-out policy-alone score picks the checkpoint, but it does not rank deployed policies
  # (the fine-tunes' last checkpoints beat their best held-out ones under sac_astar). The smooth
  # lever again, every milestone's networks kept (eval.keep_weights), so a benchmark claim can
  # choose among them by the deployed score on validation episodes.
  smooth_select:
    title: the smooth lever trained again with the networks of 8 milestones kept
    thesis: ours (the same training as smooth, 10,000-step milestones; the selection is the lever)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]  # 7-8: the third ensemble's members; 9-14 the fourth and fifth (bench_smooth_ensemble_via05_mapped, benchmarks/best_of_runs.py)
    milestones: 8
    arms: [nav_smooth]
    contrasts: []  # the same runs as smooth's (no lever), compared by their benches
    note: "The same training as the smooth lever's, episode for episode: train.csv matches smooth's
      in every column but the wall time (`diff <(cut -d, -f1-10 results/navigator/smooth/nav_smooth/seed0/train.csv)
      <(cut -d, -f1-10 results/navigator/smooth_select/nav_smooth/seed0/train.csv)`, each seed), and the
      held-out rows at the milestones both have are the same; evaluations in between change nothing
      (the held-out env and the deterministic policy draw no training random numbers)."
  # The tight passages the deployed smooth policies still fail at, which the classic controllers
  # thread at a crawl: the same training with the command slowed near obstacles, milestones kept
  # for the deployed-score choice.
  smooth_slow:
    title: the smooth lever with the wheel command slowed near obstacles
    thesis: ours (at 5 Hz a step at top speed is as long as the planner's margin; slower near obstacles, finer control there)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 8
    arms: [smooth_select/nav_smooth, nav_smooth_slow]
    contrasts:
      - {better: nav_smooth_slow, worse: smooth_select/nav_smooth, label: slowed near obstacles - not}
  # The restaurant lever closest to dwa_astar with plain sac_astar (restaurant_social), trained
  # again with every milestone's networks kept, for the benches below to choose by deployed score.
  # The deployed score of the smooth policies swings between neighbouring milestones (seed 0:
  # 0.96 at 60k, 0.68 at 70k; seed 3: 0.12 at 60k, 0.92 at 70k) and one run in five never gets
  # far (seed 4). The same training, deploying a running average of the actor's weights.
  smooth_average:
    title: the smooth lever deploying a running average of its actor's weights
    thesis: ours (the same runs as smooth_select, random number for random number; averaged weights steady the deployed policy)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2, 3, 4, 5, 6]
    milestones: 8
    arms: [smooth_select/nav_smooth, nav_smooth_average]
    contrasts:
      - {better: nav_smooth_average, worse: smooth_select/nav_smooth, label: averaged actor - online actor}
    note: "The online actor of these runs is smooth_select's: train.csv matches smooth_select's in
      every column but the wall time (`diff <(cut -d, -f1-10 results/navigator/smooth_select/nav_smooth/seed0/train.csv)
      <(cut -d, -f1-10 results/navigator/smooth_average/nav_smooth_average/seed0/train.csv)`), so
      each contrast is paired on the same training data; only the deployed weights differ."
  # The tight passages again, from the sensor side: the lidar pooled into 36 bins of 10 degrees
  # (the penalty's constants halved, so the sum over the bins charges what it did), 8 milestones
  # kept for the deployed-score choice.
  smooth_bins36:
    title: the smooth lever with the lidar pooled into 36 bins of 10 degrees
    thesis: ours (the tight passages by the door are a few cm wider than the chassis; a 20-degree bin blurs where the gap is)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2, 3, 4]
    milestones: 8
    arms: [smooth_select/nav_smooth, nav_smooth_bins36]
    contrasts:
      - {better: nav_smooth_bins36, worse: smooth_select/nav_smooth, label: 36 lidar bins - 18}
  # smooth_slow scaled both wheel speeds near obstacles and collided more (docs/training.md); the
  # same limit on the forward speed alone, the turn kept.
  smooth_slow_forward:
    title: the smooth lever with only the forward speed slowed near obstacles
    thesis: ours (smooth_slow also slowed the turn away from a wall; creep forward, turn at full rate)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 8
    arms: [smooth_select/nav_smooth, smooth_slow/nav_smooth_slow, nav_smooth_slow_forward]
    contrasts:
      - {better: nav_smooth_slow_forward, worse: smooth_select/nav_smooth, label: forward speed slowed near obstacles - not}
      - {better: nav_smooth_slow_forward, worse: smooth_slow/nav_smooth_slow, label: forward speed slowed - both wheels}
  # The passages the deployed smooth policies fail at, in every seed and in their ensembles: a
  # gap between furniture and the door frame that the planner's margin shuts. The same training
  # with a quarter of its layouts drawn among those, milestones kept for the deployed-score choice.
  smooth_tight:
    title: the smooth lever with a quarter of its training layouts drawn among the tight ones
    thesis: ours (train on the passages it fails; the test sets' layouts unchanged)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8]  # 3-8 added before any run ended (a faster machine): three ensembles
    milestones: 8
    arms: [smooth_select/nav_smooth, nav_smooth_tight]
    contrasts:
      - {better: nav_smooth_tight, worse: smooth_select/nav_smooth, label: tight layouts oversampled - not}
  # smooth_tight from scratch cost the rest of the task; the same tight quarter as a late stage
  # of the smooth runs (their best.pt, which for seed 0 is also its deployed choice), at a third
  # of the learning rate, against the same low-rate steps on plain layouts, 8 milestones kept for
  # the deployed-score choice. Rate, fraction and steps fixed before any run.
  smooth_finetune_tight:
    title: the smooth policies fine-tuned 24,000 steps at a third of the learning rate with a quarter of tight layouts, against plain layouts
    thesis: ours (a policy that drives the rest of the task learns the tight passages as a late stage)
    world: two_rooms, 5 Hz
    budget: 24000
    seeds: [0, 1, 2]
    milestones: 8
    arms: [nav_smooth_finetune_low_lr, nav_smooth_finetune_tight]
    starts_from: {nav_smooth_finetune_low_lr: smooth/nav_smooth, nav_smooth_finetune_tight: smooth/nav_smooth}
    contrasts:
      - {better: nav_smooth_finetune_tight, worse: nav_smooth_finetune_low_lr, label: tight layouts - plain (low-rate fine-tune)}
  # The good runs' last failures are contacts at corners and the door frame; a late stage at the
  # low rate (which by smooth_finetune_tight costs nothing) with the clearance penalty tripled.
  # Its control is smooth_finetune_tight's nav_smooth_finetune_low_lr (same starts, rate, steps),
  # compared through the benches. Weight fixed before any run.
  smooth_finetune_clearance:
    title: the smooth policies fine-tuned 24,000 steps at a third of the learning rate with the collision penalty (eq. 4.10) three times as heavy
    thesis: ours (a heavier clearance penalty as a late stage keeps good policies off corners and door frames)
    world: two_rooms, 5 Hz
    budget: 24000
    seeds: [0, 1, 2]
    milestones: 8
    arms: [nav_smooth_finetune_clearance]
    starts_from: {nav_smooth_finetune_clearance: smooth/nav_smooth}
    contrasts: []  # against the low-rate control and the start by its bench (same starts, paired by seed)
  # smooth_finetune_tight again from six more starts: on 1,200 validation episodes its three runs
  # failed 12 times against their start's 21 and the low-rate control's 25 (docs/training.md),
  # within the noise of three pairs. The smooth_select runs whose networks were on disk (seeds
  # 9-14, trained 2026-12-24), each from its best.pt (weights.pt written from it as RecordRun
  # writes it), the same preset, fixed before any run.
  smooth_select_finetune_tight:
    title: the smooth_select policies fine-tuned 24,000 steps at a third of the learning rate with a quarter of tight layouts
    thesis: ours (the tight late stage on six more starts)
    world: two_rooms, 5 Hz
    budget: 24000
    seeds: [9, 10, 11, 12, 13, 14]
    milestones: 8
    arms: [nav_smooth_finetune_tight]
    starts_from: {nav_smooth_finetune_tight: smooth_select/nav_smooth}
    contrasts: []  # against the start by its bench (same runs, paired by seed)
  restaurant_social_select:
    title: the restaurant among social-force people trained again with the networks of 8 milestones kept
    thesis: ours (restaurant_social's configuration, 7,000-step milestones; the selection is the lever)
    world: restaurant, social-force people, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 8
    arms: [nav_restaurant_social]
    starts_from: {nav_restaurant_social: thesis:claim3/action_freq_5hz}
    contrasts: []  # compared by their benches, each choice against the held-out one of the same runs
    note: "Not the same runs as restaurant_social's: those ran on a Zen 4 (AMD EPYC family 25 model 17),
      these on a Zen 3 (model 1), and among social-force people the floating point differs between
      the two from the first episode (train.csv returns differ in the third decimal at step 800),
      so these are new runs of the same configuration. Each bench therefore sets the deployed choice
      against the held-out choice (best.pt) of these runs."
  budget_500k:
    title: the best lever's configuration (nav_smooth) trained to 500,000 steps
    thesis: ours (the budget/benefit curve; published lidar-navigation MLPs went from 13 % at 100k transitions to 58 % at 500k)
    world: two_rooms, 5 Hz
    budget: 500000
    milestones: 10
    # One seed, one run alone with 2 torch threads: 7,118 s on a 2-core Zen 3 (AMD EPYC family 25
    # model 1, 2026-12-22, tests beside it for about 50 min of it), 10 held-out evaluations included;
    # the three benches about 14 min more. Start it early in a session: its snapshot (with the
    # replay buffer) stays out of git, so a run cut off with the machine starts again from step 0.
    # The smooth lever, not the thesis's configuration: the issue asks the curve of the best
    # configuration, and nav_smooth's policies are the best plain sac_astar ones (docs/training.md).
    seeds: [0]
    arms: [nav_smooth]
    contrasts: []  # a curve, no verdict: its benches compare it with the 80,000-step runs
  bench_thesis:
    template: two_rooms_bench
    title: the thesis's policy on the navigation benchmark
    world: two_rooms
    policies: thesis:claim3/action_freq_5hz
    references: [dwa_astar, pure_pursuit_astar]
    overrides: [env=two_rooms, episodes=100]
  bench_collision_discounted:
    template: two_rooms_bench
    title: the collision_discounted policy on the navigation benchmark
    world: two_rooms
    policies: collision_discounted/nav_collision_discounted
    references_from: bench_thesis
    overrides: [env=two_rooms, episodes=100]
  bench_planner_in_loop_path:
    template: two_rooms_bench
    title: the planner_in_loop_path policy on the navigation benchmark
    world: two_rooms
    policies: planner_in_loop_path/nav_planner_in_loop_path
    references_from: bench_thesis
    overrides: [env=two_rooms, episodes=100]
  bench_smooth_via05:
    template: two_rooms_lever_bench_via05
    title: the smooth policy with via-points 0.5 m apart, reached at 0.25 m
    policies: smooth/nav_smooth
  bench_smooth:
    template: two_rooms_lever_bench
    title: the smooth policy on the navigation benchmark (the thesis's 4 m via-points)
    policies: smooth/nav_smooth
  bench_obs_scaled:
    template: two_rooms_lever_bench
    title: the obs_scaled policy on the navigation benchmark (the thesis's 4 m via-points)
    policies: obs_scaled/nav_obs_scaled
  bench_goal_4m:
    template: two_rooms_bench
    title: the goal_4m policy on the navigation benchmark
    world: two_rooms
    policies: goal_4m/nav_goal_4m
    references_from: bench_thesis
    overrides: [env=two_rooms, episodes=100]
  bench_planner_in_loop:
    template: two_rooms_bench
    title: the planner_in_loop policy on the navigation benchmark
    world: two_rooms
    policies: planner_in_loop/nav_planner_in_loop
    references_from: bench_thesis
    overrides: [env=two_rooms, episodes=100]
  bench_thesis_via1m:
    template: two_rooms_bench
    title: the thesis's policy with via-points 1 m apart
    world: two_rooms, via-points 1 m apart
    policies: thesis:claim3/action_freq_5hz
    references: [dwa_astar, pure_pursuit_astar]
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=1.0]
  bench_thesis_via05:
    template: two_rooms_bench
    seeds: [0, 1, 2, 3, 4]  # the thesis policies of all five seeds
    title: the thesis's policy with via-points 0.5 m apart, reached at 0.25 m
    world: two_rooms, via-points 0.5 m apart
    policies: thesis:claim3/action_freq_5hz
    references: [dwa_astar, pure_pursuit_astar]
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  bench_goal_4m_via1m:
    template: two_rooms_bench
    title: the goal_4m policy with via-points 1 m apart
    world: two_rooms, via-points 1 m apart
    policies: goal_4m/nav_goal_4m
    references_from: bench_thesis_via1m
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=1.0]
  bench_planner_in_loop_path_via1m:
    template: two_rooms_bench
    title: the planner_in_loop_path policy with via-points 1 m apart
    world: two_rooms, via-points 1 m apart
    policies: planner_in_loop_path/nav_planner_in_loop_path
    references_from: bench_thesis_via1m
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=1.0]
  bench_planner_in_loop_path_1m:
    template: two_rooms_bench
    title: the planner_in_loop_path_1m policy with via-points 1 m apart, as trained
    world: two_rooms, via-points 1 m apart
    policies: planner_in_loop_path_1m/nav_planner_in_loop_path_1m
    references_from: bench_thesis_via1m
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=1.0]
  bench_planner_in_loop_1m:
    template: two_rooms_bench
    title: the planner_in_loop_1m policy with via-points 1 m apart, as trained
    world: two_rooms, via-points 1 m apart
    policies: planner_in_loop_1m/nav_planner_in_loop_1m
    references_from: bench_thesis_via1m
    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=1.0]
  bench_curriculum_via05:
    template: two_rooms_lever_bench_via05
    title: the curriculum policy with via-points 0.5 m apart, reached at 0.25 m
    policies: curriculum/nav_curriculum
  bench_frame_stack1_via05:
    template: two_rooms_lever_bench_via05
    title: the frame_stack1 policy with via-points 0.5 m apart, reached at 0.25 m
    policies: frame_stack1/nav_frame_stack1
  bench_obs_scaled_via05:
    template: two_rooms_lever_bench_via05
    title: the obs_scaled policy with via-points 0.5 m apart, reached at 0.25 m
    policies: obs_scaled/nav_obs_scaled
  bench_smooth_scaled_via05:
    template: two_rooms_lever_bench_via05
    title: the smooth_scaled policy with via-points 0.5 m apart, reached at 0.25 m
    policies: smooth_scaled/nav_smooth_scaled
  restaurant_social:
    title: the restaurant trained among social-force people
    thesis: ours (the thesis trained among random walkers only; both policies are judged on both kinds of people by the benches below)
    world: restaurant, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_social]
    starts_from: {nav_restaurant_social: thesis:claim3/action_freq_5hz}
    contrasts:
      # Each arm's held-out episodes have its own kind of people: no verdict from this one.
      - {better: nav_restaurant_social, worse: thesis:claim4/transfer_from_5hz, label: social-force - random-walk people, direction: none}
  # The speed lever (docs/training.md, "headroom"): the hybrid in the restaurant is walked into
  # 2.3x as often as dwa_astar, half of it from cruising slower (benchmarks/pedestrian_exposure.py),
  # and the policy asks for 0.72 of top speed (benchmarks/policy_actions.py). Chosen from those
  # diagnostics (committed episodes and validation seeds), before any headroom run.
  headroom:
    title: top speed inside the action box (headroom 1.5), not at tanh's edge
    thesis: ours (SAC's entropy term keeps a squashed Gaussian off the edge of its box)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_headroom]
    contrasts:
      - {better: nav_headroom, worse: thesis:claim3/action_freq_5hz, label: headroom 1.5 - 1}
  restaurant_headroom:
    title: the restaurant transfer with headroom 1.5, from the headroom two_rooms policies
    thesis: ours (the same box from start to end; init_from refuses weights trained with another box)
    world: restaurant, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_headroom]
    starts_from: {nav_restaurant_headroom: headroom/nav_headroom}
    contrasts:
      - {better: nav_restaurant_headroom, worse: thesis:claim4/transfer_from_5hz, label: headroom 1.5 - 1}
  # People's motion in the observation (docs/training.md, "people's motion"): the other half of the
  # hybrid's pedestrian gap is the rate at which people walk into it per second driven.
  motion:
    title: people's closing speeds in the observation (two_rooms, the start of the restaurant transfer)
    thesis: ours (two_rooms has nobody walking; this arm exists to carry the wider observation into the restaurant)
    world: two_rooms, 5 Hz
    budget: 80000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim3/action_freq_5hz, nav_motion]
    contrasts:
      - {better: nav_motion, worse: thesis:claim3/action_freq_5hz, label: motion entries - none}
  restaurant_motion:
    title: the restaurant transfer with people's closing speeds in the observation
    thesis: ours (the filter predicts people's motion at run time; here the policy sees it)
    world: restaurant, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_motion]
    starts_from: {nav_restaurant_motion: motion/nav_motion}
    contrasts:
      - {better: nav_restaurant_motion, worse: thesis:claim4/transfer_from_5hz, label: motion entries - none}
  # The restaurant policies lose forward speed to turning hard (|A2| about two thirds of the limit;
  # docs/benchmarks.md, "top speed inside the action box"): the smoothness penalty in the restaurant.
  restaurant_smooth:
    title: the restaurant transfer with the smoothness penalty, from the smooth two_rooms policies
    thesis: "ours (one reward from start to end: eq. 4.8 with eq. 4.7's smoothness term)"
    world: restaurant, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_smooth]
    starts_from: {nav_restaurant_smooth: smooth/nav_smooth}
    contrasts:
      - {better: nav_restaurant_smooth, worse: thesis:claim4/transfer_from_5hz, label: smoothness penalty - none}
  # obs_scaled's gain in the two_rooms hybrid is shorter, quicker paths (SPL +0.06 over the thesis's
  # policies), and in the restaurant the time driven among people is exposure (docs/benchmarks.md,
  # "the restaurant on 400 fresh episodes"): the same observation through the restaurant stage.
  restaurant_obs_scaled:
    title: the restaurant transfer with the scaled observation, from the obs_scaled two_rooms policies
    thesis: "ours (observation entries of order one: the lidar's 8 m range and 5 rad/s as units)"
    world: restaurant, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_obs_scaled]
    starts_from: {nav_restaurant_obs_scaled: obs_scaled/nav_obs_scaled}
    contrasts:
      - {better: nav_restaurant_obs_scaled, worse: thesis:claim4/transfer_from_5hz, label: scaled - thesis observation}
  # The direct lever on the hard turning: a penalty on the size of the turn command, not its changes
  # (conf/experiment/nav_restaurant_turn.yaml derives w_t = 0.2). Chosen from the policy_actions
  # diagnostics, before any run.
  restaurant_turn:
    title: the restaurant transfer with a penalty on the turn command (w_t 0.2)
    thesis: "ours (the thesis's policies turn hard: |A2| up to 0.69 of the limit in the restaurant)"
    world: restaurant, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_turn]
    starts_from: {nav_restaurant_turn: thesis:claim3/action_freq_5hz}
    contrasts:
      - {better: nav_restaurant_turn, worse: thesis:claim4/transfer_from_5hz, label: turn penalty - none}
  restaurant_goal_4m:
    title: the restaurant trained on goals 1 to 4 m away, as the via-points
    thesis: >-
      ours (the same change as goal_4m, to the thesis's restaurant transfer, judged on the thesis's
      held-out restaurant episodes; chosen when goal_4m's first three seeds looked the most even at
      0.5 m via-points, before seeds 3-4 showed they were not)
    world: restaurant, 5 Hz
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_goal_4m]
    starts_from: {nav_restaurant_goal_4m: thesis:claim3/action_freq_5hz}
    contrasts:
      - {better: nav_restaurant_goal_4m, worse: thesis:claim4/transfer_from_5hz, label: goals <= 4 m - anywhere}
  # The restaurant target: the thesis's restaurant policies (claim 4, transferred from 5 Hz) among
  # random-walk and social-force people, against the classic controllers on the same episodes.
  bench_restaurant_thesis:
    template: restaurant_bench
    title: the thesis's restaurant policy among random-walk people
    world: restaurant, random-walk people
    policies: thesis:claim4/transfer_from_5hz
    references: [dwa_astar, pure_pursuit_astar]
    overrides: [env=restaurant, episodes=100]
  bench_restaurant_thesis_sf:
    template: restaurant_bench
    title: the thesis's restaurant policy among social-force people
    world: restaurant, social-force people
    policies: thesis:claim4/transfer_from_5hz
    references: [dwa_astar, pure_pursuit_astar]
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100]
  bench_restaurant_social:
    template: restaurant_bench
    title: the social-force-trained restaurant policy among random-walk people
    world: restaurant, random-walk people
    policies: restaurant_social/nav_restaurant_social
    references_from: bench_restaurant_thesis
    # Added with the results (2026-12-20): the contrast every lever bench has, against the
    # thesis's policies on the same episodes.
    contrasts:
      - *restaurant_plain_vs_dwa
      - {better: sac_astar, worse: bench_restaurant_thesis/sac_astar, label: lever - thesis policies (sac_astar),
         metrics: [success_rate, collision_pedestrian_rate, spl]}
    overrides: [env=restaurant, episodes=100]
  # Each kind of people chooses its own checkpoint: 50 validation episodes among those people
  # (seed 3,000,000 on), against the held-out choice of restaurant_social (the same training).
  bench_restaurant_social_select:
    template: restaurant_bench
    title: the social-force-trained restaurant policies among random-walk people, each seed's checkpoint chosen by its deployed score
    controllers: [sac_astar]
    world: restaurant, random-walk people
    policies: restaurant_social_select/nav_restaurant_social
    references_from: bench_restaurant_thesis
    select: {controller: sac_astar, scenario: standard, episodes: 50, seed: 3000000}
    contrasts:
      - *restaurant_plain_vs_dwa
      - {better: sac_astar, worse: bench_restaurant_social_select_held_out/sac_astar,
         label: chosen by deployed score - by held-out score (same runs), metrics: [success_rate, collision_pedestrian_rate, spl]}
    overrides: [env=restaurant, episodes=100]
  bench_restaurant_social_select_held_out:
    template: restaurant_bench
    title: the same runs among random-walk people, each seed's best held-out checkpoint (best.pt, 8 milestones)
    world: restaurant, random-walk people
    policies: restaurant_social_select/nav_restaurant_social
    references_from: bench_restaurant_thesis
    controllers: [sac_astar]
    overrides: [env=restaurant, episodes=100]
  bench_restaurant_social_select_sf:
    template: restaurant_bench
    title: the social-force-trained restaurant policies among social-force people, each seed's checkpoint chosen by its deployed score
    controllers: [sac_astar]
    world: restaurant, social-force people
    policies: restaurant_social_select/nav_restaurant_social
    references_from: bench_restaurant_thesis_sf
    select: {controller: sac_astar, scenario: standard, episodes: 50, seed: 3000000}
    contrasts:
      - *restaurant_plain_vs_dwa
      - {better: sac_astar, worse: bench_restaurant_social_select_held_out_sf/sac_astar,
         label: chosen by deployed score - by held-out score (same runs), metrics: [success_rate, collision_pedestrian_rate, spl]}
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100]
  bench_restaurant_social_select_held_out_sf:
    template: restaurant_bench
    title: the same runs among social-force people, each seed's best held-out checkpoint (best.pt, 8 milestones)
    world: restaurant, social-force people
    policies: restaurant_social_select/nav_restaurant_social
    references_from: bench_restaurant_thesis_sf
    controllers: [sac_astar]
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100]
  bench_restaurant_social_sf:
    template: restaurant_bench
    title: the social-force-trained restaurant policy among social-force people
    world: restaurant, social-force people
    policies: restaurant_social/nav_restaurant_social
    references_from: bench_restaurant_thesis_sf
    # Added with the results (2026-12-20): the contrast every lever bench has, against the
    # thesis's policies on the same episodes.
    contrasts:
      - *restaurant_plain_vs_dwa
      - {better: sac_astar, worse: bench_restaurant_thesis_sf/sac_astar, label: lever - thesis policies (sac_astar),
         metrics: [success_rate, collision_pedestrian_rate, spl]}
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100]
  # The deployment setting that closed most of the gap in two_rooms (via-points 0.5 m apart,
  # reached at 0.25 m), in the restaurant; own references, run under the same overrides.
  bench_restaurant_thesis_via05:
    template: restaurant_bench
    seeds: [0, 1, 2, 3, 4]  # the thesis policies of all five seeds
    title: the thesis's restaurant policy among random-walk people, via-points 0.5 m apart
    world: restaurant, random-walk people, via-points 0.5 m apart
    policies: thesis:claim4/transfer_from_5hz
    # The template's contrast plus the pedestrian collisions the robot drove into (a metric since
    # 2026-12-17; these claims were evaluated again with it, same outcomes).
    contrasts:
      - &restaurant_plain_vs_dwa_active {better: sac_astar, worse: dwa_astar, label: sac_astar - dwa_astar,
                                         metrics: [success_rate, collision_pedestrian_rate,
                                                   collision_pedestrian_active_rate, collision_rate]}
    references: [dwa_astar, pure_pursuit_astar]
    overrides: [env=restaurant, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  bench_restaurant_thesis_sf_via05:
    template: restaurant_bench
    seeds: [0, 1, 2, 3, 4]  # the thesis policies of all five seeds
    title: the thesis's restaurant policy among social-force people, via-points 0.5 m apart
    world: restaurant, social-force people, via-points 0.5 m apart
    policies: thesis:claim4/transfer_from_5hz
    # The template's contrast plus the pedestrian collisions the robot drove into (a metric since
    # 2026-12-17; these claims were evaluated again with it, same outcomes).
    contrasts:
      - *restaurant_plain_vs_dwa_active
    references: [dwa_astar, pure_pursuit_astar]
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100, navigator.via_spacing=0.5,
                navigator.reach_radius=0.25]
  bench_planner_in_loop_1m_via05:
    template: two_rooms_lever_bench_via05
    title: the planner_in_loop_1m policy with via-points 0.5 m apart, reached at 0.25 m
    policies: planner_in_loop_1m/nav_planner_in_loop_1m
  bench_collision_discounted_via05:
    template: two_rooms_lever_bench_via05
    title: the collision_discounted policy with via-points 0.5 m apart, reached at 0.25 m
    policies: collision_discounted/nav_collision_discounted
  bench_goal_4m_via05:
    template: two_rooms_lever_bench_via05
    title: the goal_4m policy with via-points 0.5 m apart, reached at 0.25 m
    policies: goal_4m/nav_goal_4m
    seeds: [0, 1, 2, 3, 4]  # as goal_4m
  bench_budget_500k_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth configuration trained to 500,000 steps, the milestone chosen by its deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0]  # one policy: McNemar against dwa_astar per episode, no interval across seeds
    policies: budget_500k/nav_smooth
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: 500000 - 80000 steps (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
  # The same run's milestones chosen by a longer validation: the best 3 of the 50-episode scores
  # each scored on 150 more validation episodes, the choice made on all 200 (select.confirm_top).
  bench_budget_500k_confirm_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth configuration trained to 500,000 steps, the milestone chosen by its deployed score on 200 validation episodes for the best 3 of 50, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0]
    policies: budget_500k/nav_smooth
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000, confirm_top: 3, confirm_episodes: 150}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_budget_500k_select_via05_mapped/sac_astar,
         label: chosen on 200 validation episodes - on 50 (same run), metrics: [success_rate, collision_rate, spl]}
  bench_budget_500k_held_out_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth configuration trained to 500,000 steps, its best held-out checkpoint (best.pt, 10 milestones), on the bounded navigator whose grid grazing rays do not erase
    seeds: [0]
    policies: budget_500k/nav_smooth
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_budget_500k_select_via05_mapped/sac_astar,
         label: chosen by held-out score - by deployed score (same run), metrics: [success_rate, collision_rate, spl]}
  bench_restaurant_goal_4m_via05:
    template: restaurant_bench
    title: the restaurant_goal_4m policy among random-walk people, via-points 0.5 m apart
    world: restaurant, random-walk people, via-points 0.5 m apart
    policies: restaurant_goal_4m/nav_restaurant_goal_4m
    contrasts:
      - *restaurant_plain_vs_dwa_active
    references_from: bench_restaurant_thesis_via05
    overrides: [env=restaurant, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  bench_restaurant_goal_4m_sf_via05:
    template: restaurant_bench
    title: the restaurant_goal_4m policy among social-force people, via-points 0.5 m apart
    world: restaurant, social-force people, via-points 0.5 m apart
    policies: restaurant_goal_4m/nav_restaurant_goal_4m
    contrasts:
      - *restaurant_plain_vs_dwa_active
    references_from: bench_restaurant_thesis_sf_via05
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100, navigator.via_spacing=0.5,
                navigator.reach_radius=0.25]
  # The social-force-trained policies at the setting that did most for the thesis's in the
  # restaurant (plain sac_astar, via-points 0.5 m apart), after their 4 m rows beat the thesis's.
  bench_restaurant_social_via05:
    template: restaurant_bench
    title: the social-force-trained restaurant policy among random-walk people, via-points 0.5 m apart
    world: restaurant, random-walk people, via-points 0.5 m apart
    policies: restaurant_social/nav_restaurant_social
    contrasts:
      - *restaurant_plain_vs_dwa_active
      - {better: sac_astar, worse: bench_restaurant_thesis_via05/sac_astar, label: lever - thesis policies (sac_astar),
         metrics: [success_rate, collision_pedestrian_rate, spl]}
    references_from: bench_restaurant_thesis_via05
    overrides: [env=restaurant, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  bench_restaurant_social_sf_via05:
    template: restaurant_bench
    title: the social-force-trained restaurant policy among social-force people, via-points 0.5 m apart
    world: restaurant, social-force people, via-points 0.5 m apart
    policies: restaurant_social/nav_restaurant_social
    contrasts:
      - *restaurant_plain_vs_dwa_active
      - {better: sac_astar, worse: bench_restaurant_thesis_sf_via05/sac_astar, label: lever - thesis policies (sac_astar),
         metrics: [success_rate, collision_pedestrian_rate, spl]}
    references_from: bench_restaurant_thesis_sf_via05
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100, navigator.via_spacing=0.5,
                navigator.reach_radius=0.25]
  # A hybrid, not a lever of training: the thesis's policies unchanged, their wheel commands passed
  # through a safety filter (controller sac_astar_shield; docs/evaluation.md) that changes them only
  # where the current scan says they would hit something within a second.
  bench_thesis_shield_via05:
    template: two_rooms_bench_via05
    thesis: "sac_astar_shield at or above dwa_astar (the target, by a hybrid: the thesis policy behind a safety filter)"
    seeds: [0, 1, 2, 3, 4]  # the thesis policies of all five seeds
    title: the thesis's policy behind a safety filter, via-points 0.5 m apart, reached at 0.25 m
    world: two_rooms, via-points 0.5 m apart, safety filter
    policies: thesis:claim3/action_freq_5hz
    controllers: [sac_astar_shield]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar, metrics: [success_rate, collision_rate]}
  # The same hybrid with a recovery (docs/evaluation.md): when the A* path left to the goal has not
  # shrunk by 0.5 m in 10 s (Nav2's progress checker defaults, fixed before any result), DWA drives
  # for 5 s. Aimed at the door-frame deadlocks of the filtered policy (docs/benchmarks.md).
  bench_thesis_shield_recovery_via05:
    template: two_rooms_bench_via05
    thesis: "sac_astar_shield with a DWA recovery at or above dwa_astar (the target, by a hybrid)"
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's policy behind a safety filter with a DWA recovery when stuck, via-points 0.5 m apart
    world: two_rooms, via-points 0.5 m apart, safety filter, recovery
    policies: thesis:claim3/action_freq_5hz
    controllers: [sac_astar_shield]
    controller_overrides: [recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar, metrics: [success_rate, collision_rate]}
  bench_thesis_hybrid_via05:
    template: two_rooms_hybrid_bench
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's policy in the hybrid (filter predicting people over 2 s, DWA recovery), via-points 0.5 m apart
    policies: thesis:claim3/action_freq_5hz
  # The two_rooms levers where they would be deployed, the hybrid: smooth (the most even plain
  # sac_astar set at 0.5 m, docs/benchmarks.md), obs_scaled (the most even alone) and both together.
  bench_smooth_hybrid_via05:
    template: two_rooms_lever_hybrid_bench
    title: the smooth policy in the hybrid (filter predicting people over 2 s, DWA recovery), via-points 0.5 m apart
    policies: smooth/nav_smooth
  bench_obs_scaled_hybrid_via05:
    template: two_rooms_lever_hybrid_bench
    title: the obs_scaled policy in the hybrid (filter predicting people over 2 s, DWA recovery), via-points 0.5 m apart
    policies: obs_scaled/nav_obs_scaled
  bench_smooth_scaled_hybrid_via05:
    template: two_rooms_lever_hybrid_bench
    title: the smooth_scaled policy in the hybrid (filter predicting people over 2 s, DWA recovery), via-points 0.5 m apart
    policies: smooth_scaled/nav_smooth_scaled
    contrasts:
      - *two_rooms_hybrid_vs_dwa
      - *hybrid_lever_vs_thesis
      # The combination against each lever alone, where they are deployed.
      - {better: sac_astar_shield, worse: bench_smooth_hybrid_via05/sac_astar_shield,
         label: both - smooth policies in the hybrid, metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar_shield, worse: bench_obs_scaled_hybrid_via05/sac_astar_shield,
         label: both - scaled policies in the hybrid, metrics: [success_rate, collision_rate, spl]}
  # The filter with people's motion (shield.predict_moving: scan clusters tracked from one scan to
  # the next, checked where their velocity takes them) and a 2 s horizon, both chosen on 40
  # validation episodes (seed 3,000,000, policy seed 0), not on these test sets.
  bench_restaurant_thesis_predict_via05:
    template: restaurant_bench
    thesis: sac_astar_shield (people's motion predicted) ahead of dwa_astar in success and in pedestrian collisions
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy behind a safety filter that predicts people's motion, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, safety filter predicting people
    note: >-
      Re-run on 2026-12-18 with commit 71c1daa: the first rows, written before the review of
      commit 0581791 changed the filter, were stale (`--verify 0` on seed 0: 27 of 29 failed
      episodes differed, 5 pedestrian collisions became successes). docs/benchmarks.md gives both.
    policies: thesis:claim4/transfer_from_5hz
    controllers: [sac_astar_shield]
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
    references_from: bench_restaurant_thesis_via05
    overrides: [env=restaurant, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  bench_restaurant_thesis_predict_sf_via05:
    template: restaurant_bench
    thesis: sac_astar_shield (people's motion predicted) ahead of dwa_astar in success and in pedestrian collisions
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy behind a safety filter that predicts people's motion, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, safety filter predicting people
    note: >-
      Re-run on 2026-12-18 with commit ec626ac, as the random-walk claim was (its first rows,
      written before commit 0581791, were stale); success moved by at most 0.02 per policy.
    policies: thesis:claim4/transfer_from_5hz
    controllers: [sac_astar_shield]
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
    references_from: bench_restaurant_thesis_sf_via05
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100, navigator.via_spacing=0.5,
                navigator.reach_radius=0.25]
  # The whole hybrid, one configuration for every world: the filter predicting people (2 s) and
  # the DWA recovery when stuck.
  bench_restaurant_thesis_hybrid_via05:
    template: restaurant_hybrid_bench
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid (filter predicting people, DWA recovery), random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: thesis:claim4/transfer_from_5hz
  bench_restaurant_thesis_hybrid_sf_via05:
    template: restaurant_hybrid_bench_sf
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid (filter predicting people, DWA recovery), social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: thesis:claim4/transfer_from_5hz
  # The hybrid with a berth from people (shield.moving_margin=0.45: the filter keeps 0.45 m from
  # where the moving clusters will be over the 2 s horizon where it can without coming within
  # the margin of anything; docs/benchmarks.md, "the filter's escape"). The berth was chosen on
  # 100 validation episodes (seed 3,000,000) with policy seeds 2 and 0, never on these.
  bench_restaurant_thesis_berth_via05:
    template: restaurant_hybrid_bench
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid with a 0.45 m berth from people, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid, berth 0.45 m
    policies: thesis:claim4/transfer_from_5hz
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0, shield.moving_margin=0.45,
                           recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0]
  bench_restaurant_thesis_berth_sf_via05:
    template: restaurant_hybrid_bench_sf
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid with a 0.45 m berth from people, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid, berth 0.45 m
    policies: thesis:claim4/transfer_from_5hz
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0, shield.moving_margin=0.45,
                           recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0]
  bench_thesis_berth_via05:
    template: two_rooms_bench_via05
    thesis: "the hybrid with a 0.45 m berth from people at or above dwa_astar where nothing walks (the berth costs nothing there)"
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's policy in the hybrid with a 0.45 m berth from moving clusters, via-points 0.5 m apart
    world: two_rooms, via-points 0.5 m apart, hybrid, berth 0.45 m
    policies: thesis:claim3/action_freq_5hz
    controllers: [sac_astar_shield]
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0, shield.moving_margin=0.45,
                           recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar, metrics: [success_rate, collision_rate]}
  # The matching classic baseline: DWA behind the same filter (dwa_astar_shield, the filter
  # predicting people over 2 s), run once as this claim's reference, against the hybrid on the
  # same episodes (its rows are bench_restaurant_thesis_hybrid_via05's, re-run).
  bench_restaurant_thesis_hybrid_dwa_shield_via05:
    template: restaurant_hybrid_bench
    thesis: the hybrid ahead of DWA behind the same filter in success and in pedestrian collisions
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid against DWA behind the same filter, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid; the reference behind the same filter
    policies: thesis:claim4/transfer_from_5hz
    references_from: ""
    references: [dwa_astar_shield]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar_shield, label: sac_astar_shield - dwa_astar_shield,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
  bench_restaurant_thesis_hybrid_dwa_shield_sf_via05:
    template: restaurant_hybrid_bench_sf
    thesis: the hybrid ahead of DWA behind the same filter in success and in pedestrian collisions
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid against DWA behind the same filter, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid; the reference behind the same filter
    policies: thesis:claim4/transfer_from_5hz
    references_from: ""
    references: [dwa_astar_shield]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar_shield, label: sac_astar_shield - dwa_astar_shield,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
  # The levers' restaurant policies in the hybrid, the deployment that did most for the thesis's
  # (bench_restaurant_thesis_hybrid_via05), against the same references.
  bench_restaurant_social_hybrid_via05:
    template: restaurant_lever_hybrid_bench
    title: the social-force-trained restaurant policy in the hybrid, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: restaurant_social/nav_restaurant_social
  bench_restaurant_social_hybrid_sf_via05:
    template: restaurant_lever_hybrid_bench_sf
    title: the social-force-trained restaurant policy in the hybrid, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: restaurant_social/nav_restaurant_social
  bench_restaurant_headroom_hybrid_via05:
    template: restaurant_lever_hybrid_bench
    title: the headroom restaurant policy in the hybrid, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: restaurant_headroom/nav_restaurant_headroom
  bench_restaurant_headroom_hybrid_sf_via05:
    template: restaurant_lever_hybrid_bench_sf
    title: the headroom restaurant policy in the hybrid, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: restaurant_headroom/nav_restaurant_headroom
  bench_restaurant_motion_hybrid_via05:
    template: restaurant_lever_hybrid_bench
    title: the motion-observing restaurant policy in the hybrid, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: restaurant_motion/nav_restaurant_motion
  bench_restaurant_motion_hybrid_sf_via05:
    template: restaurant_lever_hybrid_bench_sf
    title: the motion-observing restaurant policy in the hybrid, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: restaurant_motion/nav_restaurant_motion
  bench_restaurant_smooth_hybrid_via05:
    template: restaurant_lever_hybrid_bench
    title: the smooth restaurant policy in the hybrid, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: restaurant_smooth/nav_restaurant_smooth
  bench_restaurant_smooth_hybrid_sf_via05:
    template: restaurant_lever_hybrid_bench_sf
    title: the smooth restaurant policy in the hybrid, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: restaurant_smooth/nav_restaurant_smooth
  bench_headroom_via05:
    template: two_rooms_lever_bench_via05
    title: the headroom policy with via-points 0.5 m apart, reached at 0.25 m
    policies: headroom/nav_headroom
  bench_restaurant_thesis_shield_via05:
    template: restaurant_bench
    thesis: sac_astar_shield ahead of dwa_astar in success and in pedestrian collisions (the target, by a hybrid)
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy behind a safety filter among random-walk people, via-points 0.5 m apart
    world: restaurant, random-walk people, via-points 0.5 m apart, safety filter
    policies: thesis:claim4/transfer_from_5hz
    controllers: [sac_astar_shield]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
    references_from: bench_restaurant_thesis_via05
    overrides: [env=restaurant, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  bench_restaurant_thesis_shield_sf_via05:
    template: restaurant_bench
    thesis: sac_astar_shield ahead of dwa_astar in success and in pedestrian collisions (the target, by a hybrid)
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy behind a safety filter among social-force people, via-points 0.5 m apart
    world: restaurant, social-force people, via-points 0.5 m apart, safety filter
    policies: thesis:claim4/transfer_from_5hz
    controllers: [sac_astar_shield]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
    references_from: bench_restaurant_thesis_sf_via05
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100, navigator.via_spacing=0.5,
                navigator.reach_radius=0.25]
  bench_restaurant_turn_hybrid_via05:
    template: restaurant_lever_hybrid_bench
    title: the turn-penalised restaurant policy in the hybrid, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: restaurant_turn/nav_restaurant_turn
  bench_restaurant_turn_hybrid_sf_via05:
    template: restaurant_lever_hybrid_bench_sf
    title: the turn-penalised restaurant policy in the hybrid, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: restaurant_turn/nav_restaurant_turn
  bench_obs_scaled_via05_sample:
    template: two_rooms_sample_recovery_bench
    title: the obs_scaled policy with via-points 0.5 m apart, its own samples when stuck
    policies: obs_scaled/nav_obs_scaled
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_obs_scaled_via05/sac_astar, label: sampled when stuck - mean always,
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_via05_sample:
    template: two_rooms_sample_recovery_bench
    title: the smooth policy with via-points 0.5 m apart, its own samples when stuck
    policies: smooth/nav_smooth
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_via05/sac_astar, label: sampled when stuck - mean always,
         metrics: [success_rate, collision_rate, spl]}
  bench_thesis_via05_sample:
    template: two_rooms_sample_recovery_bench
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's policy with via-points 0.5 m apart, its own samples when stuck
    policies: thesis:claim3/action_freq_5hz
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_thesis_via05/sac_astar, label: sampled when stuck - mean always,
         metrics: [success_rate, collision_rate, spl]}
  bench_restaurant_obs_scaled_hybrid_via05:
    template: restaurant_lever_hybrid_bench
    title: the obs_scaled restaurant policy in the hybrid, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: restaurant_obs_scaled/nav_restaurant_obs_scaled
  bench_restaurant_obs_scaled_hybrid_sf_via05:
    template: restaurant_lever_hybrid_bench_sf
    title: the obs_scaled restaurant policy in the hybrid, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: restaurant_obs_scaled/nav_restaurant_obs_scaled
  restaurant_shielded:
    title: the restaurant transfer trained behind the deployed safety filter
    thesis: >-
      ours (train in the MDP the policy is deployed in: behind the filter, the contacts left to
      learn from are those the filter cannot prevent, people walking into the robot)
    world: restaurant, 5 Hz, behind the hybrid's filter (predicting people over 2 s)
    budget: 56000
    seeds: [0, 1, 2]
    milestones: 4
    arms: [thesis:claim4/transfer_from_5hz, nav_restaurant_shielded]
    starts_from: {nav_restaurant_shielded: thesis:claim3/action_freq_5hz}
    contrasts:
      - {better: nav_restaurant_shielded, worse: thesis:claim4/transfer_from_5hz, label: behind the filter - alone}
  bench_restaurant_shielded_hybrid_via05:
    template: restaurant_lever_hybrid_bench
    title: the restaurant policy trained behind the filter, in the hybrid, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid
    policies: restaurant_shielded/nav_restaurant_shielded
  bench_restaurant_shielded_hybrid_sf_via05:
    template: restaurant_lever_hybrid_bench_sf
    title: the restaurant policy trained behind the filter, in the hybrid, social-force people
    world: restaurant, social-force people, via-points 0.5 m apart, hybrid
    policies: restaurant_shielded/nav_restaurant_shielded
  # A test set four times as large, drawn fresh (episodes from reset seed 4,000,000; validation
  # is 3,000,000, the 100-episode test set 2,000,000), fixed before it ran: 100 episodes give
  # +-0.04 per contrast, and validation and test disagreed by 0.04-0.05 for the settings chosen
  # on validation. Both classic references run once on the same 400 episodes.
  bench_restaurant_thesis_berth_400:
    template: restaurant_hybrid_bench
    thesis: the hybrid with the berth ahead of dwa_astar, and of DWA behind the same filter, in success and in pedestrian collisions
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid with a 0.45 m berth, 400 fresh episodes, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid, berth 0.45 m; 400 episodes from reset seed 4,000,000
    policies: thesis:claim4/transfer_from_5hz
    controller_overrides: [shield.predict_moving=true, shield.horizon=2.0, shield.moving_margin=0.45,
                           recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0]
    references_from: ""
    references: [dwa_astar, dwa_astar_shield]
    overrides: [env=restaurant, episodes=400, seed=4000000, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
      - {better: sac_astar_shield, worse: dwa_astar_shield, label: sac_astar_shield - dwa_astar_shield,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
  # +deploy=hybrid as shipped (no berth) on the same 400 episodes. Its references run again: DWA
  # behind the same filter means one without the berth here (dwa_astar reruns to the same rows).
  bench_restaurant_thesis_hybrid_400:
    template: restaurant_hybrid_bench
    thesis: the hybrid ahead of dwa_astar, and of DWA behind the same filter, in success and in pedestrian collisions
    seeds: [0, 1, 2, 3, 4]
    title: the thesis's restaurant policy in the hybrid (+deploy=hybrid), 400 fresh episodes, random-walk people
    world: restaurant, random-walk people, via-points 0.5 m apart, hybrid; 400 episodes from reset seed 4,000,000
    policies: thesis:claim4/transfer_from_5hz
    references_from: ""
    references: [dwa_astar, dwa_astar_shield]
    overrides: [env=restaurant, episodes=400, seed=4000000, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
      - {better: sac_astar_shield, worse: dwa_astar_shield, label: sac_astar_shield - dwa_astar_shield,
         metrics: [success_rate, collision_pedestrian_rate, collision_pedestrian_active_rate, collision_rate]}
  bench_smooth_via05_critic:
    template: two_rooms_critic_selection_bench
    title: the smooth policy with via-points 0.5 m apart, its critics choosing among its samples
    policies: smooth/nav_smooth
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_via05/sac_astar, label: critics' choice - mean always,
         metrics: [success_rate, collision_rate, spl]}
  bench_obs_scaled_via05_critic:
    template: two_rooms_critic_selection_bench
    title: the obs_scaled policy with via-points 0.5 m apart, its critics choosing among its samples
    policies: obs_scaled/nav_obs_scaled
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_obs_scaled_via05/sac_astar, label: critics' choice - mean always,
         metrics: [success_rate, collision_rate, spl]}
  bench_curriculum_smooth_via05:
    template: two_rooms_lever_bench_via05
    title: the curriculum_smooth policy with via-points 0.5 m apart, reached at 0.25 m
    policies: curriculum_smooth/nav_curriculum_smooth
  bench_smooth_via05_critic_bounded:
    template: two_rooms_critic_selection_bench_bounded
    title: the smooth policy, its critics choosing, on the bounded navigator with a relaxed margin
    policies: smooth/nav_smooth
    references: [dwa_astar, pure_pursuit_astar]
    references_from: ""
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_via05_critic/sac_astar, label: bounded navigator - thesis navigator,
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the smooth policy on the bounded navigator with a relaxed margin
    policies: smooth/nav_smooth
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_via05/sac_astar, label: bounded navigator - thesis navigator,
         metrics: [success_rate, collision_rate, spl]}
  # The same runs twice on the bounded navigator: each seed's checkpoint chosen by sac_astar on 50
  # long-range validation episodes (seed 3,000,000 on) among its 8 milestones, and the held-out
  # choice (the run's best.pt); 50 episodes were fixed before any run.
  bench_smooth_select_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the smooth policies trained again, each seed's checkpoint chosen by its deployed score on validation episodes
    policies: smooth_select/nav_smooth
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_held_out_via05_bounded/sac_astar,
         label: chosen by deployed score - by held-out score (same runs), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
    policies: smooth_select/nav_smooth
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    references: [dwa_astar, pure_pursuit_astar]
    references_from: ""
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_bounded/sac_astar,
         label: grid miss probability 0.45 - 0.4 (each chosen on its own navigator), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar, worse: bench_smooth_select_held_out_via05_mapped/sac_astar,
         label: chosen by deployed score - by held-out score (same runs), metrics: [success_rate, collision_rate, spl]}
  # Three smooth runs deployed as one policy: each step the median of their deterministic actions
  # (sacnav.policy.PolicyEnsemble), each member the checkpoint bench_smooth_select_via05_mapped chose by
  # its deployed score on validation episodes. The groups follow the seed order, fixed before
  # seeds 7-8 trained; disjoint, so the three ensembles are independent replicates. The median
  # (not the mean) was chosen on 150 validation episodes (long range, seed 3,000,050 on, past the
  # 50 the members were chosen on): seeds 0-2 1.00 either way, seeds 3-5 (with seed 4, the poor
  # run) 0.98 by the median against 0.31 by the mean (benchmarks/ensemble_aggregation.py). One
  # test set was seen before (long range, the mean of seeds 1-3: 1.00), which this claim does not
  # report.
  bench_smooth_ensemble_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: three smooth policies deployed as one (the median of their actions), each chosen by its deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4]  # 3-4: seeds 9-14, added before any of them trained
    controllers: [sac, sac_astar]  # sac: the ensemble alone, for the same-room target
    policies: smooth_select/nav_smooth
    ensemble: {of: bench_smooth_select_via05_mapped, members: [[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11], [12, 13, 14]]}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: ensemble of three - one policy (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_slow_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies slowed near obstacles, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    policies: smooth_slow/nav_smooth_slow
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: slowed near obstacles - not (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_slow_forward_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies with only the forward speed slowed near obstacles, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    policies: smooth_slow_forward/nav_smooth_slow_forward
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: forward speed slowed near obstacles - not (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar, worse: bench_smooth_slow_select_via05_mapped/sac_astar,
         label: forward speed slowed - both wheels (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_tight_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies trained with tight layouts oversampled, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8]
    policies: smooth_tight/nav_smooth_tight
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: tight layouts oversampled - not (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
  # The best three milestones of each run deployed together (select.ensemble_top: the median of
  # their actions), on the validation scores the selection bench above made (copied, not re-run).
  bench_smooth_tight_snapshot_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies trained with tight layouts oversampled, each run's best three milestones by deployed score as one policy (the median of their actions), on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8]
    policies: smooth_tight/nav_smooth_tight
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000, ensemble_top: 3}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_tight_select_via05_mapped/sac_astar,
         label: best three milestones as one - the best alone (same runs), metrics: [success_rate, collision_rate, spl]}
  # Each group of three tight-trained runs' chosen policies deployed as one (their median action),
  # as bench_smooth_ensemble_via05_mapped did for the smooth runs: an interval across the three
  # ensembles. Added, and seeds 3-8 with it, before any tight run ended.
  bench_smooth_tight_ensemble_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: three tight-trained smooth policies deployed as one (the median of their actions), each chosen by its deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2]
    controllers: [sac, sac_astar]  # sac: the ensemble alone, for the same-room target
    policies: smooth_tight/nav_smooth_tight
    ensemble: {of: bench_smooth_tight_select_via05_mapped, members: [[0, 1, 2], [3, 4, 5], [6, 7, 8]]}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_ensemble_via05_mapped/sac_astar,
         label: tight layouts oversampled - not (ensembles of three), metrics: [success_rate, collision_rate, spl]}
  # The low-rate fine-tunes, each run's milestone chosen by its deployed score as the smooth runs'
  # were, and the checkpoints they started from (the smooth runs' best.pt) on the same navigator.
  bench_smooth_start_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth runs' best held-out checkpoints (best.pt, 4 milestones; where the fine-tunes start), on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2]
    policies: smooth/nav_smooth
    contrasts:
      - *plain_vs_dwa
  bench_smooth_finetune_low_lr_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies fine-tuned at a third of the learning rate on plain layouts, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2]
    policies: smooth_finetune_tight/nav_smooth_finetune_low_lr
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_start_via05_mapped/sac_astar,
         label: low-rate fine-tune - its start (same runs), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_finetune_tight_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies fine-tuned at a third of the learning rate with tight layouts, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2]
    policies: smooth_finetune_tight/nav_smooth_finetune_tight
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_finetune_low_lr_select_via05_mapped/sac_astar,
         label: tight layouts - plain (low-rate fine-tunes, each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar, worse: bench_smooth_start_via05_mapped/sac_astar,
         label: tight fine-tune - its start (same runs), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_finetune_clearance_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies fine-tuned at a third of the learning rate with the collision penalty tripled, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2]
    policies: smooth_finetune_clearance/nav_smooth_finetune_clearance
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_finetune_low_lr_select_via05_mapped/sac_astar,
         label: clearance penalty tripled - not (low-rate fine-tunes, each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar, worse: bench_smooth_start_via05_mapped/sac_astar,
         label: clearance fine-tune - its start (same runs), metrics: [success_rate, collision_rate, spl]}
  # The fifteen smooth runs' chosen checkpoints (bench_smooth_select_via05_mapped's choice by plain
  # sac_astar on validation, not chosen again) behind the safety filter with the DWA recovery, the
  # settings of conf/deploy/hybrid_static.yaml (no people, no prediction), on the navigator where
  # dwa_astar reaches every goal: what the learned policies' rare collisions leave when the
  # filter takes them away. Settings as shipped, fixed before any run.
  bench_smooth_select_hybrid_via05_mapped:
    template: two_rooms_bench_via05_mapped
    thesis: "the hybrid (filter over 1 s, DWA recovery) at or above dwa_astar (the target, by a hybrid)"
    title: the smooth policies chosen by their deployed score in the static hybrid (filter over 1 s, DWA recovery), on the bounded navigator whose grid grazing rays do not erase
    world: two_rooms, via-points 0.5 m apart, A* bounded by the walls, relaxed margin, grid miss probability 0.45, static hybrid
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
    policies: smooth_select/nav_smooth
    chosen_by: bench_smooth_select_via05_mapped
    controllers: [sac_astar_shield]
    controller_overrides: [recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar_shield, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: static hybrid - plain sac_astar (the same chosen checkpoints), metrics: [success_rate, collision_rate, spl]}
  # The same choices behind the filter alone (no DWA recovery): every command the policy's, or the
  # nearest one the filter admits (3 cm of clearance for 1 s); no classic controller drives.
  bench_smooth_select_shield_via05_mapped:
    template: two_rooms_bench_via05_mapped
    thesis: "sac_astar behind the safety filter at or above dwa_astar (the target, no classic controller driving)"
    title: the smooth policies chosen by their deployed score behind the safety filter alone (over 1 s, no recovery), on the bounded navigator whose grid grazing rays do not erase
    world: two_rooms, via-points 0.5 m apart, A* bounded by the walls, relaxed margin, grid miss probability 0.45, safety filter
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
    policies: smooth_select/nav_smooth
    chosen_by: bench_smooth_select_via05_mapped
    controllers: [sac_astar_shield]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar_shield, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: filter - plain sac_astar (the same chosen checkpoints), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar_shield, worse: bench_smooth_select_hybrid_via05_mapped/sac_astar_shield,
         label: filter alone - static hybrid (the same chosen checkpoints), metrics: [success_rate, collision_rate, spl]}
  # The filter with the policy's own recovery instead of DWA's: when the A* path left has not
  # shrunk by 0.5 m in 10 s, 5 s of actions drawn from the policy's Gaussian (recovery.fallback=
  # sample, as two_rooms_sample_recovery_bench), through the filter. A learned navigator with a
  # veto and no classic controller. Settings as benchmarked before, fixed before any run.
  bench_smooth_select_shield_sample_via05_mapped:
    template: two_rooms_bench_via05_mapped
    thesis: "sac_astar behind the safety filter, sampling when stuck, at or above dwa_astar (the target, no classic controller driving)"
    title: the smooth policies chosen by their deployed score behind the safety filter, drawing their own actions when stuck (no DWA), on the bounded navigator whose grid grazing rays do not erase
    world: two_rooms, via-points 0.5 m apart, A* bounded by the walls, relaxed margin, grid miss probability 0.45, safety filter, sampled when stuck
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
    policies: smooth_select/nav_smooth
    chosen_by: bench_smooth_select_via05_mapped
    controllers: [sac_astar_shield]
    controller_overrides: [recovery.patience=10.0, recovery.min_progress=0.5, recovery.handover=5.0,
                           recovery.fallback=sample]
    contrasts:
      - {better: sac_astar_shield, worse: dwa_astar, label: sac_astar_shield - dwa_astar,
         metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar_shield, worse: bench_smooth_select_shield_via05_mapped/sac_astar_shield,
         label: own samples when stuck - filter alone (the same chosen checkpoints), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar_shield, worse: bench_smooth_select_hybrid_via05_mapped/sac_astar_shield,
         label: own samples - DWA when stuck (the same chosen checkpoints), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_select_finetune_tight_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth_select policies fine-tuned at a third of the learning rate with tight layouts, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [9, 10, 11, 12, 13, 14]
    policies: smooth_select_finetune_tight/nav_smooth_finetune_tight
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_held_out_via05_mapped/sac_astar,
         label: tight fine-tune - its start (same runs), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: tight fine-tune - the start run's own deployed choice (same runs), metrics: [success_rate, collision_rate, spl]}
  # A pilot of the same on the two smooth runs whose milestone networks were on disk when it was
  # added (seeds 7-8, trained 2026-12-23), on bench_smooth_select_via05_mapped's validation scores.
  bench_smooth_snapshot_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies, each run's best three milestones by deployed score as one policy (the median of their actions), on the bounded navigator whose grid grazing rays do not erase
    seeds: [7, 8]
    policies: smooth_select/nav_smooth
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000, ensemble_top: 3}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: best three milestones as one - the best alone (same runs), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_bins36_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies on 36 lidar bins, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4]
    policies: smooth_bins36/nav_smooth_bins36
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: 36 lidar bins - 18 (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
  # The confirmation stage on the same five runs: the best 3 of the 8 milestones scored again on
  # 150 more validation episodes, chosen on all 200 (the budget_500k bench's selection, tried first
  # where every milestone's networks are still on disk).
  bench_smooth_bins36_confirm_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies on 36 lidar bins, the milestone chosen by its deployed score on 200 validation episodes for the best 3 of 8, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4]
    policies: smooth_bins36/nav_smooth_bins36
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000, confirm_top: 3, confirm_episodes: 150}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_bins36_select_via05_mapped/sac_astar,
         label: chosen on 200 validation episodes - on 50 (same runs), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_average_select_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies deploying their actor's weight average, chosen by their deployed score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4, 5, 6]
    policies: smooth_average/nav_smooth_average
    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,
         label: averaged actor - online actor (each chosen by deployed score), metrics: [success_rate, collision_rate, spl]}
  bench_smooth_average_held_out_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies deploying their actor's weight average, chosen by their held-out score, on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4, 5, 6]
    policies: smooth_average/nav_smooth_average
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_held_out_via05_mapped/sac_astar,
         label: averaged actor - online actor (each chosen by held-out score), metrics: [success_rate, collision_rate, spl]}
  # The grid option on the other levers' policies (their held-out choice, as on the bounded
  # navigator): does it help policies it was not chosen with?
  bench_obs_scaled_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the obs_scaled policy on the bounded navigator whose grid grazing rays do not erase
    policies: obs_scaled/nav_obs_scaled
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_obs_scaled_via05_bounded/sac_astar, label: grid miss probability 0.45 - 0.4,
         metrics: [success_rate, collision_rate, spl]}
  bench_curriculum_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the curriculum policy on the bounded navigator whose grid grazing rays do not erase
    policies: curriculum/nav_curriculum
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_curriculum_via05_bounded/sac_astar, label: grid miss probability 0.45 - 0.4,
         metrics: [success_rate, collision_rate, spl]}
  bench_thesis_via05_mapped:
    template: two_rooms_bench_via05_mapped
    seeds: [0, 1, 2, 3, 4]  # the thesis policies of all five seeds
    title: the thesis's policy on the bounded navigator whose grid grazing rays do not erase
    policies: thesis:claim3/action_freq_5hz
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_thesis_via05/sac_astar, label: this navigator - the thesis navigator (both at 0.5 m),
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_select_held_out_via05_mapped:
    template: two_rooms_bench_via05_mapped
    title: the smooth policies trained again, each seed's best held-out checkpoint (best.pt, 8 milestones), on the bounded navigator whose grid grazing rays do not erase
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]  # 9-14: the starts of smooth_select_finetune_tight
    policies: smooth_select/nav_smooth
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_select_held_out_via05_bounded/sac_astar, label: grid miss probability 0.45 - 0.4,
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_select_held_out_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the smooth policies trained again, each seed's best held-out checkpoint (best.pt, 8 milestones)
    seeds: [0, 1, 2, 3, 4]
    policies: smooth_select/nav_smooth
    contrasts:
      - *plain_vs_dwa
  bench_curriculum_smooth_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the curriculum_smooth policy on the bounded navigator with a relaxed margin
    policies: curriculum_smooth/nav_curriculum_smooth
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_curriculum_smooth_via05/sac_astar, label: bounded navigator - thesis navigator,
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_narrow_door_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the smooth_narrow_door policy on the bounded navigator with a relaxed margin
    policies: smooth_narrow_door/nav_smooth_narrow_door
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_via05_bounded/sac_astar, label: narrow doors - fixed door (smooth),
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_narrow_door_via05:
    template: two_rooms_lever_bench_via05
    title: the smooth_narrow_door policy with via-points 0.5 m apart, reached at 0.25 m
    policies: smooth_narrow_door/nav_smooth_narrow_door
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_via05/sac_astar, label: narrow doors - fixed door (smooth),
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_finetune_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the smooth policies fine-tuned on the fixed door, on the bounded navigator with a relaxed margin
    policies: smooth_finetune/nav_smooth_finetune
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_via05_bounded/sac_astar, label: fine-tuned - smooth,
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_finetune_narrow_door_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the smooth policies fine-tuned on doors 0.4-0.8 m, on the bounded navigator with a relaxed margin
    policies: smooth_finetune/nav_smooth_finetune_narrow_door
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_finetune_via05_bounded/sac_astar,
         label: narrow doors - fixed door (fine-tune), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar, worse: bench_smooth_via05_bounded/sac_astar, label: narrow-door fine-tune - smooth,
         metrics: [success_rate, collision_rate, spl]}
  bench_smooth_finetune_via05_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the smooth policies fine-tuned on 0.5 m via-points, on the bounded navigator with a relaxed margin
    policies: smooth_finetune_via05/nav_smooth_finetune_via05
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_smooth_finetune_via05_bounded/sac_astar,
         label: via-points 0.5 m - goals (fine-tune), metrics: [success_rate, collision_rate, spl]}
      - {better: sac_astar, worse: bench_smooth_via05_bounded/sac_astar, label: via-point fine-tune - smooth,
         metrics: [success_rate, collision_rate, spl]}
  bench_curriculum_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the curriculum policy on the bounded navigator with a relaxed margin
    policies: curriculum/nav_curriculum
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_curriculum_via05/sac_astar, label: bounded navigator - thesis navigator,
         metrics: [success_rate, collision_rate, spl]}
  bench_obs_scaled_via05_bounded:
    template: two_rooms_bench_via05_bounded
    title: the obs_scaled policy on the bounded navigator with a relaxed margin
    policies: obs_scaled/nav_obs_scaled
    contrasts:
      - *plain_vs_dwa
      - {better: sac_astar, worse: bench_obs_scaled_via05/sac_astar, label: bounded navigator - thesis navigator,
         metrics: [success_rate, collision_rate, spl]}
  # The restaurant_social runs predate these claims: their weights.pt were written from the same
  # checkpoints/best.pt as their actor.npz (study's write_weights; actions equal to 6e-7).
  bench_restaurant_social_via05_critic:
    template: restaurant_critic_selection_bench
    title: the social-force-trained restaurant policy among random-walk people, via-points 0.5 m apart, its critics choosing
    world: restaurant, random-walk people, via-points 0.5 m apart, the critics choosing
    policies: restaurant_social/nav_restaurant_social
    contrasts:
      - *restaurant_plain_vs_dwa_active
      - {better: sac_astar, worse: bench_restaurant_social_via05/sac_astar, label: critics' choice - mean always,
         metrics: [success_rate, collision_pedestrian_rate, spl]}
    references_from: bench_restaurant_thesis_via05
    overrides: [env=restaurant, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25]
  bench_restaurant_social_sf_via05_critic:
    template: restaurant_critic_selection_bench
    title: the social-force-trained restaurant policy among social-force people, via-points 0.5 m apart, its critics choosing
    world: restaurant, social-force people, via-points 0.5 m apart, the critics choosing
    policies: restaurant_social/nav_restaurant_social
    contrasts:
      - *restaurant_plain_vs_dwa_active
      - {better: sac_astar, worse: bench_restaurant_social_sf_via05/sac_astar, label: critics' choice - mean always,
         metrics: [success_rate, collision_pedestrian_rate, spl]}
    references_from: bench_restaurant_thesis_sf_via05
    overrides: [env=restaurant, env.pedestrians.model=social_force, episodes=100, navigator.via_spacing=0.5,
                navigator.reach_radius=0.25]
