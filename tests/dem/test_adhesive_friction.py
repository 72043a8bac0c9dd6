"""Adhesion raises the Coulomb limit: a sliding contact held by van der Waals carries
|f_t| = mu |f_c + f_vdw| (Marshall 2009, eq. 31; LAMMPS granular Fncrit), where f_c is the
solid contact force and f_vdw = A r_eff / (6 max(h, z0)^2) the attraction (eq. 17),
computed here independently from the gap."""

import numpy as np

from cfddem.dem import ContactModel, DEMSystem, NearContact, ParticleState, SolidMaterial, Walls

R, A, Z0 = 25e-6, 1e-19, 4e-10
MU = 0.3


def test_sliding_adhesive_contact_sits_on_the_raised_coulomb_limit():
    h_min = 2e-9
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
    checked = 0
    for _ in range(20):
        dem.advance(5, pull[dem.state.pid])
        x = dem.state.in_id_order("x")
        f = dem.state.in_id_order("f")
        d = np.linalg.norm(x[0] - x[1])
        en = (x[0] - x[1]) / d
        h = d - 2 * R
        if h >= h_min:
            continue
        f_vdw = A * (0.5 * R) / (6.0 * max(h, Z0) ** 2)
        f = f - pull
        f_n = np.dot(f[0], en)  # net normal force on 0: f_c - f_vdw
        f_c = f_n + f_vdw
        f_t = np.linalg.norm(f[0] - f_n * en)
        assert abs(f_t - MU * abs(f_c + f_vdw)) <= 1e-9 * f_t
        assert f_t > 1.5 * MU * abs(f_c)  # near balance f_c ~ f_vdw: the old limit was half
        checked += 1
    assert checked >= 10
