"""Min-growth synthesis: the LMI certificate is checked, theta <= gamma, the refinement only
improves, and no gain beats the unavoidable initial growth rate."""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.optimize import minimize_scalar

from poiseuille_control.analysis.bounds import closed_loop_bound, flow_bound
from poiseuille_control.design import min_growth as mg
from poiseuille_control.design.synthesis import lqe, lqr
from poiseuille_control.errors import CertificateError
from poiseuille_control.model.energy import EnergyCoordinates, energy_factor, numerical_abscissa
from poiseuille_control.model.params import FlowParameters
from poiseuille_control.model.plant import build_model

from ..conftest import paper_model


def random_system(seed: int, n: int = 4, m: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """A stabilisable, strongly non-normal complex system (transient growth to beat)."""
    rng = np.random.default_rng(seed)
    A = -np.diag(rng.uniform(0.1, 1.0, n)) + np.triu(
        4 * rng.standard_normal((n, n)) + 4j * rng.standard_normal((n, n)), 1)
    B = rng.standard_normal((n, m)) + 1j * rng.standard_normal((n, m))
    return A, B


@pytest.mark.parametrize("seed", range(4))
def test_lmi_certificate_bounds_the_true_growth(seed):
    A, B = random_system(seed)
    cert = mg.growth_lmi(A, B)
    theta, _ = mg.growth(A - B @ cert.K)
    assert cert.residuals["lyapunov"] <= mg.LMI_RESIDUAL_MAX
    assert np.all(cert.poles.real < 0)
    assert cert.gamma == pytest.approx(np.linalg.cond(cert.Q), rel=1e-9)
    assert 1.0 <= theta <= cert.gamma * (1 + mg.GAMMA_RTOL)


def test_input_bound_holds_for_the_worst_unit_state():
    A, B = random_system(7)
    mu = 0.5
    cert = mg.growth_lmi(A, B, input_bound=mu)
    peak, _ = mg.output_peak(A - B @ cert.K, cert.K)
    assert cert.residuals["input"] <= mg.LMI_RESIDUAL_MAX
    assert peak <= mu * np.sqrt(cert.gamma) * (1 + 1e-6)
    # a tighter input bound cannot certify a lower growth
    assert cert.gamma >= mg.growth_lmi(A, B).gamma * (1 - 1e-6)


def test_a_tampered_certificate_is_refused():
    A, B = random_system(1)
    cert = mg.growth_lmi(A, B)
    with pytest.raises(CertificateError, match="lyapunov"):
        mg.check_certificate(A, B, np.zeros_like(cert.K) + 0 * cert.K, np.eye(len(A)))
    with pytest.raises(CertificateError, match="input"):
        mg.check_certificate(A, B, cert.K, cert.Q, input_bound=1e-6)


def test_modal_gradient_matches_expm_frechet_and_finite_differences():
    A, B = random_system(3)
    K = mg.growth_lmi(A, B).K
    _, t = mg.growth(A - B @ K)
    values, (grad,) = mg.modal_epsilon_gradients(A, B, K, [t])
    value, grad_frechet = mg.epsilon_gradient(A, B, K, t)
    assert values[0] == pytest.approx(value, rel=1e-10)
    np.testing.assert_allclose(grad, grad_frechet, rtol=1e-8, atol=1e-10 * np.abs(grad).max())
    rng = np.random.default_rng(0)
    dK = 1e-7 * (rng.standard_normal(K.shape) + 1j * rng.standard_normal(K.shape))
    plus = mg.epsilon_gradient(A, B, K + dK, t)[0]
    minus = mg.epsilon_gradient(A, B, K - dK, t)[0]
    assert (plus - minus) / 2 == pytest.approx(np.real(np.vdot(grad, dK)), rel=1e-4)


@pytest.mark.slow  # a min-growth design of the flow (about 10 s): `make test` only
def test_refinement_equalises_the_peaks_of_epsilon(lq_design):
    """At the min-growth optimum theta is a minimax: two or more local maxima of epsilon(t)
    are equal (where BFGS would stall).  The refinement is the design's (refine_gain from
    the LQ gain in the order-6 reduction basis of A - B K_lq), computed once for both tests."""
    _, _, ec = flow_case()
    design = lq_design
    assert design.start == "lq" and design.refined["lq"] == design.theta
    K = ec.gain_from_paper(design.gain)
    peaks = sorted(eps for _, eps in mg.local_peaks(ec.A - ec.B @ K))
    assert design.theta < design.theta_lq  # the refinement's theta_start is theta_LQ
    assert len(peaks) >= 2 and peaks[-2] == pytest.approx(peaks[-1], rel=1e-3)


def test_refinement_reaches_the_brute_force_optimum_of_a_two_state_system():
    """A real 2 x 2 system with one input: the refinement gets at least as low as the best
    gain of a grid over the real gains, from a start away from it."""
    A = np.array([[-0.05, 3.0], [0.0, -0.2]], dtype=complex)
    B = np.array([[0.0], [1.0]], dtype=complex)
    grid = np.linspace(-0.5, 3.0, 15)
    best = min(
        (mg.growth(A - B @ np.array([[k1, k2]]))[0], k1, k2)
        for k1 in grid for k2 in grid
        if np.all(np.linalg.eigvals(A - B @ np.array([[k1, k2]])).real < 0)
    )
    start = np.array([[best[1] + 0.3, best[2] + 0.3]], dtype=complex)
    refined = mg.refine_gain(A, B, start, decay_floor=0.0)  # the grid has no floor either
    assert refined.theta <= refined.theta_start
    assert refined.theta <= best[0] * (1 + 1e-6)


@pytest.mark.slow  # two designs (about 3 s): `make test` only
def test_a_refinement_beyond_the_input_cap_is_not_kept():
    """The kept gain needs at most MAX_EFFORT times the LQ gain's peak input.  Here the
    refinement lowers theta from 12.5 to 7.7 only with 2.6 times the LQ gain's input, so the
    LQ gain itself is kept; with a cap of 3 the refinement is."""
    A, B = random_system(1)
    K_lq = B.conj().T @ sla.solve_continuous_are(A, B, np.eye(4), np.eye(1))
    design = mg.growth_design(A, B, K_lq, 4, None, math.inf, lambda K: K, ("lq",))
    assert design.refined_peak_input["lq"] > mg.MAX_EFFORT * design.peak_input_lq
    assert design.start == mg.NO_REFINEMENT
    np.testing.assert_array_equal(design.gain, K_lq)
    assert (design.theta, design.peak_input) == (design.theta_lq, design.peak_input_lq)
    loose = mg.growth_design(A, B, K_lq, 4, None, math.inf, lambda K: K, ("lq",),
                              max_effort=3.0)
    assert loose.start == "lq" and loose.theta == loose.refined["lq"] < design.theta
    assert loose.peak_input <= 3.0 * loose.peak_input_lq


@pytest.mark.parametrize("seed", range(3))
def test_no_gain_beats_the_unavoidable_rate(seed):
    A, B = random_system(seed, n=5, m=2)
    floor = mg.unavoidable_rate(A, B)
    rng = np.random.default_rng(seed)
    for scale in (0.0, 0.1, 1.0, 10.0, 1000.0):
        K = scale * (rng.standard_normal((2, 5)) + 1j * rng.standard_normal((2, 5)))
        assert 2 * numerical_abscissa(A - B @ K) >= floor - 1e-9 * abs(floor)


def test_a_fully_actuated_system_has_no_unavoidable_rate():
    """With B^H of full column rank no state escapes the input: the rate over the empty
    null(B^H) is -inf (a gain makes 2 omega(A - B K) as negative as wished), and a
    design on such a system still runs."""
    A = np.array([[-1.0, 5.0], [0.0, -1.0]], dtype=complex)
    assert mg.unavoidable_rate(A, np.eye(2)) == -math.inf
    assert mg.unavoidable_rate(A, np.array([[0.0], [1.0]])) == pytest.approx(-2.0)
    design = mg.growth_design(A, np.eye(2, dtype=complex), np.eye(2, dtype=complex), 2, None,
                               math.inf, lambda K: K, ("lq",), max_rounds=2)
    assert design.unavoidable_rate == -math.inf and 1.0 <= design.theta <= design.theta_lq


@cache
def flow_case(N: int = 16):
    model = paper_model(N, "both")
    return model, lqr(model, 128.0), EnergyCoordinates.of(model)


def test_energy_coordinates_carry_the_energy_norm():
    model, regulator, ec = flow_case()
    K = ec.gain_from_paper(regulator.K_complex)
    np.testing.assert_allclose(ec.gain_to_paper(K), regulator.K_complex, atol=1e-10)
    theta = mg.growth(ec.A - ec.B @ K)[0]
    assert theta == pytest.approx(closed_loop_bound(model, regulator.K_complex).theta, rel=1e-9)


def test_flow_unavoidable_rate_exceeds_the_open_loop_abscissa_and_random_gains():
    model, _, ec = flow_case()
    floor = mg.unavoidable_rate(ec.A, ec.B)
    interior = model.layout.interior
    assert floor > 2 * numerical_abscissa(ec.A[interior, interior]) * 0.99
    rng = np.random.default_rng(1)
    for scale in (0.1, 1.0, 100.0):
        K = scale * (rng.standard_normal(ec.B.T.shape) + 1j * rng.standard_normal(ec.B.T.shape))
        assert 2 * numerical_abscissa(ec.A - ec.B @ K) >= floor * (1 - 1e-9)


@pytest.fixture(scope="module")
def lq_design() -> mg.GrowthDesign:
    """The min-growth feedback of flow_case refined from its LQR gain only (order 6)."""
    model, regulator, _ = flow_case()
    return mg.min_growth_feedback(model, regulator.K_complex, order=6, starts=("lq",))


@pytest.mark.slow  # a min-growth design of the flow (about 10 s): `make test` only
def test_min_growth_feedback_beats_lqr_on_the_paper_case(lq_design):
    model, regulator, _ = flow_case()
    design = lq_design
    # the design's theta is the paper's bound of A - B K for its paper-state gain
    assert design.theta == pytest.approx(closed_loop_bound(model, design.gain).theta, rel=1e-7)
    assert design.theta < design.theta_lq * 0.97
    assert design.theta_lq == pytest.approx(closed_loop_bound(model, regulator.K_complex).theta,
                                            rel=1e-9)
    assert design.refined[design.start] == design.theta
    assert design.peak_input <= design.max_effort * design.peak_input_lq
    with pytest.raises(ValueError, match="starts"):
        mg.min_growth_feedback(model, regulator.K_complex, order=6, starts=("nope",))
    assert design.unavoidable_rate > 0


@pytest.mark.slow  # a min-growth design of the flow (about 10 s): `make test` only
def test_min_growth_estimator_is_the_dual_problem():
    model, _, _ = flow_case()
    estimator = lqe(model, 2.0**-6, "tuned-outer")
    design = mg.min_growth_estimator(model, estimator.L_complex, order=6, starts=("lq",))
    all_states = slice(0, model.layout.size)
    theta_error = flow_bound(model, model.estimator_error(design.gain), all_states).theta
    assert design.theta == pytest.approx(theta_error, rel=1e-7)
    lqe_error = flow_bound(model, model.estimator_error(estimator.L_complex), all_states).theta
    assert design.theta_lq == pytest.approx(lqe_error, rel=1e-7)
    assert design.theta < design.theta_lq


def test_bad_order_and_input_bound_are_refused():
    model, regulator, ec = flow_case()
    with pytest.raises(ValueError, match="order"):
        mg.reduction_basis(ec.A - ec.B @ ec.gain_from_paper(regulator.K_complex), ec.B, 1)
    with pytest.raises(ValueError, match="input bound"):
        mg.growth_lmi(*random_system(0), input_bound=-1.0)


@pytest.mark.parametrize("discretisation", ["weak", "galerkin"])
@pytest.mark.parametrize("alpha,beta,reynolds", [(0.7, 1.3, 3000.0), (1.5, 0.2, 800.0)])
def test_the_unavoidable_rate_is_the_open_loop_rate(discretisation, alpha, beta, reynolds):
    """Measured identity (docs/min_growth.md): the largest initial rate over null(B~^H) is
    twice the numerical abscissa of the open loop with the walls at rest."""
    model = build_model(FlowParameters(alpha, beta, reynolds, 16), "both", shear_stress=True,
                        discretisation=discretisation)
    ec = EnergyCoordinates.of(model)
    inner = model.layout.interior
    assert mg.unavoidable_rate(ec.A, ec.B) == pytest.approx(
        2 * numerical_abscissa(ec.A[inner, inner]), rel=1e-10)


def dense_theta(M: np.ndarray, S: np.ndarray) -> float:
    """max_t sigma_max^2(R e^{M t} R^-1), R from numpy's QR of the energy factor S: a dense
    scan to 40 slowest-decay times, refined at its best sample by a bounded scalar search."""
    R = np.linalg.qr(S, mode="r")
    M_energy = R @ M @ np.linalg.inv(R)
    horizon = 40.0 / -np.linalg.eigvals(M_energy).real.max()
    times = np.unique(np.concatenate([np.linspace(0.0, horizon, 600),
                                      np.geomspace(1e-3, horizon, 200)]))

    def epsilon(t: float) -> float:
        return float(np.linalg.norm(sla.expm(M_energy * t), 2) ** 2)

    values = [epsilon(t) for t in times]
    i = int(np.argmax(values))
    res = minimize_scalar(lambda t: -epsilon(t), method="bounded", options={"xatol": 1e-10},
                          bounds=(times[max(i - 1, 0)], times[min(i + 1, len(times) - 1)]))
    return max(values[i], -float(res.fun))


def test_off_paper_designs_report_the_theta_of_their_loops():
    """At (alpha, beta, R) = (1, 0, 1000) the gain and the estimator of one refinement round
    are recomputed from their definitions: theta of A - B K and of A - L C (the dual problem)
    in the paper's states, by dense expm sampling in energy coordinates of numpy's own QR."""
    model = build_model(FlowParameters(1.0, 0.0, 1000.0, 12), "both", shear_stress=True)
    S = energy_factor(model, "paper")
    regulator, estimator = lqr(model, 128.0), lqe(model, 2.0**-6, "tuned-outer")
    feedback = mg.min_growth_feedback(model, regulator.K_complex, order=6, starts=("lq",),
                                      max_rounds=1)
    error = mg.min_growth_estimator(model, estimator.L_complex, order=6, starts=("lq",),
                                    max_rounds=1)
    for design, loop, loop_lq in [
        (feedback, model.closed_loop(feedback.gain, basis="paper"),
         model.closed_loop(regulator.K_complex, basis="paper")),
        (error, model.estimator_error(error.gain, basis="paper"),
         model.estimator_error(estimator.L_complex, basis="paper")),
    ]:
        assert np.linalg.eigvals(loop).real.max() < 0
        assert design.theta == pytest.approx(dense_theta(loop, S), rel=1e-7)
        assert design.theta_lq == pytest.approx(dense_theta(loop_lq, S), rel=1e-7)
        assert 1.0 <= design.theta <= design.theta_lq


def test_the_unavoidable_rate_does_not_depend_on_the_energy_coordinates():
    """Any x' = W x~ with W unitary is again energy-orthonormal, and so are the coordinates
    of the QR of the paper-basis energy factor: the rate over null(B^H) (and over null(C),
    the estimator's) is the same in all of them."""
    model, _, ec = flow_case()
    rho = mg.unavoidable_rate(ec.A, ec.B)
    rho_dual = mg.unavoidable_rate(ec.A.conj().T, ec.C.conj().T)
    rng = np.random.default_rng(0)
    n = len(ec.A)
    W, _ = np.linalg.qr(rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n)))
    assert mg.unavoidable_rate(W @ ec.A @ W.conj().T, W @ ec.B) == pytest.approx(rho, rel=1e-10)
    R = np.linalg.qr(energy_factor(model, "paper"), mode="r")
    R_inv = np.linalg.inv(R)
    A, B, C = R @ model.A @ R_inv, R @ model.B, model.C @ R_inv
    assert mg.unavoidable_rate(A, B) == pytest.approx(rho, rel=1e-10)
    assert mg.unavoidable_rate(A.conj().T, C.conj().T) == pytest.approx(rho_dual, rel=1e-10)


