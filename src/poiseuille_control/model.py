"""The linear plant model of plane Poiseuille flow with wall transpiration (paper section 3).

For a perturbation exp(i(alpha x + beta z)) about U = 1 - y^2 the linearised Navier-Stokes
equations reduce to the Orr-Sommerfeld (OS) and Squire equations (k^2 = alpha^2 + beta^2)

    (D^2 - k^2) dv/dt = [-i alpha U (D^2 - k^2) + i alpha U'' + (D^2 - k^2)^2 / R] v
    d eta/dt          = [-i alpha U + (D^2 - k^2) / R] eta - i beta U' v

with v(+1) = v_u, v(-1) = v_l, Dv(+-1) = 0, eta(+-1) = 0 (u = w = 0 on the walls).

State vector (eq. 5A), complex: Chebyshev coefficients of v and eta with the boundary
conditions built in, then the two wall velocities.  Inputs are the rates of change of the
wall velocities, u = d/dt [v_u, v_l], so the model contains two integrators.

Discretisation (issue 8).  All but the strong-form options project both equations onto the
trial space in the energy inner product (test space = trial space, exact Gauss-Legendre
quadrature).  Then x^H Q dx/dt = <x, L x>_E exactly, so the discrete energy obeys the
Reynolds-Orr inequality dE/dt <= max|U'| E at every N: no spurious short-time growth at any
(alpha, beta, R).

- ``"weak"`` (the default), length 2N + 2::

      x = [a_v,0 .. a_v,N-2 | a_eta,0 .. a_eta,N | v_u | v_l]

  v(+1) = v_u and v(-1) = v_l eliminate a_v,N-1 and a_v,N; the tangential no-slip conditions
  Dv(+-1) = 0 and eta(+-1) = 0 are imposed by symmetric Nitsche terms (see _galerkin).  The
  slip potential flow v = sinh(k(y+1))/sinh(2k) that a transpiration rate excites at once is
  then in the trial space, so the input map B is exact and theta, t_max converge spectrally
  in N with control as well (theta_LQR to 1e-7 by N = 60 at alpha != 0).  A state may slip
  at the wall by as much as the discretisation error; the slip decays on the viscous scale.
- ``"galerkin"``, length 2N - 2::

      x = [a_v,0 .. a_v,N-4 | a_eta,0 .. a_eta,N-2 | v_u | v_l]

  every boundary condition eliminates a coefficient (the four highest of v, the two highest
  of eta), so every state satisfies no-slip rigorously.  The open-loop bounds converge
  spectrally, but no no-slip state holds the slip flow above: its best approximation carries
  an excess energy ~N^-2, and theta_LQR at alpha != 0 converges only like N^-2
  (docs/weak_noslip.md).
- ``"collocation"`` puts OS at the N - 3 interior Gauss-Lobatto points of degree N - 2 (free of
  spurious complex modes at alpha = 0) and ``"paper-points"`` at cos(pi k/N), k = 2..N-2 (the
  paper's wording); both put Squire at the N - 1 interior points cos(pi k/N), with the
  galerkin states.  Their numerical abscissa in the energy norm grows like N^4, which makes
  bounds at alpha != 0 garbage; they are kept for comparison with the paper.

Outputs Y are the beta-Fourier coefficients of wall shear du/dy (the streamwise component,
default), of dw/dy ("spanwise"), or both, on the upper then the lower wall.  They are shear
rates unless ``shear_stress=True``, which gives the wall shear stresses
tau / (rho U_cl^2) = (1/R) du/dy (C scaled by 1/R).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg as sla
from numpy.polynomial.legendre import leggauss
from numpy.typing import NDArray

from .chebyshev import derivative_values, gauss_lobatto_points, wall_derivative_values

OUTPUT_CHOICES = ("streamwise", "spanwise", "both")
DISCRETISATIONS = ("weak", "galerkin", "collocation", "paper-points")  # the first is the default
# the discretisations whose states carry every boundary condition of eq. 5A
STRONG_NO_SLIP = DISCRETISATIONS[1:]
# the outward normal n at the rows of wall_derivative_values, y = +1 then y = -1
OUTWARD_NORMAL = np.array([1.0, -1.0])[:, None]


@dataclass(frozen=True)
class FlowParameters:
    """Wavenumbers, Reynolds number and discretisation of one model."""

    alpha: float
    beta: float
    reynolds: float
    N: int

    def __post_init__(self) -> None:
        if isinstance(self.N, bool) or not isinstance(self.N, int | np.integer):
            raise ValueError(f"N must be an integer, got {self.N!r}")
        if self.N < 8:
            raise ValueError(f"N must be >= 8, got {self.N}")
        for name in ("alpha", "beta", "reynolds"):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise ValueError(f"{name} must be finite, got {value!r}")
        if self.reynolds <= 0:
            raise ValueError(f"reynolds must be > 0, got {self.reynolds}")
        if self.alpha**2 + self.beta**2 == 0:
            raise ValueError("alpha and beta cannot both be zero (k^2 = alpha^2 + beta^2 = 0)")

    @property
    def k2(self) -> float:
        return self.alpha**2 + self.beta**2


@dataclass(frozen=True)
class StateLayout:
    """Index ranges of the blocks of the complex state vector (eq. 5A).

    With the tangential no-slip conditions built in (every discretisation but ``"weak"``) the
    velocity block has N - 3 coefficients and the vorticity block N - 1; with ``weak`` only
    v(+-1) = v_u, v_l is built in, so they have N - 1 and N + 1.
    """

    N: int
    weak: bool = False

    @property
    def n_velocity(self) -> int:
        return self.N - 1 if self.weak else self.N - 3

    @property
    def n_vorticity(self) -> int:
        return self.N + 1 if self.weak else self.N - 1

    @property
    def size(self) -> int:
        return self.n_velocity + self.n_vorticity + 2

    @property
    def velocity(self) -> slice:
        return slice(0, self.n_velocity)

    @property
    def vorticity(self) -> slice:
        return slice(self.n_velocity, self.n_velocity + self.n_vorticity)

    @property
    def wall(self) -> slice:
        return slice(self.size - 2, self.size)

    @property
    def interior(self) -> slice:
        """Velocity and vorticity coefficients: the states of the control-by-velocity form."""
        return slice(0, self.size - 2)


def velocity_coefficient_map(N: int, weak: bool = False) -> NDArray[np.float64]:
    """Matrix P_v with a_v,0..N = P_v x for the full state x (boundary conditions built in).

    Solves v(+1) = v_u, v(-1) = v_l, Dv(+-1) = 0 for a_v,N-3..N; with ``weak`` only the
    first two, for a_v,N-1 and a_v,N.
    """
    layout = StateLayout(N, weak)
    n = layout.n_velocity
    wall = wall_derivative_values(N, 1)
    constraints = wall[0] if weak else np.vstack([wall[0], wall[1]])  # v(1), v(-1)[, Dv]
    kept, eliminated = constraints[:, :n], constraints[:, n:]
    rhs_wall = np.zeros((len(constraints), 2))
    rhs_wall[0, 0] = rhs_wall[1, 1] = 1.0
    solve = sla.lu_factor(eliminated)
    P = np.zeros((N + 1, layout.size))
    P[:n, layout.velocity] = np.eye(n)
    P[n:, layout.velocity] = -sla.lu_solve(solve, kept)
    P[n:, layout.wall] = sla.lu_solve(solve, rhs_wall)
    return P


def vorticity_coefficient_map(N: int, weak: bool = False) -> NDArray[np.float64]:
    """Matrix P_eta with a_eta,0..N = P_eta x; eta(+-1) = 0 eliminates a_eta,N-1 and a_eta,N
    (with ``weak`` nothing is eliminated: the states are a_eta,0..N)."""
    layout = StateLayout(N, weak)
    P = np.zeros((N + 1, layout.size))
    if weak:
        P[:, layout.vorticity] = np.eye(N + 1)
        return P
    wall = wall_derivative_values(N, 0)[0]
    kept, eliminated = wall[:, : N - 1], wall[:, N - 1 :]
    P[: N - 1, layout.vorticity] = np.eye(N - 1)
    P[N - 1 :, layout.vorticity] = -np.linalg.solve(eliminated, kept)
    return P


def internal_velocity_map(N: int, weak: bool = False) -> NDArray[np.float64]:
    """Well-conditioned velocity basis: a_v,0..N = G_v x_g for the internal state x_g.

    Velocity trial functions are Shen's clamped combinations
    psi_m = T_m - 2(m+2)/(m+3) T_{m+2} + (m+1)/(m+3) T_{m+4}  (psi = Dpsi = 0 at y = +-1),
    m = 0..N-4, plus the cubics (2 +- 3y -+ y^3)/4 carrying the wall velocities v_u, v_l.  The
    paper's basis (highest coefficients eliminated) makes every trial function carry O(1)
    multiples of T_N-3..T_N, whose fourth derivatives ~N^8 cancel in smooth fields and cost
    ~5 digits at N = 150; these functions do not.  With ``weak``: the Dirichlet combinations
    (T_m - T_{m+2}) / (m + 1), m = 0..N-2 (psi = 0, Dpsi free), plus the lines (1 +- y)/2.
    """
    layout = StateLayout(N, weak)
    G = np.zeros((N + 1, layout.size))
    m = np.arange(layout.n_velocity)
    upper, lower = layout.wall.start, layout.wall.start + 1
    if weak:
        scale = 1.0 / (m + 1.0)  # |D(T_m - T_m+2)| ~ m: energies O(1), Riccati well scaled
        G[m, m] = scale
        G[m + 2, m] = -scale
        G[[0, 1], upper] = [0.5, 0.5]
        G[[0, 1], lower] = [0.5, -0.5]
        return G
    G[m, m] = 1.0
    G[m + 2, m] = -2.0 * (m + 2) / (m + 3)
    G[m + 4, m] = (m + 1) / (m + 3)
    G[[0, 1, 3], upper] = [0.5, 9.0 / 16.0, -1.0 / 16.0]
    G[[0, 1, 3], lower] = [0.5, -9.0 / 16.0, 1.0 / 16.0]
    return G


def internal_vorticity_map(N: int, weak: bool = False) -> NDArray[np.float64]:
    """Well-conditioned vorticity basis: Dirichlet combinations T_m - T_{m+2}, m = 0..N-2
    (with ``weak``: T_0..T_N)."""
    layout = StateLayout(N, weak)
    G = np.zeros((N + 1, layout.size))
    if weak:
        G[:, layout.vorticity] = np.eye(N + 1)
        return G
    m = np.arange(N - 1)
    G[m, layout.vorticity.start + m] = 1.0
    G[m + 2, layout.vorticity.start + m] = -1.0
    return G


def collocation_points(N: int, weak: bool = False) -> dict[str, NDArray[np.float64]]:
    """The y locations of the entries of X_cp (eq. 14A), y_k = cos(pi k/N).

    The points whose values the built-in boundary conditions fix (the next-to-wall
    velocities, the wall vorticities) are left out; with ``weak`` none are.
    """
    y = gauss_lobatto_points(N)
    if weak:
        return {"v": y.copy(), "eta": y.copy()}
    return {"v": np.concatenate([y[:1], y[2 : N - 1], y[N:]]), "eta": y[1:N]}


def collocation_transform(N: int, weak: bool = False) -> NDArray[np.float64]:
    """T_cp of eq. 14A: paper state x -> [v at the X_cp points | eta at the X_cp points]."""
    points = collocation_points(N, weak)
    v_rows = derivative_values(points["v"], N, 0)[0] @ velocity_coefficient_map(N, weak)
    eta_rows = derivative_values(points["eta"], N, 0)[0] @ vorticity_coefficient_map(N, weak)
    return np.vstack([v_rows, eta_rows])


def no_slip_embedding(N: int, weak: bool = False) -> NDArray[np.float64]:
    """E with x = E x_strong: the paper state of a no-slip field given by its strong state.

    Exact: a field of degree N with v(+-1) = v_u, v_l, Dv(+-1) = 0 and eta(+-1) = 0 is a
    trial field of every layout; for the strong layouts E is the identity.
    """
    strong = StateLayout(N)
    if not weak:
        return np.eye(strong.size)
    layout = StateLayout(N, weak=True)
    E = np.zeros((layout.size, strong.size))
    E[layout.velocity] = velocity_coefficient_map(N)[: layout.n_velocity]
    E[layout.vorticity] = vorticity_coefficient_map(N)
    E[layout.wall, strong.wall] = np.eye(2)
    return E


@dataclass(frozen=True)
class PlantModel:
    """Complex state-space model dx/dt = A x + B u, y = C x (eq. 5) in the paper's states.

    The same system in the internal well-conditioned basis is kept as ``A_internal`` etc.,
    related by x = to_paper @ x_internal; use it for numerics whose result does not depend
    on the basis (bounds, eigenvalues, simulations).
    """

    params: FlowParameters
    A: NDArray[np.complex128]
    B: NDArray[np.complex128]
    C: NDArray[np.complex128]
    A_internal: NDArray[np.complex128]
    B_internal: NDArray[np.complex128]
    C_internal: NDArray[np.complex128]
    to_paper: NDArray[np.float64]
    orr_sommerfeld_points: NDArray[np.float64]
    squire_points: NDArray[np.float64]
    outputs: str
    shear_stress: bool = False
    discretisation: str = DISCRETISATIONS[0]

    @property
    def weak(self) -> bool:
        """True if only v(+-1) is built into the states (``discretisation="weak"``)."""
        return self.discretisation == "weak"

    @property
    def layout(self) -> StateLayout:
        return StateLayout(self.params.N, self.weak)

    @cached_property
    def velocity_map(self) -> NDArray[np.float64]:
        """P_v: Chebyshev coefficients a_v,0..N of v from a paper state (eq. 5A)."""
        return velocity_coefficient_map(self.params.N, self.weak)

    @cached_property
    def vorticity_map(self) -> NDArray[np.float64]:
        """P_eta: Chebyshev coefficients a_eta,0..N of eta from a paper state (eq. 5A)."""
        return vorticity_coefficient_map(self.params.N, self.weak)

    @cached_property
    def internal_maps(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(G_v, G_eta): Chebyshev coefficients of v and eta from an internal state."""
        N = self.params.N
        return internal_velocity_map(N, self.weak), internal_vorticity_map(N, self.weak)

    @cached_property
    def from_paper(self) -> NDArray[np.float64]:
        """Inverse of ``to_paper``: x_internal = from_paper @ x."""
        return np.linalg.solve(self.to_paper, np.eye(self.layout.size))

    @cached_property
    def A_velocity(self) -> NDArray[np.complex128]:
        """System matrix of the control-by-velocity form with the wall velocities held at zero.

        Free of the two integrator modes; used for the open-loop worst case (section 5.1).
        """
        sl = self.layout.interior
        return self.A[sl, sl]

    @cached_property
    def A_velocity_internal(self) -> NDArray[np.complex128]:
        sl = self.layout.interior
        return self.A_internal[sl, sl]

    def _system(self, basis: str) -> tuple[NDArray, NDArray, NDArray]:
        if basis == "internal":
            return self.A_internal, self.B_internal, self.C_internal
        if basis == "paper":
            return self.A, self.B, self.C
        raise ValueError(f"basis must be 'internal' or 'paper', got {basis!r}")

    def gain(self, K_complex: NDArray, basis: str = "internal") -> NDArray[np.complex128]:
        """A state-feedback gain on the complex paper states (``Regulator.K_complex``) as it
        acts on the states of ``basis``: u = -K x = -(K to_paper) x_internal.  The one place
        a gain changes basis."""
        self._system(basis)
        K = np.asarray(K_complex)
        return K @ self.to_paper if basis == "internal" else K

    def injection(self, L_complex: NDArray, basis: str = "internal") -> NDArray[np.complex128]:
        """An estimator gain on the complex paper states (``Estimator.L_complex``) as it acts
        on the states of ``basis``: L_internal = from_paper L."""
        self._system(basis)
        L = np.asarray(L_complex)
        return self.from_paper @ L if basis == "internal" else L

    def feedback_internal(self, K_complex: NDArray) -> NDArray[np.complex128]:
        """B K in the internal basis for a gain K acting on the complex paper states."""
        return self.B_internal @ self.gain(K_complex)

    def injection_internal(self, L_complex: NDArray) -> NDArray[np.complex128]:
        """L C in the internal basis for an estimator gain L of the complex paper states."""
        return self.injection(L_complex) @ self.C_internal

    def closed_loop(self, K_complex: NDArray, basis: str = "internal") -> NDArray[np.complex128]:
        """A - B K (eq. 8): the one place the state-feedback loop is built (internal basis,
        or the paper's states with ``basis="paper"``)."""
        A, B, _ = self._system(basis)
        return A - B @ self.gain(K_complex, basis)

    def estimator_error(self, L_complex: NDArray, basis: str = "internal"
                        ) -> NDArray[np.complex128]:
        """A - L C (eq. 18): the estimator error dynamics, whose eigenvalues are the LQE's
        poles (internal basis, or the paper's states with ``basis="paper"``)."""
        A, _, C = self._system(basis)
        return A - self.injection(L_complex, basis) @ C

    def estimator_loop(self, L_complex: NDArray, K_complex: NDArray | None = None,
                       plant: PlantModel | None = None, basis: str = "internal"
                       ) -> NDArray[np.complex128]:
        """System matrix of [x; x_hat] for a plant with an LQE (eq. 12) or LQG (eq. 17) loop.

        The estimator is this model (the design); the plant is ``plant`` (default: the same
        model), measured through its own C:

            dx/dt     = A_p x - B_p K x_hat
            dx_hat/dt = L C_p x + (A - B K - L C) x_hat

        K None: open loop (the plant's wall velocities stay zero).  The paper states of
        ``plant`` and of this model must mean the same (same N).
        """
        plant = self if plant is None else plant
        if plant.params.N != self.params.N:
            raise ValueError(f"plant N = {plant.params.N} differs from design N = "
                             f"{self.params.N}")
        A_p, B_p, C_p = plant._system(basis)
        n = self.layout.size
        if K_complex is None:
            BK_plant = BK = np.zeros((n, n))
        else:
            BK_plant = B_p @ plant.gain(K_complex, basis)
            BK = self._system(basis)[1] @ self.gain(K_complex, basis)
        L = self.injection(L_complex, basis)
        return np.block([[A_p, -BK_plant], [L @ C_p, self.estimator_error(L_complex, basis) - BK]])

    def bound_system(self, K_complex: NDArray | None = None) -> tuple[NDArray, slice]:
        """The system whose transient bound and modes we take, and the states it acts on.

        Open loop (``K_complex`` None): the control-by-velocity form with the wall velocities
        held at zero, on the interior states (section 5.1); LQR: A - B K on all states, the
        walls included (eq. 8).  Internal basis.
        """
        if K_complex is None:
            return self.A_velocity_internal, self.layout.interior
        return self.closed_loop(K_complex), slice(0, self.layout.size)

    def profiles(self, x: NDArray, y: NDArray, max_order: int = 1) -> dict[str, NDArray]:
        """Fourier-coefficient profiles of a paper state (or columns of states) at points ``y``.

        Returns ``v``, ``dv`` (dv/dy), ``eta`` and the streamwise/spanwise velocities ``u``,
        ``w`` from continuity and the vorticity definition; higher derivatives of v as
        ``d2v``, ... when ``max_order`` > 1.
        """
        alpha, beta, k2 = self.params.alpha, self.params.beta, self.params.k2
        values = derivative_values(y, self.params.N, max(max_order, 1))
        v_coeff = self.velocity_map @ x
        eta_coeff = self.vorticity_map @ x
        out = {"v": values[0] @ v_coeff, "dv": values[1] @ v_coeff, "eta": values[0] @ eta_coeff}
        for p in range(2, max_order + 1):
            out[f"d{p}v"] = values[p] @ v_coeff
        out["u"] = 1j * (alpha * out["dv"] - beta * out["eta"]) / k2
        out["w"] = 1j * (beta * out["dv"] + alpha * out["eta"]) / k2
        return out

    @cached_property
    def collocation_points(self) -> dict[str, NDArray[np.float64]]:
        """The y locations of the entries of X_cp (eq. 14A) of this model's states."""
        return collocation_points(self.params.N, self.weak)

    @cached_property
    def collocation_transform(self) -> NDArray[np.float64]:
        """T_cp of eq. 14A: x -> X_cp, real-valued (the bases are real) and invertible."""
        return collocation_transform(self.params.N, self.weak)

    @cached_property
    def noise_points(self) -> dict[str, NDArray[np.float64]]:
        """The points of the no-slip fields' X_cp (eq. 14A), on which W (eq. 16) is defined."""
        return collocation_points(self.params.N)

    @cached_property
    def noise_fields(self) -> NDArray[np.float64]:
        """Internal states of unit entries of the no-slip X_cp: the process-noise directions.

        For the models whose states carry every boundary condition this is T_cp^-1 (in the
        internal basis).  The weak model receives the very same noise fields: every no-slip
        field of degree N is one of its trial fields (``no_slip_embedding``), so its
        estimator is the paper's design discretised differently, not a different design.
        """
        N = self.params.N
        strong_fields = np.linalg.solve(collocation_transform(N), np.eye(StateLayout(N).size))
        return self.from_paper @ no_slip_embedding(N, self.weak) @ strong_fields


