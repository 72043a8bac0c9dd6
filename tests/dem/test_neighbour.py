"""Neighbour list against brute force; contact history survives rebuilds and re-sorting."""

import numpy as np

from cfddem.dem.neighbour import NeighbourList, count_pairs, fill_pairs, stripes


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
    # tag each slot's history with its pair's identity (i, j)
    for i in range(n):
        for s in range(nl.start[i], nl.start[i + 1]):
            nl.hist[s, 0], nl.hist[s, 1] = i, nl.nbr[s]
    perm = nl.sort_order(x)  # new row k = old row perm[k]
    x2 = x[perm]
    nl.build(x2, radius[perm], perm)
    for k in range(n):
        for s in range(nl.start[k], nl.start[k + 1]):
            a, b = perm[k], perm[nl.nbr[s]]
            assert (nl.hist[s, 0], nl.hist[s, 1]) == (min(a, b), max(a, b))


def test_neighbour_kernels_equal_py_func():
    rng = np.random.default_rng(5)
    n = 40
    x = rng.uniform(0.0, 0.003, size=(n, 3))
    radius = np.full(n, 3e-4)
    nl = NeighbourList(np.zeros(3), np.full(3, 0.003), reach=0.0, skin=1e-4, r_max=3e-4,
                       n_hist=8)
    nl.build(x, radius)
    from cfddem.dem.neighbour import cell_sort

    order, cell_start, cid = cell_sort(x, nl.lo, nl.cell, nl.dims)
    o2, c2, _i2 = cell_sort.py_func(x, nl.lo, nl.cell, nl.dims)
    assert np.array_equal(order, o2) and np.array_equal(cell_start, c2)
    counts, counts2 = np.zeros(n, np.int64), np.zeros(n, np.int64)
    count_pairs(x, radius, nl.extra, cid, order, cell_start, nl.dims, counts)
    count_pairs.py_func(x, radius, nl.extra, cid, order, cell_start, nl.dims, counts2)
    assert np.array_equal(counts, counts2)
    start = np.concatenate(([0], np.cumsum(counts)))
    m = start[-1]
    nbr, nbr2 = np.empty(m, np.int64), np.empty(m, np.int64)
    hist, hist2 = np.empty((m, 8)), np.empty((m, 8))
    ident = np.arange(n)
    fill_pairs(x, radius, nl.extra, cid, order, cell_start, nl.dims, start, nbr, hist, ident,
               nl.start, nl.nbr, nl.hist)
    fill_pairs.py_func(x, radius, nl.extra, cid, order, cell_start, nl.dims, start, nbr2,
                       hist2, ident, nl.start, nl.nbr, nl.hist)
    assert np.array_equal(nbr, nbr2) and np.array_equal(hist, hist2)
    assert np.array_equal(stripes(n, start, nbr), stripes.py_func(n, start, nbr))
