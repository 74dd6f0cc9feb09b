"""Layer 10: learning a controller: the training config and loop, episode collection, reward
calibration, run files, sweeps, and the from-scratch benchmark on the ladder.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
