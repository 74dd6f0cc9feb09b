# pilot (stop 47): the gamma-0995 pilot's Glide (the unnormalised reward, a 20 s horizon) acting at 5 Hz, not 10: each
# action held for 24 frames, so the exploration noise lasts 0.2 s and moves the slow glide speed that 10 Hz white
# noise averages out. gamma 0.99 keeps the 20 s horizon (100 steps); 1 M steps fly 200,000 s, 1.25 times the pilot's.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 1e6
  gamma: 0.99
  gae_lambda: 0.95
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: {norm_reward: false}
  n_steps: 512
  policy_kwargs: {log_std_init: -1.0}
  env_kwargs:
    reward: glide
    exclude_position: true
    control_hz: 5.0
    glide: {level: 1.0, episode_s: 120.0, score: false, launches: [LC1, LC2],
            conditions: [calm, random-wind+turbulence]}
