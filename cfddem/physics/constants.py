"""Physical constants used by the near-contact physics (SI)."""

from __future__ import annotations

Z0 = 4.0e-10
"""Minimum molecular (repulsive) distance between two surfaces in 'physical' contact [m]
(Israelachvili 1991, as used by Zhang, Noda & Horio 2005, Sec. 1 and eq. 21)."""

G = 9.81
"""Gravitational acceleration [m/s^2] (the paper's u_t = 0.098 m/s is reproduced with it)."""
