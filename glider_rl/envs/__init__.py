"""Layer 5: the Gymnasium environment: ``GliderEnv``, its observations and actions, the rewards and the
renderer.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
