"""Agglomerate graph: components against an independent union-find, tracking of ids through
growth, merging and breakage, and the statistics of one sample."""

import numpy as np
import pytest

from cfddem.agglomeration.graph import AgglomerateTracker, clusters


def union_find_sizes(n, bonds):
    parent = list(range(n))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in bonds:
        parent[find(a)] = find(b)
    roots = [find(a) for a in range(n)]
    return sorted(np.unique(roots, return_counts=True)[1].tolist())


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_components_equal_union_find(seed):
    rng = np.random.default_rng(seed)
    n = 300
    bonds = rng.integers(0, n, size=(200, 2))
    bonds = bonds[bonds[:, 0] != bonds[:, 1]]
    labels = clusters(n, bonds)
    assert sorted(np.bincount(labels).tolist()) == union_find_sizes(n, bonds)
    for a, b in bonds:
        assert labels[a] == labels[b]


def test_sample_statistics_by_hand():
    """Chain 0-1-2 and pair 3-4 among 8 particles of masses 1..8 kg."""
    mass = np.arange(1.0, 9.0)
    row, sizes = AgglomerateTracker(mass).sample(0.5, np.array([[0, 1], [1, 2], [3, 4]]))
    assert row["n_agglomerates"] == 2 and row["largest"] == 3
    assert row["fraction_agglomerated"] == 5 / 8
    assert row["coordination"] == 2 * 3 / 8
    assert row["mean_size_number"] == 8 / 5  # 5 clusters
    # clusters: {0,1,2} mass 6 size 3, {3,4} mass 9 size 2, singles 6, 7, 8
    assert row["mean_size_mass"] == pytest.approx((6 * 3 + 9 * 2 + 6 + 7 + 8) / 36)
    assert row["mean_agglomerate_size"] == 2.5
    assert dict(zip(sizes["size"], sizes["count"], strict=True)) == {1: 3, 2: 1, 3: 1}


def test_ids_follow_growth_merge_and_breakage():
    tr = AgglomerateTracker(np.ones(8))
    tr.sample(0.0, np.array([[0, 1], [2, 3]]))           # A = {0,1}, B = {2,3}
    a, b = tr.ids[0], tr.ids[2]
    row, _ = tr.sample(1.0, np.array([[0, 1], [1, 4], [2, 3]]))  # A grows
    assert tr.ids[4] == a and row["growth"] == 1 and row["births"] == 0
    row, _ = tr.sample(2.0, np.array([[0, 1], [1, 4], [4, 2], [2, 3]]))  # A swallows B
    assert set(tr.ids[[0, 1, 2, 3, 4]]) == {a}
    row, _ = tr.sample(3.0, np.array([[0, 1], [2, 3]]))  # A splits in two
    assert row["breakage"] == 1 and tr.ids[0] == a and tr.ids[2] != a and row["births"] == 1
    life = tr.lifetimes(4.0).set_index("agglomerate")
    assert life.loc[b, "died"] == 2.0 and life.loc[b, "lifetime"] == 2.0
    assert life.loc[a, "alive"] and life.loc[a, "largest"] == 5
