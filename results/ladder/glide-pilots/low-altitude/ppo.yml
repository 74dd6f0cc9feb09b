# pilot (stop 49): launch-wide (the recipe of stop 48) with a radar altimeter's channel in the observation
# (low_altitude: min(h above ground, 2,500 ft)). The shipped seed 0 never floats: it slows to Mach 0.43 by 3,000 ft
# and flies into the ground at -6 deg, where the optimum (lqr-optimal) holds Mach 0.56 to 300 ft and then floats level
# for 87 s and 13 km. That float lies in the last 1-2 % of h's range, which a normalised h does not resolve.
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
    low_altitude: true
    control_hz: 5.0
    glide: {level: 1.0, episode_s: 120.0, score: false, launches: [LC1, LC2],
            conditions: [calm, random-wind+turbulence], launch_share: 0.25, mach: 0.08}
