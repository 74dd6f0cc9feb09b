"""Layer 2: where glides run beside each other: the process pool that survives a dead worker
(``workers``) and the Ray backend (``cluster``).

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