@dataclass(frozen=True)
class WeakForms:
    """M_os x' = L_os x and M_sq x' = L_sq x: the Orr-Sommerfeld rows (test functions or
    points in the velocity block) and the Squire rows (vorticity block), over all states."""

    os_mass: NDArray
    os_rhs: NDArray
    sq_mass: NDArray
    sq_rhs: NDArray
    os_points: NDArray[np.float64]
    sq_points: NDArray[np.float64]
    penalties: tuple[float, float] = (0.0, 0.0)  # Nitsche g_v, g_eta (weak only)


NITSCHE_FACTOR = 2.0  # penalty / the least penalty for which the viscous forms dissipate


def _nitsche_penalty(volume: NDArray, cross: NDArray, wall: NDArray) -> float:
    """The least g for which volume + cross + g wall^T wall is positive semi-definite.

    Bisection on the smallest eigenvalue after Jacobi scaling (the forms' entries span many
    orders of magnitude); relative accuracy 1e-3, ample for a penalty used with a margin.
    """
    d = 1.0 / np.sqrt(np.diag(volume))
    base = d[:, None] * (volume + cross) * d
    wall_part = d[:, None] * (wall.T @ wall) * d

    def dissipative(g: float) -> bool:
        return sla.eigvalsh(base + g * wall_part, subset_by_index=[0, 0])[0] >= -1e-9

    lo, hi = 0.0, 1.0
    while not dissipative(hi):
        lo, hi = hi, 2.0 * hi
    while hi - lo > 1e-3 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if dissipative(mid) else (mid, hi)
    return hi


