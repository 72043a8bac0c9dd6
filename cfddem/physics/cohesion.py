"""The bond a van der Waals contact makes, with the in-contact model the DEM applies.

In contact (gap h below the roughness gap h_min) the asperities hold the mean surfaces at
h_min, so the attraction stays at F0 = F_vdW(h_min) (eq. 17 at max(h_min, z0)), while the solid
contact pushes back with Hertz, F_H = (4/3) Y* sqrt(R*) delta^(3/2) (delta = h_min - h, the
overlap of the asperity contact; Johnson 1985, eq. 4.23). A pair at rest then sits at

    delta_eq = (3 F0 / (4 Y* sqrt(R*)))^(2/3),

and separating it to beyond the cut-off h0 (where the DEM stops the attraction) takes

    W = W_contact + W_gap,
    W_contact = int_0^delta_eq (F0 - F_H) d delta = F0 delta_eq - (2/5) F0 delta_eq
              = (3/5) F0 delta_eq,
    W_gap     = int_h_min^h0 F_vdW dh = A R*/6 (1/max(h_min, z0) - 1/h0)   (h_min >= z0),

the well of eq. (17) between h_min and h0 (eq. 21's A R/(12 Z0) for identical spheres,
h_min = Z0 and h0 -> infinity). W_gap does not depend on the stiffness; W_contact grows as
Y*^(-2/3): softening Y by a factor s multiplies it by s^(-2/3) at the same pull-off force F0
(4e4x softer glass: 1170x). The in-contact attraction that keeps W_contact at its value at the
real modulus, with F0 unchanged outside contact, follows from W_contact ~ F^(5/3) Y*^(-2/3):

    F_contact = F0 (Y*_mod / Y*)^(2/5),

the exponent of Haervig et al. (2017, Powder Technol. 319, 472) for the JKR surface energy,
here for Hertz plus a constant attraction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .near_contact import vdw_force


def hertz_overlap(force: float, y_eff: float, r_eff: float) -> float:
    """Hertz overlap [m] that carries a normal load ``force`` [N]: the inverse of
    F = (4/3) Y* sqrt(R*) delta^(3/2) (Johnson 1985, eq. 4.23)."""
    return (3.0 * force / (4.0 * y_eff * math.sqrt(r_eff))) ** (2.0 / 3.0)


@dataclass(frozen=True)
class Bond:
    """A van der Waals bond at rest (SI units): the attraction in contact ``f_pull`` [N], the
    equilibrium overlap ``overlap`` [m], and the separation energies ``w_contact`` (from the
    equilibrium overlap to h_min) and ``w_gap`` (h_min to h0) [J]."""

    f_pull: float
    overlap: float
    w_contact: float
    w_gap: float

    @property
    def energy(self) -> float:
        """The separation energy W = W_contact + W_gap [J]."""
        return self.w_contact + self.w_gap


def vdw_bond(hamaker: float, r_eff: float, y_eff: float, h_min: float, z0: float, h0: float,
             contact_scale: float = 1.0) -> Bond:
    """The bond of a pair held by van der Waals (eq. 17) with the solid contact at h_min and
    the attraction held at F_vdW(h_min) x ``contact_scale`` inside it (module docstring):
    delta_eq = (3 F / (4 Y* sqrt(R*)))^(2/3), W_contact = (3/5) F delta_eq,
    W_gap = A R*/6 (1/max(h_min, z0) - 1/h0)."""
    f = contact_scale * vdw_force(h_min, r_eff, hamaker, z0)
    delta = hertz_overlap(f, y_eff, r_eff)
    gap = max(h_min, z0)
    w_gap = hamaker * r_eff / 6.0 * (1.0 / gap - 1.0 / h0) if h0 > gap else 0.0
    return Bond(f_pull=f, overlap=delta, w_contact=0.6 * f * delta, w_gap=w_gap)


def softening_scale(y_eff_mod: float, y_eff_real: float) -> float:
    """In-contact attraction factor (Y*_mod / Y*_real)^(2/5) that keeps W_contact of a softened
    contact at its real-modulus value (module docstring; Haervig et al. 2017's exponent)."""
    return (y_eff_mod / y_eff_real) ** 0.4
