"""Test 2: discrete divergence at round-off after every step, with time-varying transpiration."""

import numpy as np
import pytest

from poiseuille_control.cfd import (
    ChannelSolver,
    divergence,
    fields_from_profiles,
    fourier_profiles,
    make_grid,
)

from .random_fields import random_solenoidal

BETA = 2.044


def _relative_divergence(f, g):
    """max |div| relative to the largest of the two terms that cancel in it."""
    dvdy = np.abs(np.diff(f.v, axis=0) / g.dy[:, None]).max()
    dwdz = np.abs((np.roll(f.w, -1, axis=1) - f.w) / g.dz).max()
    return np.abs(divergence(f, g)).max() / max(dvdy, dwdz)


def _wall(t):
    return 0.02 * np.exp(3j * t) + 0.01, -0.015j * np.cos(2 * t)


@pytest.mark.parametrize("ny,nz,stretching", [(24, 16, 1.5), (64, 16, 2.2)])
def test_divergence_round_off_every_step(ny, nz, stretching):
    g = make_grid(ny, nz, BETA, stretching)
    dt = 0.05
    f = random_solenoidal(g, np.random.default_rng(7), 0.05)
    assert _relative_divergence(f, g) < 1e-13
    solver = ChannelSolver(g, 1000.0, dt)
    worst = 0.0
    for n in range(1, 121):
        wall = _wall(n * dt)
        f = solver.step(f, wall)
        worst = max(worst, _relative_divergence(f, g))
        # wall rows are exactly the prescribed transpiration, with zero net flux
        prof = fourier_profiles(f, g)["v"]
        assert abs(prof[-1] - wall[0]) < 1e-15 and abs(prof[0] - wall[1]) < 1e-15
        assert abs(f.v[0].sum()) < 1e-15 and abs(f.v[-1].sum()) < 1e-15
    assert worst < 1e-13, worst
    # the transpiration really reached the interior flow (not a vacuous check)
    assert np.abs(divergence(f, g, wall_velocity=(0j, 0j))).max() > 1e-3
    assert np.isfinite(f.u).all()


def test_fields_from_profiles_is_solenoidal_with_wall_velocity():
    g = make_grid(32, 16, BETA, 1.5)
    vu, vl = 1e-3 * (1 + 1j), -2e-3

    def v_of_y(y):
        # smooth profile matching the wall values, not divergence-consistent with w on purpose
        return (1 - y**2) ** 2 * 1e-3 + vu * (1 + y) / 2 + vl * (1 - y) / 2

    f = fields_from_profiles(g, lambda y: 0 * y, v_of_y, lambda y: 1e-3 * (1 - y**2) + 0j, vu, vl)
    assert _relative_divergence(f, g) < 1e-13
    assert np.abs(divergence(f, g, wall_velocity=(vu, vl))).max() < 1e-15
    prof = fourier_profiles(f, g)["v"]
    assert abs(prof[-1] - vu) < 1e-15 and abs(prof[0] - vl) < 1e-15
