"""Shared set-up for the reproduction of Zhang, Noda & Horio (2005): the paper's materials,
pairs, velocities and isolated-pair models, all taken from ``cfddem.physics``.

Conventions (stated once, used by every figure):

- identical spheres of radius R = d/2, h0 = R (the paper's lubrication area);
- u_t is the paper's Stokes terminal velocity (its 0.098 m/s for FCC, d = 50 um, is the Stokes
  value); u_mf is Wen & Yu (1966); the package's default beyond-Stokes u_t (Schiller-Naumann) is
  reported beside it in results.json;
- St = m v0 / (6 pi mu R^2) (eq. 20), i.e. ``PairModel.stokes_number`` with the reduced mass;
- elastic contact, e_c = 1.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from cfddem.physics import pair_theory as pt
from cfddem.physics.materials import fluid, material
from cfddem.physics.pair_geometry import PairGeometry
from cfddem.physics.single_sphere import (
    min_fluidization_wen_yu,
    terminal_velocity,
)

OUT = Path(__file__).resolve().parent
AIR = fluid("air_300K")
FCC = material("fcc")
GB = material("glass_beads")
DIAMETERS = (25e-6, 50e-6, 75e-6, 100e-6)
"""Table 1 size range 25-100 um."""
SLIP_LAWS = ("slip", "slip_k2", "slip_k15", "numerical_slip")
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def geometry(mat, d: float) -> PairGeometry:
    """Two identical spheres of diameter d [m] of material ``mat``."""
    return PairGeometry(0.5 * d, 0.5 * d, mat.rho_p, mat.rho_p)


def u_t(mat, d: float, law: str = "stokes") -> float:
    """Terminal velocity [m/s] (the paper's Stokes value by default)."""
    return terminal_velocity(d, mat.rho_p, AIR.rho_f, AIR.mu, law=law)


def u_mf(mat, d: float) -> float:
    """Minimum fluidization velocity [m/s], Wen & Yu (1966)."""
    return min_fluidization_wen_yu(d, mat.rho_p, AIR.rho_f, AIR.mu)


def model(mat, d: float, law: str, vdw: bool = False) -> pt.PairModel:
    """Isolated-pair model of the package for one law.

    ``law`` is a ``near_contact`` law name; ``numerical`` is the exact-gap quadrature of the
    continuum eq. (4) and ``numerical_slip`` the same law with Maxwell slip, eq. (12).
    Slip laws get the Table 1 mean free path, continuum laws l0 = 0.
    """
    slip = law in SLIP_LAWS
    name = "numerical" if law == "numerical_slip" else law
    return pt.PairModel(geometry(mat, d), AIR.mu, AIR.l0 if slip else 0.0, name,
                        hamaker=mat.hamaker if vdw else 0.0)


def restitution(mdl: pt.PairModel, v0: float, h0: float, h_min: float) -> float:
    """e = v_e / v0 of the package's exact isolated-pair solution (0 if captured)."""
    return pt.collide(mdl, v0, h0, h_min).e


def legend_sizes_styles(ax, diameters, styles, **kw) -> None:
    """One legend: a coloured line per diameter, a black line per (format, meaning) style."""
    handles = [ax.plot([], [], "-", color=c, label=f"d = {d * 1e6:g} um")[0]
               for d, c in zip(diameters, COLORS)]
    handles += [ax.plot([], [], fmt, color="k", label=text)[0] for fmt, text in styles]
    ax.legend(handles=handles, **kw)


def save(fig, name: str) -> str:
    """Write a figure into validation/paper/ and close it; returns the file name."""
    fig.tight_layout()
    fig.savefig(OUT / name, dpi=110)
    plt.close(fig)
    return name


def rel(a: float, b: float) -> float:
    """Relative difference (a - b) / b."""
    return (a - b) / b if b != 0 else math.inf
