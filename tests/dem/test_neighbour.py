"""Neighbour list against brute force; contact history survives rebuilds and re-sorting."""

import numpy as np

from cfddem.dem.layout import H_STATE, H_SX, H_SZ, H_V_IN
from cfddem.dem.neighbour import NeighbourList, compact_pairs, gather_pairs, stripes


def brute_pairs(x, radius, extra):
    n = x.shape[0]
    out = set()
    for i in range(n):
        for j in range(i + 1, n):
            if np.linalg.norm(x[i] - x[j]) < radius[i] + radius[j] + extra:
                out.add((i, j))
    return out


def test_half_list_equals_brute_force_and_stripes_separate_pairs():
    rng = np.random.default_rng(3)
    n = 300
    x = rng.uniform(0.0, 0.01, size=(n, 3))
    radius = rng.uniform(2e-4, 5e-4, size=n)
    nl = NeighbourList(np.zeros(3), np.full(3, 0.01), reach=1e-4, skin=2e-4, r_max=5e-4,
                       n_hist=8)
    order = nl.sort_order(x)  # cell order, as the DEM keeps it: short row distances j - i
    x, radius = x[order], radius[order]
    nl.build(x, radius)
    got = {(i, int(j)) for i in range(n) for j in nl.nbr[nl.start[i]:nl.start[i + 1]]}
    assert got == brute_pairs(x, radius, 3e-4)
    # every pair lies in its owner's stripe or the next one: stripes of one parity are
    # independent (race-free force kernel)
    edges = nl.stripe_start
    assert edges[0] == 0 and edges[-1] == n and np.all(np.diff(edges) > 0)
    stripe = np.searchsorted(edges, np.arange(n), side="right") - 1
    assert len(edges) > 3  # the test must exercise several stripes
    for i, j in got:
        assert stripe[j] - stripe[i] in (0, 1)


def test_history_follows_the_pair_through_rebuild_and_permutation():
    rng = np.random.default_rng(4)
    n = 200
    x = rng.uniform(0.0, 0.006, size=(n, 3))
    radius = np.full(n, 4e-4)
    nl = NeighbourList(np.zeros(3), np.full(3, 0.006), reach=0.0, skin=1e-4, r_max=4e-4,
                       n_hist=8)
    nl.build(x, radius)
    # tag each slot's history with its pair's identity (i, j), and give it an elongation of i
    # relative to j (a vector that changes sign with the pair's order): x_i - x_j
    for i in range(n):
        for s in range(nl.start[i], nl.start[i + 1]):
            nl.hist[s, H_STATE], nl.hist[s, H_V_IN] = i, nl.nbr[s]
            nl.hist[s, H_SX:H_SZ + 1] = x[i] - x[nl.nbr[s]]
    perm = nl.sort_order(x)  # new row k = old row perm[k]
    x2 = x[perm]
    nl.build(x2, radius[perm], perm)
    swapped = 0
    for k in range(n):
        for s in range(nl.start[k], nl.start[k + 1]):
            a, b = perm[k], perm[nl.nbr[s]]
            assert (nl.hist[s, H_STATE], nl.hist[s, H_V_IN]) == (min(a, b), max(a, b))
            # the elongation follows the new order: x_i - x_j of the new rows
            assert np.array_equal(nl.hist[s, H_SX:H_SZ + 1], x2[k] - x2[nl.nbr[s]])
            swapped += a > b
    assert swapped > 0  # the re-sort did swap pairs' order


