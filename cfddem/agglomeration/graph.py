"""Agglomerates: connected components of the bond graph, tracked from one sample to the next.

A bond is a particle pair whose gap has stayed below the bond gap for at least the
persistence time (``DEMSystem.bonds``). The components of the graph of bonds over all N
particles (:func:`scipy.sparse.csgraph.connected_components`) are the clusters; a cluster of
two or more particles is an agglomerate.

Tracking. Each agglomerate of a new sample inherits the id of the previous agglomerate with
which it shares the most particles, if that agglomerate is not claimed by another one sharing
more (ties: the lower id); the others get new ids. Per sample: births (new id, no particle
previously in an agglomerate), deaths (an old id whose particles are all single now),
growth (a tracked id with more particles) and breakage (a tracked id with fewer particles, or
an old agglomerate whose particles now lie in two or more clusters).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

SAMPLE_UNITS = {"time": "s", "n_particles": "-", "n_bonds": "-", "coordination": "-",
                "n_agglomerates": "-", "fraction_agglomerated": "-", "mean_size_number": "-",
                "mean_size_mass": "-", "mean_agglomerate_size": "-", "largest": "-",
                "births": "-", "deaths": "-", "growth": "-", "breakage": "-"}
"""agglomerates.csv columns and their units (sizes in particles): sample time, particles,
bonds, coordination number (2 bonds / particles), agglomerates (clusters of 2 or more),
fraction of particles in them, number- and mass-weighted mean cluster size (singles
included), mean agglomerate size, largest cluster, and per sample the births, deaths, growth
and breakage of tracked agglomerates."""
SAMPLE_COLUMNS = list(SAMPLE_UNITS)


def clusters(n: int, bonds: np.ndarray) -> np.ndarray:
    """Cluster label per particle id (0..n-1) for the bonds (m, 2) of permanent ids."""
    b = np.asarray(bonds, dtype=np.int64).reshape(-1, 2)
    graph = coo_matrix((np.ones(b.shape[0]), (b[:, 0], b[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


class AgglomerateTracker:
    """Samples of the bond graph: statistics per sample, agglomerate ids, lifetimes.

    Parameters
    ----------
    mass_by_id : (N,) float64
        Particle masses [kg] by permanent id (for the mass-weighted mean size).
    """

    def __init__(self, mass_by_id: np.ndarray):
        self.mass = np.asarray(mass_by_id, dtype=np.float64)
        self.n = self.mass.size
        self.ids = np.full(self.n, -1, dtype=np.int64)  # agglomerate id per particle
        self._next_id = 0
        self.born: dict[int, float] = {}
        self.died: dict[int, float] = {}
        self.max_size: dict[int, int] = {}
        self._time = 0.0

    def sample(self, time: float, bonds: np.ndarray) -> tuple[dict, pd.DataFrame]:
        """Take one sample at ``time`` [s]; returns its statistics row (``SAMPLE_COLUMNS``) and
        the size distribution (columns time, size, count: clusters of each size, singles
        included)."""
        self._time = time
        labels = clusters(self.n, bonds)
        sizes = np.bincount(labels)
        size_of = sizes[labels]
        in_agg = size_of >= 2
        new_ids, stats = self._track(labels, in_agg)
        self.ids = new_ids
        cluster_mass = np.bincount(labels, weights=self.mass)
        n_agg = int(np.count_nonzero(sizes >= 2))
        row = {
            "time": time, "n_particles": self.n, "n_bonds": int(len(bonds)),
            "coordination": 2.0 * len(bonds) / self.n,
            "n_agglomerates": n_agg, "fraction_agglomerated": float(in_agg.mean()),
            "mean_size_number": self.n / sizes.size,
            "mean_size_mass": float(np.sum(cluster_mass * sizes) / np.sum(cluster_mass)),
            "mean_agglomerate_size": float(sizes[sizes >= 2].mean()) if n_agg else 0.0,
            "largest": int(sizes.max()), **stats}
        hist = np.bincount(sizes)
        size_rows = pd.DataFrame({"time": time, "size": np.nonzero(hist)[0],
                                  "count": hist[np.nonzero(hist)[0]]})
        return row, size_rows

    def _track(self, labels: np.ndarray, in_agg: np.ndarray) -> tuple[np.ndarray, dict]:
        old = self.ids
        new = np.full(self.n, -1, dtype=np.int64)
        pairs = pd.DataFrame({"label": labels[in_agg], "old": old[in_agg]})
        overlap = pairs[pairs["old"] >= 0].value_counts().rename("shared").reset_index()
        overlap = overlap.sort_values(["shared", "old"], ascending=[False, True])
        claimed_old, label_id = set(), {}
        for label, old_id in zip(overlap["label"], overlap["old"], strict=True):
            if label in label_id or old_id in claimed_old:
                continue
            label_id[label] = int(old_id)
            claimed_old.add(int(old_id))
        births = 0
        for label in np.unique(labels[in_agg]):
            if label not in label_id:
                label_id[label] = self._next_id
                self.born[self._next_id] = self._time
                self._next_id += 1
                births += 1
        lab = labels[in_agg]
        new[in_agg] = np.array([label_id[k] for k in lab], dtype=np.int64)
        old_sizes = pd.Series(old[old >= 0]).value_counts()
        new_sizes = pd.Series(new[new >= 0]).value_counts()
        for k, s in new_sizes.items():
            self.max_size[int(k)] = max(self.max_size.get(int(k), 0), int(s))
        growth = int(sum(new_sizes.get(k, 0) > s for k, s in old_sizes.items()))
        shrink = {int(k) for k, s in old_sizes.items() if 0 < new_sizes.get(k, 0) < s}
        split = set(pd.DataFrame({"old": old, "label": labels})[old >= 0]
                    .groupby("old")["label"].nunique().loc[lambda c: c > 1].index.astype(int))
        dead = [int(k) for k in old_sizes.index if k not in new_sizes.index]
        deaths = 0
        for k in dead:
            if not np.any(in_agg[old == k]):
                deaths += 1
            self.died[k] = self._time
        return new, {"births": births, "deaths": deaths, "growth": growth,
                     "breakage": len(shrink | split)}

    def lifetimes(self, end_time: float) -> pd.DataFrame:
        """One row per agglomerate id: born, died (NaN if alive at ``end_time``), lifetime
        (to ``end_time`` if alive) [s], alive, largest size."""
        ids = sorted(self.born)
        born = np.array([self.born[k] for k in ids])
        died = np.array([self.died.get(k, np.nan) for k in ids])
        alive = np.isnan(died)
        return pd.DataFrame({"agglomerate": ids, "born": born, "died": died,
                             "lifetime": np.where(alive, end_time, died) - born,
                             "alive": alive, "largest": [self.max_size.get(k, 0) for k in ids]})
