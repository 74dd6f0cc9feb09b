"""Layer 9: the paper's figures and Tacview ACMI files, drawn from evaluation results.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
