"""Layer 4: what the airframe can do, derived from the sim: trim, linearisation, the trimmed polar, the
optimal glide (the range limit), the reachable footprint and the aero-table
generator.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
