"""Layer 1, imported by every other: units and frames, run records and run directories, the derived-
model cache, SIGTERM handling and the test-only pause points.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
