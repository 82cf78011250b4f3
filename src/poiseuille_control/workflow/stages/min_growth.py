"""Workflow stages of the min-growth study (workflow/rules/min_growth.smk).

The designs at the paper's point (gains for the CFD and the compensators), the trade-off of
theta against the input against LQR, convergence in the reduced order and in N, the map of
the unavoidable growth rate, and the non-linear table of the min-growth loops.  The numerics
are in :mod:`poiseuille_control.design.min_growth`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence

import numpy as np

from ...analysis.bounds import closed_loop_bound
from ...design.min_growth import (
    DECAY_FLOOR,
    MAX_EFFORT,
    MAX_ROUNDS,
    START_GAINS,
    GrowthDesign,
    growth,
    min_growth_estimator,
    min_growth_feedback,
    output_peak,
    reduced_lmi,
    reduction_basis,
    refine_gain,
)
from ...design.synthesis import lqr
from ...io.artefacts import read_h5, write_h5
from ...io.atomic import write_text
from ...io.model_store import load_model
from ...model.energy import EnergyCoordinates
from ...model.params import FlowParameters
from ...model.plant import PlantModel, build_model
from ...report.cfd_tables import group_runs, production_uncertainty, run_values, window_field
from ...report.tables import to_csv
from ...studies.compensators import (
    compensator_summary,
    lqr_at_input,
    unavoidable_rate_map,
)

__all__ = [
    "DESIGN_FIELDS", "COMPENSATORS", "design_stage", "TRADEOFF_KEYS", "tradeoff_point_stage",
    "tradeoff_stage", "tradeoff_markdown", "convergence_stage", "unavoidable_map_stage",
    "BEYOND_LABELS", "BEYOND_FIELDS", "beyond_table3_rows", "beyond_table3_stage", "summary_rows",
    "summary_stage"
]


log = logging.getLogger("min_growth")

DESIGN_FIELDS = ("theta", "t_max", "peak_input", "gamma_reduced", "theta_lmi", "theta_lq",
                 "peak_input_lq", "unavoidable_rate", "order", "seconds", "theta_lower",
                 "theta_upper", "slowest_pole", "decay_floor", "stationarity")
# the artefact's name -> GrowthDesign's (gamma bounds the reduced loop only: docs/min_growth.md)
_DESIGN_ATTRIBUTE = {"gamma_reduced": "gamma"}


def _design_datasets(prefix: str, design: GrowthDesign) -> dict:
    out = {f"{prefix}/{name}": getattr(design, _DESIGN_ATTRIBUTE.get(name, name))
           for name in DESIGN_FIELDS}
    for start, theta in design.refined.items():
        out[f"{prefix}/refined/{start}/theta"] = theta
        out[f"{prefix}/refined/{start}/peak_input"] = design.refined_peak_input[start]
        out[f"{prefix}/refined/{start}/slowest_pole"] = design.refined_slowest_pole[start]
    return out


def _design_attrs(prefix: str, design: GrowthDesign) -> dict:
    return {f"{prefix}_start": design.start, f"{prefix}_solver_status": design.solver_status,
            f"{prefix}_reason": design.reason}


COMPENSATORS = {  # name -> (state feedback, estimator)
    "LQG": ("lqr", "lqe"),
    "LQR+MinGrowthLQE": ("lqr", "min_growth"),
    "MinGrowth+MinGrowthLQE": ("min_growth", "min_growth"),
}


def design_stage(model_path: str, lqr_path: str, lqe_path: str, output: str, order: int,
                 dt: float, t_end: float, starts: Sequence[str] = START_GAINS,
                 rounds: int = MAX_ROUNDS, decay_floor: float = DECAY_FLOOR) -> None:
    """Min-growth state feedback and estimator at the production model.

    Designed from the paper's LQR and LQE, with the compensators' linear runs (as Table 2).  The
    artefact holds K_complex, L_complex and the min-growth loop's X_worst, as a CFD run reads
    them.

    Parameters
    ----------
    model_path : str
        The model artefact (:func:`~poiseuille_control.workflow.stages.paper.model_stage`).
    lqr_path : str
        The LQR artefact (its ``K_complex``).
    lqe_path : str
        The LQE artefact (its ``L_complex``).
    output : str
        The artefact to write.
    order : int
        The reduced order of the LMI and of the refinement basis.
    dt : float
        The sampling interval of the exact propagation.
    t_end : float
        The end of the simulation.
    starts : sequence of str, optional
        The gains the refinement starts from
        (:data:`~poiseuille_control.design.min_growth.START_GAINS`).
    rounds : int, optional
        The largest number of trust-region rounds of the refinement.
    decay_floor : float, optional
        The fraction of its start gain's decay rate that each refinement keeps.
    """
    model = load_model(model_path)
    K_lqr = read_h5(lqr_path)[0]["K_complex"]
    L_lqe = read_h5(lqe_path)[0]["L_complex"]
    feedback = min_growth_feedback(model, K_lqr, int(order), starts=starts,
                                   max_rounds=int(rounds), decay_floor=float(decay_floor))
    log.info("state feedback: theta %.6g (LQR %.6g) from %s in %.0f s", feedback.theta,
             feedback.theta_lq, feedback.start, feedback.seconds)
    estimator = min_growth_estimator(model, L_lqe, int(order), starts=starts,
                                     max_rounds=int(rounds), decay_floor=float(decay_floor))
    log.info("estimator: theta_Error %.6g (LQE %.6g) from %s in %.0f s", estimator.theta,
             estimator.theta_lq, estimator.start, estimator.seconds)
    bound = closed_loop_bound(model, feedback.gain)
    gains = {"lqr": K_lqr, "lqe": L_lqe, "min_growth": None}
    data = {"K_complex": feedback.gain, "L_complex": estimator.gain,
            "x_worst": bound.x_worst, "theta": bound.theta, "t_max": bound.t_max}
    data |= _design_datasets("feedback", feedback) | _design_datasets("estimator", estimator)
    for name, (k, e) in COMPENSATORS.items():
        K = feedback.gain if k == "min_growth" else gains[k]
        L = estimator.gain if e == "min_growth" else gains[e]
        for field, value in compensator_summary(model, K, L, dt, t_end).items():
            data[f"compensators/{name}/{field}"] = value
        log.info("compensator %s done", name)
    write_h5(output, data, {"N": model.params.N, "order": int(order),
                            "compensators": list(COMPENSATORS)}
             | _design_attrs("feedback", feedback) | _design_attrs("estimator", estimator))


def _model(alpha: float, beta: float, reynolds: float, N: int, outputs: str,
           shear_stress: bool, discretisation: str) -> PlantModel:
    return build_model(FlowParameters(alpha, beta, reynolds, int(N)), outputs,
                       shear_stress=bool(shear_stress), discretisation=discretisation)


TRADEOFF_KEYS = ("family", "parameter", "theta", "peak_input", "gamma_reduced")


def _rows_datasets(rows: list[dict], keys: Sequence[str], text: Sequence[str]) -> dict:
    return {key: np.array([row[key] for row in rows], dtype="S" if key in text else float)
            for key in keys}


def _datasets_rows(data: dict, keys: Sequence[str], text: Sequence[str]) -> list[dict]:
    columns = {key: [v.decode() if key in text else float(v) for v in np.atleast_1d(data[key])]
               for key in keys}
    return [dict(zip(keys, values, strict=True)) for values in zip(*columns.values(),
                                                                     strict=True)]


def tradeoff_point_stage(output: str, alpha: float, beta: float, reynolds: float, N: int,
                         r: float, order: int, outputs: str = "both", shear_stress: bool = True,
                         discretisation: str = "weak", rounds: int = MAX_ROUNDS,
                         decay_floor: float = DECAY_FLOOR) -> None:
    """One point of the trade-off: the LQR gain of weight r and its min-growth refinement.

    Each with theta and the peak input max_t ||u(t)|| of the worst unit-energy state.

    Parameters
    ----------
    output : str
        The artefact to write.
    alpha, beta : float
        The wavenumbers of the model.
    reynolds : float
        Reynolds number.
    N : int
        Chebyshev degree.
    r : float
        The LQR weight.
    order : int
        The reduced order of the refinement basis.
    outputs : {"streamwise", "spanwise", "both"}, optional
        The wall shears measured.
    shear_stress : bool, optional
        Measure shear stresses.
    discretisation : str, optional
        One of :data:`~poiseuille_control.model.bases.DISCRETISATIONS`.
    rounds : int, optional
        The largest number of trust-region rounds of the refinement.
    decay_floor : float, optional
        The fraction of the LQR gain's decay rate that the refinement keeps.
    """
    model = _model(alpha, beta, reynolds, N, outputs, shear_stress, discretisation)
    ec = EnergyCoordinates.of(model)
    K = ec.gain_from_paper(lqr(model, float(r)).K_complex)
    M = ec.A - ec.B @ K
    refined = refine_gain(ec.A, ec.B, K, basis=reduction_basis(M, ec.B, int(order)),
                          max_rounds=int(rounds), decay_floor=float(decay_floor))
    rows = [{"family": "LQR", "parameter": float(r), "theta": growth(M)[0],
             "peak_input": output_peak(M, K)[0], "gamma_reduced": math.nan},
            {"family": "MinGrowth", "parameter": float(r), "theta": refined.theta,
             "peak_input": output_peak(ec.A - ec.B @ refined.K, refined.K)[0],
             "gamma_reduced": math.nan}]
    log.info("r = %g: LQR %.6g, min-growth %.6g", r, rows[0]["theta"], refined.theta)
    write_h5(output, _rows_datasets(rows, TRADEOFF_KEYS, ("family",)),
             {"r": float(r), "N": int(N), "order": int(order)})


def tradeoff_stage(output: str, csv: str, md: str, points: Sequence[str], alpha: float,
                   beta: float, reynolds: float, N: int, mu_values: Sequence[float],
                   order: int, r: float, outputs: str = "both", shear_stress: bool = True,
                   discretisation: str = "weak") -> None:
    """theta against the peak input.

    The LQR/min-growth points (:func:`tradeoff_point_stage`) and the reduced LMI over the input
    bounds mu (its certificate gamma_reduced and the true theta of its gain on the full model; the
    reduction basis is that of the LQR gain of weight r).

    Parameters
    ----------
    output : str
        The artefact to write.
    csv, md : str
        The CSV and Markdown tables to write.
    points : sequence of str
        The artefacts of :func:`tradeoff_point_stage`.
    alpha, beta : float
        The wavenumbers of the model.
    reynolds : float
        Reynolds number.
    N : int
        Chebyshev degree.
    mu_values : sequence of float
        The input bounds of the reduced LMI.
    order : int
        The reduced order.
    r : float
        The LQR weight whose gain gives the reduction basis.
    outputs : {"streamwise", "spanwise", "both"}, optional
        The wall shears measured.
    shear_stress : bool, optional
        Measure shear stresses.
    discretisation : str, optional
        One of :data:`~poiseuille_control.model.bases.DISCRETISATIONS`.
    """
    rows = [row for path in points
            for row in _datasets_rows(read_h5(path)[0], TRADEOFF_KEYS, ("family",))]
    model = _model(alpha, beta, reynolds, N, outputs, shear_stress, discretisation)
    ec = EnergyCoordinates.of(model)
    K_ref = ec.gain_from_paper(lqr(model, float(r)).K_complex)
    basis = reduction_basis(ec.A - ec.B @ K_ref, ec.B, int(order))
    for mu in mu_values:
        cert = reduced_lmi(ec.A, ec.B, basis, float(mu))
        M = ec.A - ec.B @ cert.K
        try:
            theta, peak = growth(M)[0], output_peak(M, cert.K)[0]
        except ValueError:  # the reduced gain destabilises the full model
            theta, peak = math.inf, math.inf
        rows.append({"family": "LMI", "parameter": float(mu), "theta": theta,
                     "peak_input": peak, "gamma_reduced": cert.gamma})
        log.info("mu = %g: gamma %.6g, true theta %.6g", mu, cert.gamma, theta)
    for row in rows:
        row["theta_lqr_same_input"] = lqr_at_input(rows, row["peak_input"])
    write_h5(output, _rows_datasets(rows, (*TRADEOFF_KEYS, "theta_lqr_same_input"),
                                    ("family",)),
             {"alpha": alpha, "beta": beta, "reynolds": reynolds, "N": int(N),
              "order": int(order)})
    write_text(csv, to_csv(rows))
    write_text(md, tradeoff_markdown(rows, N, order))


def tradeoff_markdown(rows: list[dict], N: int, order: int) -> str:
    """The trade-off table, with each gain's theta against LQR's at the same peak input.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`tradeoff_stage`, with ``theta_lqr_same_input``.
    N : int
        Chebyshev degree (for the heading).
    order : int
        The reduced order (for the heading).

    Returns
    -------
    str
        The Markdown text.
    """
    lines = [f"### Min-growth against LQR at the paper's point (N = {N}, reduced order "
             f"{order})", "",
             "| family | r or μ | θ | peak ‖u‖ | γ_reduced (LMI) | θ_LQR at the same peak ‖u‖ "
             "| ratio |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for row in rows:
        same = row["theta_lqr_same_input"]
        same_text, ratio = ("–", "–") if math.isnan(same) else (f"{same:.6g}",
                                                                 f"{row['theta'] / same:.4f}")
        gamma = "–" if math.isnan(row["gamma_reduced"]) else f"{row['gamma_reduced']:.6g}"
        lines.append(f"| {row['family']} | {row['parameter']:g} | {row['theta']:.6g} | "
                     f"{row['peak_input']:.4g} | {gamma} | {same_text} | {ratio} |")
    lines += ["", "peak ‖u‖: max over t of ‖u(t)‖ for the worst initial state of unit "
              "energy (the diachronic bound of the output u = -Kx, computed, not bounded). "
              "MinGrowth: the LQR gain of the same r refined by direct minimisation of θ "
              "(docs/min_growth.md). LMI: the reduced LMI with input bound μ; γ_reduced "
              "certifies the reduced loop, θ is the true bound of its gain on the full model. "
              "θ_LQR at the same peak ‖u‖: the LQR curve interpolated (log-log) at the row's peak "
              "input; – outside the swept range."]
    return "\n".join(lines) + "\n"


def convergence_stage(output: str, csv: str, alpha: float, beta: float, reynolds: float,
                      r: float, orders: Sequence[int], order: int, N_values: Sequence[int],
                      N: int, outputs: str = "both", shear_stress: bool = True,
                      discretisation: str = "weak", starts: Sequence[str] = START_GAINS,
                      rounds: int = MAX_ROUNDS, decay_floor: float = DECAY_FLOOR) -> None:
    """theta of the min-growth gain against the reduced order (at N) and against N (at ``order``).

    Each is designed as the study's design is (from the LQR gain of weight r and ``starts``,
    ``rounds`` trust-region rounds) and evaluated on the full model.

    Parameters
    ----------
    output : str
        The artefact to write.
    csv : str
        The CSV table to write.
    alpha, beta, reynolds : float
        The case.
    r : float
        The LQR weight.
    orders : sequence of int
        The reduced orders of the order study.
    order : int
        The reduced order of the N study.
    N_values : sequence of int
        The degrees of the N study.
    N : int
        The degree of the order study.
    outputs : {"streamwise", "spanwise", "both"}, optional
        The wall shears measured.
    shear_stress : bool, optional
        Measure shear stresses.
    discretisation : str, optional
        One of :data:`~poiseuille_control.model.bases.DISCRETISATIONS`.
    starts : sequence of str, optional
        The gains the refinement starts from
        (:data:`~poiseuille_control.design.min_growth.START_GAINS`).
    rounds : int, optional
        The largest number of trust-region rounds of the refinement.
    decay_floor : float, optional
        The fraction of its start gain's decay rate that each refinement keeps.
    """
    rows = []
    cases = [("order", int(q), int(N)) for q in orders]
    cases += [("N", int(order), int(n)) for n in N_values]
    designs: dict[tuple[int, int], GrowthDesign] = {}  # (order, N) is in both studies once
    for study, q, n in cases:
        if (q, n) not in designs:
            model = _model(alpha, beta, reynolds, n, outputs, shear_stress, discretisation)
            designs[q, n] = min_growth_feedback(model, lqr(model, float(r)).K_complex, q,
                                                starts=starts, max_rounds=int(rounds),
                                                decay_floor=float(decay_floor))
        design = designs[q, n]
        rows.append({"study": study, "order": q, "N": n, "theta": design.theta,
                     "t_max": design.t_max, "peak_input": design.peak_input,
                     "theta_lqr": design.theta_lq, "seconds": design.seconds})
        log.info("%s study: order %d, N %d: theta %.8g", study, q, n, design.theta)
    data = {key: np.array([row[key] for row in rows],
                          dtype="S" if key == "study" else float) for key in rows[0]}
    write_h5(output, data, {"r": float(r)})
    write_text(csv, to_csv(rows))


def unavoidable_map_stage(output: str, csv: str, reynolds: float, N: int,
                          alphas: Sequence[float], betas: Sequence[float],
                          paper_point: Sequence[float], outputs: str = "both",
                          shear_stress: bool = True, discretisation: str = "weak") -> None:
    """The unavoidable initial growth rate (1/E) dE/dt over null(B~^H) on the growth-map grid.

    Beside it, twice the open-loop numerical abscissa (walls at rest).

    Parameters
    ----------
    output : str
        The artefact to write.
    csv : str
        The CSV table to write.
    reynolds : float
        Reynolds number.
    N : int
        Chebyshev degree.
    alphas, betas : sequence of float
        The grid (the point alpha = beta = 0 is left NaN).
    paper_point : sequence of float
        The paper's (alpha, beta), stored for the figure.
    outputs : {"streamwise", "spanwise", "both"}, optional
        The wall shears measured.
    shear_stress : bool, optional
        Measure shear stresses.
    discretisation : str, optional
        One of :data:`~poiseuille_control.model.bases.DISCRETISATIONS`.
    """
    alphas, betas = np.asarray(alphas, float), np.asarray(betas, float)
    rate, open_loop = unavoidable_rate_map(
        alphas, betas, lambda a, b: _model(a, b, reynolds, N, outputs, shear_stress,
                                           discretisation))
    write_h5(output, {"alpha": alphas, "beta": betas, "unavoidable_rate": rate,
                      "open_loop_rate": open_loop},
             {"reynolds": reynolds, "N": int(N), "paper_point": list(map(float, paper_point))})
    rows = [{"alpha": a, "beta": b, "unavoidable_rate": rate[i, j],
             "open_loop_rate": open_loop[i, j]}
            for i, a in enumerate(alphas) for j, b in enumerate(betas)]
    write_text(csv, to_csv(rows))


BEYOND_LABELS = {"mingrowth": "MinGrowth", "mingrowth_of": "MinGrowthOF"}
BEYOND_FIELDS = ("E_max", "t", "E_est_max", "t_est", "onset")


def beyond_table3_rows(runs: dict[str, str], window: float) -> list[dict]:
    """Table 3's columns for the min-growth CFD runs: value, u grid, u dt, u total.

    Parameters
    ----------
    runs : dict of str to str
        The min-growth CFD run artefacts, named as in
        :mod:`~poiseuille_control.report.cfd_tables`.
    window : float
        Table 3's time window: peaks over t < window.

    Returns
    -------
    list of dict
        quantity, value, u_grid, u_dt, u_total and stable ('yes' or 'no').
    """
    rows = []
    for run, members in group_runs(runs).items():
        system, _, m = run.rpartition("_m")
        found = run_values(members["production"][0], window)
        errors = production_uncertainty(members, window) if members["grid"] else {}
        for field in (*BEYOND_FIELDS, window_field(window)):
            if field not in found:
                continue
            u = errors.get(field, {})
            rows.append({"quantity": f"{BEYOND_LABELS[system]}.m{m}.{field}",
                         "value": found[field],
                         **{f"u_{p}": float(u.get(p, math.nan)) for p in ("grid", "dt", "total")},
                         "stable": "yes" if math.isnan(found["onset"]) else "no"})
    return rows


def beyond_table3_stage(csv: str, md: str, window: float, **runs: str) -> None:
    """The min-growth loops in the non-linear runs, as Table 3 (CSV and Markdown).

    Parameters
    ----------
    csv, md : str
        The tables to write.
    window : float
        Table 3's time window: peaks over t < window.
    **runs : str
        The CFD run artefacts (:func:`beyond_table3_rows`).
    """
    rows = beyond_table3_rows(runs, float(window))
    write_text(csv, to_csv(rows))
    lines = [f"### Min-growth loops in the non-linear runs, max over t < {window:g}", "",
             "| quantity | value | u grid | u dt | u total | stable |",
             "|---|---:|---:|---:|---:|:---:|"]
    for row in rows:
        cells = " | ".join("n/a" if math.isnan(row[k]) else f"{row[k]:.3g}"
                           for k in ("u_grid", "u_dt", "u_total"))
        lines.append(f"| `{row['quantity']}` | {row['value']:.6g} | {cells} | {row['stable']} |")
    lines += ["", "MinGrowth: the min-growth state feedback from its own X_worst. MinGrowthOF: "
              "the min-growth estimator with the min-growth gain (u = -K x_hat), from the same "
              "X_worst and a zero estimate. onset: sustained exponential growth of E or of the "
              "wall velocity (NaN: stable). Uncertainties as in Table 3."]
    write_text(md, "\n".join(lines) + "\n")


def summary_rows(design: dict, convergence: dict) -> list[dict]:
    """One row per reported quantity of the min-growth study (its summary table).

    Parameters
    ----------
    design : dict
        The datasets of the :func:`design_stage` artefact.
    convergence : dict
        The datasets of the :func:`convergence_stage` artefact.

    Returns
    -------
    list of dict
        quantity, value, LQ (the LQ design's value, or NaN) and note.
    """
    rows = []
    for loop, lq in (("feedback", "LQR"), ("estimator", "LQE")):
        what = "theta" if loop == "feedback" else "theta_Error"
        rows += [
            {"quantity": f"{loop}.{what}", "value": float(design[f"{loop}/theta"]),
             "LQ": float(design[f"{loop}/theta_lq"]), "note": f"min-growth against {lq}"},
            {"quantity": f"{loop}.peak_input", "value": float(design[f"{loop}/peak_input"]),
             "LQ": float(design[f"{loop}/peak_input_lq"]),
             "note": "max_t of the gain's output for the worst unit-energy state"},
            *({"quantity": f"{loop}.refined_from_{start}.theta",
               "value": float(design[f"{loop}/refined/{start}/theta"]), "LQ": math.nan,
               "note": f"refined from the {start} gain, peak input "
                       f"{float(design[f'{loop}/refined/{start}/peak_input']):.4g}"}
              for start in ("lq", "lmi") if f"{loop}/refined/{start}/theta" in design),
            {"quantity": f"{loop}.gamma_reduced",
             "value": float(design[f"{loop}/gamma_reduced"]),
             "LQ": math.nan, "note": "LMI certificate of the reduced loop"},
            {"quantity": f"{loop}.theta_lmi", "value": float(design[f"{loop}/theta_lmi"]),
             "LQ": math.nan, "note": "true theta of the LMI gain on the full model"},
            {"quantity": f"{loop}.unavoidable_rate",
             "value": float(design[f"{loop}/unavoidable_rate"]), "LQ": math.nan,
             "note": "max (1/E) dE/dt at t = 0 where the gain cannot act"},
        ]
    for name in COMPENSATORS:
        for field in ("theta", "theta_est", "max_E_error", "theta_error", "gain_norm",
                      "noise_h2"):
            rows.append({"quantity": f"{name}.{field}",
                         "value": float(design[f"compensators/{name}/{field}"]),
                         "LQ": math.nan, "note": "linear run from X_worst, zero estimate"})
    study = [v.decode() if isinstance(v, bytes) else str(v) for v in convergence["study"]]
    for i, kind in enumerate(study):
        rows.append({"quantity": f"convergence.{kind}.order{int(convergence['order'][i])}"
                                 f".N{int(convergence['N'][i])}",
                     "value": float(convergence["theta"][i]),
                     "LQ": float(convergence["theta_lqr"][i]),
                     "note": "theta of the min-growth gain (LQR at the same N beside it)"})
    return rows


def summary_stage(design: str, convergence: str, csv: str, md: str) -> None:
    """The min-growth study's numbers in one table (CSV and Markdown).

    Parameters
    ----------
    design : str
        The :func:`design_stage` artefact.
    convergence : str
        The :func:`convergence_stage` artefact.
    csv, md : str
        The tables to write.
    """
    rows = summary_rows(read_h5(design)[0], read_h5(convergence)[0])
    write_text(csv, to_csv(rows))
    attrs = read_h5(design)[1]
    lines = [f"### Min-growth control at the paper's point (N = {int(attrs['N'])}, reduced "
             f"order {int(attrs['order'])})", "", "| quantity | min-growth | LQ | note |",
             "|---|---:|---:|---|"]
    for row in rows:
        lq = "–" if math.isnan(row["LQ"]) else f"{row['LQ']:.6g}"
        lines.append(f"| `{row['quantity']}` | {row['value']:.6g} | {lq} | {row['note']} |")
    lines += ["", f"Kept: the state feedback refined from the {attrs['feedback_start']} gain, "
              f"the estimator from the {attrs['estimator_start']} gain (the lowest theta "
              f"with at most {MAX_EFFORT:g} times the LQ gain's peak input); LMI solver status "
              f"{attrs['feedback_solver_status']} / {attrs['estimator_solver_status']}. "
              "Compensators: u = -K x_hat with the estimator gain named second."]
    write_text(md, "\n".join(lines) + "\n")
