"""Pure physics of cfddem: near-contact laws, contact sub-models, drag laws.

Near-contact physics (Zhang, Noda & Horio, Powder Technol. 2005), all SI:

- Lubrication between a pair approaching head-on, F_L = -g(h) v_n, with g from the paper's laws
  (:mod:`.near_contact`): classical eq. (6), paraboloid to R eq. (11), K1-corrected eq. (10),
  Maxwell slip eq. (14), K2-corrected eq. (13), K2 = 1.5 (Case 3), and an exact-gap quadrature
  of eqs. (4)/(12) with p(r_cut) = 0 (:mod:`.lubrication_quadrature`, tables
  :mod:`.law_tables`). General pairs use the reduced radius and mass (:mod:`.pair_geometry`).
- Van der Waals attraction eq. (17), floored at Z0 = 4e-10 m (:mod:`.constants`).
- Isolated-pair theory (:mod:`.pair_theory`): along the path m_eff dv = g dh, so the critical
  contact/escape Stokes numbers, velocities and the restitution e = v_e / v0 follow from the
  integral of the law (exact quadrature; an energy ODE in h with van der Waals), beside the
  paper's closed forms eqs. (22)-(28). St = m_eff v0 / (12 pi mu r_eff^2) (= eq. 20 for
  identical spheres, reduced mass m/2, which the paper's numbers require).
- Regime selection Case 1/2/3 (:mod:`.regime`); Table 1 presets (:mod:`.materials`);
  single-sphere drag, terminal and minimum fluidization velocities (:mod:`.single_sphere`).
"""
