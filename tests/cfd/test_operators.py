"""Grid and discrete-operator consistency: eigenbases, Fourier symbols, Poisson residual."""

import numpy as np
import pytest
import scipy.fft

from poiseuille_control.cfd import ChannelSolver, divergence, make_grid
from poiseuille_control.cfd.convection import explicit_terms
from poiseuille_control.cfd.fields import Fields
from poiseuille_control.cfd.mesh_limits import wall_cell_width
from poiseuille_control.cfd.operators import (
    YEigen,
    laplacian_centres,
    laplacian_faces,
    y_matrix_centres,
    y_matrix_faces,
    y_matrix_poisson,
    z_symbols,
)
from poiseuille_control.cfd.poisson import PoissonSolver

from .random_fields import random_solenoidal

BETA = 2.044


def test_grid_geometry():
    g = make_grid(20, 12, BETA, stretching=1.8)
    assert g.y_faces[0] == -1.0 and g.y_faces[-1] == 1.0
    assert np.all(g.dy > 0) and np.isclose(g.dy.sum(), 2.0)
    assert g.dy[0] < 0.5 * g.dy[g.ny // 2]  # clustered towards the walls
    np.testing.assert_allclose(g.y_centres, 0.5 * (g.y_faces[1:] + g.y_faces[:-1]))
    np.testing.assert_allclose(g.dy[::-1], g.dy)  # symmetric about the centreline
    assert np.isclose(g.nz * g.dz, 2 * np.pi / BETA)
    np.testing.assert_allclose(g.z_centres - g.z_faces, 0.5 * g.dz)
    uniform = make_grid(20, 12, BETA)
    np.testing.assert_allclose(uniform.dy, 0.1)


@pytest.mark.parametrize("builder", [y_matrix_centres, y_matrix_faces, y_matrix_poisson])
def test_eigenbasis_reconstructs_operator(builder):
    a, weights = builder(make_grid(24, 8, BETA, stretching=2.0))
    eig = YEigen.from_matrix(a, weights)
    np.testing.assert_allclose(eig.s @ np.diag(eig.lam) @ eig.s_inv, a, atol=1e-9 * abs(a).max())
    np.testing.assert_allclose(eig.s @ eig.s_inv, np.eye(len(a)), atol=1e-12)


def test_physical_laplacians_match_matrices_and_symbols():
    g = make_grid(16, 8, BETA, stretching=1.5)
    rng = np.random.default_rng(3)
    q = rng.normal(size=(g.ny, g.nz))
    sym = z_symbols(g)["second"]
    a_c, _ = y_matrix_centres(g)
    expect = a_c @ q + scipy.fft.irfft(sym * scipy.fft.rfft(q, axis=1), n=g.nz, axis=1)
    np.testing.assert_allclose(laplacian_centres(q, g), expect, atol=1e-10)
    v = rng.normal(size=(g.ny + 1, g.nz))
    v[0] = v[-1] = 0.0
    a_f, _ = y_matrix_faces(g)
    vi = v[1:-1]
    expect = a_f @ vi + scipy.fft.irfft(sym * scipy.fft.rfft(vi, axis=1), n=g.nz, axis=1)
    np.testing.assert_allclose(laplacian_faces(v, g), expect, atol=1e-10)


def test_poisson_solver_residual():
    g = make_grid(32, 16, BETA, stretching=1.5)
    yc, zc = np.meshgrid(g.y_centres, g.z_centres, indexing="ij")
    rhs = np.cos(np.pi * yc) * np.cos(BETA * zc) + yc**2 * np.sin(2 * BETA * zc) + yc
    rhs -= (g.dy @ rhs.sum(axis=1)) / (2 * g.nz)  # compatibility with the Neumann walls
    phi = PoissonSolver(g).solve(rhs)
    a, _ = y_matrix_poisson(g)
    lap = a @ phi + (np.roll(phi, -1, 1) - 2 * phi + np.roll(phi, 1, 1)) / g.dz**2
    assert np.abs(lap - rhs).max() < 1e-11 * np.abs(rhs).max()
    assert abs(g.dy @ phi.sum(axis=1)) < 1e-12 * np.abs(phi).max()  # null mode removed


def test_convection_is_energy_neutral():
    """Skew-symmetric convection: sum(q . N(q)) = 0 for solenoidal fields with closed walls."""
    g = make_grid(20, 12, BETA, stretching=1.8)
    f = random_solenoidal(g, np.random.default_rng(5), 0.1)
    ru, rv, rw = explicit_terms(f, g)
    ru_conv = ru - 2.0 * g.y_centres[:, None] * 0.5 * (f.v[1:] + f.v[:-1])
    scale = np.abs(ru).max() * np.abs(f.u).max() * 2 * g.lz
    assert abs(g.dy @ (f.u * ru_conv).sum(axis=1) * g.dz) < 1e-13 * scale
    vw = (g.hc @ (f.v[1:-1] * rv).sum(axis=1) + g.dy @ (f.w * rw).sum(axis=1)) * g.dz
    assert abs(vw) < 1e-13 * scale
    # ... while lift-up does produce energy: the check above is not vacuous.
    assert abs(g.dy @ (f.u * (ru - ru_conv)).sum(axis=1) * g.dz) > 1e-6 * scale


def _vortex_with_streak(g):
    """Discretely solenoidal (v, w) from a corner streamfunction psi = (1-y^2)^2 cos(beta z)."""
    yf = g.y_faces[:, None]
    zf = np.concatenate([g.z_faces, [g.lz]])[None, :]
    psi = (1 - yf**2) ** 2 * np.cos(BETA * zf)  # at (y_faces, z_faces), periodic copy appended
    v = np.diff(psi, axis=1) / g.dz
    w = -np.diff(psi[:, :-1], axis=0) / g.dy[:, None]
    yc, zc = np.meshgrid(g.y_centres, g.z_centres, indexing="ij")
    u = (1 - yc**2) * (0.5 + np.sin(BETA * zc))
    return Fields(u, v, w)


def test_convection_second_order_on_stretched_grid():
    """Explicit terms -(u.grad)u - v U_b' against the analytic values at every staggered point."""
    b = BETA

    def exact(y, z, comp):
        s, c, q = np.sin(b * z), np.cos(b * z), 1 - y**2
        v, w = -b * q**2 * s, 4 * y * q * c
        if comp == "u":
            return -(v * (-2 * y) * (0.5 + s) + w * q * b * c) + 2 * y * v
        if comp == "v":
            return -(v * 4 * b * y * q * s + w * (-(b**2) * q**2 * c))
        return -(v * (4 - 12 * y**2) * c + w * (-4 * b * y * q * s))

    errs = []
    for n in (16, 32, 64):
        g = make_grid(n, n, BETA, stretching=1.5)
        f = _vortex_with_streak(g)
        ru, rv, rw = explicit_terms(f, g)
        yc, zc = np.meshgrid(g.y_centres, g.z_centres, indexing="ij")
        yi, zi = np.meshgrid(g.y_faces[1:-1], g.z_centres, indexing="ij")
        yw, zw = np.meshgrid(g.y_centres, g.z_faces, indexing="ij")
        errs.append([np.abs(ru - exact(yc, zc, "u")).max(), np.abs(rv - exact(yi, zi, "v")).max(),
                     np.abs(rw - exact(yw, zw, "w")).max()])
    errs = np.array(errs)
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all((orders > 1.7) & (orders < 2.3)), (errs, orders)


@pytest.mark.parametrize("kwargs,match", [
    (dict(beta=float("nan")), "beta must be finite"),
    (dict(beta=float("inf")), "beta must be finite"),
    (dict(beta=2.0, stretching=float("nan")), "stretching must be finite"),
    # tanh(25 xi) / tanh(25) rounds the wall cells to zero width: the solver's eigh then
    # failed on NaN matrices, far from the cause
    (dict(beta=2.0, stretching=25.0), r"0\.0e\+00 wide"),
    # 1e-9 wide wall cells: the projection left a divergence of 0.9 dv/dy (run silently)
    (dict(ny=192, beta=2.0, stretching=10.0), "192-cell mesh 9.5e-10 wide"),
    (dict(beta=2.0, nz=3), "nz=3"),
])
def test_grid_refuses_degenerate_parameters(kwargs, match):
    args = dict(ny=32, nz=8) | kwargs
    with pytest.raises(ValueError, match=match):
        make_grid(args.pop("ny"), args.pop("nz"), **args)


@pytest.mark.parametrize("ny", [8, 33, 192])
@pytest.mark.parametrize("stretching", [0.0, 1.5, 4.0, 6.0])
def test_the_config_checks_wall_cell_is_the_grids_narrowest(ny, stretching):
    """mesh_limits (plain math, for the numpy-free config checks) sees the mesh the grid
    builds, so a config passes the checks exactly when its grids can be built."""
    assert wall_cell_width(ny, stretching) == pytest.approx(
        make_grid(ny, 8, BETA, stretching).dy.min(), rel=1e-9)


def test_strongest_accepted_stretching_keeps_round_off_divergence():
    """Just above the smallest accepted wall cell the projection still reaches round-off."""
    g = make_grid(192, 8, BETA, stretching=6.0)
    assert g.dy.min() < 1e-5
    f = random_solenoidal(g, np.random.default_rng(1), 0.01)
    solver = ChannelSolver(g, 5000.0, 0.5)
    for _ in range(10):
        f = solver.step(f, (1e-3j, 1e-3))
    dvdy = np.abs(np.diff(f.v, axis=0) / g.dy[:, None]).max()
    assert np.abs(divergence(f, g)).max() < 1e-11 * dvdy


def _poisson_exact(y, z, b):
    """Neumann-compatible phi (dphi/dy = 0 at y = +-1) with mean, beta and 2 beta parts."""
    phi = np.cos(np.pi * y) * np.cos(b * z) + (y**2 - 1) ** 2 * np.sin(2 * b * z) \
        + np.cos(2 * np.pi * y)
    lap = (-(np.pi**2 + b**2) * np.cos(np.pi * y) * np.cos(b * z)
           + (12 * y**2 - 4 - 4 * b**2 * (y**2 - 1) ** 2) * np.sin(2 * b * z)
           - 4 * np.pi**2 * np.cos(2 * np.pi * y))
    return phi, lap


def _zero_mean(q, g):
    """``q`` less its dy-weighted mean: the Neumann problem's compatible part / gauge."""
    return q - (g.dy @ q.sum(axis=1)) / (2 * g.nz)


@pytest.mark.parametrize("beta,stretching,nz0", [(1.0, 0.0, 9), (3.0, 2.0, 8), (0.5, 1.5, 10),
                                                 (4.0, 2.5, 7)])
def test_poisson_manufactured_solution_second_order(beta, stretching, nz0):
    """The solution, not only the residual, converges at second order to the continuous one,
    on stretched meshes and for odd, even and power-of-two nz."""
    errs = []
    for level in (1, 2, 4):
        g = make_grid(16 * level, nz0 * level, beta, stretching)
        yc, zc = np.meshgrid(g.y_centres, g.z_centres, indexing="ij")
        phi, lap = _poisson_exact(yc, zc, beta)
        got = PoissonSolver(g).solve(_zero_mean(lap, g))
        errs.append(np.abs(got - _zero_mean(phi, g)).max() / np.abs(phi).max())
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 1.8) & (orders < 2.3)), (errs, orders)
    assert errs[-1] < 2e-2
