"""Feedback designed for transient growth: min-growth state feedback and, by duality, estimators.

The paper designs LQR/LQE gains (sections 4.1-4.2) and measures their diachronic bound theta
(eq. 21) afterwards.  Here theta itself is the design objective (Whidborne & McKernan 2007,
IEEE TAC 52(9); docs/min_growth.md has the derivations).  Everything works in energy
coordinates x~ = T x (E = ||x~||^2, eq. 19 and 33), where theta(M) = max_t sigma_max^2(e^{M t}):

1. :func:`growth_lmi` - the quadratic-Lyapunov certificate: maximise s subject to
   s I <= Q <= I and A Q + Q A^H - B Y - Y^H B^H <= 0; then K = Y Q^-1 and theta <= cond(Q)
   = gamma.  An optional input bound [[mu^2 I, Y], [Y^H, Q]] >= 0 (Boyd et al. 1994, 7.2.3)
   gives ||u(t)|| <= mu sqrt(gamma) for unit initial energy.  The certificate is re-checked
   in floating point (:func:`check_certificate`); a failed check raises
   :class:`CertificateError`.
2. :func:`refine_gain` - direct minimisation of the true theta over K: theta is the largest
   of the local maxima of epsilon(t), and at the optimum several are equal (theta is not
   differentiable there), so it is solved as the epigraph problem over those peaks (SLSQP in
   a trust region), with the gradients from the Frechet derivative of expm.  A gain may move
   in a subspace only, K = K0 + D V^H (``basis`` V): the design of a reduced model, always
   evaluated on the full one.
3. :func:`unavoidable_rate` - the largest initial growth rate (1/E) dE/dt over the states
   that the input cannot reach (B^H x = 0): no linear state feedback lowers it.

The estimator error obeys de/dt = (A - L C) e, whose propagator has the norm of
e^{(A - L C)^H t} = e^{(A^H - C^H L^H) t}: the feedback problem for (A^H, C^H) with gain L^H.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray
from scipy.optimize import minimize, minimize_scalar

from ..analysis.bounds import EIGENBASIS_CONDITION_LIMIT, diachronic_bound, transient_bound
from ..errors import CertificateError, InvalidValueError, SynthesisError, UnstableSystemError
from ..model.energy import EnergyCoordinates
from ..model.plant import PlantModel

__all__ = [
    "LMI_RESIDUAL_MAX", "GAMMA_RTOL", "SOLVER", "ACCEPTED_STATUSES",
    "GrowthCertificate", "check_certificate", "growth_lmi", "growth", "Refinement", "MAX_ROUNDS",
    "refine_gain", "epsilon_gradient", "modal_epsilon_gradients", "PEAK_FRACTION", "local_peaks",
    "minimax_polish", "DECAY_FLOOR", "FLOOR_EIGENVALUES", "FLOOR_MARGIN", "decay_rate",
    "decay_rate_gradients",
    "output_peak", "unavoidable_rate", "reduction_basis",
    "reduced_lmi", "DEFAULT_ORDER", "GrowthDesign", "START_GAINS", "MAX_EFFORT", "NO_REFINEMENT",
    "min_growth_feedback", "min_growth_estimator", "growth_design", "STATIONARITY_TOL",
    "ACTIVE_FRACTION", "min_norm_combination", "stationarity",
]


LMI_RESIDUAL_MAX = 1e-6  # max eigenvalue of a checked LMI, relative to its matrices' scale
GAMMA_RTOL = 1e-6  # theta <= gamma (1 + GAMMA_RTOL): the certificate must bound the truth
SOLVER = "CLARABEL"
ACCEPTED_STATUSES = ("optimal", "optimal_inaccurate")


# -- the LMI certificate --------------------------------------------------------------------


@dataclass(frozen=True)
class GrowthCertificate:
    """K = Y Q^-1 with theta(A - B K) <= gamma = cond(Q), checked in floating point.

    Parameters
    ----------
    K : ndarray of complex
        The gain Y Q^-1 (energy coordinates).
    Q : ndarray of complex
        The Lyapunov matrix, s I <= Q <= I.
    gamma : float
        cond(Q), the certified bound on theta.
    status : str
        The LMI solver's status.
    residuals : dict of str to float
        The checked residuals and gamma (:func:`check_certificate`).
    poles : ndarray of complex
        The eigenvalues of A - B K.
    input_bound : float or None
        The input bound mu imposed, or None.
    solve_time : float
        Seconds the solver took.
    """

    K: NDArray[np.complex128]
    Q: NDArray[np.complex128]
    gamma: float
    status: str
    residuals: dict[str, float]
    poles: NDArray[np.complex128]
    input_bound: float | None
    solve_time: float


def _hermitian(M: NDArray) -> NDArray:
    return 0.5 * (M + M.conj().T)


def check_certificate(A: NDArray, B: NDArray, K: NDArray, Q: NDArray,
                      input_bound: float | None = None,
                      tolerance: float = LMI_RESIDUAL_MAX) -> dict[str, float]:
    """Check the LMIs for the gain actually returned, in floating point; raise on failure.

    Residuals are largest eigenvalues that must be <= 0, relative to the scale of the
    matrices involved: the Lyapunov inequality (A - B K) Q + Q (A - B K)^H <= 0, Q > 0, and
    with ``input_bound`` mu, K Q K^H <= mu^2 I (the Schur complement of the input LMI).
    Returns them with gamma = cond(Q).

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    K : ndarray
        The gain.
    Q : ndarray
        The Lyapunov matrix of the certificate.
    input_bound : float, optional
        The input bound mu, if one is imposed.
    tolerance : float
        The largest relative residual accepted.

    Returns
    -------
    dict of str to float
        The residuals ``lyapunov``, ``q_min`` (and ``input``) and ``gamma``.
    """
    Q = _hermitian(np.asarray(Q))
    q = np.linalg.eigvalsh(Q)
    M = A - B @ K
    lyapunov = np.linalg.eigvalsh(_hermitian(M @ Q + Q @ M.conj().T))[-1]
    scale = np.linalg.norm(M, 2) * q[-1]
    residuals = {"lyapunov": float(lyapunov / scale), "q_min": float(q[0] / q[-1])}
    if input_bound is not None:
        KQK = np.linalg.eigvalsh(_hermitian(K @ Q @ K.conj().T))[-1]
        residuals["input"] = float((KQK - input_bound**2) / input_bound**2)
    failures = [name for name, value in residuals.items()
                if (name == "q_min" and not value > 0) or (name != "q_min" and value > tolerance)]
    if failures or not np.all(np.isfinite(list(residuals.values()))):
        raise CertificateError(f"LMI certificate fails its check ({', '.join(failures)}): "
                               f"residuals {residuals}, tolerance {tolerance:g}")
    residuals["gamma"] = float(q[-1] / q[0])
    return residuals


def growth_lmi(A: NDArray, B: NDArray, input_bound: float | None = None,
               tolerance: float = LMI_RESIDUAL_MAX) -> GrowthCertificate:
    """The min-growth LMI on (A, B) in energy coordinates (docs/min_growth.md, eq. M1-M3).

    Complex Hermitian variables keep the gain a complex (shift-invariant in z) gain.  The
    Lyapunov LMI carries a small decay margin so that the floating-point check of the gain
    actually returned is not lost to the solver's tolerance.

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    input_bound : float, optional
        The input bound mu (positive); None for none.
    tolerance : float
        The largest relative residual of the floating-point check.

    Returns
    -------
    GrowthCertificate
        The checked gain and certificate.
    """
    import cvxpy as cp

    A, B = np.asarray(A, dtype=complex), np.asarray(B, dtype=complex)
    n, m = B.shape
    if input_bound is not None and not (math.isfinite(input_bound) and input_bound > 0):
        raise InvalidValueError(f"input bound mu must be a positive number, got {input_bound!r}")
    Q = cp.Variable((n, n), hermitian=True)
    Y = cp.Variable((m, n), complex=True)
    s = cp.Variable()
    eye = np.eye(n)
    margin = 1e-7 * np.linalg.norm(A, 2)
    lyapunov = A @ Q + Q @ A.conj().T - B @ Y - Y.conj().T @ B.conj().T + 2 * margin * Q
    constraints = [Q << eye, Q >> s * eye, lyapunov << 0]
    if input_bound is not None:
        constraints.append(cp.bmat([[input_bound**2 * np.eye(m), Y], [Y.conj().T, Q]]) >> 0)
    problem = cp.Problem(cp.Maximize(s), constraints)
    start = time.perf_counter()
    try:
        with warnings.catch_warnings():  # "inaccurate" is kept in the status and checked below
            warnings.filterwarnings("ignore", message="Solution may be inaccurate")
            problem.solve(solver=SOLVER)
    except cp.error.SolverError as err:
        raise SynthesisError(f"LMI solver {SOLVER} failed: {err}") from err
    elapsed = time.perf_counter() - start
    if problem.status not in ACCEPTED_STATUSES or Q.value is None:
        raise SynthesisError(f"min-growth LMI: solver status {problem.status!r}")
    Q_value, Y_value = _hermitian(Q.value), Y.value
    K = np.linalg.solve(Q_value.T, Y_value.T).T  # Y Q^-1
    residuals = check_certificate(A, B, K, Q_value, input_bound, tolerance)
    return GrowthCertificate(K, Q_value, residuals["gamma"], str(problem.status), residuals,
                             np.linalg.eigvals(A - B @ K), input_bound, elapsed)


# -- the true theta and its gradient --------------------------------------------------------


def growth(M: NDArray) -> tuple[float, float]:
    """theta and t_max of dx/dt = M x in energy coordinates (eq. 21, the paper's search).

    Parameters
    ----------
    M : ndarray
        The stable loop matrix in energy coordinates.

    Returns
    -------
    theta, t_max : float
        The diachronic bound and the time it is attained.
    """
    bound = diachronic_bound(M)
    return bound.theta, bound.t_max


@dataclass(frozen=True)
class Refinement:
    """The best gain found by direct minimisation of theta, and its history.

    Parameters
    ----------
    K : ndarray of complex
        The best gain.
    theta : float
        Its diachronic bound.
    t_max : float
        The time theta is attained.
    theta_start : float
        theta of the start gain.
    evaluations : int
        The number of gains evaluated.
    rounds : int
        The number of trust-region rounds.
    seconds : float
        The time the refinement took.
    decay_rate : float
        The decay rate of the best gain's loop.
    decay_rate_start : float
        The decay rate of the start gain's loop.
    decay_floor : float
        The fraction of the start's decay rate that every step kept.
    """

    K: NDArray[np.complex128]
    theta: float
    t_max: float
    theta_start: float
    evaluations: int
    rounds: int
    seconds: float
    decay_rate: float = math.nan
    decay_rate_start: float = math.nan
    decay_floor: float = 0.0


MAX_ROUNDS = 16  # trust-region rounds of the minimax refinement
DECAY_FLOOR = 0.5  # a refinement keeps at least this fraction of its start's decay rate


def refine_gain(A: NDArray, B: NDArray, K0: NDArray, basis: NDArray | None = None,
                time_limit: float = math.inf, max_rounds: int = MAX_ROUNDS,
                decay_floor: float = DECAY_FLOOR) -> Refinement:
    """Minimise the true theta(A - B K) over K from K0 (:func:`minimax_polish`).

    With ``basis`` V (n x r, orthonormal columns) the gain moves as K = K0 + D V^H and only
    D moves: a reduced design whose theta is always that of the full system.  The loop's
    decay rate -max Re lambda(A - B K) stays at least ``decay_floor`` times that of K0 (a
    constraint of every step, :func:`minimax_polish`).

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    K0 : ndarray
        The start gain (a stabilising one).
    basis : ndarray, optional
        V, orthonormal columns: the gain moves as K0 + D V^H.  None: every direction.
    time_limit : float, optional
        Seconds of refinement (checked between rounds).
    max_rounds : int, optional
        The largest number of trust-region rounds.
    decay_floor : float, optional
        The fraction, in [0, 1), of K0's decay rate below which no step may take the loop's;
        0: stability only.

    Returns
    -------
    Refinement
        The best gain, its theta and t_max, and its decay rate beside K0's.
    """
    A, B, K0 = (np.asarray(M, dtype=complex) for M in (A, B, K0))
    V = np.eye(A.shape[0]) if basis is None else np.asarray(basis)
    start_clock = time.perf_counter()
    theta_start = growth(A - B @ K0)[0]
    K, rounds, evaluations = minimax_polish(A, B, K0, V, max_rounds=max_rounds,
                                            time_limit=time_limit, decay_floor=decay_floor)
    theta, t_max = growth(A - B @ K)
    return Refinement(K, theta, t_max, theta_start, evaluations, rounds,
                      time.perf_counter() - start_clock, decay_rate(A - B @ K),
                      decay_rate(A - B @ K0), float(decay_floor))


def epsilon_gradient(A: NDArray, B: NDArray, K: NDArray, t: float) -> tuple[float, NDArray]:
    """epsilon(t) = sigma_max^2(e^{(A - B K) t}) and d epsilon / dK at fixed t, by scipy's
    expm_frechet: d sigma^2 = 2 sigma Re(u^H dPhi v) with (sigma, u, v) the top singular
    triplet of Phi = e^{M t} and the adjoint of the Frechet derivative L(M t, .) being
    L((M t)^H, .).  At a local maximiser in t the same holds for the peak value.

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    K : ndarray
        The gain.
    t : float
        The time.

    Returns
    -------
    epsilon : float
        epsilon(t).
    gradient : ndarray
        d epsilon / dK, of K's shape.
    """
    M = A - B @ K
    Phi = sla.expm(M * t)
    U, sigma, Vh = np.linalg.svd(Phi)
    _, adjoint = sla.expm_frechet((M * t).conj().T, np.outer(U[:, 0], Vh[0]),
                                  compute_expm=True)
    return float(sigma[0] ** 2), -(B.conj().T @ (2.0 * sigma[0] * t * adjoint))


def _propagator_divided_differences(lam: NDArray, t: float) -> NDArray:
    """F_ij = (e^{lam_i t} - e^{lam_j t}) / (lam_i - lam_j), t e^{lam t} on the diagonal:
    in the eigenbasis the Frechet derivative of e^{M t} in M is E -> F o E (Daleckii-Krein),
    here by expm1 where the exponents are close (no cancellation)."""
    e = np.exp(lam * t)
    d = (lam[:, None] - lam[None, :]) * t
    close = np.abs(d) < 1.0
    safe = np.where(close, 1.0, d)
    phi = np.where(close, np.expm1(np.where(close, d, 0.0)) / np.where(d == 0, 1.0, d), 0.0)
    phi = np.where(d == 0, 1.0, phi)
    far = (e[:, None] - e[None, :]) * t / safe
    return np.where(close, e[None, :] * t * phi, far)


def modal_epsilon_gradients(A: NDArray, B: NDArray, K: NDArray, times: Sequence[float],
                            V: NDArray | None = None) -> tuple[NDArray, list[NDArray]]:
    """epsilon(t_j) and d epsilon(t_j) / dD for K + D V^H at several times from one
    eigen-decomposition of M = A - B K (the same numbers as :func:`epsilon_gradient`, at
    O(n^2) per time beyond the propagator and its top singular pair).

    With Phi v = sigma u, a = Psi^H u, b = Psi^-1 v and C_ij = conj(a_i) F_ij b_j,
    d sigma = Re tr(Psi C^T Psi^-1 dM) and dM = -B dK.

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    K : ndarray
        The gain at D = 0.
    times : sequence of float
        The times t_j.
    V : ndarray, optional
        The directions of D; None for d epsilon / dK.

    Returns
    -------
    values : ndarray
        epsilon(t_j).
    gradients : list of ndarray
        d epsilon(t_j) / dD (or / dK without ``V``).
    """
    M = A - B @ K
    lam, Psi = np.linalg.eig(M)
    if np.linalg.cond(Psi) > EIGENBASIS_CONDITION_LIMIT:  # nearly defective: expm's route
        pairs = [epsilon_gradient(A, B, K, t) for t in times]
        return (np.array([v for v, _ in pairs]),
                [g if V is None else g @ V for _, g in pairs])
    Psi_inv = np.linalg.solve(Psi, np.eye(len(Psi)))
    Psi_inv_B = Psi_inv @ B
    values, grads = [], []
    for t in times:
        Phi = (Psi * np.exp(lam * t)) @ Psi_inv
        U, sigma, Vh = np.linalg.svd(Phi)
        a, b = Psi.conj().T @ U[:, 0], Psi_inv @ Vh[0].conj()
        C = a.conj()[:, None] * _propagator_divided_differences(lam, t) * b[None, :]
        HB = Psi @ (C.T @ Psi_inv_B)  # H B with d sigma = Re tr(H dM)
        grad_K = -2.0 * sigma[0] * HB.conj().T
        values.append(float(sigma[0] ** 2))
        grads.append(grad_K if V is None else grad_K @ V)
    return np.array(values), grads


def _real_rows(grads: Sequence[NDArray]) -> NDArray:
    """Complex gradients d/dD as rows of real gradients in x = [Re D, Im D] (D row by row),
    the variables of :func:`minimax_polish`."""
    return np.array([np.concatenate([g.real.ravel(), g.imag.ravel()]) for g in grads])


def _parabolic_peak(epsilon: Callable, t: float, width: float = 0.02) -> float:
    """One parabolic step to the maximum of epsilon near t (through t, t +- width t): the
    peak value is insensitive to the time at first order, so one step tracks a moving peak."""
    h = width * t
    left, centre, right = epsilon(np.array([t - h, t, t + h]))
    curvature = left - 2 * centre + right
    if not curvature < 0:
        return t
    return float(t + np.clip(0.5 * h * (left - right) / curvature, -h, h))


PEAK_FRACTION = 0.5  # local maxima of epsilon(t) above this fraction of theta are tracked


def local_peaks(M: NDArray, fraction: float = PEAK_FRACTION) -> list[tuple[float, float]]:
    """(t, epsilon) of every local maximum of epsilon(t) above ``fraction`` of the largest,
    from the bound search's own scan (horizon, resolution) refined by its golden section
    (:meth:`TransientBound.local_maxima`); (0, 1) if the energy never grows.

    Parameters
    ----------
    M : ndarray
        The stable loop matrix in energy coordinates.
    fraction : float
        The fraction of the largest maximum below which maxima are dropped.

    Returns
    -------
    list of tuple of (float, float)
        (t, epsilon) of each local maximum kept.
    """
    return transient_bound(M).local_maxima(fraction)


FLOOR_EIGENVALUES = 4  # the slowest eigenvalues constrained by the decay floor
# SLSQP aims this far (relative) inside the floor: it may end a hair outside its target,
# and a round that ends outside the floor itself is not kept, so with no margin a loop
# that reached the floor could never move again (the refinement stopped there, measured on
# random systems: theta 184 where a margin of 1e-4 reaches 110, docs/min_growth.md)
FLOOR_MARGIN = 1e-4


def decay_rate(M: NDArray) -> float:
    """-max Re lambda(M): the loop's asymptotic decay rate (negative if it is unstable).

    Parameters
    ----------
    M : ndarray
        The loop matrix.

    Returns
    -------
    float
        Minus the spectral abscissa.
    """
    return float(-np.linalg.eigvals(M).real.max())


def decay_rate_gradients(A: NDArray, B: NDArray, K: NDArray, V: NDArray,
                         count: int = FLOOR_EIGENVALUES) -> tuple[NDArray, NDArray]:
    """-Re lambda of the ``count`` slowest eigenvalues of A - B (K + D V^H) and their
    gradients in [Re D, Im D] at D = 0.

    For a simple eigenvalue with right and left eigenvectors psi and w^H (w^H psi = 1),
    d lambda = w^H dM psi = -(w^H B) dD (V^H psi).

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    K : ndarray
        The gain at D = 0.
    V : ndarray
        The directions in which the gain moves.
    count : int, optional
        How many of the slowest eigenvalues.

    Returns
    -------
    rates : ndarray
        -Re lambda, slowest first.
    gradients : ndarray
        One row per rate: d(-Re lambda) / d[Re D, Im D] (D flattened row by row).
    """
    lam, Psi = np.linalg.eig(A - B @ K)
    order = np.argsort(-lam.real)[:count]
    W_B = np.linalg.solve(Psi, B)  # rows: w_i^H B
    Vh_Psi = V.conj().T @ Psi
    rows = []
    for i in order:
        outer = np.outer(W_B[i], Vh_Psi[:, i])  # d lambda = -sum outer * dD
        rows.append(np.concatenate([outer.real.ravel(), -outer.imag.ravel()]))
    return -lam.real[order], np.array(rows)


def minimax_polish(A: NDArray, B: NDArray, K0: NDArray, V: NDArray, max_iter: int = 20,
                   max_rounds: int = MAX_ROUNDS, step: float = 0.05,
                   time_limit: float = math.inf, decay_floor: float = DECAY_FLOOR
                   ) -> tuple[NDArray, int, int]:
    """min_K max_j epsilon(t_j(K); K) over the tracked local maxima t_j of epsilon(t), as the
    epigraph problem min s s.t. epsilon_j / theta_0 <= s (SLSQP): at the minimiser two or
    more peaks of epsilon(t) are equal and theta is not differentiable there, where BFGS
    stalls.  Each peak time is re-maximised near its last value at every step; the full
    search checks every round and adds the peaks it finds.  K = K0 + D V^H as in
    :func:`refine_gain`.  Each round is a trust region: D stays in a box of relative size
    ``step`` about the best gain so far; the box halves after a round that does not improve
    theta and grows after one that does.

    With ``decay_floor`` f the loop's decay rate -max Re lambda stays at least f times K0's:
    the slowest eigenvalues (:func:`decay_rate_gradients`) are constraints of every SLSQP
    step, aimed :data:`FLOOR_MARGIN` inside the floor, and a round whose result breaks the
    floor (SLSQP may end slightly infeasible) is not kept.  Without it (f = 0) the only rule
    is stability, and the minimax slides the loop's slowest pole to the imaginary axis
    (theta does not see the decay rate).

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    K0 : ndarray
        The stabilising start gain.
    V : ndarray
        The directions of D (orthonormal columns).
    max_iter : int
        The SLSQP iterations of each round.
    max_rounds : int
        The largest number of trust-region rounds.
    step : float
        The initial relative size of the trust region.
    time_limit : float
        Seconds of refinement (checked between rounds).
    decay_floor : float
        The fraction f, in [0, 1), of K0's decay rate that every step keeps.

    Returns
    -------
    K : ndarray
        The best gain found.
    rounds : int
        The number of rounds run.
    evaluations : int
        The number of gains evaluated.
    """
    if not (math.isfinite(decay_floor) and 0.0 <= decay_floor < 1.0):
        raise InvalidValueError(f"decay floor must be a fraction in [0, 1), got {decay_floor!r}")
    shape = (B.shape[1], V.shape[1])
    half = shape[0] * shape[1]
    best_K, best = K0, growth(A - B @ K0)[0]
    floor = decay_floor * decay_rate(A - B @ K0)  # the smallest decay rate allowed
    start_clock = time.perf_counter()
    evaluations = rounds = 0
    for rounds in range(1, max_rounds + 1):  # noqa: B007 (the count is returned)
        if step < 1e-4 or time.perf_counter() - start_clock > time_limit:
            break
        K_start, scale = best_K, best
        box = step * np.linalg.norm(K_start, 2) / math.sqrt(2 * half)
        times = [t for t, _ in local_peaks(A - B @ K_start)]
        cache: dict[bytes, tuple[NDArray, NDArray]] = {}

        def gain(x: NDArray, K_start=K_start) -> NDArray:
            return K_start + (x[:half] + 1j * x[half:2 * half]).reshape(shape) @ V.conj().T

        def peaks_at(x: NDArray, times=times, cache=cache, gain=gain, scale=scale
                     ) -> tuple[NDArray, NDArray]:
            nonlocal evaluations
            key = x[:-1].tobytes()
            if key not in cache:
                evaluations += 1
                K = gain(x)
                try:
                    bound = transient_bound(A - B @ K)
                except UnstableSystemError:
                    cache[key] = (np.full(len(times), 1e3), np.zeros((len(times), 2 * half)))
                    return cache[key]
                for j, t in enumerate(times):
                    times[j] = _parabolic_peak(bound.epsilon, t)
                values, grads = modal_epsilon_gradients(A, B, K, times, V)
                cache[key] = (values / scale, _real_rows(grads) / scale)
            return cache[key]

        ones = np.ones((len(times), 1))
        objective = np.zeros(2 * half + 1)
        objective[-1] = 1.0
        constraint = {"type": "ineq",
                      "fun": lambda x, peaks_at=peaks_at: x[-1] - peaks_at(x)[0],
                      "jac": lambda x, peaks_at=peaks_at, ones=ones:
                          np.hstack([-peaks_at(x)[1], ones])}
        constraints = [constraint]
        if floor > 0:
            rate_scale = floor
            decay_cache: dict[bytes, tuple[NDArray, NDArray]] = {}

            def rates_at(x: NDArray, gain=gain, decay_cache=decay_cache,
                         rate_scale=rate_scale) -> tuple[NDArray, NDArray]:
                key = x[:-1].tobytes()
                if key not in decay_cache:
                    rates, grads = decay_rate_gradients(A, B, gain(x), V)
                    decay_cache[key] = ((rates - floor * (1 + FLOOR_MARGIN)) / rate_scale,
                                        np.hstack([grads, np.zeros((len(rates), 1))])
                                        / rate_scale)
                return decay_cache[key]

            constraints.append({"type": "ineq", "fun": lambda x, r=rates_at: r(x)[0],
                                "jac": lambda x, r=rates_at: r(x)[1]})
        x0 = np.zeros(2 * half + 1)
        x0[-1] = 1.0
        bounds = [(-box, box)] * (2 * half) + [(0.0, 2.0)]
        result = minimize(lambda x: x[-1], x0, jac=lambda x, g=objective: g, method="SLSQP",
                          bounds=bounds, constraints=constraints,
                          options={"maxiter": max_iter, "ftol": 1e-9})
        try:
            theta = growth(A - B @ gain(result.x))[0]
        except UnstableSystemError:
            theta = math.inf
        if floor > 0 and decay_rate(A - B @ gain(result.x)) < floor:
            theta = math.inf  # SLSQP ended outside the floor: the round is not kept
        if theta < best * (1 - 1e-7):
            best, best_K, step = theta, gain(result.x), 1.5 * step
        else:
            step *= 0.5
    return best_K, rounds, evaluations


STATIONARITY_TOL = 1e-3  # a design whose stationarity measure is above this says so
ACTIVE_FRACTION = 1e-2  # peaks within 1 % of theta (and rates of the floor) count as active


def min_norm_combination(G: NDArray, H: NDArray | None = None) -> float:
    """min || sum_j l_j g_j - sum_k m_k h_k || over l >= 0, sum l = 1, m >= 0.

    The rows g_j of ``G`` are the gradients of the active pieces of a max function, the rows
    h_k of ``H`` those of active constraints c_k >= 0: zero exactly when the point is Clarke
    stationary for min max_j f_j subject to c >= 0 (the KKT conditions of the epigraph
    problem).  A small quadratic programme, solved by SLSQP.

    Parameters
    ----------
    G : ndarray
        One row per active piece (at least one).
    H : ndarray, optional
        One row per active constraint.

    Returns
    -------
    float
        The least norm.
    """
    G = np.atleast_2d(np.asarray(G, dtype=float))
    H = np.zeros((0, G.shape[1])) if H is None else np.atleast_2d(np.asarray(H, dtype=float))
    P = np.vstack([G, -H]).T  # columns: the g_j, then the -h_k
    n_g, n = G.shape[0], G.shape[0] + H.shape[0]
    if n == 1:
        return float(np.linalg.norm(G[0]))
    scale = np.linalg.norm(P, axis=0).max()
    if scale == 0:
        return 0.0
    PtP = (P / scale).T @ (P / scale)  # unit scale: SLSQP's tolerances are absolute
    z0 = np.r_[np.full(n_g, 1.0 / n_g), np.zeros(n - n_g)]
    result = minimize(lambda z: z @ PtP @ z, z0, jac=lambda z: 2 * PtP @ z, method="SLSQP",
                      bounds=[(0.0, None)] * n,
                      constraints=[{"type": "eq", "fun": lambda z: z[:n_g].sum() - 1.0,
                                    "jac": lambda z: np.r_[np.ones(n_g), np.zeros(n - n_g)]}],
                      options={"maxiter": 500, "ftol": 1e-14})
    z = np.clip(result.x, 0.0, None)
    z[:n_g] /= z[:n_g].sum()
    return float(np.linalg.norm(P @ z))


def stationarity(A: NDArray, B: NDArray, K: NDArray, V: NDArray | None = None,
                 floor: float = 0.0, active: float = ACTIVE_FRACTION) -> float:
    """Clarke stationarity of theta(A - B (K + D V^H)) at D = 0, a relative slope.

    The active peaks are the local maxima of epsilon(t) within ``active`` of theta; their
    gradients in [Re D, Im D] (:func:`modal_epsilon_gradients`) and those of the slowest
    rates within ``active`` of the decay ``floor`` (:func:`decay_rate_gradients`, the
    minimax's constraints) give :func:`min_norm_combination`, times ||K V|| / theta (the
    scale of d theta / dD, so the measure is relative): 0 at a stationary point of the
    minimax of :func:`minimax_polish`; otherwise the slope, relative in theta and in the
    gain, at which theta can still fall (tested by finite differences).

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    K : ndarray
        The gain (a stabilising one).
    V : ndarray, optional
        The directions in which the gain moves (the design's basis); None: every direction.
    floor : float, optional
        The smallest decay rate allowed (0: none).
    active : float, optional
        The relative tolerance of "active".

    Returns
    -------
    float
        The relative measure (NaN if the energy never grows: no peak).
    """
    A, B, K = (np.asarray(M, dtype=complex) for M in (A, B, K))
    V = np.eye(A.shape[0]) if V is None else np.asarray(V)
    peaks = local_peaks(A - B @ K)
    theta = max(eps for _, eps in peaks)
    times = [t for t, eps in peaks if eps >= (1 - active) * theta and t > 0]
    if not times:
        return math.nan  # the energy never grows: theta = 1 at t = 0, not a peak
    _, grads = modal_epsilon_gradients(A, B, K, times, V)
    G = _real_rows(grads)
    H = None
    if floor > 0:
        rates, rate_grads = decay_rate_gradients(A, B, K, V)
        near = rates <= floor * (1 + active)
        if near.any():
            H = rate_grads[near] / np.linalg.norm(rate_grads[near], axis=1, keepdims=True)
    # d theta / dD scales as theta / ||K V||: relative to that, the measure is free of units
    return min_norm_combination(G, H) * np.linalg.norm(K @ V) / theta


# -- the input a gain needs -----------------------------------------------------------------


def output_peak(M: NDArray, K: NDArray, points: int = 400) -> tuple[float, float]:
    """max over t and unit-energy x(0) of ||K x(t)||, dx/dt = M x (energy coordinates).

    The diachronic bound of the output u = -K x: max_t sigma_max(K e^{M t}), by a scan on the
    eigen-decomposition (times up to where the slowest mode has decayed 1e-8 relative to the
    peak so far) refined by golden-section search.

    Parameters
    ----------
    M : ndarray
        The stable loop matrix in energy coordinates.
    K : ndarray
        The gain (the output map).
    points : int
        The number of scanned times.

    Returns
    -------
    peak, t_peak : float
        max_t sigma_max(K e^{M t}) and the time it is attained.
    """
    lam, Psi = np.linalg.eig(M)
    if not np.all(lam.real < 0):
        raise UnstableSystemError("the loop is unstable: its input grows without bound")
    Psi_inv = np.linalg.solve(Psi, np.eye(len(Psi)))
    KPsi = K @ Psi

    def sigma(t: float) -> float:
        return float(np.linalg.norm((KPsi * np.exp(lam * t)) @ Psi_inv, 2))

    horizon = math.log(1e8) / -lam.real.max()
    times = np.concatenate([np.geomspace(1e-3, horizon, points // 2),
                            np.linspace(0.0, horizon, points // 2)])
    times = np.unique(times)
    values = np.array([sigma(t) for t in times])
    i = int(np.argmax(values))
    lo, hi = times[max(i - 1, 0)], times[min(i + 1, len(times) - 1)]
    if hi > lo:
        res = minimize_scalar(lambda t: -sigma(t), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-8 * max(hi, 1.0)})
        if -res.fun > values[i]:
            return float(-res.fun), float(res.x)
    return float(values[i]), float(times[i])


# -- the growth no actuation removes --------------------------------------------------------


def unavoidable_rate(A: NDArray, B: NDArray) -> float:
    """max (1/E) dE/dt at t = 0 over states with B^H x = 0 (energy coordinates).

    dE/dt = 2 Re x^H (A - B K) x = x^H (A + A^H) x - 2 Re (B^H x)^H K x, so on null(B^H) the
    input drops out for every K: the rate is 2 lambda_max(N^H H N), H the Hermitian part of
    A and N an orthonormal basis of null(B^H).  Hence 2 omega(A - B K) >= this for all K
    (omega the numerical abscissa).  If B^H has full column rank every state is actuated and
    the rate is -inf: no floor (a gain makes omega(A - B K) as negative as wished).

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.

    Returns
    -------
    float
        The unavoidable initial growth rate (-inf if every state is actuated).
    """
    null = sla.null_space(np.asarray(B).conj().T)
    if null.shape[1] == 0:
        return -math.inf
    H = _hermitian(np.asarray(A))
    return float(2.0 * np.linalg.eigvalsh(null.conj().T @ H @ null)[-1])


# -- reduced designs ------------------------------------------------------------------------


def reduction_basis(M_reference: NDArray, B: NDArray, order: int) -> NDArray[np.complex128]:
    """An orthonormal n x order basis for a reduced design (energy coordinates).

    The input directions B first, then alternately the dominant eigenvectors of the two
    Gramians of the reference loop dx/dt = M x from every unit initial state: where its
    trajectories go (M X + X M^H + I = 0) and which initial states feed them
    (M^H Y + Y M + I = 0), as balanced truncation pairs them.

    Parameters
    ----------
    M_reference : ndarray
        The stable reference loop matrix (the LQ loop).
    B : ndarray
        The input matrix.
    order : int
        The number of basis vectors, from B's column count to n.

    Returns
    -------
    ndarray of complex
        The orthonormal basis, n x order.
    """
    n = M_reference.shape[0]
    if not (isinstance(order, int | np.integer) and B.shape[1] <= order <= n):
        raise InvalidValueError(f"order must be an integer from {B.shape[1]} to {n}, got {order!r}")
    eye = np.eye(n)
    X = sla.solve_continuous_lyapunov(M_reference, -eye)
    Y = sla.solve_continuous_lyapunov(M_reference.conj().T, -eye)
    vx = np.linalg.eigh(_hermitian(X))[1][:, ::-1]
    vy = np.linalg.eigh(_hermitian(Y))[1][:, ::-1]
    candidates = [B[:, j] for j in range(B.shape[1])]
    for j in range(n):
        candidates += [vx[:, j], vy[:, j]]
    basis: list[NDArray] = []
    for c in candidates:
        w = c - sum((b.conj() @ c) * b for b in basis) if basis else c.astype(complex)
        w = w - sum((b.conj() @ w) * b for b in basis) if basis else w
        norm = np.linalg.norm(w)
        if norm > 1e-8 * np.linalg.norm(c):
            basis.append(w / norm)
        if len(basis) == order:
            break
    return np.column_stack(basis)


def reduced_lmi(A: NDArray, B: NDArray, basis: NDArray, input_bound: float | None = None
                ) -> GrowthCertificate:
    """The LMI on the Galerkin-reduced model V^H A V, V^H B; its gain is K_r V^H.

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates.
    basis : ndarray
        V, orthonormal columns (:func:`reduction_basis`).
    input_bound : float, optional
        The input bound mu; None for none.

    Returns
    -------
    GrowthCertificate
        The reduced certificate with the gain lifted to the full states (Q stays reduced).
    """
    Vh = basis.conj().T
    cert = growth_lmi(Vh @ A @ basis, Vh @ B, input_bound)
    return GrowthCertificate(cert.K @ Vh, cert.Q, cert.gamma, cert.status, cert.residuals,
                             cert.poles, cert.input_bound, cert.solve_time)


# -- designs for the flow model -------------------------------------------------------------

DEFAULT_ORDER = 10


@dataclass(frozen=True)
class GrowthDesign:
    """The best min-growth gain found for one loop, beside the LQ gain it started from.

    For state feedback ``gain`` is K on the complex paper states (u = -K x, eq. 5A); for an
    estimator it is L (eq. 12).  ``theta`` is the true diachronic bound of the loop (A - B K,
    or A - L C: theta_Error of eq. 31), ``start`` the gain the best refinement started from,
    ``gamma`` the LMI certificate of the reduced design (an upper bound on theta of the
    reduced loop under the LMI gain; NaN if the LMI failed), ``theta_lmi`` the true theta of
    the LMI gain on the full model.  ``peak_input`` is max_t ||u(t)|| (or max_t ||L y~||)
    for the worst unit-energy initial state, computed as a diachronic bound of the output.
    The gain kept is the lowest theta among the refinements whose peak input is at most
    ``max_effort`` times the LQ gain's (a high-gain loop is not a usable controller: it needs
    the input and it stiffens the loop); if none is, the LQ gain itself is kept and ``start``
    is NO_REFINEMENT.  ``refined`` and ``refined_peak_input`` hold every refinement, kept or
    not.  ``theta_lower`` <= ``theta`` <= ``theta_upper`` is the certified interval of the kept
    loop's theta (docs/bounds.md) and ``slowest_pole`` the largest real part of its
    eigenvalues (of A - B K, or of A - L C).  Every refinement kept its loop's decay rate
    -slowest_pole at least ``decay_floor`` times its start gain's (0: stability only), and
    ``reason`` says in one line why the kept gain is kept (with NO_REFINEMENT: the best
    refinement's theta and peak input, which the effort rule refused);
    ``refined_slowest_pole`` holds every refinement's slowest pole.  ``stationarity`` is the
    kept gain's Clarke stationarity measure in the design's directions (:func:`stationarity`,
    with its refinement's decay floor): at most :data:`STATIONARITY_TOL` at a stationary
    minimax, and a refined gain's ``reason`` says "not stationary" above it.

    Parameters
    ----------
    gain : ndarray of complex
        The kept gain (K or L) on the complex paper states.
    theta : float
        Its loop's true diachronic bound.
    t_max : float
        The time theta is attained.
    peak_input : float
        The kept gain's peak input.
    start : str
        The start gain of the kept refinement, or NO_REFINEMENT.
    refined : dict of str to float
        theta of every refinement, by start gain.
    refined_peak_input : dict of str to float
        The peak input of every refinement.
    max_effort : float
        The effort rule's factor.
    gamma : float
        The reduced LMI certificate (NaN if the LMI failed).
    theta_lmi : float
        The true theta of the LMI gain on the full model.
    solver_status : str
        The LMI solver's status (or why it failed).
    theta_lq : float
        theta of the LQ gain.
    peak_input_lq : float
        The LQ gain's peak input.
    unavoidable_rate : float
        The growth rate no gain can lower (:func:`unavoidable_rate`).
    order : int
        The order of the reduction basis.
    seconds : float
        The time the design took.
    theta_lower, theta_upper : float
        The certified interval of the kept loop's theta.
    slowest_pole : float
        The largest real part of the kept loop's eigenvalues.
    decay_floor : float
        The fraction of its start's decay rate each refinement kept.
    reason : str
        Why the kept gain is kept.
    refined_slowest_pole : dict of str to float
        Every refinement's slowest pole.
    stationarity : float
        The kept gain's stationarity measure (NaN if its energy never grows).
    """

    gain: NDArray[np.complex128]
    theta: float
    t_max: float
    peak_input: float
    start: str
    refined: dict[str, float]
    refined_peak_input: dict[str, float]
    max_effort: float
    gamma: float
    theta_lmi: float
    solver_status: str
    theta_lq: float
    peak_input_lq: float
    unavoidable_rate: float
    order: int
    seconds: float
    theta_lower: float = math.nan
    theta_upper: float = math.nan
    slowest_pole: float = math.nan
    decay_floor: float = 0.0
    reason: str = ""
    refined_slowest_pole: dict[str, float] = field(default_factory=dict)
    stationarity: float = math.nan


START_GAINS = ("lq", "lmi")
MAX_EFFORT = 2.0  # the kept gain needs at most this times the LQ gain's peak input
NO_REFINEMENT = "none"  # GrowthDesign.start when every refinement needs more input than that


def _design(A: NDArray, B: NDArray, K_lq: NDArray, order: int, input_bound: float | None,
            time_limit: float, starts: Sequence[str] = START_GAINS,
            max_rounds: int = MAX_ROUNDS, decay_floor: float = DECAY_FLOOR
            ) -> tuple[dict, NDArray, GrowthCertificate | None, str]:
    """Refine from the LQ gain and from the reduced LMI gain (those in ``starts``); the
    caller keeps the lower theta."""
    if not set(starts) <= set(START_GAINS) or not starts:
        raise InvalidValueError(f"starts must be some of {START_GAINS}, got {tuple(starts)!r}")
    n = A.shape[0]
    order = min(int(order), n)
    M_lq = A - B @ K_lq
    basis = reduction_basis(M_lq, B, order)
    certificate, status = None, "not run"
    gains = {"lq": K_lq}
    try:
        certificate = reduced_lmi(A, B, basis, input_bound)
        status = certificate.status
        gains["lmi"] = certificate.K
    except (SynthesisError, CertificateError) as err:
        status = f"failed: {err}"
    refined = {name: refine_gain(A, B, K0, basis=basis, time_limit=time_limit,
                                 max_rounds=max_rounds, decay_floor=decay_floor)
               for name, K0 in gains.items()
               if name in starts and np.all(np.linalg.eigvals(A - B @ K0).real < 0)}
    return refined, basis, certificate, status


def growth_design(A: NDArray, B: NDArray, K_lq: NDArray, order: int,
                   input_bound: float | None, time_limit: float,
                   to_paper: Callable[[NDArray], NDArray],
                   starts: Sequence[str] = START_GAINS,
                   max_effort: float = MAX_EFFORT,
                   max_rounds: int = MAX_ROUNDS,
                   decay_floor: float = DECAY_FLOOR) -> GrowthDesign:
    """The min-growth design of one loop in energy coordinates (:class:`GrowthDesign`).

    Parameters
    ----------
    A, B : ndarray
        The plant in energy coordinates (for an estimator: the dual, A^H and C^H).
    K_lq : ndarray
        The LQ gain in energy coordinates (a stabilising one).
    order : int
        The reduced order of the LMI and of the refinement basis.
    input_bound : float or None
        The LMI's input bound mu; None: none.
    time_limit : float
        Seconds of each refinement.
    to_paper : callable
        Maps a gain in energy coordinates to the one stored (the paper's states).
    starts : sequence of str, optional
        The gains refined (:data:`START_GAINS`).
    max_effort : float, optional
        The kept gain needs at most this times the LQ gain's peak input.
    max_rounds : int, optional
        The largest number of trust-region rounds of each refinement.
    decay_floor : float, optional
        The fraction of its start's decay rate that each refinement keeps (:func:`refine_gain`).

    Returns
    -------
    GrowthDesign
        The kept gain, the reason it is kept, and the numbers of every candidate.
    """
    start_clock = time.perf_counter()
    refined, basis, certificate, status = _design(A, B, K_lq, order, input_bound, time_limit,
                                                  starts, max_rounds, decay_floor)
    peak_lq = output_peak(A - B @ K_lq, K_lq)[0]
    peaks = {name: output_peak(A - B @ ref.K, ref.K)[0] for name, ref in refined.items()}
    theta_lq, t_max_lq = growth(A - B @ K_lq)
    usable = [name for name in refined if peaks[name] <= max_effort * peak_lq]
    if usable:
        start = min(usable, key=lambda name: refined[name].theta)
        K, theta, t_max, peak = (refined[start].K, refined[start].theta, refined[start].t_max,
                                 peaks[start])
        reason = (f"refined from the {start} gain: theta {theta:.6g} against the LQ gain's "
                  f"{theta_lq:.6g}, peak input {peak:.4g} against {peak_lq:.4g}")
    else:
        start, K, theta, t_max, peak = NO_REFINEMENT, K_lq, theta_lq, t_max_lq, peak_lq
        reason = _refusal(refined, peaks, max_effort, peak_lq)
    floor = (0.0 if start == NO_REFINEMENT
             else refined[start].decay_floor * refined[start].decay_rate_start)
    measure = stationarity(A, B, K, basis, floor)
    if start != NO_REFINEMENT and measure > STATIONARITY_TOL:  # (the LQ gain never is)
        reason += f"; not stationary (measure {measure:.2g} > {STATIONARITY_TOL:g})"
    kept = diachronic_bound(A - B @ K)  # the same search as growth(): the same theta
    theta_lmi = math.nan
    if certificate is not None:
        try:
            theta_lmi = growth(A - B @ certificate.K)[0]
        except UnstableSystemError:
            theta_lmi = math.inf
    return GrowthDesign(
        gain=to_paper(K), theta=theta, t_max=t_max, peak_input=peak, start=start,
        refined={name: ref.theta for name, ref in refined.items()},
        refined_peak_input=peaks, max_effort=max_effort,
        gamma=certificate.gamma if certificate is not None else math.nan,
        theta_lmi=theta_lmi, solver_status=status, theta_lq=theta_lq,
        peak_input_lq=peak_lq,
        unavoidable_rate=unavoidable_rate(A, B), order=basis.shape[1],
        seconds=time.perf_counter() - start_clock, theta_lower=kept.theta_lower,
        theta_upper=kept.theta_upper, slowest_pole=float(kept.eigenvalues.real.max()),
        decay_floor=float(decay_floor), reason=reason,
        refined_slowest_pole={name: -ref.decay_rate for name, ref in refined.items()},
        stationarity=measure)


def _refusal(refined: dict[str, Refinement], peaks: dict[str, float], max_effort: float,
             peak_lq: float) -> str:
    """Why no refinement is kept: the best one's theta and the input the effort rule refused."""
    if not refined:
        return "no stable start gain to refine: the LQ gain is kept"
    best = min(refined, key=lambda name: refined[name].theta)
    return (f"no refinement within the effort rule (peak input <= {max_effort:g} x the LQ "
            f"gain's {peak_lq:.4g}): best theta {refined[best].theta:.6g} (from the {best} "
            f"gain) at peak input {peaks[best]:.4g}")


def min_growth_feedback(model: PlantModel, K_lqr: NDArray, order: int = DEFAULT_ORDER,
                        input_bound: float | None = None, time_limit: float = math.inf,
                        starts: Sequence[str] = START_GAINS, max_rounds: int = MAX_ROUNDS,
                        decay_floor: float = DECAY_FLOOR, max_effort: float = MAX_EFFORT
                        ) -> GrowthDesign:
    """Min-growth state feedback for the rate plant (eq. 5), refined from the LQR gain
    ``K_lqr`` (complex paper states, ``Regulator.K_complex``) and from the reduced LMI gain
    (``starts``); ``time_limit`` (seconds) caps each refinement, ``decay_floor`` is the
    fraction of its start's decay rate each refinement keeps and ``max_effort`` the effort
    rule (:func:`growth_design`).

    Parameters
    ----------
    model : PlantModel
        The plant model.
    K_lqr : ndarray
        The LQR gain on the complex paper states.
    order : int
        The reduced order of the LMI and the refinement basis.
    input_bound : float, optional
        The LMI's input bound mu; None for none.
    time_limit : float
        Seconds of each refinement.
    starts : sequence of str
        The gains refined (START_GAINS).
    max_rounds : int
        The largest number of trust-region rounds of each refinement.
    decay_floor : float
        The fraction of its start's decay rate that each refinement keeps.
    max_effort : float
        The kept gain needs at most this times the LQR gain's peak input.

    Returns
    -------
    GrowthDesign
        The design, its gain K on the complex paper states.
    """
    ec = EnergyCoordinates.of(model)
    return growth_design(ec.A, ec.B, ec.gain_from_paper(K_lqr), order, input_bound,
                          time_limit, ec.gain_to_paper, starts, max_effort=max_effort,
                          max_rounds=max_rounds, decay_floor=decay_floor)


def min_growth_estimator(model: PlantModel, L_lqe: NDArray, order: int = DEFAULT_ORDER,
                         input_bound: float | None = None, time_limit: float = math.inf,
                         starts: Sequence[str] = START_GAINS, max_rounds: int = MAX_ROUNDS,
                         decay_floor: float = DECAY_FLOOR, max_effort: float = MAX_EFFORT
                         ) -> GrowthDesign:
    """Min-growth estimator: theta_Error of A - L C minimised as the dual feedback problem
    (A^H, C^H) with gain L^H, from the LQE gain ``L_lqe`` (``Estimator.L_complex``).

    ``unavoidable_rate`` is then that of the error states the sensors do not see (C x = 0);
    ``decay_floor`` and ``max_effort`` as in :func:`min_growth_feedback`.

    Parameters
    ----------
    model : PlantModel
        The plant model.
    L_lqe : ndarray
        The LQE gain on the complex paper states.
    order : int
        The reduced order of the LMI and the refinement basis.
    input_bound : float, optional
        The LMI's bound mu on the dual input; None for none.
    time_limit : float
        Seconds of each refinement.
    starts : sequence of str
        The gains refined (START_GAINS).
    max_rounds : int
        The largest number of trust-region rounds of each refinement.
    decay_floor : float
        The fraction of its start's decay rate that each refinement keeps.
    max_effort : float
        The kept gain needs at most this times the LQE gain's peak input.

    Returns
    -------
    GrowthDesign
        The design, its gain L on the complex paper states.
    """
    ec = EnergyCoordinates.of(model)
    A_dual, B_dual = ec.A.conj().T, ec.C.conj().T
    K_dual = ec.estimator_from_paper(L_lqe).conj().T

    def to_paper(K: NDArray) -> NDArray:
        return ec.estimator_to_paper(K.conj().T)

    return growth_design(A_dual, B_dual, K_dual, order, input_bound, time_limit, to_paper,
                          starts, max_effort=max_effort, max_rounds=max_rounds,
                          decay_floor=decay_floor)