def _galerkin(params: FlowParameters, G_v: NDArray, G_eta: NDArray, weak: bool = False
              ) -> WeakForms:
    """Galerkin projection in the energy inner product (test space = trial space).

    The OS equation is multiplied by the clamped trial functions psi_m and the Squire equation
    by the Dirichlet ones chi_m, then integrated over y; integration by parts (the boundary
    terms vanish because psi = Dpsi = chi = 0 at the walls) leaves at most second derivatives:

        int psi (D^2 - k^2) v'  = -int (Dpsi Dv' + k^2 psi v')
        int psi (D^2 - k^2)^2 v =  int (D^2 - k^2) psi (D^2 - k^2) v
        int chi D^2 eta         = -int Dchi Deta

    -OS mass + Squire mass is 8 k^2 Q on the interior states, so x^H M x' = 8 k^2 <x, L x>_E
    exactly: the discrete operator is the energy-orthogonal compression of the continuous one,
    and its numerical abscissa in the energy norm is bounded by the continuous one (the
    Reynolds-Orr inequality, max|U'|/2 = 1 for U = 1 - y^2).  Gauss-Legendre with N + 3 nodes
    integrates every product (degree <= 2N + 2) exactly.

    ``weak`` (issue 8, docs/weak_noslip.md): the trial and test functions keep only
    v(+-1) = v_u, v_l; Dv(+-1) = 0 and eta(+-1) = 0 are imposed weakly by symmetric Nitsche
    terms, with [f] = f(1) - f(-1) and L = D^2 - k^2,

        int psi L^2 v   ->  int L psi L v - [Dpsi Lv] - [L psi Dv] + g_v sum_walls Dpsi Dv
        -int chi L eta  ->  int (Dchi Deta + k^2 chi eta) - [chi Deta] - [Dchi eta]
                            + g_eta sum_walls chi eta

    (the first boundary term of each is the integration by parts, which the test functions no
    longer remove; the second makes the form symmetric and, like the penalty, vanishes on the
    no-slip solution, so the scheme stays consistent).  With each penalty NITSCHE_FACTOR times
    the least that makes its form positive semi-definite, the viscous terms dissipate and the
    Reynolds-Orr bound holds as before, while the slip potential flow that a transpiration
    rate excites is in the trial space: B is exact and theta_LQR converges spectrally.
    """
    N, alpha, beta, R, k2 = params.N, params.alpha, params.beta, params.reynolds, params.k2
    layout = StateLayout(N, weak)
    nodes, weights = leggauss(N + 3)
    T = derivative_values(nodes, N, 2)
    U, dU, d2U = 1.0 - nodes**2, -2.0 * nodes, -2.0
    V = [T[p] @ G_v for p in range(3)]  # trial v, Dv, D^2v (wall-velocity functions included)
    H = [T[p] @ G_eta for p in range(3)]
    psi = [Vp[:, layout.velocity] for Vp in V]  # clamped (weak: Dirichlet) test functions
    chi = [Hp[:, layout.vorticity] for Hp in H]  # Dirichlet (weak: all) test functions

    def integral(test: NDArray, trial: NDArray, factor: NDArray | float = 1.0) -> NDArray:
        return test.T @ ((weights * factor)[:, None] * trial)

    os_mass = -(integral(psi[1], V[1]) + k2 * integral(psi[0], V[0]))
    laplacian = V[2] - k2 * V[0]
    viscous_os = integral(psi[2] - k2 * psi[0], laplacian)
    eta_mass = integral(chi[0], H[0])
    viscous_sq = integral(chi[1], H[1]) + k2 * eta_mass
    penalties = (0.0, 0.0)
    if weak:
        wall = wall_derivative_values(N, 2)
        sign = OUTWARD_NORMAL  # [f] = f(1) - f(-1) = sum over the walls of n f
        Vw = [wall[p] @ G_v for p in range(3)]
        Hw = [wall[p] @ G_eta for p in range(2)]
        Lw = Vw[2] - k2 * Vw[0]
        v_test, eta_test = layout.velocity, layout.vorticity
        cross_os = -(Vw[1][:, v_test].T @ (sign * Lw) + Lw[:, v_test].T @ (sign * Vw[1]))
        cross_sq = -(Hw[0][:, eta_test].T @ (sign * Hw[1]) + Hw[1][:, eta_test].T @ (sign * Hw[0]))
        g_v = NITSCHE_FACTOR * _nitsche_penalty(viscous_os[:, v_test], cross_os[:, v_test],
                                                Vw[1][:, v_test])
        g_eta = NITSCHE_FACTOR * _nitsche_penalty(viscous_sq[:, eta_test], cross_sq[:, eta_test],
                                                  Hw[0][:, eta_test])
        penalties = (g_v, g_eta)
        viscous_os = viscous_os + cross_os + g_v * Vw[1][:, v_test].T @ Vw[1]
        viscous_sq = viscous_sq + cross_sq + g_eta * Hw[0][:, eta_test].T @ Hw[0]
    os_rhs = (
        -1j * alpha * integral(psi[0], laplacian, U)
        + 1j * alpha * d2U * integral(psi[0], V[0])
        + viscous_os / R
    )
    sq_mass = eta_mass[:, layout.vorticity]
    sq_rhs = (
        -1j * alpha * integral(chi[0], H[0], U)
        - viscous_sq / R
        - 1j * beta * integral(chi[0], V[0], dU)
    )
    return WeakForms(os_mass, os_rhs, sq_mass, sq_rhs, nodes, nodes, penalties)


