"""Layer 5: the Gymnasium environments: ``GliderEnv``, the target task (``TargetEnv``) and the ladder's rungs
(``StabiliseEnv``, ``HeadingEnv``, ``GlideEnv``), their observations and actions, the sensors, the rewards and
the renderer.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
