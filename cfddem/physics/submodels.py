"""Registries of the contact chain's sub-models and of the drag closures (one leaf module).

In the style of LAMMPS ``pair_style granular`` (src/GRANULAR, ``gran_sub_mod_*``): a contact
is a fixed chain of typed sub-models, one choice per kind, each declaring its name, its
integer id, the parameters it reads (with units), the contact-history columns it needs, how
far beyond solid contact it acts, and the time-step limits it imposes. Kinds:

- ``normal``: elastic normal law (``hertz``, ``linear``);
- ``damping``: normal and tangential dashpot (``restitution``: the dashpot that gives the
  prescribed restitution e for the chosen normal law; e = 1 is the undamped contact, so
  there is no separate ``none``);
- ``tangential``: ``none``, ``history`` (spring with the Coulomb limit);
- ``rolling``: ``none``, ``cdt`` (constant directional torque);
- ``near_law``: lubrication law of the near-contact sub-model (``none``, the paper's laws);
- ``near_scheme``: its time integration (``explicit``, ``exponential``, ``path``);
- ``drag``: gas-particle drag closure (``wen_yu``, ``gidaspow``, ``di_felice``, ``beetstra``).

Everything else is derived from these tables: the integer ids the numba kernels branch on
(the ``NORMAL_HERTZ``, ``LAW_K1``, ... constants below, compile-time globals), the schema
choices (:mod:`cfddem.bed.schema`, :mod:`cfddem.pair.scene`), the CLI choices
(:mod:`cfddem.commands.pair`), the time-step limits (:mod:`cfddem.dem.timestep`) and the
checks of :class:`cfddem.dem.model.ContactModel` (a parameter of a model that is not chosen
is refused naming both).

Ids are append-only: a new model takes the next free id and no id is ever renumbered (numba
caches compiled kernels with the ids folded in as constants). This module imports nothing of
the package, so the kernel modules can import their ids from it. How to add a model:
``docs/contributing.md``.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

REACH_CONTACT = "contact"
"""Acts only in solid contact (h < h_min; h < 0 when dry)."""
REACH_H0 = "h0"
"""Acts beyond contact, up to the near-contact cut-off h0 = h0_over_r x min(R1, R2)."""
REACH_NONE = "none"
"""No range of its own (drag: a gas-particle force; a scheme: the range of its law)."""


@dataclass(frozen=True)
class Param:
    """A parameter a sub-model reads.

    Attributes
    ----------
    name : str
        Its argument name in :class:`cfddem.dem.model.ContactModel` (or the coupler).
    unit : str
        SI unit (``"-"``: dimensionless).
    doc : str
        One-line description.
    default : float or None
        The value that means "not set"; a model that is not chosen refuses any other value.
        ``None``: the parameter is shared (given whatever the choice), never refused.
    positive : bool
        The chosen model needs it > 0.
    key : str
        The dotted case-file key that sets it (bed scene, :mod:`cfddem.bed.schema`): the one
        place a parameter of a registered model is named; the schema takes its unit, doc and
        default from here where the parameter belongs to one model.
    """

    name: str
    unit: str
    doc: str
    default: float | None = None
    positive: bool = False
    key: str = ""


@dataclass(frozen=True)
class SubModel:
    """One registered model of a kind.

    Attributes
    ----------
    kind, name, id : str, str, int
        Kind (``normal``, ...), name used in case files and on the command line, integer id
        passed to the kernels.
    doc : str
        What it is, with its equation and source.
    params : tuple of Param
        Parameters it reads.
    history : tuple of str
        Contact-history columns it needs (names of :mod:`cfddem.dem.layout`, ``H_*``).
    reach : str
        ``REACH_CONTACT``, ``REACH_H0`` or ``REACH_NONE`` (module constants).
    limits : tuple of str
        Names of the time-step limits it imposes (:func:`cfddem.dem.timestep.time_step_limits`).
    tabulated : bool
        (near_law) Its impulse or resistance comes from a table (``law_table``).
    """

    kind: str
    name: str
    id: int
    doc: str
    params: tuple[Param, ...] = ()
    history: tuple[str, ...] = ()
    reach: str = REACH_CONTACT
    limits: tuple[str, ...] = ()
    tabulated: bool = False

    def param(self, name: str) -> Param:
        """The parameter ``name`` (``KeyError`` if the model does not read it)."""
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(f"{self.kind} = {self.name!r} reads no parameter {name!r}")


class Registry(Mapping):
    """The models of one kind: a read-only mapping name -> integer id, plus the entries.

    ``registry[name]`` is the id, ``registry.entry(name)`` the :class:`SubModel`,
    ``registry.name_of(id)`` the name. Iteration is in registration order (the order of the
    schema and CLI choices). :meth:`with_entry` returns an extended copy (for tests and
    plug-ins; the shipped registries are built once below).
    """

    def __init__(self, kind: str, entries):
        self.kind = kind
        self._entries: dict[str, SubModel] = {}
        for e in entries:
            self._add(e)

    def _add(self, e: SubModel) -> None:
        if e.kind != self.kind:
            raise ValueError(f"{e.name!r} is a {e.kind} model, not {self.kind}")
        if e.name in self._entries:
            raise ValueError(f"{self.kind} model {e.name!r} is registered twice")
        taken = {x.id: x.name for x in self._entries.values()}
        if e.id in taken:
            raise ValueError(f"{self.kind} model {e.name!r}: id {e.id} is taken by "
                             f"{taken[e.id]!r}; use {self.next_id()}")
        if e.reach not in (REACH_CONTACT, REACH_H0, REACH_NONE):
            raise ValueError(f"{self.kind} model {e.name!r}: reach {e.reach!r}; allowed: "
                             f"{REACH_CONTACT!r}, {REACH_H0!r}, {REACH_NONE!r}")
        self._entries[e.name] = e

    def __getitem__(self, name: str) -> int:
        return self._entries[name].id

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {dict(self)!r})"

    def entry(self, name: str) -> SubModel:
        """The entry ``name``; ``ValueError`` naming the kind and the allowed names."""
        if name not in self._entries:
            raise ValueError(f"{self.kind} = {name!r}: unknown; allowed: " + ", ".join(self))
        return self._entries[name]

    def name_of(self, model_id: int) -> str:
        """Name of the model with id ``model_id``; ``ValueError`` listing the ids."""
        for e in self._entries.values():
            if e.id == model_id:
                return e.name
        raise ValueError(f"{self.kind} id {model_id!r}: unknown; allowed: "
                         + ", ".join(f"{e.id} ({e.name})" for e in self._entries.values()))

    def choices(self) -> tuple[str, ...]:
        """The names, in registration order (schema and CLI choices)."""
        return tuple(self._entries)

    def entries(self) -> tuple[SubModel, ...]:
        return tuple(self._entries.values())

    def ids_where(self, **match) -> tuple[int, ...]:
        """Ids of the entries whose attributes equal ``match`` (e.g. ``tabulated=True``)."""
        return tuple(e.id for e in self._entries.values()
                     if all(getattr(e, k) == v for k, v in match.items()))

    def next_id(self) -> int:
        return max((e.id for e in self._entries.values()), default=-1) + 1

    def with_entry(self, entry: SubModel) -> Registry:
        """A copy with ``entry`` added (same checks as the shipped registries)."""
        return Registry(self.kind, list(self._entries.values()) + [entry])


# ---------------------------------------------------------------------------------- normal
NORMAL_IDS = Registry("normal", [
    SubModel("normal", "hertz", 0,
             "Hertz, LIGGGHTS model hertz: k_n = 4/3 Y* sqrt(R* delta) (secant), "
             "k_t = 8 G* sqrt(R* delta) (cfddem.physics.contact)",
             params=(Param("young", "Pa", "Young's modulus of each material",
                           key="particles.young"),
                     Param("poisson", "-", "Poisson's ratio of each material",
                           key="particles.poisson")),
             limits=("rayleigh", "hertz")),
    SubModel("normal", "linear", 1,
             "linear spring: constant k_n, k_t = kt_ratio x k_n (cfddem.physics.contact)",
             params=(Param("kn_linear", "N/m", "normal stiffness k_n", default=0.0,
                           positive=True, key="contact.kn_linear"),
                     Param("kt_ratio", "-", "tangential over normal stiffness k_t / k_n",
                           default=2.0 / 7.0, key="contact.kt_ratio")),
             limits=("linear",)),
])
NORMAL_HERTZ = NORMAL_IDS["hertz"]
NORMAL_LINEAR = NORMAL_IDS["linear"]

# --------------------------------------------------------------------------------- damping
DAMPING_IDS = Registry("damping", [
    SubModel("damping", "restitution", 0,
             "dashpot giving the restitution e for the normal law: Hertz gamma_n = -2 "
             "sqrt(5/6) beta sqrt(S_n m*), beta = ln e / sqrt(ln^2 e + pi^2) (LIGGGHTS); "
             "linear gamma_n = 2 sqrt(m* k_n) (-ln e)/sqrt(pi^2 + ln^2 e) (Schwager & "
             "Poeschel 2007); e = 1: undamped",
             params=(Param("restitution", "-", "normal coefficient of restitution e, "
                           "0 < e <= 1", key="particles.restitution"),),
             limits=("damping",)),
])

# ------------------------------------------------------------------------------ tangential
TANGENTIAL_IDS = Registry("tangential", [
    SubModel("tangential", "none", 0, "no tangential force"),
    SubModel("tangential", "history", 1,
             "spring-dashpot on the accumulated elongation with the Coulomb limit "
             "|f_t| <= friction |f_n| (LAMMPS mindlin reset)",
             params=(Param("friction", "-", "Coulomb friction coefficient",
                           key="particles.friction"),),
             history=("H_SX", "H_SY", "H_SZ")),
])
TANGENTIAL_NONE = TANGENTIAL_IDS["none"]
TANGENTIAL_HISTORY = TANGENTIAL_IDS["history"]

# --------------------------------------------------------------------------------- rolling
ROLLING_IDS = Registry("rolling", [
    SubModel("rolling", "none", 0, "no rolling resistance"),
    SubModel("rolling", "cdt", 1,
             "constant directional torque M_r = -rolling_friction k_n delta R* w/|w| (Ai et "
             "al. 2011)",
             params=(Param("rolling_friction", "-", "rolling friction coefficient",
                           default=0.0, positive=True, key="particles.rolling_friction"),)),
])
ROLLING_NONE = ROLLING_IDS["none"]
ROLLING_CDT = ROLLING_IDS["cdt"]

# -------------------------------------------------------------------- near-contact: laws
_MU = Param("mu", "Pa s", "gas viscosity", positive=True, key="gas.mu")
_L0 = Param("l0", "m", "mean free path (0: continuum)", key="gas.l0")
_NEAR_HISTORY = ("H_STATE",)
LAW_IDS = Registry("near_law", [
    SubModel("near_law", "none", 0, "no lubrication", history=_NEAR_HISTORY, reach=REACH_H0),
    SubModel("near_law", "classical", 1,
             "eq. (6): paraboloid gap, pressure integrated to infinity",
             params=(_MU,), history=_NEAR_HISTORY, reach=REACH_H0),
    SubModel("near_law", "paraboloid_r", 2,
             "eq. (11): paraboloid gap, eq. (5) pressure integrated to R",
             params=(_MU,), history=_NEAR_HISTORY, reach=REACH_H0),
    SubModel("near_law", "k1", 3,
             "eq. (10) x eq. (11): K1-corrected continuum law (paper, Case 1)",
             params=(_MU,), history=_NEAR_HISTORY, reach=REACH_H0, tabulated=True),
    SubModel("near_law", "slip", 4, "eq. (14): Maxwell slip, paraboloid gap, K2 = 1",
             params=(_MU, _L0), history=_NEAR_HISTORY, reach=REACH_H0),
    SubModel("near_law", "slip_k2", 5,
             "eq. (13) x eq. (14): K2-corrected slip law (paper, Case 2)",
             params=(_MU, _L0), history=_NEAR_HISTORY, reach=REACH_H0, tabulated=True),
    SubModel("near_law", "slip_k15", 6,
             "1.5 x eq. (14): slip law with K2 = 1.5 (paper, Case 3)",
             params=(_MU, _L0), history=_NEAR_HISTORY, reach=REACH_H0),
    SubModel("near_law", "numerical", 7,
             "quadrature of eq. (4)/(12) with the exact gap (8), p(r_cut) = 0",
             params=(_MU, _L0), history=_NEAR_HISTORY, reach=REACH_H0, tabulated=True),
])
LAW_NONE = LAW_IDS["none"]
LAW_CLASSICAL = LAW_IDS["classical"]
LAW_PARABOLOID_R = LAW_IDS["paraboloid_r"]
LAW_K1 = LAW_IDS["k1"]
LAW_SLIP = LAW_IDS["slip"]
LAW_SLIP_K2 = LAW_IDS["slip_k2"]
LAW_SLIP_K15 = LAW_IDS["slip_k15"]
LAW_NUMERICAL = LAW_IDS["numerical"]
TABULATED = LAW_IDS.ids_where(tabulated=True)
"""Law ids whose impulse (and, for ``numerical``, resistance) come from a table."""

# ------------------------------------------------------------------ near-contact: schemes
SCHEME_IDS = Registry("near_scheme", [
    SubModel("near_scheme", "explicit", 0,
             "F_L = -g(h) v_n at force time; unstable once g dt / m_eff > 2",
             reach=REACH_NONE, limits=("lubrication",)),
    SubModel("near_scheme", "exponential", 1,
             "exact decay of v_n over one step for g frozen", reach=REACH_NONE),
    SubModel("near_scheme", "path", 2,
             "exact path impulse m_eff dv = -g dh, solved implicitly for the step",
             reach=REACH_NONE),
])
SCHEME_EXPLICIT = SCHEME_IDS["explicit"]
SCHEME_EXPONENTIAL = SCHEME_IDS["exponential"]
SCHEME_PATH = SCHEME_IDS["path"]

# ------------------------------------------------------------------------------------ drag
DRAG_LAWS = Registry("drag", [
    SubModel("drag", "wen_yu", 0, "Wen & Yu (1966), Schiller-Naumann C_D, eps^-2.65",
             reach=REACH_NONE),
    SubModel("drag", "gidaspow", 1, "Gidaspow (1994): Ergun below eps 0.8, Wen & Yu above",
             reach=REACH_NONE),
    SubModel("drag", "di_felice", 2, "Di Felice (1994), Dallavalle C_D", reach=REACH_NONE),
    SubModel("drag", "beetstra", 3, "Beetstra, van der Hoef & Kuipers (2007), eq. 11",
             reach=REACH_NONE),
])
WEN_YU = DRAG_LAWS["wen_yu"]
GIDASPOW = DRAG_LAWS["gidaspow"]
DI_FELICE = DRAG_LAWS["di_felice"]
BEETSTRA = DRAG_LAWS["beetstra"]

CONTACT_KINDS = {"normal": NORMAL_IDS, "damping": DAMPING_IDS, "tangential": TANGENTIAL_IDS,
                 "rolling": ROLLING_IDS}
"""The dry chain, in evaluation order."""
REGISTRIES = {**CONTACT_KINDS, "near_law": LAW_IDS, "near_scheme": SCHEME_IDS,
              "drag": DRAG_LAWS}
"""Every registry by kind."""