# -- the decay-rate floor (docs/min_growth.md, "An admissible design") ----------------------


def test_decay_rate_gradients_match_finite_differences():
    A, B = random_system(3, n=5, m=2)
    rng = np.random.default_rng(1)
    K = 0.1 * (rng.standard_normal((2, 5)) + 1j * rng.standard_normal((2, 5)))
    V = np.linalg.qr(rng.standard_normal((5, 3)) + 1j * rng.standard_normal((5, 3)))[0]
    rates, grads = mg.decay_rate_gradients(A, B, K, V)
    assert rates[0] == pytest.approx(mg.decay_rate(A - B @ K), rel=1e-12)
    assert np.all(np.diff(rates) >= 0)  # slowest first
    x = rng.standard_normal(12)
    dK = (x[:6] + 1j * x[6:]).reshape(2, 3) @ V.conj().T
    h = 1e-7
    slope = (mg.decay_rate(A - B @ (K + h * dK)) - mg.decay_rate(A - B @ (K - h * dK))) / (2 * h)
    assert slope == pytest.approx(grads[0] @ x, rel=1e-5)


def test_the_refinement_keeps_the_decay_floor_on_a_random_system():
    """Without a floor the minimax trades decay rate for theta; with one, no step goes
    below the floor, and theta is still below the start's."""
    A, B = random_system(2)
    K0 = B.conj().T @ sla.solve_continuous_are(A, B, np.eye(4), np.eye(1))
    rate0 = mg.decay_rate(A - B @ K0)
    for floor in (0.5, 0.9):
        refined = mg.refine_gain(A, B, K0, decay_floor=floor)
        assert refined.decay_rate_start == pytest.approx(rate0)
        assert refined.decay_rate >= floor * rate0
        assert refined.theta < refined.theta_start
    with pytest.raises(ValueError, match="decay floor"):
        mg.refine_gain(A, B, K0, decay_floor=1.0)


