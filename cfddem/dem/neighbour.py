"""Neighbour search: cell lists and a half Verlet list (pairs i < j within reach + skin).

The list is CSR (``start[i] .. start[i+1]`` index ``nbr`` and the per-slot contact history).
The history is stored column-major (``HIST_ORDER``): the force loop reads the state column of
every listed pair each step but the other columns only for pairs in range, so one column
is one contiguous stream.
History belongs to the contact: at a rebuild each new slot (i, j) copies the history of the
old slot holding the same pair, found through the permutation that cell sorting applied
(``perm[k]`` = old row of new row k), so it survives both rebuilds and re-sorting.
Stripes of consecutive rows (:func:`cut_stripes`) let the force kernel add each pair to both
particles without races (:mod:`cfddem.dem.kernels`); a DEM with two lists (contact and near
contact, :class:`cfddem.dem.system.DEMSystem`) cuts its stripes for the wider reach of the
two.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .layout import H_SX, H_SZ

HIST_ORDER = "F"
STRIPE_MULTIPLE = 4


@njit(cache=True)
def cell_sort(x, lo, cell, dims):
    """Counting sort of particles by cell (``cell``: (3,) widths): (order, cell_start, cid).

    ``order`` lists particle rows cell by cell (x fastest), ``cell_start`` (n_cells + 1) the
    CSR offsets, ``cid`` each particle's cell. Points outside the grid go to its edge cells."""
    n = x.shape[0]
    nx, ny, nz = dims[0], dims[1], dims[2]
    n_cells = nx * ny * nz
    cid = np.empty(n, dtype=np.int64)
    counts = np.zeros(n_cells + 1, dtype=np.int64)
    for i in range(n):
        cx = min(max(int((x[i, 0] - lo[0]) / cell[0]), 0), nx - 1)
        cy = min(max(int((x[i, 1] - lo[1]) / cell[1]), 0), ny - 1)
        cz = min(max(int((x[i, 2] - lo[2]) / cell[2]), 0), nz - 1)
        c = cx + nx * (cy + ny * cz)
        cid[i] = c
        counts[c + 1] += 1
    for c in range(n_cells):
        counts[c + 1] += counts[c]
    cell_start = counts.copy()
    order = np.empty(n, dtype=np.int64)
    fill = counts[:n_cells].copy()
    for i in range(n):
        c = cid[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, cell_start, cid


@njit(cache=True)
def near_rows(i, x, radius, extra, cid, order, cell_start, dims, nbr, s):
    """Every j > i with |x_i - x_j| < r_i + r_j + extra, from the 27 cells around i's cell:
    written to ``nbr[s], nbr[s + 1], ...`` as far as ``nbr`` reaches (the rest only counted).
    Returns the slot after the last one found.

    The three cells of a stencil row are consecutive in ``order`` (x varies fastest), so each
    row is one run of candidates; the distance is computed for every candidate and tested
    together with j > i, one branch that is rarely taken (a separate j > i test is taken half
    the time at random and cost a third of the search)."""
    nx, ny, nz = dims[0], dims[1], dims[2]
    room = nbr.shape[0]
    c = cid[i]
    cx = c % nx
    cy = (c // nx) % ny
    cz = c // (nx * ny)
    xi, yi, zi = x[i, 0], x[i, 1], x[i, 2]
    ri = radius[i]
    x0, x1 = max(cx - 1, 0), min(cx + 2, nx)
    for zz in range(max(cz - 1, 0), min(cz + 2, nz)):
        for yy in range(max(cy - 1, 0), min(cy + 2, ny)):
            row = nx * (yy + ny * zz)
            for q in range(cell_start[row + x0], cell_start[row + x1]):
                j = order[q]
                lim = ri + radius[j] + extra
                dx = xi - x[j, 0]
                dy = yi - x[j, 1]
                dz = zi - x[j, 2]
                if (dx * dx + dy * dy + dz * dz < lim * lim) & (j > i):
                    if s < room:
                        nbr[s] = j
                    s += 1
    return s


@njit(cache=True, parallel=True)
def gather_pairs(x, radius, extra, cid, order, cell_start, dims, rows, counts):
    """The one search of a build: row i's partners j > i within r_i + r_j + extra into
    ``rows[i, :]`` in the order found, and their number into ``counts[i]`` (when a row holds
    more than the width of ``rows``, the rest are counted, not written)."""
    for i in prange(x.shape[0]):
        counts[i] = near_rows(i, x, radius, extra, cid, order, cell_start, dims, rows[i], 0)


@njit(cache=True, parallel=True)
def compact_pairs(rows, start, nbr, hist, perm, old_start, old_nbr, old_hist):
    """The half list from :func:`gather_pairs`' rows: row i into slots ``start[i] ..
    start[i+1]``, sorted by j (memory-order access in the force loop), each slot with the
    history of the same pair in the old list (``perm``: new row -> old row), zero if new. Where
    the re-sort swapped the pair's order (the new i was the old j), the tangential spring
    elongation, a vector of i relative to j, changes sign; every other history column is
    symmetric in i and j (states, times, gaps, speeds, normal forces and impulses along the
    normal from j to i)."""
    n = start.shape[0] - 1
    nh = hist.shape[1]
    for i in prange(n):
        s0, s1 = start[i], start[i + 1]
        for a in range(s1 - s0):
            nbr[s0 + a] = rows[i, a]
        for a in range(s0 + 1, s1):  # insertion sort by j (short rows)
            v = nbr[a]
            b = a - 1
            while b >= s0 and nbr[b] > v:
                nbr[b + 1] = nbr[b]
                b -= 1
            nbr[b + 1] = v
        for a in range(s0, s1):
            pi = perm[i]
            pj = perm[nbr[a]]
            lo = min(pi, pj)
            hi = max(pi, pj)
            found = -1
            if lo < old_start.shape[0] - 1:
                for b in range(old_start[lo], old_start[lo + 1]):
                    if old_nbr[b] == hi:
                        found = b
                        break
            if found >= 0:
                for k in range(nh):
                    hist[a, k] = old_hist[found, k]
                if pi > pj:  # the pair's i and j swapped: the elongation (of i relative to
                    for k in range(H_SX, H_SZ + 1):  # j) changes sign; the rest is symmetric
                        hist[a, k] = -hist[a, k]
            else:
                for k in range(nh):
                    hist[a, k] = 0.0


@njit(cache=True)
def row_reach(n, start, nbr):
    """The largest j - i of a listed pair (i, j) (at least 1)."""
    reach = 1
    for i in range(n):
        for s in range(start[i], start[i + 1]):
            reach = max(reach, nbr[s] - i)
    return reach


@njit(cache=True)
def cut_stripes(n, reach):
    """Cut rows 0..n-1 into stripes (CSR offsets) at least ``reach`` rows wide, so that the
    pairs owned by a stripe, none reaching further than ``reach`` rows, touch only its own
    rows and the next stripe's. The count is a multiple of STRIPE_MULTIPLE when there is
    room, so that each parity shares out evenly over 1, 2 or 4 threads (the cut itself never
    depends on the thread count)."""
    n_stripes = max(1, n // reach)
    if n_stripes >= STRIPE_MULTIPLE:
        n_stripes -= n_stripes % STRIPE_MULTIPLE
    width = (n + n_stripes - 1) // n_stripes
    out = np.empty(n_stripes + 1, dtype=np.int64)
    for k in range(n_stripes):
        out[k] = min(k * width, n)
    out[n_stripes] = n
    return out


def stripes(n, start, nbr):
    """Stripes (:func:`cut_stripes`) at least as wide as the largest j - i of a listed pair
    (i, j) of one list."""
    return cut_stripes(n, row_reach(n, start, nbr))


class NeighbourList:
    """Half Verlet list with skin over a cell grid covering the box [lo, hi].

    Parameters
    ----------
    lo, hi : (3,) float64
        Box corners [m] (the grid covers it; particles outside go to edge cells).
    reach : float
        Largest gap at which any pair interacts [m] (0 dry; h0 with near-contact on).
    skin : float
        Verlet skin [m]; the list is rebuilt when a particle moved more than skin/2.
    r_max : float
        Largest particle radius [m] (sets the cell size 2 r_max + reach + skin).
    n_hist : int
        Contact-history floats per slot.
    """

    FIRST_ROW_WIDTH = 16  # partners per row the first build makes room for

    # checkpointed (cfddem.statedict): the list, its contact history and how it grew
    STATE = ("start", "nbr", "hist", "stripe_start", "row_reach", "builds", "row_width")
    REBUILT = ("lo", "hi", "extra", "skin", "dims", "cell", "n_hist")  # from the set-up

    def __init__(self, lo, hi, reach, skin, r_max, n_hist):
        self.lo = np.asarray(lo, dtype=np.float64)
        self.hi = np.asarray(hi, dtype=np.float64)
        self.extra = float(reach + skin)
        self.skin = float(skin)
        width = 2.0 * r_max + self.extra
        span = np.maximum(self.hi - self.lo, width)
        self.dims = np.array([max(1, math.floor(s / width)) for s in span],
                             dtype=np.int64)
        # cells at least `width` wide: a 27-cell stencil holds every pair within reach
        self.cell = span / self.dims
        self.n_hist = n_hist
        self.start = np.zeros(1, dtype=np.int64)
        self.nbr = np.zeros(0, dtype=np.int64)
        self.hist = np.zeros((0, n_hist), order=HIST_ORDER)
        self.stripe_start = np.zeros(1, dtype=np.int64)
        self.row_reach = 1
        self.builds = 0
        self.row_width = self.FIRST_ROW_WIDTH

    def sort_order(self, x) -> np.ndarray:
        """Permutation that orders particles by cell (new row k = old row order[k])."""
        order, _, _ = cell_sort(x, self.lo, self.cell, self.dims)
        return order

    def build(self, x, radius, perm=None) -> None:
        """Rebuild for positions ``x``; ``perm`` maps new rows to the rows of the last build
        (identity if None) so that each pair keeps its contact history.

        One search (:func:`gather_pairs`) into rows of ``row_width`` partners, then the CSR
        list (:func:`compact_pairs`); a row that did not fit makes the search run again with
        rows wide enough. The width follows the fullest row of the last build (x 1.25 + 2), so
        the second search is rare; the list is the same whatever the width."""
        n = x.shape[0]
        if perm is None:
            perm = np.arange(n, dtype=np.int64)
        order, cell_start, cid = cell_sort(x, self.lo, self.cell, self.dims)
        counts = np.zeros(n, dtype=np.int64)
        rows = np.empty((n, self.row_width), dtype=np.int64)
        gather_pairs(x, radius, self.extra, cid, order, cell_start, self.dims, rows, counts)
        fullest = int(counts.max()) if n else 0
        if fullest > self.row_width:
            rows = np.empty((n, fullest), dtype=np.int64)
            gather_pairs(x, radius, self.extra, cid, order, cell_start, self.dims, rows, counts)
        self.row_width = max(self.FIRST_ROW_WIDTH // 2, (5 * fullest) // 4 + 2)
        start = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(counts, out=start[1:])
        m = int(start[-1])
        nbr = np.empty(m, dtype=np.int64)
        hist = np.empty((m, self.n_hist), order=HIST_ORDER)
        compact_pairs(rows, start, nbr, hist, perm, self.start, self.nbr, self.hist)
        self.start, self.nbr, self.hist = start, nbr, hist
        self.row_reach = int(row_reach(n, start, nbr))
        self.stripe_start = cut_stripes(n, self.row_reach)
        self.builds += 1

    def clear(self, n: int) -> None:
        """An empty list over ``n`` particles (no pairs; not counted as a build)."""
        self.start = np.zeros(n + 1, dtype=np.int64)
        self.nbr = np.zeros(0, dtype=np.int64)
        self.hist = np.zeros((0, self.n_hist), order=HIST_ORDER)
        self.row_reach = 1
        self.stripe_start = cut_stripes(n, 1)

    @property
    def n_slots(self) -> int:
        return self.nbr.shape[0]
