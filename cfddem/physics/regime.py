"""Near-contact regime selection (Zhang, Noda & Horio 2005, Sec. 2.2), with reasons as text.

From the minimum approachable gap h_min (roughness) against the mean free path l0 and the
collapse distance, and from the Hamaker constant A:

- Case 3 (van der Waals): A > 0 and the collapse distance h_collapse (eq. 18 at the approach
  velocity v0: 1.5 x eq. 15 x v0 = eq. 17) is at or above h_min: the attraction overcomes the
  lubrication before the asperities touch. Law ``slip_k15`` + van der Waals.
- Case 2 (Maxwell slip): otherwise, if h_min < ``SLIP_NEAR`` l0 = 10 l0. The paper's Case 1
  needs h_min 'much larger than the mean free path'; 10 l0 quantifies 'much': at h = 10 l0 the
  slip law (eq. 14) is already about 16 % below the continuum law (eq. 11) (the correction is
  about 2 l0 / h). Law ``slip_k2``.
- Case 1 (continuum): h_min >= 10 l0. Law ``k1``.

Van der Waals 'matters' in Cases 1-2 when A > 0 and switching it on changes the exactly
integrated restitution e by at least ``VDW_E_TOL`` = 1e-3 (or changes the outcome) at v0;
it is then switched on with the case's law. Slip is on in Cases 2 and 3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import near_contact as nc
from .constants import Z0
from .pair_geometry import PairGeometry
from .pair_theory import PairModel, collapse_distance, collapse_distance_eq18, collide

SLIP_NEAR = 10.0
VDW_E_TOL = 1e-3


@dataclass
class Regime:
    """The selected regime.

    Attributes
    ----------
    case : int
        1, 2 or 3 (Sec. 2.2).
    law : str
        The paper's lubrication law for that case (``near_contact.PAPER_LAW``).
    slip, vdw : bool
        Maxwell slip / van der Waals switched on.
    reasons : list of str
        One line per decision, with the numbers behind it.
    h_collapse : float
        Collapse distance [m] at v0 (eq. 18; nan without attraction).
    slip_correction : float
        1 - g_slip / g_continuum at h_min (eq. 14 over eq. 11) [-].
    vdw_delta_e : float
        Change of e when van der Waals is switched on (nan if not evaluated).
    """

    case: int
    law: str
    slip: bool
    vdw: bool
    reasons: list[str] = field(default_factory=list)
    h_collapse: float = math.nan
    slip_correction: float = math.nan
    vdw_delta_e: float = math.nan


def select_regime(geometry: PairGeometry, mu: float, l0: float, hamaker: float, h_min: float,
                  h0: float, v0: float, e_c: float = 1.0, z0: float = Z0) -> Regime:
    """Pick Case 1, 2 or 3 and the physics to switch on, saying why (module docstring).

    Parameters are SI: viscosity mu, mean free path l0 (0 = continuum liquid), Hamaker constant,
    minimum gap h_min, lubrication-area entry gap h0, approach velocity v0, contact restitution
    e_c, minimum molecular distance z0.
    """
    a_cut = geometry.a_cut
    x_min = h_min / a_cut
    slip_corr = 1.0 - nc.ghat_slip(x_min, 6.0 * l0 / a_cut) / nc.ghat_paraboloid(x_min)
    h_col = math.nan
    if hamaker > 0.0:
        if l0 > 0.0:
            h_col = collapse_distance_eq18(geometry.r_eff, mu, l0, v0, hamaker)
            how = "eq. (18) at v0"
        else:
            h_col = collapse_distance(PairModel(geometry, mu, 0.0, "k1", hamaker, z0), v0, z0,
                                      h0)
            how = "F_vw = g_k1 v0"
    reasons = []
    if hamaker > 0.0 and h_col >= h_min:
        case = 3
        reasons.append(f"Case 3: A = {hamaker:.3g} J > 0 and the collapse distance "
                       f"h_collapse = {h_col:.3g} m ({how}) >= h_min = {h_min:.3g} m: van der "
                       "Waals overcomes lubrication before the roughness touches")
    elif l0 > 0.0 and h_min < SLIP_NEAR * l0:
        case = 2
        reasons.append(f"Case 2: h_min = {h_min:.3g} m < {SLIP_NEAR:g} l0 = "
                       f"{SLIP_NEAR * l0:.3g} m: the gas is not a continuum near contact "
                       f"(slip lowers the force at h_min by {100 * slip_corr:.1f} %)")
    else:
        case = 1
        reasons.append(f"Case 1: h_min = {h_min:.3g} m >= {SLIP_NEAR:g} l0 = "
                       f"{SLIP_NEAR * l0:.3g} m: continuum gas (slip would change the force at "
                       f"h_min by {100 * slip_corr:.1f} %, neglected as in the paper)")
    law = nc.PAPER_LAW[case]
    reasons.append(f"lubrication law {law!r}: {nc.LAW_EQUATIONS[law]}")
    slip = case >= 2
    reasons.append(("slip on" if slip else "slip off") + f" (h_min / l0 = {h_min / l0:.3g})"
                   if l0 > 0.0 else "slip off (l0 = 0: continuum fluid)")
    regime = Regime(case, law, slip, case == 3, reasons, h_col, slip_corr)
    if hamaker <= 0.0:
        reasons.append("van der Waals off (A = 0)")
    elif case == 3:
        reasons.append("van der Waals on (Case 3)")
    else:
        base = PairModel(geometry, mu, l0, law, 0.0, z0)
        with_vdw = PairModel(geometry, mu, l0, law, hamaker, z0)
        r0 = collide(base, v0, h0, h_min, e_c)
        r1 = collide(with_vdw, v0, h0, h_min, e_c)
        regime.vdw_delta_e = r1.e - r0.e
        regime.vdw = abs(regime.vdw_delta_e) >= VDW_E_TOL or r0.stage != r1.stage
        outcome = "" if r0.stage == r1.stage else \
            f", and the outcome from {r0.stage!r} to {r1.stage!r}"
        reasons.append(("van der Waals on" if regime.vdw else "van der Waals off")
                       + f": switching it on changes e by {regime.vdw_delta_e:+.2e} "
                       f"(threshold {VDW_E_TOL:g}){outcome}; h_collapse = {h_col:.3g} m < h_min")
    return regime