REPRODUCERS = [(0.5, 2.5, 8000.0), (1.0, 1.0, 2000.0)]


@cache
def reproducer_design(alpha: float, beta: float, reynolds: float, loop: str
                      ) -> tuple[mg.GrowthDesign, float]:
    """The default design (N = 16, order 10, both starts, floor 0.5) and its LQ gain's
    decay rate, for the state feedback (``K``) or the estimator (``L``)."""
    model = build_model(FlowParameters(alpha, beta, reynolds, 16), "both", shear_stress=True)
    ec = EnergyCoordinates.of(model)
    if loop == "K":
        K_lqr = lqr(model, 128.0).K_complex
        rate = mg.decay_rate(ec.A - ec.B @ ec.gain_from_paper(K_lqr))
        return mg.min_growth_feedback(model, K_lqr), rate
    L_lqe = lqe(model, 2.0**-6, "tuned-outer").L_complex
    rate = mg.decay_rate(ec.A - ec.estimator_from_paper(L_lqe) @ ec.C)
    return mg.min_growth_estimator(model, L_lqe), rate


@pytest.mark.slow  # one default design at N = 16 (10-25 s each): `make test` only
@pytest.mark.parametrize("loop", ["K", "L"])
@pytest.mark.parametrize("point", REPRODUCERS)
def test_the_decay_floor_holds_off_the_paper_point(point, loop):
    """Without the floor the refinement from the LQ gain ended with its slowest pole at
    -2e-10 (K at (0.5, 2.5, 8000)), -5e-10 (L there) and -2e-12 (K at (1, 1, 2000)), from
    about -6e-3: now it keeps half the LQ loop's decay rate, and still lowers theta."""
    design, rate_lq = reproducer_design(*point, loop)
    assert design.decay_floor == mg.DECAY_FLOOR == 0.5
    assert design.refined_slowest_pole["lq"] <= -mg.DECAY_FLOOR * rate_lq
    assert design.refined["lq"] < design.theta_lq
    assert design.slowest_pole < 0
    if design.start == "lq":
        assert design.slowest_pole == pytest.approx(design.refined_slowest_pole["lq"])
        assert design.slowest_pole <= -mg.DECAY_FLOOR * rate_lq