def _collocation(params: FlowParameters, G_v: NDArray, G_eta: NDArray, os_points: NDArray
                 ) -> WeakForms:
    """Strong form: OS at ``os_points`` (N - 3 interior points), Squire at cos(pi k/N)."""
    N, alpha, beta, R, k2 = params.N, params.alpha, params.beta, params.reynolds, params.k2
    T = derivative_values(os_points, N, 4)
    U, d2U = (1.0 - os_points**2)[:, None], -2.0
    laplacian = T[2] - k2 * T[0]
    biharmonic = T[4] - 2.0 * k2 * T[2] + k2**2 * T[0]
    os_mass = laplacian @ G_v
    os_rhs = (-1j * alpha * U * laplacian + 1j * alpha * d2U * T[0] + biharmonic / R) @ G_v

    y_sq = gauss_lobatto_points(N)[1:-1]
    S = derivative_values(y_sq, N, 2)
    U_sq, dU_sq = (1.0 - y_sq**2)[:, None], (-2.0 * y_sq)[:, None]
    sq_mass = (S[0] @ G_eta)[:, StateLayout(N).vorticity]
    sq_rhs = (-1j * alpha * U_sq * S[0] + (S[2] - k2 * S[0]) / R) @ G_eta
    sq_rhs = sq_rhs - 1j * beta * dU_sq * (S[0] @ G_v)
    return WeakForms(os_mass, os_rhs, sq_mass, sq_rhs, os_points, y_sq)


