"""Coupling of the finite-volume solver to the spectral model (paper sections 5.2, 6.7).

The solver shares nothing with the model except what crosses this module: the initial
condition (a model state mapped to the mesh), the gains K and L, and the projection of the
mesh field's beta Fourier component back onto the model's states (for the LQR feedback and
for the energy from the states, X^T Q X).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from ..energy import energy_factor
from ..model import PlantModel
from .fields import Fields, fields_from_profiles, fourier_profiles, kinetic_energy, wall_shear
from .grid import Grid


def check_streamwise_constant(model: PlantModel) -> None:
    if model.params.alpha != 0:
        raise ValueError(
            f"the finite-volume solver is streamwise-constant: alpha must be 0, "
            f"got {model.params.alpha}"
        )


def initial_fields(
    model: PlantModel, x: NDArray, grid: Grid, energy: float
) -> tuple[Fields, float]:
    """Mesh fields of the paper state ``x`` made divergence-free and scaled to ``energy``.

    Returns the fields and the amplitude factor applied to ``x`` (energy by mesh integration).
    """
    check_streamwise_constant(model)

    def profile(name: str):
        return lambda y: model.profiles(x, np.asarray(y))[name]

    vu, vl = x[model.layout.wall]
    fields = fields_from_profiles(grid, profile("u"), profile("v"), profile("w"), vu, vl)
    scale = float(np.sqrt(energy / kinetic_energy(fields, grid)))
    return Fields(scale * fields.u, scale * fields.v, scale * fields.w), scale


class StateProjection:
    """Least-squares fit of the mesh's beta component onto the model's internal states.

    v~ at the y-faces and eta~ = i beta u~ at the cell centres are fitted, weighted by the
    cell sizes (a discrete L2 projection), with the wall-velocity states fixed to the
    transpiration actually applied.
    """

    def __init__(self, model: PlantModel, grid: Grid):
        check_streamwise_constant(model)
        self.model, self.grid = model, grid
        layout = model.layout
        basis = model.to_paper  # columns: internal basis functions as paper states
        v_rows = model.profiles(basis, grid.y_faces)["v"]
        eta_rows = model.profiles(basis, grid.y_centres)["eta"]
        w_faces = np.sqrt(np.gradient(grid.y_faces))[:, None]
        w_centres = np.sqrt(grid.dy)[:, None]
        self._weights = (w_faces, w_centres)
        rows = np.vstack([w_faces * v_rows, w_centres * eta_rows])
        self._wall_columns = rows[:, layout.wall]
        self._pinv = np.linalg.pinv(rows[:, layout.interior])
        self.factor = energy_factor(model, "internal")

    def __call__(self, fields: Fields, wall: tuple[complex, complex]) -> NDArray:
        """Internal-basis state of ``fields`` given the applied wall velocities."""
        p = fourier_profiles(fields, self.grid)
        w_faces, w_centres = self._weights
        data = np.concatenate([w_faces[:, 0] * p["v"],
                               w_centres[:, 0] * 1j * self.grid.beta * p["u"]])
        wall = np.asarray(wall, dtype=complex)
        x = np.zeros(self.model.layout.size, dtype=complex)
        x[self.model.layout.interior] = self._pinv @ (data - self._wall_columns @ wall)
        x[self.model.layout.wall] = wall
        return x

    def energy(self, x_internal: NDArray) -> float:
        return float(np.sum(np.abs(self.factor @ x_internal) ** 2))


def measured_outputs(model: PlantModel, fields: Fields, grid: Grid) -> NDArray:
    """Wall shear measurements Y of the model's output definition, from the mesh.

    Shear rates du/dy, dw/dy, or the stresses (1/R) d/dy when the model measures stresses.
    """
    shear = wall_shear(fields, grid)
    stream = [shear["dudy_upper"], shear["dudy_lower"]]
    span = [shear["dwdy_upper"], shear["dwdy_lower"]]
    outputs = {"streamwise": stream, "spanwise": span, "both": stream + span}
    chosen = np.asarray(outputs[model.outputs])
    return chosen / model.params.reynolds if model.shear_stress else chosen


class _WallIntegrator:
    """Wall velocities: the controls are their rates of change (eq. 5), integrated per step."""

    def __init__(self, dt: float, wall: NDArray):
        self.dt = dt
        self.wall = np.asarray(wall, dtype=complex).copy()

    def advance(self, rate: NDArray) -> tuple[complex, complex]:
        self.wall = self.wall + self.dt * rate
        return complex(self.wall[0]), complex(self.wall[1])


class StateFeedback:
    """LQR on the projected state: u = -K X (section 6.7)."""

    def __init__(self, model: PlantModel, grid: Grid, K_complex: NDArray, dt: float,
                 wall0: NDArray):
        self.projection = StateProjection(model, grid)
        self.K = K_complex @ model.to_paper
        self.integrator = _WallIntegrator(dt, wall0)
        self.last_rate = np.zeros(2, dtype=complex)

    def __call__(self, t: float, fields: Fields) -> tuple[complex, complex]:
        x = self.projection(fields, tuple(self.integrator.wall))
        self.last_rate = -self.K @ x
        return self.integrator.advance(self.last_rate)

    def record(self, t: float, fields: Fields) -> dict[str, float | complex]:
        x = self.projection(fields, tuple(self.integrator.wall))
        return {"E_states": self.projection.energy(x), "control_upper": complex(self.last_rate[0])}

    def get_state(self) -> dict[str, NDArray]:
        return {"wall": self.integrator.wall.copy(), "last_rate": self.last_rate.copy()}

    def set_state(self, state: dict[str, NDArray]) -> None:
        self.integrator.wall = np.asarray(state["wall"], dtype=complex)
        self.last_rate = np.asarray(state["last_rate"], dtype=complex)


class EstimatorFeedback:
    """LQE estimator fed by the measured wall shear (eq. 12); LQG control u = -K X_hat.

    With ``K_complex`` None the walls stay still (open loop) and the estimator only
    observes.  The estimator is integrated exactly over each step with the measurement held
    (zero-order hold): unconditionally stable for its stiff, fast poles (||LC|| ~ 1e7), the
    role the paper's implicit scheme plays.  Estimates start at zero.
    """

    def __init__(self, model: PlantModel, grid: Grid, L_complex: NDArray, dt: float,
                 wall0: NDArray, K_complex: NDArray | None = None):
        self.model, self.grid = model, grid
        self.projection = StateProjection(model, grid)
        A, B, C = model.A_internal, model.B_internal, model.C_internal
        L = model.from_paper @ L_complex
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        M = np.zeros((n + m + p, n + m + p), dtype=complex)
        M[:n, :n] = A - L @ C
        M[:n, n : n + m] = B
        M[:n, n + m :] = L
        E = sla.expm(M * dt)
        self._Phi, self._Gamma_u, self._Gamma_y = E[:n, :n], E[:n, n : n + m], E[:n, n + m :]
        self.K = None if K_complex is None else K_complex @ model.to_paper
        self.integrator = _WallIntegrator(dt, wall0)
        self.x_hat = np.zeros(n, dtype=complex)

    def __call__(self, t: float, fields: Fields) -> tuple[complex, complex]:
        y = measured_outputs(self.model, fields, self.grid)
        rate = np.zeros(2, dtype=complex) if self.K is None else -self.K @ self.x_hat
        self.x_hat = self._Phi @ self.x_hat + self._Gamma_u @ rate + self._Gamma_y @ y
        if self.K is None:
            return complex(self.integrator.wall[0]), complex(self.integrator.wall[1])
        return self.integrator.advance(rate)

    def record(self, t: float, fields: Fields) -> dict[str, float]:
        x = self.projection(fields, tuple(self.integrator.wall))
        return {"E_states": self.projection.energy(x),
                "E_est": self.projection.energy(self.x_hat)}

    def get_state(self) -> dict[str, NDArray]:
        return {"wall": self.integrator.wall.copy(), "x_hat": self.x_hat.copy()}

    def set_state(self, state: dict[str, NDArray]) -> None:
        self.integrator.wall = np.asarray(state["wall"], dtype=complex)
        self.x_hat = np.asarray(state["x_hat"], dtype=complex)
