"""Shared pieces of the granular-gas checks (granular_gas.py, haff_cooling.py and
tests/agglomeration/test_granular_gas.py): the gas in a closed elastic box, and the kinetic
theory it is checked against.

The gas. N identical spheres (FCC of Zhang, Noda & Horio 2005, d = 50 um, rho_p = 1400 kg/m3,
air mu = 1.94e-5 Pa s) placed at random (no two closer than ``excl``) in a cube of side L
chosen for the solids fraction phi = N (pi d^3 / 6) / L^3, no gravity, no gas motion, no drag:
only the DEM contact chain acts. Velocities are Maxwellian, zero mean, rescaled so that the
measured granular temperature is exactly T0. The six walls are frictionless and elastic (a
second material row, restitution 1, ``wall_material`` = 1) and without near-contact forces
(``NearContact(walls=False)``), so they remove no energy. Young's modulus is set low (soft
contacts, overlap about ``OVERLAP`` R at the fast tail of impacts) so that the contact time,
and with it the time step, is affordable: at phi = 1 % a particle flies ~500 contact times
between two collisions, so the collisions are still binary and short (hard-sphere kinetic
theory applies), and the near-contact law is off during the contact (h < h_min), so the
isolated-pair theory's e(St) does not depend on the stiffness.

Kinetic theory (temperature in velocity units, sigma^2 = T/m = <|c|^2>/3 per component).
For two particles of a Maxwellian gas the relative velocity g is Gaussian with variance
2 sigma^2 per component. The collision (or passage) rate per unit volume through the sphere
|r_ij| = D is (1/2) n^2 g(D) int dk D^2 int d^3g f(g) (g.k)^+ (Chapman & Cowling 1970, ch. 16;
Brilliantov & Poeschel 2004, "Kinetic Theory of Granular Gases", ch. 6). For fixed k the
normal component v_n = g.k is a 1D Gaussian of variance 2 sigma^2 independent of the two
tangential components, so the impact (normal) velocity of colliding pairs is flux weighted:

    p(v_n) = v_n / (2 sigma^2) exp(-v_n^2 / (4 sigma^2)),  P(v_n < v) = 1 - exp(-v^2/(4 sigma^2)),

and the rate is Gamma = 2 sqrt(pi) n^2 g(D) D^2 sigma per unit volume, i.e. the collision
frequency of one particle omega = 4 sqrt(pi) n g(D) D^2 sigma. The tangential relative
speed v_t has P(v_t^2 < a) = 1 - exp(-a / (4 sigma^2)), so the near-head-on passages with
impact cosine v_n / sqrt(v_n^2 + v_t^2) >= c (v_t^2 <= k v_n^2, k = 1/c^2 - 1) have, with
s = v_n^2 / (4 sigma^2),

    p(s) ds = (1 + k)/k e^(-s) (1 - e^(-k s)) ds,
    P(s < s*) = (1 + k)/k [(1 - e^(-s*)) - (1 - e^(-(1 + k) s*)) / (1 + k)].

Energy: a collision with normal impact speed v_n and restitution e removes
(1/2) m_eff v_n^2 (1 - e^2) (m_eff = m/2). With constant e the flux-weighted mean of v_n^2 is
4 sigma^2, so d/dt (3/2 sigma^2) = -(omega/2) sigma^2 (1 - e^2) / 1 per particle, i.e.

    d sigma^2 / dt = -(1/3) (1 - e^2) omega sigma^2 = -A sigma^3,
    A = (4 sqrt(pi)/3) (1 - e^2) n g(d) d^2,

whose solution is Haff's law (Haff 1983, J. Fluid Mech. 134, 401) sigma^2(t) = sigma0^2 /
(1 + t/tau)^2 with tau = 2 / (A sigma0) = 6 / ((1 - e^2) omega0) (the same cooling rate
zeta = (1 - e^2) omega / 3 as Brilliantov & Poeschel 2004, ch. 6, in the Maxwellian
approximation; the Sonine correction factor 1 + 3 a2/16 is below 1e-3 for e >= 0.7, van
Noije & Ernst 1998, Granular Matter 1, 57). g(d) is the Enskog factor, Carnahan-Starling
g0 = (1 - phi/2) / (1 - phi)^3; at a larger separation D > d (the near-contact range,
D = 2R + h0) the low-density pair correlation of hard spheres g(D) = 1 + n V_lens(D), V_lens
the overlap volume of two spheres of radius d at distance D (zero beyond 2d), is used (it
gives 1 + 2.5 phi at D = d, the first order of Carnahan-Starling).

Walls (the correction the closed box needs): centres move in the cube of side L' = L - 2R,
so n = N / L'^3 (not N / L^3: 8 % more at L = 37 d), and a centre closer than D to a wall
has part of its collision sphere outside the accessible cube. ``wall_factor`` is the mean
fraction of the sphere |r| = D around a uniform point of the cube that lies inside it
(Monte Carlo, 1 - 3 D / (2 L') to first order). Both are applied; the JSON reports the
nominal (no-wall) values beside them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.spatial import cKDTree

from cfddem.dem import ContactModel, DEMSystem, NearContact, ParticleState, SolidMaterial, Walls

RADIUS = 25e-6          # m, FCC d = 50 um (Zhang, Noda & Horio 2005, Table 1)
RHO_P = 1400.0          # kg/m3
MU_AIR = 1.94e-5        # Pa s (air, 300 K)
POISSON = 0.3
OVERLAP = 0.05          # largest overlap / R at the fast tail of impacts (FAST_TAIL sigma)
FAST_TAIL = 5.0         # relative normal impact speed of the tail, in units of sigma


def box_side(n: int, phi: float, radius: float = RADIUS) -> float:
    """Side L [m] of the cube holding ``n`` spheres at solids fraction ``phi``."""
    return (n * 4.0 / 3.0 * math.pi * radius ** 3 / phi) ** (1.0 / 3.0)


def random_positions(n: int, side: float, radius: float, excl: float,
                     rng: np.random.Generator) -> np.ndarray:
    """(n, 3) centres uniform in [radius + margin, side - radius - margin]^3 with no two closer
    than ``excl`` (random sequential addition; margin = excl/2 - radius keeps wall gaps like
    pair gaps)."""
    margin = max(0.5 * excl - radius, 0.0) + radius
    x = rng.uniform(margin, side - margin, (n, 3))
    for _ in range(1000):
        pairs = cKDTree(x).query_pairs(excl, output_type="ndarray")
        if pairs.size == 0:
            return x
        bad = np.unique(pairs[:, 1])
        x[bad] = rng.uniform(margin, side - margin, (bad.size, 3))
    raise RuntimeError(f"could not place {n} spheres with exclusion {excl:g} m in {side:g} m")


def maxwellian(n: int, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """(n, 3) Gaussian velocities, zero mean, rescaled so <|c|^2>/3 = sigma^2 exactly."""
    v = rng.normal(0.0, sigma, (n, 3))
    v -= v.mean(axis=0)
    return v * (sigma / math.sqrt(np.mean(np.sum(v * v, axis=1)) / 3.0))


def temperature(v: np.ndarray) -> float:
    """sigma^2 = T/m [m^2/s^2]: peculiar kinetic energy per particle and component."""
    c = v - v.mean(axis=0)
    return float(np.mean(np.sum(c * c, axis=1)) / 3.0)


def mass(radius: float = RADIUS, rho: float = RHO_P) -> float:
    return 4.0 / 3.0 * math.pi * radius ** 3 * rho


def hertz_young_for(v_fast: float, overlap: float = OVERLAP, radius: float = RADIUS,
                    rho: float = RHO_P) -> float:
    """Young's modulus [Pa] whose sphere-sphere Hertz overlap at impact speed ``v_fast`` is
    ``overlap`` R: delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, Sec. 11.4),
    E* = E / (2 (1 - nu^2)), R* = R/2, m* = m/2."""
    m_eff, r_eff, delta = 0.5 * mass(radius, rho), 0.5 * radius, overlap * radius
    y_eff = 15.0 * m_eff * v_fast ** 2 / (16.0 * math.sqrt(r_eff) * delta ** 2.5)
    return 2.0 * (1.0 - POISSON ** 2) * y_eff


def linear_kn_for(v_fast: float, overlap: float = OVERLAP, radius: float = RADIUS,
                  rho: float = RHO_P) -> float:
    """Linear stiffness [N/m] with overlap ``overlap`` R at impact speed ``v_fast``:
    delta = v sqrt(m*/k_n)."""
    return 0.5 * mass(radius, rho) * (v_fast / (overlap * radius)) ** 2


@dataclass
class Gas:
    """A gas built by :func:`build_gas`: the DEM, its box and the nominal parameters."""

    dem: DEMSystem
    n: int
    side: float
    phi: float
    sigma0: float
    radius: float


def build_gas(n: int, phi: float, sigma0: float, seed: int, *, near: NearContact | None,
              restitution: float, normal: str = "hertz", excl_gap: float = 0.2 * RADIUS,
              radius: float = RADIUS, rho: float = RHO_P) -> Gas:
    """The gas of the module docstring. ``near`` None: dry contacts (Haff); ``restitution``
    is the sphere-sphere e (e_c of the near-contact theory), walls get 1. ``excl_gap``: the
    smallest initial gap (set above h0 so no pair starts inside the near-contact range)."""
    rng = np.random.default_rng(seed)
    side = box_side(n, phi, radius)
    x = random_positions(n, side, radius, 2.0 * radius + excl_gap, rng)
    v = maxwellian(n, sigma0, rng)
    state = ParticleState.spheres(x, radius, rho, v=v)
    v_fast = FAST_TAIL * sigma0
    e = np.array([[restitution, 1.0], [1.0, 1.0]])
    if normal == "hertz":
        y = hertz_young_for(v_fast, radius=radius, rho=rho)
        model = ContactModel([SolidMaterial(y, POISSON), SolidMaterial(y, POISSON)],
                             restitution=e, friction=0.0, tangential="none", wall_material=1,
                             near_contact=near)
    else:
        kn = linear_kn_for(v_fast, radius=radius, rho=rho)
        model = ContactModel([SolidMaterial(1e9, POISSON), SolidMaterial(1e9, POISSON)],
                             restitution=e, friction=0.0, tangential="none", normal="linear",
                             kn_linear=kn, wall_material=1, near_contact=near)
    lo, hi = np.zeros(3), np.full(3, side)
    # a dilute gas has no packing to carry Rayleigh waves: the contact time sets dt
    dem = DEMSystem(state, model, Walls.box(lo, hi), lo, hi, gravity=(0.0, 0.0, 0.0),
                    v_char=v_fast, dt_exclude=("rayleigh",))
    return Gas(dem, n, side, phi, sigma0, radius)


# ---------------------------------------------------------------- kinetic theory
def g0_carnahan_starling(phi: float) -> float:
    """Enskog contact value g0 = (1 - phi/2) / (1 - phi)^3 (Carnahan & Starling 1969)."""
    return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3


def lens_volume(dist: float, d: float) -> float:
    """Overlap volume of two spheres of radius d whose centres are ``dist`` apart (0 beyond
    2d): pi (2d - r)^2 (r^2 + 4 d r) / (12 r)."""
    if dist >= 2.0 * d:
        return 0.0
    return math.pi * (2.0 * d - dist) ** 2 * (dist ** 2 + 4.0 * d * dist) / (12.0 * dist)


def pair_correlation(dist: float, n_density: float, d: float, phi: float) -> float:
    """g(D): Carnahan-Starling at contact (D = d), 1 + n V_lens(D) beyond (dilute hard
    spheres, first order in density)."""
    if dist <= d * (1.0 + 1e-12):
        return g0_carnahan_starling(phi)
    return 1.0 + n_density * lens_volume(dist, d)


def wall_factor(side_access: float, dist: float, samples: int = 400000,
                seed: int = 12345) -> float:
    """Mean fraction of the sphere of radius ``dist`` around a uniform point of the cube of
    side ``side_access`` that lies inside the cube (Monte Carlo; standard error printed by
    the callers as sqrt(p (1 - p) / samples))."""
    rng = np.random.default_rng(seed)
    p = rng.uniform(0.0, side_access, (samples, 3))
    k = rng.normal(size=(samples, 3))
    k /= np.linalg.norm(k, axis=1)[:, None]
    q = p + dist * k
    return float(np.mean(np.all((q >= 0.0) & (q <= side_access), axis=1)))


@dataclass(frozen=True)
class GasTheory:
    """Collision kinetics of the gas in its box (module docstring)."""

    n: int
    side: float
    radius: float
    dist: float  # collision (or passage) distance D between centres [m]

    @property
    def side_access(self) -> float:
        return self.side - 2.0 * self.radius

    @property
    def n_density(self) -> float:
        """Centres per accessible volume [1/m3]."""
        return self.n / self.side_access ** 3

    @property
    def phi(self) -> float:
        return self.n_density * 4.0 / 3.0 * math.pi * self.radius ** 3

    @property
    def g(self) -> float:
        return pair_correlation(self.dist, self.n_density, 2.0 * self.radius, self.phi)

    @cached_property
    def f_wall(self) -> float:
        return wall_factor(self.side_access, self.dist)

    def omega(self, sigma: float, walls: bool = True) -> float:
        """Collision (passage) frequency of one particle, 4 sqrt(pi) n g(D) D^2 sigma [1/s];
        ``walls`` False: the nominal bulk value n = N / L^3, no wall factor."""
        if walls:
            return 4.0 * math.sqrt(math.pi) * self.n_density * self.g * self.dist ** 2 * sigma \
                * self.f_wall
        n0 = self.n / self.side ** 3
        g0 = pair_correlation(self.dist, n0, 2.0 * self.radius, n0 * 4 / 3 * math.pi
                              * self.radius ** 3)
        return 4.0 * math.sqrt(math.pi) * n0 * g0 * self.dist ** 2 * sigma

    def haff_tau(self, sigma0: float, e: float, walls: bool = True) -> float:
        """Haff time tau = 6 / ((1 - e^2) omega0) [s]."""
        return 6.0 / ((1.0 - e * e) * self.omega(sigma0, walls))


def haff(t, sigma2_0: float, tau: float):
    """Haff's law sigma^2(t) = sigma0^2 / (1 + t/tau)^2."""
    return sigma2_0 / (1.0 + np.asarray(t) / tau) ** 2


