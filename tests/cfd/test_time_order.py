"""Second-order time accuracy of the projection scheme with time-varying wall transpiration.

Pressure and wall-velocity coupling only matter for v and w, which test 1 does not exercise; here a
decaying streamwise vortex is driven by oscillating transpiration at both walls, and the error
against a small-dt solution must fall at second order in dt (CN + AB2 + incremental
pressure correction, with the new wall velocity entering both momentum and Poisson equations).
"""

import numpy as np

from poiseuille_control.cfd import ChannelSolver, fields_from_profiles, make_grid

BETA = 2.044
R = 100.0
T = 4.0


def _run(g, dt):
    amp = 1e-3
    f = fields_from_profiles(g, lambda y: 0 * y, lambda y: amp * (1 - y**2) ** 2 + 0j,
                             lambda y: 1j * amp * (-4 * y * (1 - y**2)) / BETA)
    solver = ChannelSolver(g, R, dt)
    for i in range(round(T / dt)):
        t = (i + 1) * dt
        f = solver.step(f, (1e-3 * np.sin(2 * t) * (1 + 1j), 5e-4 * (1 - np.cos(3 * t))))
    return f


def test_time_second_order_with_transpiration():
    g = make_grid(24, 12, BETA, 1.5)
    ref = _run(g, 0.005)
    errs = []
    for dt in (0.2, 0.1, 0.05):
        f = _run(g, dt)
        errs.append([np.abs(f.u - ref.u).max(), np.abs(f.v - ref.v).max(),
                     np.abs(f.w - ref.w).max()])
    errs = np.array(errs)
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all((orders > 1.7) & (orders < 2.3)), (errs, orders)
