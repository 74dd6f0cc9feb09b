"""glider-rl: a JSBSim testbed for learned and classical control of an inverted-V-tail glide UAV."""

from importlib.metadata import PackageNotFoundError, version

from gymnasium.envs.registration import register

try:
    __version__ = version("glider-rl")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

ENV_ID = "glider_rl/VTailGlider-v0"
register(id=ENV_ID, entry_point="glider_rl.envs.glider_env:GliderEnv")
