"""Test 1: exact decaying solution u = cos(pi y/2) cos(beta z) exp(-(pi^2/4 + beta^2) t / R).

With v = w = 0 the lift-up and convective terms vanish identically, so this isolates the
diffusion discretisation (space: stretched FV; time: Crank-Nicolson); refining grid and dt
together must give second-order convergence.
"""

import numpy as np
import pytest
import scipy.optimize

from poiseuille_control.cfd import (
    ChannelSolver,
    fields_from_profiles,
    make_grid,
    mode_energy,
    sample_profiles,
)

BETA = 2.044
R = 50.0
T = 5.0
RATE = (np.pi**2 / 4 + BETA**2) / R


def _run(ny, nz, dt, stretching):
    g = make_grid(ny, nz, BETA, stretching)
    f = sample_profiles(g, lambda y: np.cos(np.pi * y / 2) + 0j, lambda y: 0 * y, lambda y: 0 * y)
    solver = ChannelSolver(g, R, dt)
    n = round(T / dt)
    e_mid = None
    for i in range(n):
        f = solver.step(f, (0j, 0j))
        if i + 1 == n // 5:
            e_mid = mode_energy(f, g)
    exact = (np.cos(np.pi * g.y_centres / 2)[:, None] * np.cos(BETA * g.z_centres)[None, :]
             * np.exp(-RATE * T))
    weights = g.dy[:, None] * g.dz
    err = np.sqrt((weights * (f.u - exact) ** 2).sum() / (weights * exact**2).sum())
    # Energy decays at twice the amplitude rate.
    rate = np.log(e_mid / mode_energy(f, g)) / (2 * (T - (n // 5) * dt))
    assert np.abs(f.v).max() == 0.0 and np.abs(f.w).max() == 0.0
    return err, rate


@pytest.mark.parametrize("stretching", [0.0, 1.5])
def test_decay_second_order(stretching):
    levels = [(16, 8, 0.2), (32, 16, 0.1), (64, 32, 0.05)]
    results = [_run(*lvl, stretching) for lvl in levels]
    errs = np.array([r[0] for r in results])
    rate_errs = np.array([abs(r[1] / RATE - 1) for r in results])
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all((orders > 1.7) & (orders < 2.3)), orders
    assert errs[-1] < 3e-3
    assert rate_errs[-1] < 5e-3, rate_errs
    rate_orders = np.log2(rate_errs[:-1] / rate_errs[1:])
    assert np.all((rate_orders > 1.7) & (rate_orders < 2.3)), rate_orders


@pytest.mark.parametrize("beta,R,stretching", [(1.0, 1000.0, 1.5), (4.0, 10000.0, 2.5),
                                               (0.5, 500.0, 0.0)])
def test_streamwise_vortex_decays_at_the_stokes_rate(beta, R, stretching):
    """The least-damped even alpha = 0 Orr-Sommerfeld mode, v = cos(g y)/cos g - cosh(b y)/cosh b
    with g tan g = -b tanh b, decays at (g^2 + b^2)/R: unlike the u mode above it runs through
    the pressure projection and the v, w diffusion.  Second order with grid and dt refined."""
    gam = scipy.optimize.brentq(lambda x: x * np.tan(x) + beta * np.tanh(beta),
                                np.pi / 2 + 1e-9, np.pi - 1e-9)
    rate = (gam**2 + beta**2) / R

    def v_of_y(y):
        return 1e-4 * (np.cos(gam * y) / np.cos(gam) - np.cosh(beta * y) / np.cosh(beta)) + 0j

    def w_of_y(y):  # continuity: v' + i beta w = 0
        dv = -gam * np.sin(gam * y) / np.cos(gam) - beta * np.sinh(beta * y) / np.cosh(beta)
        return 1j * 1e-4 * dv / beta

    t_end = 0.5 / rate
    errs = []
    for ny, nz, steps in ((16, 8, 20), (32, 16, 40), (64, 32, 80)):
        g = make_grid(ny, nz, beta, stretching)
        f = fields_from_profiles(g, lambda y: 0 * y, v_of_y, w_of_y)
        solver = ChannelSolver(g, R, t_end / steps)
        energies = []
        for _ in range(steps):
            f = solver.step(f, (0j, 0j))
            # v and w alone: lift-up feeds u but not back (linear amplitude)
            energies.append(g.hc @ (f.v[1:-1] ** 2).sum(axis=1) + g.dy @ (f.w**2).sum(axis=1))
        k = steps // 4
        measured = np.log(energies[k - 1] / energies[-1]) / (2 * (steps - k) * t_end / steps)
        errs.append(abs(measured / rate - 1))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 1.8) & (orders < 2.2)), (errs, orders)
    assert errs[-1] < 3e-3, errs
