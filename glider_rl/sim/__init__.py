"""Layer 3: the aircraft in JSBSim: the JSBSim root and its assets, property names, the flight
envelope, launch conditions, wind and turbulence, and the ``GliderSim`` wrapper.

See the README's "The package" for the layer order; ``make lint`` enforces it (import-linter).
"""
