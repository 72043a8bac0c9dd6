"""Soft-sphere DEM (numba): particle state, neighbour search, contact chain, walls, integrator.

API for coupling (all arrays SI, contiguous float64, rows in *storage order*)::

    from cfddem.dem import ParticleState, ContactModel, SolidMaterial, NearContact, Walls, \
        DEMSystem
    state = ParticleState.spheres(x, radius, density)            # (N,3), (N,) or scalars
    model = ContactModel([SolidMaterial(young, poisson)], restitution=0.9, friction=0.3,
                         near_contact=NearContact(law="k1", mu=1.8e-5, h_min=2.5e-6))
    dem = DEMSystem(state, model, Walls.box(lo, hi), lo, hi, gravity=(0, 0, -9.81), dt=None)
    for cfd_step in ...:
        f_ext = drag_etc(dem.state.x, dem.state.v, dem.state.radius)   # (N,3) in row order
        dem.advance(n_sub, f_ext)      # n_sub steps of dem.dt, f_ext held constant
        # read dem.state.x, .v, .w, .radius, .mass, .pid (permanent ids), dem.time

Rows may be re-sorted by cell inside ``advance`` (``sort_every`` rebuilds; 0 disables it):
always read the arrays from ``dem.state`` after the call, never keep references across calls,
and use ``state.pid`` (or ``state.in_id_order(name)``) for particle identity. Failures raise
:class:`DEMFailure` naming particle, step and the setting to change. ``dem.dt`` is the time
step (automatic when ``dt=None``: ``dem.dt_auto``, ``dem.dt_reason``). Threads: ``threads=N``
(default numba's setting); below 2,000 particles the kernels run on one thread.

Near-contact passages (``NearContact(record=True)``): ``dem.event_table()`` rows
(time, id_i, id_j or -2-k for wall k, v_in, touched, v_out) of pairs that left h0, and
``dem.open_passages()`` for pairs still inside (captured or in passage).
The isolated-pair scene through the DEM: :func:`cfddem.pair.dem_run.simulate_pair`
(``cfddem pair --dem``).
"""

from .flags import DEMFailure
from .model import ContactModel, NearContact, SolidMaterial
from .state import ParticleState
from .system import DEMSystem
from .walls import Walls

__all__ = ["ContactModel", "DEMFailure", "DEMSystem", "NearContact", "ParticleState",
           "SolidMaterial", "Walls"]
