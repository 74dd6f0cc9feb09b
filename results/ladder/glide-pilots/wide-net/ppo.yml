# pilot (stop 49): launch-wide (the recipe of stop 48) with networks of 256-256 for the actor and the critic, not
# SB3's 64-64. The recipe's curves flatten at 0.85-0.89 after 600,000 steps while its action spread has fallen to
# 0.03 (exp(log_std) of the shipped seed 0): what is left to learn is a finer schedule (the float, the top), not
# more exploration.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 3e6
  gamma: 0.99
  gae_lambda: 0.95
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: {norm_reward: false}
  n_steps: 2048
  batch_size: 256
  policy_kwargs: {log_std_init: -1.0, net_arch: [256, 256]}
  env_kwargs:
    reward: glide
    exclude_position: true
    control_hz: 5.0
    glide: {level: 1.0, episode_s: 120.0, score: false, launches: [LC1, LC2],
            conditions: [calm, random-wind+turbulence], launch_share: 0.25, mach: 0.08}
