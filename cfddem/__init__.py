"""cfddem: two-way coupled CFD-DEM for gas-solid fluidized beds.

Layers (dependencies point one way): ``physics`` <- ``dem``, ``cfd``, ``coupling``
<- ``simulation`` <- ``cli``. All quantities are SI.
"""

__version__ = "0.1.0"
