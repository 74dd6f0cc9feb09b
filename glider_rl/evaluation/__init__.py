"""Layer 8: judging controllers: one glide (``rollout``) and the seeded Monte-Carlo comparison with its
statistics and tables (``compare``).

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
