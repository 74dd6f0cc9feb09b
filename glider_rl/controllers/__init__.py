"""Layer 7: what flies a glide: the ``Policy`` protocol, the LQR and LQG baselines, guidance to an aim
point over them, the ladder's reference pilots, and loaders for learned policies (ours, SB3, any callable).

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
