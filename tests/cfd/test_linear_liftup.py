"""Test 4: small-amplitude lift-up against an independent 1D linear reference, at three (beta, R).

Reference: the streamwise-constant linearised equations (eq. 3 without (u.grad)u) in the
velocity-vorticity form, on a fine uniform finite-difference mesh, integrated exactly in time by
the matrix exponential:

    d/dt (D^2 - b^2) v = (1/R) (D^2 - b^2)^2 v,   v = Dv = 0 at y = +-1,
    d/dt u = 2 y v + (1/R) (D^2 - b^2) u,         u = 0 at y = +-1,

with w = i Dv / b from continuity. It shares nothing with the finite-volume solver but the PDE.
"""

import numpy as np
import pytest
import scipy.linalg

from poiseuille_control.cfd import (
    ChannelSolver,
    fields_from_profiles,
    fourier_profiles,
    kinetic_energy,
    make_grid,
    mode_energy,
)

AMP = 1e-6
TIMES = (50.0, 100.0, 200.0)
# the paper's point, then a longer wave at a lower R and a shorter one at a higher R
# (`make test` only: 2 s each)
CASES = [(2.044, 5000.0), pytest.param(1.0, 2000.0, marks=pytest.mark.slow),
         pytest.param(4.0, 10000.0, marks=pytest.mark.slow)]


def _reference_energy(times, beta, R, n=200):
    h = 2.0 / n
    y = np.linspace(-1.0, 1.0, n + 1)
    yi = y[1:-1]
    m = n - 1
    eye = np.eye(m)
    d2 = (np.diag(-2.0 * np.ones(m)) + np.diag(np.ones(m - 1), 1)
          + np.diag(np.ones(m - 1), -1)) / h**2
    d4 = (np.diag(6.0 * np.ones(m)) + np.diag(-4.0 * np.ones(m - 1), 1)
          + np.diag(-4.0 * np.ones(m - 1), -1) + np.diag(np.ones(m - 2), 2)
          + np.diag(np.ones(m - 2), -2))
    d4[0, 0] = d4[-1, -1] = 7.0  # clamped wall: ghost v_{-1} = v_1 (Dv = 0), v_0 = 0
    d4 /= h**4
    lap = d2 - beta**2 * eye
    a_v = np.linalg.solve(lap, d4 - 2 * beta**2 * d2 + beta**4 * eye) / R
    a = np.block([[a_v, np.zeros((m, m))], [np.diag(2.0 * yi), lap / R]])
    x0 = np.concatenate([AMP * (1 - yi**2) ** 2, np.zeros(m)])
    out, u_last = [], None
    for t in times:
        x = scipy.linalg.expm(a * t) @ x0
        v = np.concatenate([[0.0], x[:m], [0.0]])
        u = np.concatenate([[0.0], x[m:], [0.0]])
        w_abs = np.gradient(v, h, edge_order=2) / beta
        out.append(np.trapezoid(u**2 + v**2 + w_abs**2, y) / 8.0)
        u_last = u
    return np.array(out), y, u_last


@pytest.mark.parametrize("beta,R", CASES)
def test_liftup_matches_linear_reference(beta, R):
    g = make_grid(32, 16, beta, 1.5)
    dt = 0.1
    f = fields_from_profiles(
        g,
        lambda y: 0.0 * y,
        lambda y: AMP * (1 - y**2) ** 2 + 0j,
        lambda y: 1j * AMP * (-4.0 * y * (1 - y**2)) / beta,
    )
    solver = ChannelSolver(g, R, dt)
    energies = [mode_energy(f, g)]
    n = 0
    for t in TIMES:
        while n < round(t / dt):
            f = solver.step(f, (0j, 0j))
            n += 1
        energies.append(mode_energy(f, g))
    ref, y_ref, u_ref = _reference_energy((0.0, *TIMES), beta, R)
    rel = np.array(energies) / ref - 1
    assert np.all(np.abs(rel) < 1e-2), rel
    # the streak itself (sign and shape of u~, not only its energy) at the last time
    u_fv = fourier_profiles(f, g)["u"]
    u_expect = np.interp(g.y_centres, y_ref, u_ref)
    assert np.abs(u_fv - u_expect).max() < 1e-2 * np.abs(u_ref).max()
    assert energies[-1] > 100 * energies[0]  # strong transient growth by lift-up in every case
    # linear regime: the non-linear transfer out of beta is negligible
    assert kinetic_energy(f, g) - energies[-1] < 1e-6 * energies[-1]