def flux_cdf(v, sigma: float, cos_min: float = 0.0):
    """P(v_n < v) for colliding pairs of a Maxwellian gas (module docstring); with
    ``cos_min`` > 0 only passages with impact cosine >= cos_min."""
    s = np.asarray(v, dtype=float) ** 2 / (4.0 * sigma * sigma)
    if cos_min <= 0.0:
        return 1.0 - np.exp(-s)
    k = 1.0 / cos_min ** 2 - 1.0
    return (1.0 + k) / k * ((1.0 - np.exp(-s)) + np.expm1(-(1.0 + k) * s) / (1.0 + k))


def flux_sample(sigma: float, samples: int, rng: np.random.Generator):
    """Monte Carlo of the collisions of a Maxwellian gas, independent of the closed form:
    pairs of Gaussian velocities (variance sigma^2 per component each) and uniform random
    contact normals k, each kept with probability (g.k)^+ / max (rejection on the flux).
    Returns (v_n, impact cosine) of the kept collisions."""
    v1 = rng.normal(0.0, sigma, (samples, 3))
    v2 = rng.normal(0.0, sigma, (samples, 3))
    k = rng.normal(size=(samples, 3))
    k /= np.linalg.norm(k, axis=1)[:, None]
    g = v1 - v2
    vn = np.einsum("ij,ij->i", g, k)
    keep = rng.uniform(0.0, vn.max(), samples) < vn
    cos = vn / np.linalg.norm(g, axis=1)
    return vn[keep], cos[keep]


