# pilot (stop 47): the hz5-batch pilot (5 Hz, 8,192 steps per update, minibatches of 256) with its fins' chatter
# charged: 0.02 km per squared change of the normalised fins (env action_change_weight, CAPS's temporal smoothness
# in the reward). The hz5 policy swings its fins 8-12 deg a step (alpha +-0.8-1.3 deg about its mean, the
# optimum's +-0.02); a swing of 0.3 of the fins' range then costs 2 m, what a step off the optimum's speed loses.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 1e6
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
    action_change_weight: 0.02
    glide: {level: 1.0, episode_s: 120.0, score: false, launches: [LC1, LC2],
            conditions: [calm, random-wind+turbulence]}
