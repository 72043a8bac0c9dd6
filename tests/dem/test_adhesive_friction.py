"""Adhesion raises the Coulomb limit: a sliding contact held by van der Waals carries
|f_t| = mu |f_c + f_vdw| (Marshall 2009, eq. 31; LAMMPS granular Fncrit), where f_c is the
solid contact force and f_vdw = A r_eff / (6 h_min^2) the attraction (eq. 17 at the roughness
gap, where the asperities hold the surfaces), computed here independently."""

import numpy as np

from cfddem.dem import ContactModel, DEMSystem, NearContact, ParticleState, SolidMaterial, Walls

R, A, Z0 = 25e-6, 1e-19, 4e-10
MU = 0.3


def test_sliding_adhesive_contact_sits_on_the_raised_coulomb_limit():
    h_min = Z0  # smooth (Case 3): the strongest attraction, F_vdW(z0)
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=MU,
                         near_contact=NearContact(law="none", mu=1.94e-5, h_min=h_min,
                                                  hamaker=A, z0=Z0))
    overlap = 0.005 * R  # about where Hertz balances the attraction (E = 1e7 Pa)
    st = ParticleState.spheres(np.array([[0.0, 0, 0], [2 * R + h_min - overlap, 0, 0]]), R,
                               2650.0, v=np.array([[0, 0.05, 0], [0, -0.05, 0]]))
    dem = DEMSystem(st, model, Walls.none(), np.full(3, -5e-4), np.full(3, 5e-4),
                    gravity=(0, 0, 0), sort_every=0)
    # a tangential pull above the raised limit keeps the contact sliding
    pull = np.array([[0.0, 1.5e-6, 0.0], [0.0, -1.5e-6, 0.0]])
    checked = on_limit = 0
    for _ in range(20):
        dem.advance(5, pull[dem.state.pid])
        x = dem.state.in_id_order("x")
        f = dem.state.in_id_order("f")
        d = np.linalg.norm(x[0] - x[1])
        en = (x[0] - x[1]) / d
        h = d - 2 * R
        if h >= h_min:
            continue
        f_vdw = A * (0.5 * R) / (6.0 * max(h, h_min) ** 2)  # held at h_min in contact
        f = f - pull
        f_n = np.dot(f[0], en)  # net normal force on 0: f_c - f_vdw
        f_c = f_n + f_vdw
        f_t = np.linalg.norm(f[0] - f_n * en)
        limit = MU * abs(f_c + f_vdw)
        assert f_t <= limit * (1 + 1e-9)
        if abs(f_t - limit) <= 1e-9 * limit:  # sliding (the pull also spins the spheres:
            on_limit += 1                     # at times they roll and the contact sticks)
            assert f_t > 1.5 * MU * abs(f_c)  # near balance f_c ~ f_vdw: the old limit was half
        checked += 1
    assert checked >= 10 and on_limit >= 5