def _weak_forms(params: FlowParameters, discretisation: str, G_v: NDArray, G_eta: NDArray
                ) -> WeakForms:
    N = params.N
    if discretisation in ("galerkin", "weak"):
        return _galerkin(params, G_v, G_eta, weak=discretisation == "weak")
    if discretisation == "collocation":
        return _collocation(params, G_v, G_eta, gauss_lobatto_points(N - 2)[1:-1])
    if discretisation == "paper-points":
        return _collocation(params, G_v, G_eta, gauss_lobatto_points(N)[2:-2])
    raise ValueError(f"discretisation must be one of {DISCRETISATIONS}, got {discretisation!r}")


def _assemble(
    params: FlowParameters, layout: StateLayout, G_v: NDArray, G_eta: NDArray,
    discretisation: str
) -> tuple[NDArray, NDArray, dict[str, NDArray], WeakForms]:
    """A, B and the wall-shear rows for states x with coefficients G_v x and G_eta x.

    The wall velocities are states whose rates are the inputs, so the wall columns of the OS
    mass matrix move to the input side: M_v a' + M_wall u = L x.  With ``weak`` the wall shear
    is the flux of the Nitsche forms, D^2 v - n g_v Dv and D eta - n g_eta eta (n = +-1 the
    outward normal): consistent with the penalty, and about 100 times more accurate at a given
    N than the pointwise derivatives, which carry the weakly imposed Dv, eta != 0.
    """
    N, alpha, beta, k2 = params.N, params.alpha, params.beta, params.k2
    forms = _weak_forms(params, discretisation, G_v, G_eta)
    os_mass_lu = sla.lu_factor(forms.os_mass[:, layout.velocity])

    n = layout.size
    A = np.zeros((n, n), dtype=complex)
    A[layout.velocity] = sla.lu_solve(os_mass_lu, forms.os_rhs)
    A[layout.vorticity] = np.linalg.solve(forms.sq_mass, forms.sq_rhs)
    B = np.zeros((n, 2), dtype=complex)
    B[layout.velocity] = -sla.lu_solve(os_mass_lu, forms.os_mass[:, layout.wall])
    B[layout.wall] = np.eye(2)

    wall = wall_derivative_values(N, 2)
    d2v_wall, deta_wall = wall[2] @ G_v, wall[1] @ G_eta
    if layout.weak:  # the fluxes of the Nitsche forms (_galerkin), consistent with the penalty
        g_v, g_eta = forms.penalties
        d2v_wall = d2v_wall - OUTWARD_NORMAL * g_v * (wall[1] @ G_v)
        deta_wall = deta_wall - OUTWARD_NORMAL * g_eta * (wall[0] @ G_eta)
    shear = {
        "streamwise": 1j * (alpha * d2v_wall - beta * deta_wall) / k2,
        "spanwise": 1j * (beta * d2v_wall + alpha * deta_wall) / k2,
    }
    return A, B, shear, forms