@pytest.mark.slow  # shares the designs of the test above
@pytest.mark.parametrize("loop", ["K", "L"])
@pytest.mark.parametrize("point", REPRODUCERS)
def test_the_design_says_why_it_keeps_its_gain(point, loop):
    design, _ = reproducer_design(*point, loop)
    if design.start == mg.NO_REFINEMENT:
        best = min(design.refined, key=design.refined.get)
        assert design.reason.startswith("no refinement within the effort rule")
        assert f"best theta {design.refined[best]:.6g}" in design.reason
        assert f"peak input {design.refined_peak_input[best]:.4g}" in design.reason
        assert design.refined_peak_input[best] > design.max_effort * design.peak_input_lq
    else:
        assert design.reason.startswith(f"refined from the {design.start} gain")
    assert "\n" not in design.reason


def test_a_refused_refinement_is_reported_with_its_theta_and_input():
    A, B = random_system(1)
    K_lq = B.conj().T @ sla.solve_continuous_are(A, B, np.eye(4), np.eye(1))
    design = mg.growth_design(A, B, K_lq, 4, None, math.inf, lambda K: K, ("lq",),
                              max_effort=1e-9, max_rounds=2)
    assert design.start == mg.NO_REFINEMENT
    assert design.reason == (
        "no refinement within the effort rule (peak input <= 1e-09 x the LQ gain's "
        f"{design.peak_input_lq:.4g}): best theta {design.refined['lq']:.6g} (from the lq "
        f"gain) at peak input {design.refined_peak_input['lq']:.4g}")


