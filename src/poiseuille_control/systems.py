"""The plant and its loops as python-control ``StateSpace`` objects (real-split, eq. 5, 8, 17).

States are the paper's (eq. 5A) split as [Re x; Im x], inputs the wall-velocity rates
[Re u; Im u] and outputs the wall shears [Re y; Im y], so every python-control tool
(``forced_response``, ``step_response``, ``feedback``, ``lqr`` ...) applies directly.
"""

from __future__ import annotations

import control
import numpy as np

from .model import PlantModel, real_form
from .synthesis import Estimator, Regulator


def plant(model: PlantModel) -> control.StateSpace:
    """dX/dt = A X + B U, Y = C X (eq. 5), real-split."""
    A, B, C = real_form(model.A), real_form(model.B), real_form(model.C)
    return control.ss(A, B, C, np.zeros((C.shape[0], B.shape[1])))


def lqr_loop(model: PlantModel, regulator: Regulator) -> control.StateSpace:
    """The state-feedback loop of eq. 8, dX/dt = (A - B K) X + B U_ext, Y = C X."""
    A, B, C = real_form(model.A), real_form(model.B), real_form(model.C)
    return control.ss(A - B @ regulator.K, B, C, np.zeros((C.shape[0], B.shape[1])))


def lqg_loop(model: PlantModel, regulator: Regulator, estimator: Estimator) -> control.StateSpace:
    """The output-feedback loop of eq. 17 with states [X; X_hat] and inputs [w_d; w_n]
    (process noise on every state, measurement noise on every output); outputs Y = C X."""
    A, B, C = real_form(model.A), real_form(model.B), real_form(model.C)
    L, K = real_form(estimator.L_complex), regulator.K
    n, p = A.shape[0], C.shape[0]
    M = np.block([[A, -B @ K], [L @ C, A - B @ K - L @ C]])
    G = np.block([[np.eye(n), np.zeros((n, p))], [np.zeros((n, n)), L]])
    return control.ss(M, G, np.hstack([C, np.zeros_like(C)]), np.zeros((p, n + p)))
