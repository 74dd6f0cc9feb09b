# glider-benchmark's PPO, in rl-zoo3's format (python -m rl_zoo3.train --algo ppo --env <id> --gym-packages glider_rl
# -conf configs/benchmark/ppo.yml). SB3's defaults (Schulman et al. 2017's clip 0.2, GAE 0.95, 10 epochs, lr 3e-4),
# untuned, on four envs of 512 steps per update (2,048 transitions, SB3's default batch) and VecNormalize; the Glide's
# entry is tuned (below).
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

# The Glide (README "The glide from scratch", and how each choice was found): the range reward shaped by the range
# limit's potential (reward.GlideReward), unnormalised; the position dropped (a policy trained on 120 s episodes never
# saw P_N beyond 25 km; the full glide flies 150); a smaller first action spread (std 0.37 of the fins' range, not 1);
# episodes drawn over both launches and both conditions, a quarter of them started at the launch itself; a radar
# altimeter's channel in the observation (low_altitude: the final float below 300 ft, which a normalised h does not
# resolve); acting at 5 Hz with a 20 s horizon (gamma 0.99), four envs of 2,048 steps per update in minibatches of 256,
# 3 M steps; the trial flown at its best curve point (glider-benchmark's best/, on the calm nominal LC2 glide).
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