# -- the identity rho = 2 omega(walls at rest), by discretisation ---------------------------


@pytest.mark.parametrize("discretisation", ["weak", "galerkin", "collocation", "paper-points"])
def test_the_unavoidable_rate_identity_holds_exactly_for_galerkin_mass_forms(discretisation):
    """docs/min_growth.md, section 3: the identity holds iff the input acts on the wall
    block only in energy coordinates (B~ = [0; T22]), which the Galerkin mass form (the
    energy inner product against test functions vanishing at the walls) makes exact.  The
    collocation models' B~ has interior rows, and there rho differs from twice the
    walls-at-rest abscissa by 2-3 % (above it for collocation, below for paper-points)."""
    model = build_model(FlowParameters(0.7, 1.3, 3000.0, 16), "both", shear_stress=True,
                        discretisation=discretisation)
    ec = EnergyCoordinates.of(model)
    inner = model.layout.interior
    interior_input = np.abs(ec.B[inner]).max() / np.abs(ec.B).max()
    rho = mg.unavoidable_rate(ec.A, ec.B)
    open_loop = 2 * numerical_abscissa(ec.A[inner, inner])
    if discretisation in ("weak", "galerkin"):
        assert interior_input < 1e-12
        assert rho == pytest.approx(open_loop, rel=1e-12)
    else:
        assert interior_input > 1e-2
        assert abs(rho - open_loop) > 1e-2 * abs(open_loop)


