# glider-benchmark's PPO, in rl-zoo3's format (python -m rl_zoo3.train --algo ppo --env <id> --gym-packages glider_rl
# -conf configs/benchmark/ppo.yml). SB3's defaults (Schulman et al. 2017's clip 0.2, GAE 0.95, 10 epochs, lr 3e-4),
# untuned, on four envs of 512 steps per update (2,048 transitions, SB3's default batch) and VecNormalize.
glider_rl/VTailGlider-Stabilise-v0:
  n_timesteps: !!float 2e5
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: true
  n_steps: 512

glider_rl/VTailGlider-Heading-v0:
  n_timesteps: !!float 2e5
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: true
  n_steps: 512

# The Glide: the range reward shaped by the range limit's potential (reward.GlideReward), the position dropped (a
# policy trained on 120 s episodes never saw P_N beyond 25 km; the full glide flies 150), a smaller first action
# spread (std 0.37 of the fins' range, not 1), episodes drawn over both launches and both conditions.
# pilot (stop 46): the unnormalised reward, a longer horizon (gamma 0.995: 20 s at 10 Hz; GAE 0.98), 1.6 M steps
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 1.6e6
  gamma: 0.995
  gae_lambda: 0.98
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: {norm_reward: false}
  n_steps: 512
  policy_kwargs: {log_std_init: -1.0}
  env_kwargs:
    reward: glide
    exclude_position: true
    glide: {level: 1.0, episode_s: 120.0, score: false, launches: [LC1, LC2],
            conditions: [calm, random-wind+turbulence]}
