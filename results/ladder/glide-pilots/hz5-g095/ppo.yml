# pilot (stop 47): the hz5 pilot with gamma 0.95, a 4 s horizon (20 steps at 5 Hz), not 20 s. The glide reward's
# potential charges a step for the energy it spends, so a step's reward already says how good its glide ratio
# was; if the plateau is the critic's error over a long horizon, a short one should lift it.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 1e6
  gamma: 0.95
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