def test_neighbour_kernels_against_numpy_brute_force():
    """Each kernel of the build against a numpy / brute-force version written here: the cell
    index (x fastest, edge cells for outside points), a stable sort by cell with CSR offsets,
    per-row pair counts, rows sorted by j with the history of the same pair carried over (new
    pairs zero), and stripes at least as wide as the largest j - i."""
    from cfddem.dem.neighbour import cell_sort

    rng = np.random.default_rng(5)
    n = 40
    x = rng.uniform(-2e-4, 0.0032, size=(n, 3))  # a few outside the grid: edge cells
    radius = np.full(n, 3e-4)
    nl = NeighbourList(np.zeros(3), np.full(3, 0.003), reach=0.0, skin=1e-4, r_max=3e-4,
                       n_hist=8)
    nl.build(x, radius)
    for i in range(n):  # tag the old list's history with each pair's identity
        for s in range(nl.start[i], nl.start[i + 1]):
            nl.hist[s, :2] = i, nl.nbr[s]
    order, cell_start, cid = cell_sort(x, nl.lo, nl.cell, nl.dims)
    dims = np.asarray(nl.dims)
    ijk = np.clip(((x - nl.lo) / nl.cell).astype(np.int64), 0, dims - 1)
    assert np.array_equal(cid, ijk[:, 0] + dims[0] * (ijk[:, 1] + dims[1] * ijk[:, 2]))
    assert np.array_equal(order, np.argsort(cid, kind="stable"))
    assert np.array_equal(cell_start, np.concatenate(
        ([0], np.cumsum(np.bincount(cid, minlength=int(np.prod(dims)))))))
    pairs = brute_pairs(x, radius, nl.extra)
    assert len(pairs) > 10
    want_counts = np.bincount([i for i, _ in pairs], minlength=n)
    assert want_counts.max() >= 2
    # rows too narrow for the fullest: the rest counted, not written (the build's overflow)
    narrow, counts = np.full((n, 1), -1, np.int64), np.zeros(n, np.int64)
    gather_pairs(x, radius, nl.extra, cid, order, cell_start, nl.dims, narrow, counts)
    assert np.array_equal(counts, want_counts)
    for i in range(n):
        got = [j for j in narrow[i] if j >= 0]
        assert len(got) == min(1, want_counts[i]) and {(i, j) for j in got} <= pairs
    rows = np.full((n, int(want_counts.max())), -1, np.int64)
    gather_pairs(x, radius, nl.extra, cid, order, cell_start, nl.dims, rows, counts)
    start = np.concatenate(([0], np.cumsum(counts)))
    m = start[-1]
    nbr, hist = np.full(m, -1, np.int64), np.full((m, 8), np.nan)
    old = (nl.start.copy(), nl.nbr.copy(), nl.hist.copy())
    perm = np.arange(n)  # rows of x are old rows perm[k]: half kept, half shuffled
    perm[n // 2:] = rng.permutation(perm[n // 2:])
    carried = 0
    compact_pairs(rows, start, nbr, hist, perm, *old)
    for i in range(n):
        row = nbr[start[i]:start[i + 1]]
        assert list(row) == sorted(j for a, j in pairs if a == i)
        for s, j in zip(range(start[i], start[i + 1]), row):
            a, b = sorted((perm[i], perm[j]))
            want = (a, b) if (a, b) in pairs else (0.0, 0.0)  # old pair: carried; new: zero
            carried += (a, b) in pairs
            assert tuple(hist[s, :2]) == want and np.all(hist[s, 2:] == 0.0)
    assert 0 < carried < len(pairs)  # both branches of the carry-over
    edges = stripes(n, start, nbr)
    reach = max(j - i for i, j in pairs)
    assert edges[0] == 0 and edges[-1] == n and np.all(np.diff(edges)[:-1] >= reach)


def test_build_is_the_same_list_whatever_the_row_width():
    """A first search with rows narrower than the fullest row runs again wide enough: the list
    is the brute-force one, and the width then follows the fullest row."""
    rng = np.random.default_rng(6)
    n = 400
    x = rng.uniform(0.0, 0.004, size=(n, 3))  # dense: rows of 10 and more partners
    radius = rng.uniform(2e-4, 3e-4, size=n)
    nl = NeighbourList(np.zeros(3), np.full(3, 0.004), reach=0.0, skin=1e-4, r_max=3e-4,
                       n_hist=4)
    want = brute_pairs(x, radius, nl.extra)
    fullest = int(np.bincount([i for i, _ in want], minlength=n).max())
    assert fullest > 3
    for width in (1, 3, fullest, 4 * fullest):
        nl.row_width = width
        nl.build(x, radius)
        got = {(i, int(j)) for i in range(n) for j in nl.nbr[nl.start[i]:nl.start[i + 1]]}
        assert got == want
        assert nl.row_width == max(nl.FIRST_ROW_WIDTH // 2, 5 * fullest // 4 + 2)