def energy_loss_rate(sigma2: float, theory: GasTheory, e_of_v, m: float,
                     points: int = 2000) -> float:
    """d sigma^2/dt [m^2/s^3] of a Maxwellian gas whose collisions (at distance D) each
    remove (1/2) m_eff v_n^2 (1 - e(v_n)^2): -(2/(3 n m)) x (1/2) n^2 g 4 pi D^2 f_wall
    x int_0^inf v (m/4) v^2 (1 - e(v)^2) phi(v; 2 sigma^2) dv, phi the 1D Gaussian density.
    Evaluated in s = v^2 / (4 sigma^2) by the trapezoid rule on s in [0, 40], ``points``
    nodes (e(v) has a kink at v_e*; 2000 nodes give 1e-6 relative error for e = const)."""
    sigma = math.sqrt(max(sigma2, 0.0))
    if sigma == 0.0:
        return 0.0
    s = np.linspace(0.0, 40.0, points)
    v = 2.0 * sigma * np.sqrt(s)
    # v^3 exp(-v^2/4s2) dv = 8 sigma^4 s e^-s ds ; phi = exp(..)/sqrt(4 pi sigma^2)
    integrand = 8.0 * sigma ** 4 * s * np.exp(-s) * (1.0 - e_of_v(v) ** 2)
    integral = np.trapezoid(integrand, s) / math.sqrt(4.0 * math.pi * sigma2) * m / 4.0
    n = theory.n_density
    rate_per_volume = 0.5 * n * n * theory.g * 4.0 * math.pi * theory.dist ** 2 \
        * theory.f_wall * integral
    return -2.0 / (3.0 * n * m) * rate_per_volume
