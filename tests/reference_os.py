"""An independent, textbook Orr-Sommerfeld-Squire discretisation for the tests.

Written separately from ``poiseuille_control``: Chebyshev collocation on the Gauss-Lobatto
grid with clamped walls and no transpiration states (Weideman & Reddy 2000: cheb4c for the
clamped fourth derivative, Trefethen 2000 for the rest), energy from Clenshaw-Curtis
quadrature, and the transient growth evaluated the literature's way (Reddy & Henningson 1993;
Schmid & Henningson 2001, section 4.4): an eigenvector expansion over the modes with
Re(lambda) > -cutoff, G(t) = ||F e^{Lambda t} F^-1||^2 with M = F^H F the energy Gram matrix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize_scalar


def cheb(N: int) -> tuple[np.ndarray, np.ndarray]:
    """Trefethen's Chebyshev differentiation matrix on x_j = cos(pi j/N)."""
    x = np.cos(np.pi * np.arange(N + 1) / N)
    c = np.hstack([2.0, np.ones(N - 1), 2.0]) * (-1.0) ** np.arange(N + 1)
    X = np.tile(x, (N + 1, 1)).T
    dX = X - X.T
    D = np.outer(c, 1.0 / c) / (dX + np.eye(N + 1))
    D -= np.diag(D.sum(axis=1))
    return D, x


def cheb4c(points: int) -> np.ndarray:
    """Weideman & Reddy's cheb4c: derivatives 1..4 of the clamped interpolant
    p(y) = (1 - y^2)^2 q(y) at the interior points cos(pi k/(points - 1)), k = 1..points-2,
    by the recursion of Welfert (more accurate than matrix powers).  Shape (4, n, n)."""
    N = points
    n = N - 2
    n1, n2 = int(np.floor(N / 2 - 1)), int(np.ceil(N / 2 - 1))
    k = np.arange(1, N - 1)
    th = k * np.pi / (N - 1)
    x = np.sin(np.pi * np.arange(N - 3, 2 - N, -2) / (2 * (N - 1)))
    s = np.concatenate([np.sin(th[:n1]), np.sin(th[:n2])[::-1]])
    a = s**4
    B = np.vstack([-4 * s**2 * x / a, 4 * (3 * x**2 - 1) / a, 24 * x / a, 24 / a])
    T = np.tile(th / 2, (n, 1)).T
    DX = 2 * np.sin(T.T + T) * np.sin(T.T - T)
    DX = np.vstack([DX[:n1], -np.flipud(np.fliplr(DX[:n2]))])
    np.fill_diagonal(DX, 1.0)
    ss = s**2 * (-1.0) ** k
    C = ss[:, None] / ss[None, :]
    Z = 1.0 / DX
    np.fill_diagonal(Z, 0.0)
    X = np.array([np.delete(Z[j], j) for j in range(n)]).T  # column j: row j of Z, no diagonal
    Y = np.ones((n - 1, n))
    D = np.eye(n)
    DM = np.zeros((4, n, n))
    for ell in range(1, 5):
        Y = np.cumsum(np.vstack([B[ell - 1], ell * Y[: n - 1] * X]), axis=0)
        D = ell * Z * (C * np.diag(D)[:, None] - D)
        np.fill_diagonal(D, Y[-1])
        DM[ell - 1] = D
    return DM


def clenshaw_curtis_weights(N: int) -> np.ndarray:
    """Quadrature weights on x_j = cos(pi j/N) (Trefethen's clencurt)."""
    theta = np.pi * np.arange(N + 1) / N
    w = np.zeros(N + 1)
    v = np.ones(N - 1)
    interior = theta[1:-1]
    if N % 2 == 0:
        w[0] = w[N] = 1.0 / (N**2 - 1)
        for k in range(1, N // 2):
            v -= 2.0 * np.cos(2 * k * interior) / (4 * k**2 - 1)
        v -= np.cos(N * interior) / (N**2 - 1)
    else:
        w[0] = w[N] = 1.0 / N**2
        for k in range(1, (N - 1) // 2 + 1):
            v -= 2.0 * np.cos(2 * k * interior) / (4 * k**2 - 1)
    w[1:-1] = 2.0 * v / N
    return w


@dataclass
class ReferenceGrowth:
    theta: float
    t_max: float
    modes_kept: int


def reference_growth(alpha: float, beta: float, R: float, N: int = 120,
                     cutoff: float = 2.0, t_end: float | None = None,
                     samples: int = 1500) -> ReferenceGrowth:
    """G_max = max_t max_{E(0)=1} E(t) of the clamped-wall OS-Squire system."""
    k2 = alpha**2 + beta**2
    D, x = cheb(N)
    inner = slice(1, N)
    eye = np.eye(N - 1)
    d2 = (D @ D)[inner, inner]  # Dirichlet second derivative (Squire, OS mass)
    clamped = cheb4c(N + 1)  # derivatives of the clamped interpolant of v
    d4 = clamped[3]
    y = x[inner]
    U, dU = np.diag(1 - y**2), np.diag(-2 * y)
    lap = d2 - k2 * eye
    L_os = -1j * alpha * U @ lap - 2j * alpha * eye + (d4 - 2 * k2 * d2 + k2**2 * eye) / R
    L_sq = -1j * alpha * U + lap / R
    Z = np.zeros_like(eye)
    L = np.block([[L_os, Z], [-1j * beta * dU, L_sq]])
    M = np.block([[lap, Z], [Z, eye]])
    lam, Q = sla.eig(L, M)
    keep = np.isfinite(lam) & (lam.real > -cutoff)
    lam, Q = lam[keep], Q[:, keep]

    # energy E = (1/8) int |v|^2 + (|Dv|^2 + |eta|^2)/k^2, with Dv of the clamped interpolant
    w = clenshaw_curtis_weights(N)
    v = np.zeros((N + 1, lam.size), complex)
    eta = np.zeros_like(v)
    v[inner], eta[inner] = Q[: N - 1], Q[N - 1 :]
    dv = np.zeros_like(v)
    dv[inner] = clamped[0] @ Q[: N - 1]
    W = w[:, None] / 8.0
    gram = (v.conj().T @ (W * v)) + (dv.conj().T @ (W * dv) + eta.conj().T @ (W * eta)) / k2
    F = sla.cholesky(0.5 * (gram + gram.conj().T), lower=False)
    F_inv = sla.solve_triangular(F, np.eye(lam.size))

    def growth(t: float) -> float:
        decay = np.exp(lam * t)
        decay[np.abs(decay) < 1e-150] = 0.0  # subnormal numbers slow BLAS down 100-fold
        return float(np.linalg.norm((F * decay) @ F_inv, 2) ** 2)

    if t_end is None:
        t_end = 20.0 / -lam.real.max()
    times = np.linspace(0.0, t_end, samples)
    values = np.array([growth(t) for t in times])
    i = int(values.argmax())
    lo, hi = times[max(i - 1, 0)], times[min(i + 1, times.size - 1)]
    res = minimize_scalar(lambda t: -growth(t), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-10 * max(hi, 1.0)})
    return ReferenceGrowth(float(-res.fun), float(res.x), int(lam.size))
