"""Riccati synthesis (section 4, 6.1): solvers, residuals, LQR bound of Table 1."""

import numpy as np
import pytest

import poiseuille_control.synthesis as synthesis
from poiseuille_control.bounds import closed_loop_bound
from poiseuille_control.model import real_form
from poiseuille_control.synthesis import RiccatiAccuracyError, lqr, riccati_residual, solve_care

from .conftest import paper_model


@pytest.mark.parametrize("solver", ["scipy", "slycot"])
def test_scalar_riccati_analytic(solver):
    """2 a p - p^2 b^2 / r + q = 0 with a = -1, b = q = r = 1: p = sqrt(2) - 1."""
    one = np.ones((1, 1))
    sol = solve_care(-one, one, one, one, [solver])
    assert sol.P[0, 0] == pytest.approx(np.sqrt(2) - 1, rel=1e-12)
    assert sol.residual < 1e-14


def test_complex_system_solvers_agree():
    rng = np.random.default_rng(3)
    n = 6
    A = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n)) - 3 * np.eye(n)
    B = rng.standard_normal((n, 2)) + 1j * rng.standard_normal((n, 2))
    Q = np.eye(n).astype(complex)
    R = np.eye(2).astype(complex)
    scipy_sol = solve_care(A, B, Q, R, ["scipy"])
    slycot_sol = solve_care(A, B, Q, R, ["slycot"])
    np.testing.assert_allclose(scipy_sol.P, slycot_sol.P, rtol=1e-10, atol=1e-12)
    real = [real_form(M) for M in (A, B, Q, R)]
    assert riccati_residual(*real, scipy_sol.P) < 1e-12


def test_unknown_solver_is_named():
    with pytest.raises(ValueError, match="'matlab'"):
        solve_care(-np.eye(1), np.eye(1), np.eye(1), np.eye(1), ["matlab"])


def test_lqr_residual_and_structure():
    m = paper_model(30)
    reg = lqr(m, 128.0)
    assert reg.riccati.residual < synthesis.LQR_RESIDUAL_MAX
    assert set(reg.riccati.residuals) == {"scipy"}  # accepted: slycot is only a fallback
    np.testing.assert_allclose(real_form(reg.K_complex), reg.K, atol=1e-9 * abs(reg.K).max())
    assert np.all(np.linalg.eigvals(real_form(m.A) - real_form(m.B) @ reg.K).real < 0)


def test_second_solver_is_a_fallback_when_the_first_fails_the_check(monkeypatch):
    def inaccurate(A, B, Q, R):
        return 1e-3 * np.eye(2 * len(A))

    monkeypatch.setitem(synthesis._SOLVER_FUNCTIONS, "scipy", inaccurate)
    reg = lqr(paper_model(20), 128.0)
    assert reg.riccati.solver == "slycot"
    assert reg.riccati.residuals["scipy"] > synthesis.LQR_RESIDUAL_MAX > reg.riccati.residual


def test_inaccurate_solution_is_an_error_naming_r_and_N(monkeypatch):
    monkeypatch.setattr(synthesis, "LQR_RESIDUAL_MAX", 1e-30)
    with pytest.raises(RiccatiAccuracyError, match=r"r = 64, N = 20"):
        lqr(paper_model(20), 64.0)


@pytest.mark.parametrize("r", [0.0, -2.0, float("inf")])
def test_bad_weight(r):
    with pytest.raises(ValueError, match="control weight r"):
        lqr(paper_model(12), r)


def test_lqr_bound_of_table1(published):
    """theta_LQR = 848.81 at t = 187.03 (N = 100, r = 128); Table 1 targets 0.1 %."""
    ref = published["table1"]["eigensystem"]
    m = paper_model(100)
    reg = lqr(m, published["weights"]["r"])
    assert reg.riccati.residual < published["riccati_relative_residual_max"]["lqr"]
    b = closed_loop_bound(m, reg.K_complex)
    assert b.theta == pytest.approx(ref["lqr"], rel=1e-3)
    assert b.t_max == pytest.approx(ref["lqr_time"], rel=1e-3)


def test_lqr_bound_converged_by_N_30():
    theta = [closed_loop_bound(paper_model(N), lqr(paper_model(N), 128.0).K_complex).theta
             for N in (30, 50)]
    assert theta[0] == pytest.approx(theta[1], rel=1e-4)
