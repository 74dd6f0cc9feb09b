# pilot (stop 48): batch-3m with a quarter of the episodes started at the launch itself (launch_share 0.25) and the
# start's Mach half-width 0.08, not 0.05. batch-3m's bands showed the first 60 s from LC1 as the least learned part of
# the glide: it dives to Mach 0.91 at 28,000-32,000 ft, a Mach that the starts (the optimum's 0.80 +- 0.05) never gave.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 3e6
  gamma: 0.99
  gae_lambda: 0.95
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: {norm_reward: false}
  n_steps: 2048
  batch_size: 256
  policy_kwargs: {log_std_init: -1.0}
  env_kwargs:
    reward: glide
    exclude_position: true
    control_hz: 5.0
    glide: {level: 1.0, episode_s: 120.0, score: false, launches: [LC1, LC2],
            conditions: [calm, random-wind+turbulence], launch_share: 0.25, mach: 0.08}
