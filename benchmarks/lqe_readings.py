"""Which reading of the paper's estimator recipe reproduces Table 2?  (sections 4.2, 5.1, 6.2, 6.4)

McKernan, Whidborne & Papadakis (2007) leave several choices of the LQE design and of the
Table 2 measurements open.  Every row below is one physically meaningful reading, never a
fitted constant: s = 2^-6, r = 128 and the 1e-3 wall-velocity variance are the paper's.

Per reading the script reports, from zero initial estimates (linear simulation, exact
propagation, sampled every dt):

- OL-LQE: the open-loop plant (wall velocities held at zero) from the open-loop X_worst with
  the estimator running; max E_est (eq. 28) and max E_error (eq. 29), both candidates for
  Table 2's "OL LQE theta_Est" = 4235.73;
- LQG: plant + estimator + u = -K x_hat (eq. 17) from the LQR X_worst; max E (Table 2:
  937.00; text of section 6.4: ~934) and max E_est / E_error (Table 2: 729.30),

with relative errors, the relative RMS of the three errors under the E_est reading of
theta_Est ("rms est") and under the paper's literal "largest error energy" ("rms err"), the
relative Riccati residual and the slowest estimator pole max Re eig(A - LC).

Usage: ``OPENBLAS_NUM_THREADS=1 python benchmarks/lqe_readings.py [--N 100] [--no-convergence]``
(4-7 minutes on one core); prints Markdown tables (saved in docs/lqe_readings.md).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np
import scipy.linalg as sla
import yaml

from poiseuille_control.bounds import closed_loop_bound, open_loop_bound
from poiseuille_control.energy import energy_factor
from poiseuille_control.linsim import propagate, simulate_estimator
from poiseuille_control.model import (
    FlowParameters,
    PlantModel,
    build_model,
    complex_form,
    real_form,
    real_vector,
)
from poiseuille_control.synthesis import (
    WALL_VELOCITY_VARIANCE,
    RiccatiAccuracyError,
    lqe,
    lqr,
    process_noise,
    solve_care,
)

PUBLISHED = Path(__file__).resolve().parents[1] / "data" / "published.yaml"
ALPHA, BETA, REYNOLDS = 0.0, 2.044, 5000.0
R_WEIGHT, S_WEIGHT = 128.0, 2.0**-6
DT, T_END = 0.5, 1000.0


def published() -> dict[str, float]:
    table2 = yaml.safe_load(PUBLISHED.read_text())["table2"]
    return {
        "ol_est": table2["ol_lqe_theta_est"],
        "lqg": table2["lqg_theta"],
        "lqg_est": table2["lqg_lqe_theta_est"],
    }


# ----------------------------------------------------------------------------------------
# plant, bounds and LQR of one discretisation


@cache
def plant(N: int, outputs: str = "streamwise", stress: bool = False) -> PlantModel:
    return build_model(FlowParameters(ALPHA, BETA, REYNOLDS, N), outputs, shear_stress=stress)


@cache
def control(N: int):
    """Open-loop bound, LQR regulator and LQR bound (independent of the outputs)."""
    model = plant(N)
    ol = open_loop_bound(model)
    reg = lqr(model, R_WEIGHT)
    return ol, reg, closed_loop_bound(model, reg.K_complex)


# ----------------------------------------------------------------------------------------
# estimator designs.  All return the gain for the paper states (complex n x p, or real
# 2n x 2p for a real-linear estimator) and the relative Riccati residual.


def _transform(model: PlantModel, v_points=None) -> np.ndarray:
    """T_cp (paper states -> X_cp) with the velocity values taken at ``v_points``."""
    if v_points is None:
        return model.collocation_transform
    from poiseuille_control.chebyshev import derivative_values

    N = model.params.N
    v_rows = derivative_values(v_points, N, 0)[0] @ model.velocity_map
    eta_rows = derivative_values(model.collocation_points["eta"], N, 0)[0] @ model.vorticity_map
    return np.vstack([v_rows, eta_rows])


def design_cp(model: PlantModel, W: np.ndarray, T_cp: np.ndarray | None = None):
    """Complex LQE in collocation coordinates with process noise W (as synthesis.lqe).

    Unlike ``lqe`` it accepts any W and T_cp and does not enforce the 1e-7 residual.
    """
    T_cp = model.collocation_transform if T_cp is None else T_cp
    T = T_cp @ model.to_paper  # internal -> X_cp
    T_inv = np.linalg.solve(T, np.eye(len(T)))
    A_cp, C_cp = T @ model.A_internal @ T_inv, model.C_internal @ T_inv
    V = S_WEIGHT * np.eye(C_cp.shape[0], dtype=complex)
    sol = solve_care(A_cp.conj().T, C_cp.conj().T, W.astype(complex), V)
    P = complex_form(sol.P)
    return model.to_paper @ T_inv @ (P @ C_cp.conj().T / S_WEIGHT), sol.residual


def design_library(model: PlantModel, kind: str):
    """synthesis.lqe; if its residual misses 1e-7 the same design without the check."""
    try:
        est = lqe(model, S_WEIGHT, kind)
        return est.L_complex, est.riccati.residual
    except RiccatiAccuracyError:
        return design_cp(model, process_noise(model, kind))


def design_real(model: PlantModel, W_real: np.ndarray, coordinates: str = "collocation"):
    """Real LQE of the real-split system [Re; Im] (section 3), V = s I on the 2p outputs.

    ``coordinates`` "collocation": eq. 15's X_cp with W_real; "paper": the states of eq. 5A
    with the same noise transformed there, W_paper = T_cp^-1 W_real T_cp^-T.
    """
    if coordinates == "collocation":
        T = real_form(model.collocation_transform @ model.to_paper)
        T_inv = np.linalg.solve(T, np.eye(len(T)))
        A = T @ real_form(model.A_internal) @ T_inv
        C = real_form(model.C_internal) @ T_inv
        W, back = W_real, real_form(model.to_paper) @ T_inv
    else:
        Tp_inv = real_form(np.linalg.solve(model.collocation_transform, np.eye(model.layout.size)))
        A, C, back = real_form(model.A), real_form(model.C), np.eye(2 * model.layout.size)
        W = Tp_inv @ W_real @ Tp_inv.T
        W = 0.5 * (W + W.T)
    sol = solve_care(A.T, C.T, W, S_WEIGHT * np.eye(C.shape[0]))
    return back @ (sol.P @ C.T / S_WEIGHT), sol.residual


def design_velocity_form(model: PlantModel, W: np.ndarray):
    """LQE of the control-by-velocity plant (walls held at zero, not estimated).

    X_cp without its two wall velocities (which are zero), W without their rows/columns.
    Returns the gain for the interior internal states.
    """
    sl, n_v = model.layout.interior, len(model.collocation_points["v"])
    keep = [k for k in range(model.layout.size) if k not in (0, n_v - 1)]
    T = (model.collocation_transform @ model.to_paper)[np.ix_(keep, range(sl.stop))]
    T_inv = np.linalg.solve(T, np.eye(len(T)))
    A_cp, C_cp = T @ model.A_velocity_internal @ T_inv, model.C_internal[:, sl] @ T_inv
    V = S_WEIGHT * np.eye(C_cp.shape[0], dtype=complex)
    sol = solve_care(A_cp.conj().T, C_cp.conj().T, W[np.ix_(keep, keep)].astype(complex), V)
    P = complex_form(sol.P)
    return T_inv @ (P @ C_cp.conj().T / S_WEIGHT), sol.residual


# process-noise variants in X_cp (eq. 16)


def _g(model: PlantModel, v_points=None):
    points = model.collocation_points
    v = points["v"] if v_points is None else v_points
    return 1.0 - v**2, 1.0 - points["eta"] ** 2


def w_outer_wall_in_vector(model: PlantModel) -> np.ndarray:
    """Eq. 16 with the wall velocities inside the rank-one vector: g_wall = sqrt(1e-3).

    The wall velocities then covary with the interior velocities (not just a diagonal 1e-3).
    """
    g_v, g_eta = _g(model)
    g_v = g_v.copy()
    g_v[[0, -1]] = np.sqrt(WALL_VELOCITY_VARIANCE)
    return sla.block_diag(np.outer(g_v, g_v), np.outer(g_eta, g_eta))


def w_outer(model: PlantModel, wall_variance=WALL_VELOCITY_VARIANCE, v_points=None):
    """Eq. 16 (rank one per block) plus ``wall_variance`` on the two wall velocities."""
    g_v, g_eta = _g(model, v_points)
    W = sla.block_diag(np.outer(g_v, g_v), np.outer(g_eta, g_eta))
    n_v = len(g_v)
    W[0, 0] += wall_variance
    W[n_v - 1, n_v - 1] += wall_variance
    return W


def os_velocity_points(model: PlantModel) -> np.ndarray:
    """Walls plus the Orr-Sommerfeld collocation points the model actually uses."""
    return np.concatenate([[1.0], model.orr_sommerfeld_points, [-1.0]])


def w_reim_correlated(model: PlantModel) -> np.ndarray:
    """Eq. 16 over the real-split X_cp = [Re v; Re eta; Im v; Im eta] with each block's
    rank-one covariance spanning both the real and the imaginary parts (Re and Im noise fully
    correlated); 1e-3 on the four wall entries.  Real-linear, not complex-linear."""
    W = w_outer(model, 0.0)
    n = len(W)
    W_real = np.block([[W, W], [W, W]])
    n_v = len(model.collocation_points["v"])
    for k in (0, n_v - 1, n, n + n_v - 1):
        W_real[k, k] += WALL_VELOCITY_VARIANCE
    return W_real


# ----------------------------------------------------------------------------------------
# simulations


@dataclass
class Result:
    """Peak energies (and the times of the E_est / LQG E peaks) of one reading."""

    ol_est: float
    ol_err: float
    lqg: float
    lqg_est: float
    lqg_err: float
    residual: float
    slowest: complex
    times: dict[str, float]
    notes: list[str] = field(default_factory=list)


def _peaks(sim: dict, dt: float) -> tuple[float, float, float, float, float]:
    """max E, max E_est, max E_error and the sample times of the first two maxima."""
    E, E_est = sim["E"], sim["E_est"]
    return (float(E.max()), float(E_est.max()), float(sim["E_error"].max()),
            dt * int(np.argmax(E)), dt * int(np.argmax(E_est)))


def simulate_complex(model, L, x0, K=None, dt=DT, known_walls=False):
    """simulate_estimator, or the same system with the wall estimates started at the truth."""
    if not known_walls:
        return simulate_estimator(model, L, x0, dt, T_END, K_complex=K)
    n = model.layout.size
    A, B, C = model.A_internal, model.B_internal, model.C_internal
    LC = (model.from_paper @ L) @ C
    BK = B @ (K @ model.to_paper)
    M = np.block([[A, -BK], [LC, A - BK - LC]])
    z0 = np.concatenate([model.from_paper @ x0, np.zeros(n, complex)])
    z0[n:][model.layout.wall] = z0[:n][model.layout.wall]
    return _energies(model, propagate(M, z0, dt, int(round(T_END / dt))), n)


def _energies(model, states, n, S=None):
    S = energy_factor(model, "internal") if S is None else S
    x, x_hat = states[:, :n], states[:, n:]

    def energy(z):
        return np.sum(np.abs(z @ S.T) ** 2, axis=1)

    return {"E": energy(x), "E_est": energy(x_hat), "E_error": energy(x - x_hat)}


def simulate_real(model, L_real, x0, K=None):
    """Plant + real-linear estimator on the real-split system (paper's phase of x0 kept)."""
    n = 2 * model.layout.size
    A, B, C = (real_form(M) for M in (model.A_internal, model.B_internal, model.C_internal))
    LC = real_form(model.from_paper) @ L_real @ C
    BK = np.zeros((n, n)) if K is None else B @ real_form(K @ model.to_paper)
    M = np.block([[A, -BK], [LC, A - BK - LC]])
    z0 = np.concatenate([real_vector(model.from_paper @ x0), np.zeros(n)])
    S = sla.block_diag(*[energy_factor(model, "internal")] * 2)
    return _energies(model, propagate(M, z0, DT, int(round(T_END / DT))), n, S)


def slowest_pole(model, L, real=False) -> complex:
    if real:
        M = real_form(model.A_internal) - real_form(model.from_paper) @ L @ real_form(
            model.C_internal
        )
    else:
        M = model.A_internal - (model.from_paper @ L) @ model.C_internal
    ev = np.linalg.eigvals(M)
    return complex(ev[np.argmax(ev.real)])


def evaluate(model, L, residual, *, lqg_x0="lqr", dt=DT, known_walls=False, ol_x0="ol",
             ol_energy="full", real=False, L_ol=None, notes=()) -> Result:
    """All Table 2 quantities of one estimator reading."""
    N = model.params.N
    ol, reg, cl = control(N)
    x_lqg = cl.x_worst if lqg_x0 == "lqr" else ol.x_worst
    x_ol = ol.x_worst if ol_x0 == "ol" else cl.x_worst
    if real:
        sim_ol = simulate_real(model, L, x_ol)
        sim_lqg = simulate_real(model, L, x_lqg, reg.K_complex)
    else:
        if L_ol is not None:  # velocity-form estimator for the OL plant
            sim_ol = _simulate_velocity_form(model, L_ol, x_ol)
        elif ol_energy == "interior":
            sim_ol = _simulate_interior_energy(model, L, x_ol)
        else:
            sim_ol = simulate_complex(model, L, x_ol, dt=dt)
        sim_lqg = simulate_complex(model, L, x_lqg, reg.K_complex, dt=dt, known_walls=known_walls)
    _, ol_est, ol_err, _, t_ol_est = _peaks(sim_ol, dt)
    lqg, lqg_est, lqg_err, t_lqg, t_lqg_est = _peaks(sim_lqg, dt)
    times = {"ol_est": t_ol_est, "lqg": t_lqg, "lqg_est": t_lqg_est}
    return Result(ol_est, ol_err, lqg, lqg_est, lqg_err, residual,
                  slowest_pole(model, L, real), times, list(notes))


def _simulate_velocity_form(model, L_int, x0):
    sl, n = model.layout.interior, model.layout.interior.stop
    A, C = model.A_velocity_internal, model.C_internal[:, sl]
    M = np.block([[A, np.zeros((n, n))], [L_int @ C, A - L_int @ C]])
    z0 = np.concatenate([(model.from_paper @ x0)[sl], np.zeros(n)])
    return _energies(model, propagate(M, z0, DT, int(round(T_END / DT))), n,
                     energy_factor(model, "internal")[:, sl])


def _simulate_interior_energy(model, L, x0):
    """OL-LQE with every energy measured by the open-loop (interior-state) Q: the estimated
    wall velocities, which the open-loop Q has no entries for, are ignored."""
    n, sl = model.layout.size, model.layout.interior
    A, C = model.A_internal, model.C_internal
    LC = (model.from_paper @ L) @ C
    M = np.block([[A, np.zeros((n, n))], [LC, A - LC]])
    z0 = np.concatenate([model.from_paper @ x0, np.zeros(n)])
    states = propagate(M, z0, DT, int(round(T_END / DT)))
    to_paper = np.kron(np.eye(2), model.to_paper)
    paper = states @ to_paper.T
    S = energy_factor(model, "paper")[:, sl]
    keep = np.r_[np.arange(sl.stop), n + np.arange(sl.stop)]
    return _energies(model, paper[:, keep], sl.stop, S)


# ----------------------------------------------------------------------------------------
# readings


def main_sweep(N: int) -> list[tuple[str, Result]]:
    """W form x output x shear rate/stress, all with synthesis.lqe and linsim."""
    rows = []
    for outputs in ("streamwise", "spanwise", "both"):
        for stress in (False, True):
            model = plant(N, outputs, stress)
            for kind in ("tuned-outer", "tuned", "uniform"):
                L, res = design_library(model, kind)
                label = f"{outputs}, {'(1/R) shear stress' if stress else 'shear rate'}, {kind}"
                rows.append((label, evaluate(model, L, res)))
    return rows


def variants(N: int, outputs: str, stress: bool) -> list[tuple[str, Result]]:
    """Readings of the remaining open choices around one output definition (tuned-outer)."""
    model = plant(N, outputs, stress)
    rows: list[tuple[str, Result]] = []
    L, res = design_library(model, "tuned-outer")
    W = process_noise(model, "tuned-outer")
    # "replace" the wall diagonal by 1e-3 instead of adding it: eq. 16 vanishes at y = +-1.
    g_v = 1.0 - model.collocation_points["v"] ** 2
    assert g_v[0] == 0.0 and abs(g_v[-1]) < 1e-15
    replaced = W.copy()
    n_v = len(g_v)
    replaced[0, 0] = replaced[n_v - 1, n_v - 1] = WALL_VELOCITY_VARIANCE
    assert np.allclose(replaced, W, atol=1e-30), "add and replace differ"
    L_lib, _ = design_cp(model, W)
    agree = np.linalg.norm(L_lib - L) / np.linalg.norm(L)
    rows.append(("base: tuned-outer (1e-3 added = replaced)",
                 evaluate(model, L, res, notes=[f"local design agrees to {agree:.0e}"])))
    rows.append(("base, dt = 0.05", evaluate(model, L, res, dt=0.05)))
    rows.append(("base, LQG from open-loop X_worst", evaluate(model, L, res, lqg_x0="ol")))
    rows.append(("base, LQG wall estimates start at the true wall velocities",
                 evaluate(model, L, res, known_walls=True)))
    rows.append(("base, OL-LQE from LQR X_worst (plant u = 0)",
                 evaluate(model, L, res, ol_x0="lqr")))
    rows.append(("base, OL-LQE energies by the open-loop (interior) Q",
                 evaluate(model, L, res, ol_energy="interior")))
    L_v, res_v = design_velocity_form(model, W)
    rows.append(("OL-LQE estimator designed on the control-by-velocity plant",
                 evaluate(model, L, res_v, L_ol=L_v)))
    for label, W_alt in (
        ("wall velocity inside the rank-one vector, g_wall = sqrt(1e-3)",
         w_outer_wall_in_vector(model)),
        ("1e-3 read as a standard deviation (variance 1e-6)", w_outer(model, 1e-6)),
    ):
        L_alt, res_alt = design_cp(model, W_alt)
        rows.append((label, evaluate(model, L_alt, res_alt)))
    v_points = os_velocity_points(model)
    L_os, res_os = design_cp(model, w_outer(model, v_points=v_points), _transform(model, v_points))
    rows.append(("X_cp velocities at the model's Orr-Sommerfeld points",
                 evaluate(model, L_os, res_os)))
    W_u = np.eye(model.layout.size)
    W_u[0, 0] = W_u[n_v - 1, n_v - 1] = WALL_VELOCITY_VARIANCE
    L_u, res_u = design_cp(model, W_u)
    rows.append(("uniform W = I with the wall variances replaced by 1e-3",
                 evaluate(model, L_u, res_u)))
    L_r, res_r = design_real(model, real_form(W))
    rows.append(("real-split design in X_cp, blkdiag(W, W)",
                 evaluate(model, L_r, res_r, real=True)))
    L_p, res_p = design_real(model, real_form(W), "paper")
    rows.append(("real-split design in the paper's states (eq. 5A)",
                 evaluate(model, L_p, res_p, real=True)))
    L_c, res_c = design_real(model, w_reim_correlated(model))
    rows.append(("real-split W with Re and Im noise correlated",
                 evaluate(model, L_c, res_c, real=True)))
    if outputs == "both":
        full = full_stress_tensor(model)
        L_f, res_f = design_cp(full, process_noise(full, "tuned-outer"))
        rows.append(("spanwise output the full stress tau_yz ~ dw/dy + dv/dz (+ i beta v_wall)",
                     evaluate(full, L_f, res_f)))
    return rows


def full_stress_tensor(model: PlantModel) -> PlantModel:
    """The spanwise outputs as the viscous stress tau_yz ~ dw/dy + dv/dz, which adds
    i beta v_u, i beta v_l (scaled like the rest of C) once the walls transpire."""
    import dataclasses

    C = model.C_internal.copy()
    scale = 1.0 / model.params.reynolds if model.shear_stress else 1.0
    upper = model.layout.wall.start  # internal wall states are v_u, v_l themselves
    C[2, upper] += 1j * model.params.beta * scale
    C[3, upper + 1] += 1j * model.params.beta * scale
    return dataclasses.replace(model, C_internal=C, C=C @ model.from_paper)


# ----------------------------------------------------------------------------------------
# tables


def _rel(value: float, target: float) -> float:
    return value / target - 1.0


def _cell(value: float, target: float, t: float | None = None) -> str:
    at = "" if t is None else f" @{t:g}"
    return f"{value:.1f} ({100 * _rel(value, target):+.1f}%){at}"


def _rms(pairs) -> float:
    return float(np.sqrt(np.mean([_rel(v, t) ** 2 for v, t in pairs])))


def table(rows: list[tuple[str, Result]], paper: dict[str, float]) -> str:
    head = ("| reading | OL-LQE max E_est | OL-LQE max E_err | LQG max E | LQG max E_est "
            "| LQG max E_err | rms est | rms err | residual | slowest pole |")
    lines = [head, "|" + "---|" * 10]
    lines.append(f"| **paper (Table 2)** | {paper['ol_est']} | {paper['ol_est']} "
                 f"| {paper['lqg']} | {paper['lqg_est']} | {paper['lqg_est']} | | | | |")
    for label, r in rows:
        p = paper
        rms_est = _rms([(r.ol_est, p["ol_est"]), (r.lqg, p["lqg"]), (r.lqg_est, p["lqg_est"])])
        rms_err = _rms([(r.ol_err, p["ol_est"]), (r.lqg, p["lqg"]), (r.lqg_err, p["lqg_est"])])
        note = f" ({'; '.join(r.notes)})" if r.notes else ""
        flag = " †" if r.residual >= 1e-7 else ""
        cells = [
            _cell(r.ol_est, p["ol_est"], r.times["ol_est"]), _cell(r.ol_err, p["ol_est"]),
            _cell(r.lqg, p["lqg"], r.times["lqg"]),
            _cell(r.lqg_est, p["lqg_est"], r.times["lqg_est"]), _cell(r.lqg_err, p["lqg_est"]),
            f"{100 * rms_est:.1f}%", f"{100 * rms_err:.1f}%", f"{r.residual:.1e}{flag}",
            f"{r.slowest.real:.3e}",
        ]
        lines.append(f"| {label}{note} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def convergence(Ns, outputs: str, stress: bool, paper) -> str:
    lines = ["| N | OL theta | LQR theta | OL-LQE max E_est | LQG max E | LQG max E_est "
             "| LQE residual | slowest estimator pole | slowest plant pole (OL) |",
             "|" + "---|" * 9]
    for N in Ns:
        model = plant(N, outputs, stress)
        ol, _, cl = control(N)
        try:
            est = lqe(model, S_WEIGHT, "tuned-outer")
        except RiccatiAccuracyError as err:
            lines.append(f"| {N} | {ol.theta:.2f} | {cl.theta:.2f} | {err} | | | | | |")
            continue
        r = evaluate(model, est.L_complex, est.riccati.residual)
        plant_ev = np.linalg.eigvals(model.A_velocity_internal)
        lines.append(
            f"| {N} | {ol.theta:.2f} | {cl.theta:.2f} | {_cell(r.ol_est, paper['ol_est'])} "
            f"| {_cell(r.lqg, paper['lqg'])} | {_cell(r.lqg_est, paper['lqg_est'])} "
            f"| {r.residual:.1e} | {r.slowest.real:.5f}{r.slowest.imag:+.5f}i "
            f"| {plant_ev.real.max():.5f} |"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--N", type=int, default=100)
    parser.add_argument("--no-convergence", action="store_true")
    args = parser.parse_args()
    paper = published()
    start = time.time()
    ol, _, cl = control(args.N)
    print(f"N = {args.N}, s = 2^-6, r = {R_WEIGHT:g}, dt = {DT}, t_end = {T_END:g}; "
          f"OL theta = {ol.theta:.2f}, LQR theta = {cl.theta:.2f}; † = LQE residual >= 1e-7\n")
    print("### 1. Process noise x measured output (OL-LQE from OL X_worst, LQG from LQR X_worst)\n")
    print(table(main_sweep(args.N), paper), flush=True)
    for outputs, stress, title in (
        ("both", True, "both shear components, (1/R) shear stress"),
        ("streamwise", False, "streamwise shear rate (the former default)"),
    ):
        print(f"\n### 2. Remaining choices, {title}, tuned-outer\n")
        print(table(variants(args.N, outputs, stress), paper), flush=True)
    if not args.no_convergence:
        print("\n### 3. Convergence with N: both shear components, (1/R) shear stress, "
              "tuned-outer\n")
        print(convergence((30, 40, 50, 70, 100, 120), "both", True, paper))
    print(f"\n(run time {time.time() - start:.0f} s)")


if __name__ == "__main__":
    main()
