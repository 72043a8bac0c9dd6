"""DEMSystem: particles + contact model + walls + neighbour list, advanced by velocity Verlet."""

from __future__ import annotations

import numba
import numpy as np

from ..statedict import generic_state, load_generic_state
from .flags import check_flags, new_flags
from .interaction import H_EVENT, H_STATE, H_VIN, H_VOUT, N_HIST
from .kernels import pair_forces, run_steps, walls_kick_drift
from .neighbour import HIST_ORDER, NeighbourList
from .state import MODES, ParticleState
from .timestep import auto_time_step, check_user_time_step
from .walls import Walls

_MASKS = {"3d": ((1.0, 1.0, 1.0), (1.0, 1.0, 1.0)),
          "slab": ((1.0, 1.0, 1.0), (1.0, 1.0, 1.0)),
          "2d": ((1.0, 0.0, 1.0), (0.0, 1.0, 0.0))}


class DEMSystem:
    """A soft-sphere DEM of ``state`` with contact ``model`` inside ``walls``.

    Parameters
    ----------
    state : ParticleState
        Particles (modified in place; rows may be re-sorted by cell, see ``pid``).
    model : ContactModel
        Contact sub-model chain.
    walls : Walls
        Planar walls (``Walls.none()`` for none).
    lo, hi : (3,) array
        Domain box [m]: the neighbour grid covers it; a particle centre leaving it stops the run.
    gravity : (3,) array
        Gravitational acceleration [m/s^2].
    dt : float or None
        Time step [s]; None = automatic (``cfddem.dem.timestep``). A user dt larger than the
        automatic one gets a warning naming both.
    v_char : float
        Characteristic impact velocity for the automatic dt [m/s].
    dt_exclude : tuple of str
        Automatic-dt criteria to leave out (``cfddem.dem.timestep``), e.g. ``("rayleigh",)``
        for an isolated pair.
    mode : str
        ``3d``, ``slab`` (3D motion; give front/back walls) or ``2d`` (motion in x-z, rotation
        about y only).
    skin : float or None
        Verlet skin [m]; default 0.4 x the largest radius (LIGGGHTS settle uses 0.2 d).
    sort_every : int
        Re-sort particles by cell every this many neighbour rebuilds (0 = never).
    max_overlap : float
        Overlap (from h_min) above this fraction of the smaller radius stops the run.
    threads : int or None
        Numba threads for the kernels (default: numba's current setting); systems with fewer
        than ``PARALLEL_MIN_PARTICLES`` particles always run on one thread, because waking a
        second thread costs more than the work (and much more on a loaded machine).
    """

    PARALLEL_MIN_PARTICLES = 2000

    def __init__(self, state: ParticleState, model, walls: Walls, lo, hi,
                 gravity=(0.0, 0.0, -9.81), dt=None, v_char=1.0, mode="3d", skin=None,
                 sort_every=20, max_overlap=0.1, threads=None, dt_exclude=()):
        if mode not in MODES:
            raise ValueError(f"mode = {mode!r}: unknown; allowed: " + ", ".join(MODES))
        self.state = state
        self.model = model
        self.walls = walls
        self.lo = np.asarray(lo, dtype=np.float64)
        self.hi = np.asarray(hi, dtype=np.float64)
        self.gravity = np.asarray(gravity, dtype=np.float64)
        self.mode = mode
        self.tmask = np.array(_MASKS[mode][0])
        self.rmask = np.array(_MASKS[mode][1])
        if mode == "2d":
            state.v[:, 1] = 0.0
            state.w[:, 0] = 0.0
            state.w[:, 2] = 0.0
        r_max = float(np.max(state.radius))
        self.skin = 0.4 * r_max if skin is None else float(skin)
        self.sort_every = int(sort_every)
        self.max_overlap = float(max_overlap)
        self.threads = 1 if state.n < self.PARALLEL_MIN_PARTICLES else threads
        self.nct = np.ascontiguousarray(model.law_tables(state.radius))
        self.dt_auto, self.dt_reason = auto_time_step(model, state.radius, state.mass, v_char,
                                                      self.nct, dt_exclude)
        if dt is None:
            self.dt = self.dt_auto
        else:
            self.dt = float(dt)
            check_user_time_step(self.dt, self.dt_auto, self.dt_reason)
        self.nlist = NeighbourList(self.lo, self.hi, model.reach(r_max), self.skin, r_max,
                                   N_HIST)
        n, nw = state.n, walls.count
        self.whist = np.zeros((n * nw, N_HIST), order=HIST_ORDER)
        self.f_ext = np.zeros((n, 3))
        self.flags, self.fvals = new_flags()
        self.step = 0
        self.time = 0.0
        self.events: list[np.ndarray] = []
        self._x_ref = state.x.copy()
        self._rebuild(sort=self.sort_every > 0)
        self._forces(self.dt, with_kick=False)

    # ------------------------------------------------------------------ internals
    def _rebuild(self, sort: bool) -> None:
        st = self.state
        perm = None
        if sort:
            perm = self.nlist.sort_order(st.x)
            st.permute(perm)
            nw = self.walls.count
            rows = (perm[:, None] * nw + np.arange(nw)).ravel()
            self.whist = np.asarray(self.whist[rows], order=HIST_ORDER)
            self.f_ext = np.ascontiguousarray(self.f_ext[perm])
        self.nlist.build(st.x, st.radius, perm)
        self._x_ref = st.x.copy()

    def _forces(self, dt: float, with_kick: bool = True) -> None:
        """Total force at the current positions into ``state.f``, ``state.t``, then the
        closing half kick of the step (none with ``with_kick`` False, e.g. at set-up)."""
        st, nl, m = self.state, self.nlist, self.model
        st.f[:] = st.mass[:, None] * self.gravity
        if self._has_ext:
            st.f += self.f_ext
        st.t[:] = 0.0
        pair_forces(st.x, st.v, st.w, st.f, st.t, st.radius, st.mass, st.mat, nl.start, nl.nbr,
                    nl.stripe_start, nl.hist, m.pp, m.n_mat, m.ids, m.ncp, self.nct, dt,
                    self.max_overlap, self.flags, self.fvals)
        walls_kick_drift(st.x, st.v, st.w, st.f, st.t, st.radius, st.mass, st.inertia, st.mat,
                         self.walls.normal, self.walls.offset, m.wall_material, self.whist,
                         m.pp, m.n_mat, m.ids, m.ncp, self.nct, self.f_ext, self._has_ext,
                         self.gravity[0], self.gravity[1], self.gravity[2], self.tmask,
                         self.rmask, dt, True, 1.0 if with_kick else 0.0, False, self._x_ref,
                         self.lo, self.hi, self.max_overlap, self.flags, self.fvals)

    _has_ext = False

    # ------------------------------------------------------------------ public API
    def advance(self, n_steps: int, f_ext: np.ndarray | None = None) -> None:
        """Advance ``n_steps`` velocity-Verlet steps of ``self.dt``.

        Parameters
        ----------
        n_steps : int
            Number of DEM steps.
        f_ext : (N, 3) float64 array or None
            External force per particle [N] (drag, pressure gradient, buoyancy), in the
            current storage order of ``state`` rows, held constant over the call (it is
            re-sorted with the particles if they are re-sorted). None = no external force.

        With ``NearContact(record=True)`` completed passages are collected at every neighbour
        rebuild and at the end of the call (a pair passing twice between two collections
        keeps only its last passage).

        Raises
        ------
        DEMFailure
            NaN, excessive overlap or a particle leaving the domain, naming particle and step.
        """
        prev = numba.get_num_threads()
        numba.set_num_threads(min(self.threads or prev, numba.config.NUMBA_NUM_THREADS))
        try:
            self._advance(n_steps, f_ext)
        finally:
            numba.set_num_threads(prev)

    def _advance(self, n_steps, f_ext) -> None:
        if f_ext is not None:
            self.f_ext[:] = f_ext
            self._has_ext = True
        elif self._has_ext:
            self.f_ext[:] = 0.0
            self._has_ext = False
        st, nl, m, dt = self.state, self.nlist, self.model, self.dt
        half_skin2 = (0.5 * self.skin) ** 2
        record = m.near is not None and m.near.record
        done = 0
        while done < n_steps:
            k, rebuild = run_steps(
                n_steps - done, st.x, st.v, st.w, st.f, st.t, st.radius, st.mass, st.inertia,
                st.mat, nl.start, nl.nbr, nl.stripe_start, nl.hist, self.walls.normal,
                self.walls.offset, m.wall_material, self.whist, m.pp, m.n_mat, m.ids, m.ncp,
                self.nct, self.f_ext, self._has_ext,
                self.gravity[0], self.gravity[1], self.gravity[2], self.tmask, self.rmask, dt,
                self.lo, self.hi, self._x_ref, half_skin2, self.max_overlap, self.flags,
                self.fvals)
            done += k
            self.step += k
            self.time += k * dt
            check_flags(self.flags, self.fvals, st.pid, self.step, dt, self.max_overlap)
            if rebuild:
                if record:
                    self._collect_events()
                sort = self.sort_every > 0 and self.nlist.builds % self.sort_every == 0
                self._rebuild(sort)
                st, nl = self.state, self.nlist
                self._forces(dt)
                check_flags(self.flags, self.fvals, st.pid, self.step, dt, self.max_overlap)
        if record:
            self._collect_events()

    def _collect_events(self) -> None:
        """Move completed lubrication passages (H_EVENT != 0) into ``self.events`` rows
        (time, id_i, id_j (-2-k: wall k), v_in, touched, v_out)."""
        pid = self.state.pid
        nl = self.nlist
        slots = np.nonzero(nl.hist[:, H_EVENT])[0]
        if slots.size:
            owner = np.searchsorted(nl.start, slots, side="right") - 1
            h = nl.hist[slots]
            self.events.append(np.column_stack([
                np.full(slots.size, self.time), pid[owner], pid[nl.nbr[slots]], h[:, H_VIN],
                h[:, H_EVENT] == 2.0, h[:, H_VOUT]]))
            nl.hist[slots, H_EVENT] = 0.0
        rows = np.nonzero(self.whist[:, H_EVENT])[0]
        if rows.size:
            p, k = np.divmod(rows, self.walls.count)
            h = self.whist[rows]
            self.events.append(np.column_stack([
                np.full(p.size, self.time), pid[p], -2 - k, h[:, H_VIN], h[:, H_EVENT] == 2.0,
                h[:, H_VOUT]]))
            self.whist[rows, H_EVENT] = 0.0

    def event_table(self) -> np.ndarray:
        """All recorded passages so far, (n_events, 6); see ``_collect_events``."""
        return np.vstack(self.events) if self.events else np.zeros((0, 6))

    def open_passages(self) -> np.ndarray:
        """Pairs currently inside the lubrication range: rows (id_i, id_j, v_in, touched)."""
        nl, pid = self.nlist, self.state.pid
        slots = np.nonzero(nl.hist[:, H_STATE])[0]
        owner = np.searchsorted(nl.start, slots, side="right") - 1
        h = nl.hist[slots]
        return np.column_stack([pid[owner], pid[nl.nbr[slots]], h[:, H_VIN],
                                h[:, H_STATE] == 2.0])

    # ------------------------------------------------------------------ checkpoint
    STATE_CHILDREN = ("state", "nlist")

    def state_dict(self) -> dict:
        """Everything that evolves, for an exact restart (copies). GENERIC, so arrays added
        later are checkpointed without edits here: every attribute of the system, of its
        ``state`` (ParticleState) and of its ``nlist`` (NeighbourList) that is a numpy array,
        a number, a string or a list of arrays (:mod:`cfddem.statedict`), e.g. positions,
        velocities, contact and wall history, near-contact passage state, the neighbour
        list, the reference positions of the skin test, step, time, builds, dt."""
        return generic_state(self, self.STATE_CHILDREN)

    def load_state_dict(self, d: dict) -> None:
        """Restore :meth:`state_dict` into a system built from the same configuration."""
        load_generic_state(self, d, self.STATE_CHILDREN)
