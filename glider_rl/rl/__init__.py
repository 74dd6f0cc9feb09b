"""Layer 6: learning machinery that knows nothing of controllers or experiments: replay buffers and the
DDPG/TD3 agent.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
