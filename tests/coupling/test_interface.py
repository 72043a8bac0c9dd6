"""The coupler-gas interface is named: the drag fields the coupler returns carry the names of
the gas solver's keywords, the fluid force is named, and the coupler's records are all
declared when it is built (none appears later)."""

import inspect

import numpy as np
import pytest

from cfddem.cfd.solver import GasSolver
from cfddem.coupling.coupler import FaceDrag, FluidForce
from tests.coupling.test_momentum_balance import face_gradients
from tests.coupling.test_momentum_balance import setup as coupler_setup


def test_face_drag_names_are_the_gas_step_keywords():
    step = inspect.signature(GasSolver.step).parameters
    assert set(FaceDrag._fields) <= set(step)
    assert all(step[name].kind is inspect.Parameter.POSITIONAL_OR_KEYWORD
               for name in FaceDrag._fields)


@pytest.mark.parametrize("implicit", [True, False])
def test_exchange_and_forces_are_named_and_add_no_attribute(implicit):
    grid, c, _pos, vel, u, v, p = coupler_setup(implicit)
    declared = set(vars(c))
    drag = c.exchange(u, v, vel)
    assert isinstance(drag, FaceDrag)
    shapes = {"beta_u": (grid.nx + 1, grid.ny), "src_u": (grid.nx + 1, grid.ny),
              "beta_v": (grid.nx, grid.ny + 1), "src_v": (grid.nx, grid.ny + 1)}
    assert {k: getattr(drag, k).shape for k in FaceDrag._fields} == shapes
    force = c.particle_forces(u, v, *face_gradients(grid, p))
    assert isinstance(force, FluidForce)
    assert force.total.shape == force.drag.shape == vel.shape
    # the pressure-gradient part is what total adds to the drag: non-zero under this gradient
    assert np.abs(force.total - force.drag).max() > 0.0
    assert set(vars(c)) == declared
    u_g, v_g = c.gas_velocity_at_particles(vel.shape[0])
    assert u_g.shape == v_g.shape == (vel.shape[0],)
