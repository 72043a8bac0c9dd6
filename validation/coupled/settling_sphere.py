"""Terminal velocity of one sphere settling in still air, two-way coupled.

``python validation/coupled/settling_sphere.py`` runs ``cases/settling_sphere`` and writes
settling_sphere.png and settling_sphere.json.

Reference: u_t of the drag correlation the case uses at eps -> 1 (Wen & Yu -> Schiller &
Naumann), from ``cfddem.physics.single_sphere.terminal_velocity`` (root of the force balance),
and the velocity history v(t) from integrating m dv/dt = (m - rho_f V) g - 3 pi mu d f(Re) v
with scipy's solve_ivp. Pass: the slip speed |v_p - u_gas(x_p)| at the end is within 2% of u_t.
Also reported: the ground-frame speed |v_p|, which differs from the slip by the gas velocity the
sphere itself induces in its cells (a known CFD-DEM self-induced error, of order 3 pi d / cell
size for Stokes flow).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pyvista as pv
from scipy.integrate import solve_ivp

from cfddem.config.typed import typed
from cfddem.physics.constants import G
from cfddem.physics.drag import cd_re_24_schiller_naumann
from cfddem.physics.single_sphere import terminal_velocity
from cfddem.scenes import load_case

HERE = Path(__file__).parent
CASE = HERE.parents[1] / "cases" / "settling_sphere"
TOL = 0.02


def main(argv=None) -> int:
    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args(argv)
    _, _, scene, cfg = load_case(CASE, ["run.progress=false", "output.vtk_every={time = 0.01}",
                                        "output.snapshot=false"])
    out = Path(tempfile.mkdtemp(prefix="settling_sphere_"))
    scene.run(CASE, cfg, out)
    reader = pv.get_reader(str(out / "particles.pvd"))
    times, vp, ug = [], [], []
    for t in reader.time_values:
        reader.set_active_time_value(t)
        m = reader.read()[0]
        times.append(t)
        vp.append(m.point_data["velocity"][0, 1])
        ug.append(m.point_data["gas_velocity"][0, 1])
    times, vp, ug = np.array(times), np.array(vp), np.array(ug)
    d = cfg["particles"]["diameter"]
    ph = scene.build.physics(typed(cfg, scene.SCHEMA))
    rho_p, rho_f, mu = ph.rho_p, ph.rho_f, ph.mu
    u_t = terminal_velocity(d, rho_p, rho_f, mu, "schiller_naumann")
    vol = math.pi * d ** 3 / 6
    mass = rho_p * vol

    def rhs(_t, y):
        v = y[0]  # downward speed
        re = rho_f * abs(v) * d / mu
        return [((mass - rho_f * vol) * G - 3 * math.pi * mu * d
                 * cd_re_24_schiller_naumann(re) * v) / mass]

    ode = solve_ivp(rhs, (0, times[-1]), [0.0], dense_output=True, rtol=1e-10, atol=1e-12)
    slip_end = abs(vp[-1] - ug[-1])
    ground_end = abs(vp[-1])
    err_slip = slip_end / u_t - 1
    err_ground = ground_end / u_t - 1
    ok = abs(err_slip) < TOL
    hist_dev = float(np.max(np.abs(-vp - ode.sol(times)[0])) / u_t)
    tt = np.linspace(0, times[-1], 300)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(tt, ode.sol(tt)[0], "k-", lw=1, label="ODE, Schiller-Naumann (isolated sphere)")
    ax.plot(times, -vp, "o", ms=3, label="CFD-DEM |v_p| (ground frame)")
    ax.plot(times, ug - vp, "s", ms=3, mfc="none", label="CFD-DEM slip u_gas(x_p) - v_p")
    ax.axhline(u_t, color="r", lw=0.8, label=f"u_t = {u_t:.4f} m/s")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("downward speed [m/s]")
    ax.set_title(f"glass sphere d = {d * 1e6:.0f} um in air: slip {100 * err_slip:+.2f} %, "
                 f"ground {100 * err_ground:+.2f} %", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "settling_sphere.png", dpi=120)
    res = {"u_t_correlation": u_t, "slip_speed_end": slip_end, "ground_speed_end": ground_end,
           "gas_velocity_at_particle_end": float(ug[-1]), "rel_error_slip": err_slip,
           "rel_error_ground": err_ground,
           "ode_speed_at_end": float(ode.sol(times[-1])[0]),
           "max_history_deviation_over_u_t": hist_dev, "tolerance": TOL, "pass": bool(ok),
           "command": "python validation/coupled/settling_sphere.py"}
    (HERE / "settling_sphere.json").write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps(res))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