def test_the_least_convex_combination_of_gradients():
    """Clarke stationarity of min max_j f_j s.t. c_k >= 0: 0 when the active gradients
    cancel or a constraint's gradient balances them, else the least norm."""
    assert mg.min_norm_combination([[1.0, 0.0], [-1.0, 0.0]]) == pytest.approx(0, abs=1e-9)
    assert mg.min_norm_combination([[1.0, 0.0], [0.0, 1.0]]) == pytest.approx(math.sqrt(0.5))
    assert mg.min_norm_combination([[3.0, 4.0]]) == pytest.approx(5.0)
    # a constraint c >= 0 whose gradient is the objective's: stationary (grad f = mu grad c)
    assert mg.min_norm_combination([[1.0, 0.0]], [[2.0, 0.0]]) == pytest.approx(0, abs=1e-9)
    # ... but not one pointing the other way (mu >= 0) or across
    assert mg.min_norm_combination([[1.0, 0.0]], [[-1.0, 0.0]]) == pytest.approx(1.0)
    assert mg.min_norm_combination([[1.0, 1.0]], [[0.0, 1.0]]) == pytest.approx(1.0)
    # free of the gradients' scale (the flow's are ~1e5: SLSQP's tolerances are absolute)
    G = np.random.default_rng(0).standard_normal((4, 40))
    assert mg.min_norm_combination(1e5 * G) == pytest.approx(
        1e5 * mg.min_norm_combination(G), rel=1e-6)
    samples = np.random.default_rng(1).dirichlet(np.ones(4), 20000)  # the simplex, densely
    assert mg.min_norm_combination(G) <= np.linalg.norm(samples @ G, axis=1).min() + 1e-9