def build_model(
    params: FlowParameters,
    outputs: str = "streamwise",
    shear_stress: bool = False,
    discretisation: str = DISCRETISATIONS[0],
) -> PlantModel:
    """Assemble the complex plant model of eq. 5 for any alpha, beta, R and N >= 8.

    Assembled in the internal well-conditioned basis, then transformed exactly to the
    paper's states by the banded, block-triangular map x = to_paper @ x_internal (the paper's
    a_v,0..N-4 and a_eta,0..N-2 are the leading Chebyshev coefficients).

    ``shear_stress=True`` measures the non-dimensional wall shear stresses (1/R) du/dy,
    (1/R) dw/dy instead of the shear rates: C is divided by R.  Only an estimator designed
    with V = s I sees the difference (it amounts to V = s R^2 I on the shear rates).
    """
    if outputs not in OUTPUT_CHOICES:
        raise ValueError(f"outputs must be one of {OUTPUT_CHOICES}, got {outputs!r}")
    weak = discretisation == "weak"
    N, layout = params.N, StateLayout(params.N, weak)
    G_v, G_eta = internal_velocity_map(N, weak), internal_vorticity_map(N, weak)
    A_g, B_g, shear, forms = _assemble(params, layout, G_v, G_eta, discretisation)
    if outputs == "both":
        C_g = np.vstack([shear["streamwise"], shear["spanwise"]])
    else:
        C_g = shear[outputs]
    if shear_stress:
        C_g = C_g / params.reynolds
    to_paper = np.vstack([G_v[: layout.n_velocity], G_eta[: layout.n_vorticity],
                          np.eye(layout.size)[layout.wall]])
    from_paper = np.linalg.solve(to_paper, np.eye(layout.size))
    return PlantModel(
        params=params,
        A=to_paper @ A_g @ from_paper,
        B=to_paper @ B_g,
        C=(C_g @ from_paper).astype(complex),
        A_internal=A_g,
        B_internal=B_g,
        C_internal=C_g.astype(complex),
        to_paper=to_paper,
        orr_sommerfeld_points=forms.os_points,
        squire_points=forms.sq_points,
        outputs=outputs,
        shear_stress=bool(shear_stress),
        discretisation=discretisation,
    )


def real_form(M: NDArray) -> NDArray[np.float64]:
    """Real representation [[Re M, -Im M], [Im M, Re M]] of a complex linear map (section 3).

    Real states/inputs/outputs are ordered [Re(all) ; Im(all)].  For a vector use
    :func:`real_vector`; x^H Q x = X^T real_form(Q) X for Hermitian Q.
    """
    M = np.asarray(M)
    if M.ndim == 1:
        return real_vector(M)
    return np.block([[M.real, -M.imag], [M.imag, M.real]])


def real_vector(x: NDArray) -> NDArray[np.float64]:
    """Stack [Re x; Im x] along the first axis."""
    x = np.asarray(x)
    return np.concatenate([x.real, x.imag], axis=0)


def complex_form(X: NDArray) -> NDArray[np.complex128]:
    """Inverse of :func:`real_form` (matrices) and :func:`real_vector` (vectors)."""
    X = np.asarray(X)
    rows = X.shape[0] // 2
    if X.ndim == 1:
        return X[:rows] + 1j * X[rows:]
    cols = X.shape[1] // 2
    return X[:rows, :cols] + 1j * X[rows:, :cols]
