"""Near-contact passages and agglomerates in a bed, set against the isolated-pair theory.

- :mod:`.passages`: the DEM's passage events as a table with the pair theory's Stokes number,
  the measured restitution and the impact angle;
- :mod:`.theory`: e(St), the capture step and St_c*, St_e* of the isolated pair for the law and
  parameters the bed runs with (:mod:`cfddem.physics.pair_theory`);
- :mod:`.graph`: agglomerates as connected components of the bond graph, tracked over time;
- :mod:`.compare`: binned statistics of the bed's passages against the theory;
- :mod:`.figures`: the figure comparing the bed's collisions with the pair theory.
"""