def test_the_stationarity_measure_is_the_slope_theta_can_still_fall_along():
    """At an LQ gain (one active peak, no floor) the measure is ||d theta / dK|| ||K|| /
    theta: a step of relative size h against the gradient lowers theta by about h times the
    measure (relative), as finite differences of the true theta show."""
    A, B = random_system(1)
    K = B.conj().T @ sla.solve_continuous_are(A, B, np.eye(4), np.eye(1))
    measure = mg.stationarity(A, B, K)
    theta = mg.growth(A - B @ K)[0]
    t = max(mg.local_peaks(A - B @ K), key=lambda p: p[1])[0]
    _, g = mg.epsilon_gradient(A, B, K, t)
    h = 1e-5
    step = -h * np.linalg.norm(K) * g / np.linalg.norm(g)
    slope = (theta - mg.growth(A - B @ (K + step))[0]) / (h * theta)
    assert measure > 1.0 and slope == pytest.approx(measure, rel=1e-3)


def test_a_refinement_that_reaches_the_floor_goes_on_along_it():
    """The loops of random systems reach the decay floor on the way down; SLSQP aims
    FLOOR_MARGIN inside it, so rounds go on there: theta lower and the stationarity measure
    smaller than where the refinement used to stop (rounds refused for a 1e-14 breach)."""
    A, B = random_system(0)
    K0 = B.conj().T @ sla.solve_continuous_are(A, B, np.eye(4), np.eye(1))
    refined = mg.refine_gain(A, B, K0, decay_floor=0.5, max_rounds=40)
    floor = 0.5 * refined.decay_rate_start
    assert refined.decay_rate >= floor
    assert refined.decay_rate <= floor * (1 + 10 * mg.FLOOR_MARGIN)  # on the floor
    assert refined.theta < 0.9 * 183.7  # where the refinement stopped with no margin
    assert mg.stationarity(A, B, refined.K, floor=floor) < 0.5 * mg.stationarity(A, B, K0)
