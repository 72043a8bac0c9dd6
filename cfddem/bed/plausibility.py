"""Warnings for a bed case that is valid but almost surely not what its author meant (a unit
slip, a key that the chosen method does not read). Each is one line naming the key, issued as
a :class:`cfddem.errors.RunWarning` by ``check`` and ``run`` (the CLI prints it as one line);
what cannot be meant at all is a ConfigError in :func:`cfddem.bed.build.check` instead.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

from ..errors import RunWarning
from ..physics.constants import G
from ..physics.contact import effective_moduli
from .build import EPS_MF_NOMINAL, depth
from .schema import SCHEMA

FREEBOARD_LIMIT = 100.0
"""Column height over settled-bed height beyond which the column is taken for a unit slip."""


def bed_height(cfg, ph) -> float:
    """Height of the settled bed [m]: the particles' volume spread over the floor at the
    packed voidage EPS_MF_NOMINAL (0.4)."""
    volume = ph.n * math.pi * ph.d ** 3 / 6.0
    return volume / (cfg.domain.width * depth(cfg) * (1.0 - EPS_MF_NOMINAL))


def resting_overlap(cfg, ph, layers: float) -> float:
    """Hertz overlap over R of two touching particles carrying the weight of ``layers``
    particles, delta = (3 F / (4 Y* sqrt(R*)))^(2/3) with F = (4/3) Y* sqrt(R*) delta^(3/2)
    (Johnson 1985, Contact Mechanics, Sec. 4.2; Y*, R* of two identical spheres): an upper
    estimate of the settled bed's overlaps (its bottom contacts share the load)."""
    y_eff, _ = effective_moduli(ph.young, ph.poisson, ph.young, ph.poisson)
    r = 0.5 * ph.d
    force = max(layers, 1.0) * ph.rho_p * math.pi * ph.d ** 3 / 6.0 * G
    delta = (3.0 * force / (4.0 * y_eff * math.sqrt(0.5 * r))) ** (2.0 / 3.0)
    return delta / r


def implausible(cfg, ph, case_dir=None) -> list[str]:
    """The warnings of the module docstring for the typed configuration ``cfg`` and its
    physics ``ph`` (``case_dir``: where bed.settled_file is looked for; None skips that)."""
    out = []
    b, inl, dom = cfg.bed, cfg.inlet, cfg.domain
    if b.method != "positions" and b.positions_file:
        out.append(f"bed.positions_file = {b.positions_file!r} is not read with bed.method = "
                   f"{b.method!r} (it is read with bed.method = 'positions')")
    if b.method != "place" and b.place_height is not None:
        out.append(f"bed.place_height = {b.place_height:g} m is not used with bed.method = "
                   f"{b.method!r} (it is used with bed.method = 'place')")
    default = SCHEMA["bed"]["settled_file"].default
    if (b.method == "settle" and b.cache and case_dir is not None and b.settled_file != default
            and not (Path(case_dir) / b.settled_file).is_file()):
        out.append(f"bed.settled_file = {b.settled_file!r}: no such file in {case_dir}; the bed "
                   "is settled (or taken from the user cache)")
    dx = dom.width / dom.nx
    if 0.0 < inl.jet_width < (1.0 - 1e-9) * dx:
        out.append(f"inlet.jet_width = {inl.jet_width:g} m is narrower than one gas cell "
                   f"({dx:.3g} m): the jet is the whole cell(s) whose centre it covers")
    if b.method == "settle":
        h = bed_height(cfg, ph)
        if h < ph.d:
            out.append(f"particles: {ph.n} particles of {ph.d:g} m cover {h / ph.d:.2g} of the "
                       f"floor of domain.width = {dom.width:g} m (less than one layer): a unit "
                       "slip in domain.width, domain.depth or particles.diameter?")
        elif dom.height > FREEBOARD_LIMIT * h:
            out.append(f"domain.height = {dom.height:g} m is {dom.height / h:.3g} x the settled "
                       f"bed's height ({h:.3g} m): a unit slip?")
        if cfg.contact.normal == "hertz":
            over = resting_overlap(cfg, ph, h / ph.d)
            if over > cfg.contact.max_overlap:
                out.append(f"particles.young = {ph.young:g} Pa: the settled bed's contacts "
                           f"would overlap up to {over:.3g} R under its weight (Hertz), beyond "
                           f"contact.max_overlap = {cfg.contact.max_overlap:g}: a unit slip?")
    return out


def warn_implausible(cfg, ph, case_dir=None) -> None:
    """Issue each line of :func:`implausible` as a RunWarning."""
    for line in implausible(cfg, ph, case_dir):
        warnings.warn(line, RunWarning, stacklevel=2)
