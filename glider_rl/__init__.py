"""glider-rl: a JSBSim testbed for learned and classical control of an inverted-V-tail glide UAV."""

from gymnasium.envs.registration import register

ENV_ID = "glider_rl/VTailGlider-v0"
register(id=ENV_ID, entry_point="glider_rl.env:GliderEnv")
