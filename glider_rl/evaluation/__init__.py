"""Layer 8: judging controllers: one glide (``rollout``) and the seeded Monte-Carlo comparison with its
statistics and tables (``scenarios``, ``runner``, ``statistics``, ``reports``), and the target task's
comparison (``targeting``).

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
