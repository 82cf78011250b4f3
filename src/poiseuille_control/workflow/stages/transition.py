"""The workflow stages of the transition thresholds (`make transition`, needs the DNS).

:func:`threshold_stage` bisects the initial energy of one disturbance under one controller
(:mod:`poiseuille_control.cfd.dns.thresholds`), one DNS per E0
(:func:`~poiseuille_control.cfd.dns.transition.run_to_outcome`).  Every finished run is
appended to a record beside the artefact (HDF5, written to a temporary file and renamed),
so a killed job resumes where it stopped; the record is only reused by the same search (same
parameters and stage code).  :func:`thresholds_table_stage` collects the artefacts into
``thresholds.csv`` and ``thresholds.md``.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from ...io.artefacts import read_h5, write_h5
from ...io.atomic import write_text
from ...report.tables import markdown_table, to_csv
from ..mpi_stage import is_writer, relaunch, under_mpi, world_size

__all__ = ["COLUMNS", "gain_stage", "read_record", "read_wave_design", "threshold_stage",
           "thresholds_table_stage", "transition_figures_stage", "write_record"]

COLUMNS = ("controller", "disturbance", "reynolds", "E_threshold", "E_laminar", "E_turbulent",
           "resolution_uncertainty")
_LOG = logging.getLogger("transition")


def _box(box: Mapping[str, Any], reynolds: float) -> Any:
    """The DNS Box of a search's ``box`` parameters."""
    from ...cfd.dns.box import Box

    return Box(Lx=float(box["Lx"]), Lz=float(box["Lz"]), nx=int(box["nx"]), ny=int(box["ny"]),
               nz=int(box["nz"]), reynolds=float(reynolds))


def _criterion(levels: Mapping[str, Any]) -> Any:
    """The Criterion of a search's ``criterion`` parameters (None, or "None" read back)."""
    from ...cfd.dns.thresholds import Criterion

    return Criterion(**{k: None if v in (None, "None") else float(v) for k, v in levels.items()})


def _min_growth_options(min_growth: Mapping[str, Any] | None) -> dict[str, Any]:
    """The min-growth designs' keyword arguments from the config (``starts`` as a tuple)."""
    return {k: (tuple(v) if k == "starts" else v) for k, v in (min_growth or {}).items()}


def _identity(params: Mapping[str, Any]) -> str:
    from ..stage_code import stage_code

    text = json.dumps(dict(params), sort_keys=True, default=float)
    return hashlib.sha256((text + stage_code("transition.threshold_stage")).encode()).hexdigest()


def read_record(path: str | os.PathLike, identity: str) -> dict[float, Any]:
    """The runs done so far by the search ``identity`` ({} if none, or another search's).

    Parameters
    ----------
    path : str or os.PathLike
        The record file.
    identity : str
        The search's hash.

    Returns
    -------
    dict of float to RunResult
        E0 -> the run (:class:`~poiseuille_control.cfd.dns.transition.RunResult`: outcome,
        history, seconds).
    """
    from ...cfd.dns.transition import RunResult

    path = Path(path)
    if not path.exists():
        return {}
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("identity") != identity:
                _LOG.info("record %s is of another search: starting afresh", path)
                return {}
            runs = {}
            for i, (E0, outcome, seconds) in enumerate(zip(
                    np.asarray(f["E0"], dtype=float), f["outcome"], f["seconds"],
                    strict=True)):
                h = f[f"runs/{i}"]
                runs[float(E0)] = RunResult(
                    float(E0), outcome.decode() if isinstance(outcome, bytes) else str(outcome),
                    *(np.asarray(h[k], dtype=float) for k in ("t", "E", "shear")),
                    float(seconds))
    except (OSError, KeyError, ValueError) as err:
        _LOG.warning("record %s unreadable (%s): starting afresh", path, err)
        return {}
    return runs


def write_record(path: str | os.PathLike, identity: str, runs: Mapping[float, Any]) -> None:
    """Write the record atomically (a temporary file beside it, then a rename).

    Parameters
    ----------
    path : str or os.PathLike
        The record file.
    identity : str
        The search's hash.
    runs : mapping of float to RunResult
        E0 -> the run: its outcome, seconds and history are kept (the figures draw the
        bracketing runs' E(t) from them).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    E0 = list(runs)
    with h5py.File(tmp, "w") as f:
        f.attrs["identity"] = identity
        f.create_dataset("E0", data=np.asarray(E0, dtype=float))
        f.create_dataset("outcome", data=np.asarray([runs[e].outcome for e in E0], dtype="S16"))
        f.create_dataset("seconds", data=np.asarray([runs[e].seconds for e in E0], dtype=float))
        for i, e in enumerate(E0):
            for key in ("t", "E", "shear"):
                f.create_dataset(f"runs/{i}/{key}", data=np.asarray(getattr(runs[e], key)))
    os.replace(tmp, path)


def gain_stage(output: str, controller: str, reynolds: float, box: dict, i: int, j: int,
               N: int, discretisation: str, r: float, s: float = 2.0**-6,
               process_noise: str = "tuned-outer", outputs: str = "both",
               shear_stress: bool = True, min_growth: dict | None = None) -> None:
    """The gains of one controlled wave of the transition box (one job per wave, cached).

    Parameters
    ----------
    output : str
        The artefact: ``K_complex``, and ``L_complex`` where the controller estimates; the
        min-growth design's ``reason`` as an attribute.
    controller : str
        'lqr', 'lqg', 'min_growth' or 'min_growth_of'
        (:func:`~poiseuille_control.cfd.dns.transition.design_wave`).
    reynolds : float
        R.
    box : dict
        ``Lx``, ``Lz`` (and the grid) of the DNS box.
    i, j : int
        The wave (i 2 pi / Lx, j 2 pi / Lz)
        (:func:`~poiseuille_control.cfd.dns.transition.wave_indices`).
    N, discretisation : int, str
        The wave's linear model.
    r, s, process_noise : float, float, str
        The LQR weight; the estimator's noise weight and process noise (config ``lqe``).
    outputs, shear_stress : str, bool, optional
        The measured wall shear (config ``outputs``, ``shear_stress``).
    min_growth : dict, optional
        The min-growth designs' options (config ``studies.min_growth``).
    """
    from ...cfd.dns.transition import design_wave, wave_model

    model = wave_model(float(box["Lx"]), float(box["Lz"]), float(reynolds), int(i), int(j),
                       int(N), discretisation, outputs, bool(shear_stress))
    alpha, beta = model.params.alpha, model.params.beta
    design = design_wave(model, controller, float(r), float(s), process_noise,
                         _min_growth_options(min_growth))
    if design.reason:
        _LOG.info("min-growth design at (%g, %g): %s", alpha, beta, design.reason)
    data = {"K_complex": design.K_complex}
    if design.L_complex is not None:
        data["L_complex"] = design.L_complex
    write_h5(output, data, {"controller": controller, "alpha": alpha, "beta": beta,
                            "reynolds": float(reynolds), "N": int(N), "r": float(r),
                            "reason": design.reason})


def read_wave_design(path: str | os.PathLike) -> Any:
    """The :class:`~poiseuille_control.cfd.dns.transition.WaveDesign` of a
    :func:`gain_stage` artefact.

    Parameters
    ----------
    path : str or os.PathLike
        The artefact.

    Returns
    -------
    WaveDesign
        Its gains and reason.
    """
    from ...cfd.dns.transition import WaveDesign

    data, attrs = read_h5(path)
    return WaveDesign(np.asarray(data["K_complex"]), None if "L_complex" not in data
                      else np.asarray(data["L_complex"]), str(attrs.get("reason", "")))


def threshold_stage(output: str, record: str, controller: str, disturbance: str,
                    reynolds: float, box: dict, dt: float, horizon: float, sample_every: int,
                    N: int, discretisation: str, r: float, noise_fraction: float, seed: int,
                    criterion: dict, bracket: dict, resolution: str = "base",
                    start_from: str | None = None, start_margin: float | None = None,
                    s: float = 2.0**-6,
                    process_noise: str = "tuned-outer", outputs: str = "both",
                    shear_stress: bool = True, control_cutoff: dict | None = None,
                    min_growth: dict | None = None, gains: Sequence[str] | None = None,
                    ranks: int = 1) -> None:
    """Bisect the threshold E0 of one disturbance under one controller (module docstring).

    Parameters
    ----------
    output : str
        The artefact: the bracket, its status and every run.
    record : str
        The resumable record of the runs done.
    controller : str
        'ol', 'lqr' (full-information LQR on the disturbance's wave), 'lqg' (the LQR gain
        on an estimator driven by the wave's wall shear), 'min_growth' or 'min_growth_of'
        (:func:`~poiseuille_control.cfd.dns.transition.make_case`).
    disturbance : str
        'vortices' or 'oblique'.
    reynolds : float
        R.
    box : dict
        ``Lx``, ``Lz``, ``nx``, ``ny``, ``nz`` of the DNS box.
    dt, horizon : float
        Time step and the longest run.
    sample_every : int
        Steps between samples (criterion checks).
    N : int
        The linear model's resolution (the worst state and the gain).
    discretisation : str
        The linear model's discretisation.
    r : float
        The LQR weight.
    noise_fraction : float
        The noise's share of E0 (vortices).
    seed : int
        The noise's seed.
    criterion : dict
        :class:`~poiseuille_control.cfd.dns.thresholds.Criterion` fields.
    bracket : dict
        ``E_low``, ``E_high``, ``rel_width`` and optionally ``expand``, ``max_expansions``,
        ``max_runs`` of :func:`~poiseuille_control.cfd.dns.thresholds.bisect_threshold`.
    resolution : str, optional
        'base' or 'fine' (the same search on a finer grid: the resolution uncertainty).
    start_from : str, optional
        Another search's artefact: start from its bracket widened by ``start_margin`` at
        each end (:func:`~poiseuille_control.cfd.dns.thresholds.bracket_around`), not from
        ``E_low`` and ``E_high``.  The fine search starts from the base one's; a controlled
        search from the open loop's (config ``bracket.controlled_margin``).
    start_margin : float, optional
        That widening (default ``rel_width``: a fine search's threshold moves by less).
    s, process_noise : float, str, optional
        LQG: the estimator's measurement-noise weight and process noise (config ``lqe``).
    outputs, shear_stress : str, bool, optional
        LQG: the measured wall shear (config ``outputs``, ``shear_stress``).
    control_cutoff : dict, optional
        ``kx``, ``kz``: control every wave of the box up to these indices
        (:func:`~poiseuille_control.cfd.dns.transition.control_waves`), not only the
        disturbance's.
    min_growth : dict, optional
        The min-growth designs' options (config ``studies.min_growth``: ``order``,
        ``starts``, ``max_rounds``, ``decay_floor``).
    gains : sequence of str, optional
        The controlled waves' :func:`gain_stage` artefacts, in the order of
        :func:`~poiseuille_control.cfd.dns.transition.wave_indices` (designed here if not
        given).
    ranks : int, optional
        MPI ranks per DNS: above 1 the stage reruns itself under ``mpiexec``
        (:mod:`~poiseuille_control.workflow.mpi_stage`); rank 0 writes.
    """
    if int(ranks) > 1 and not under_mpi():
        kwargs = {k: v for k, v in locals().items() if k != "ranks"}
        relaunch("transition.threshold_stage", kwargs | {"gains": list(gains or [])},
                 int(ranks), Path(record).with_name(Path(record).name + ".args.json"))
        return
    from ...cfd.dns.thresholds import bisect_threshold, bracket_around
    from ...cfd.dns.transition import make_case, run_to_outcome

    E_low, E_high = float(bracket["E_low"]), float(bracket["E_high"])
    if start_from is not None:
        first, _ = read_h5(start_from)
        margin = float(bracket["rel_width"] if start_margin is None else start_margin)
        E_low, E_high = bracket_around(float(first["E_laminar"]), float(first["E_turbulent"]),
                                       margin, (E_low, E_high))
    params = {"controller": controller, "disturbance": disturbance, "reynolds": reynolds,
              "box": box, "dt": dt, "horizon": horizon, "sample_every": sample_every, "N": N,
              "discretisation": discretisation, "r": r, "noise_fraction": noise_fraction,
              "seed": seed, "criterion": criterion,
              "bracket": {**bracket, "E_low": E_low, "E_high": E_high},
              "resolution": resolution}
    if controller in ("lqg", "min_growth_of"):  # only these measure
        params |= {"s": s, "process_noise": process_noise, "outputs": outputs,
                   "shear_stress": shear_stress}
    options = None
    if controller.startswith("min_growth"):
        options = _min_growth_options(min_growth)
        params["min_growth"] = dict(min_growth or {})
    cutoff = None
    if control_cutoff is not None and controller != "ol":
        cutoff = (int(control_cutoff["kx"]), int(control_cutoff["kz"]))
        params["control_cutoff"] = {"kx": cutoff[0], "kz": cutoff[1]}
    designs = None if not gains else [read_wave_design(path) for path in gains]
    if designs:
        digest = hashlib.sha256()
        for d in designs:
            for gain_matrix in (d.K_complex, d.L_complex):
                if gain_matrix is not None:
                    digest.update(np.ascontiguousarray(gain_matrix).tobytes())
        params["gains"] = digest.hexdigest()  # the record is the search's with these gains
    identity = _identity(params)
    case = make_case(_box(box, reynolds), disturbance, controller, N=int(N),
                     discretisation=discretisation,
                     r=float(r), noise_fraction=float(noise_fraction), seed=int(seed),
                     s=float(s), process_noise=process_noise, outputs=outputs,
                     shear_stress=bool(shear_stress), control_cutoff=cutoff,
                     min_growth=options, designs=designs)
    for line in case.designs:
        _LOG.info("min-growth design: %s", line)
    crit = _criterion(criterion)
    done = read_record(record, identity)
    if done:
        _LOG.info("resuming: %d runs done", len(done))

    def run(E0: float) -> str:
        if E0 not in done:
            result = run_to_outcome(case, E0, crit, float(dt), float(horizon),
                                    int(sample_every))
            _LOG.info("E0 = %.6g: %s at t = %.4g (max E %.4g, max shear %.4g, %.1f s)", E0,
                      result.outcome, result.t[-1], np.max(result.E), np.max(result.shear),
                      result.seconds)
            done[E0] = result
            if is_writer():
                write_record(record, identity, done)
        return done[E0].outcome

    b = {k: bracket[k] for k in ("expand", "max_expansions", "max_runs") if k in bracket}
    result = bisect_threshold(run, E_low, E_high, rel_width=float(bracket["rel_width"]), **b)
    _LOG.info("%s / %s: %s, E in (%.6g, %.6g]", controller, disturbance, result.status,
              result.E_laminar, result.E_turbulent)
    ends = {}
    for kind in ("laminar", "turbulent"):  # the bracketing runs' histories (the figures)
        E0 = getattr(result, f"E_{kind}")
        if math.isfinite(E0):
            end = done[E0]
            ends |= {f"{kind}/E0": E0, f"{kind}/t": end.t, f"{kind}/E": end.E,
                     f"{kind}/shear": end.shear,
                     f"{kind}/outcome": np.array(end.outcome, dtype="S16")}
    if not is_writer():
        return
    write_h5(output, {
        "E0": np.array([e for e, _ in result.runs], dtype=float),
        "outcome": np.array([o for _, o in result.runs], dtype="S16"),
        "seconds": np.array([done[e].seconds for e, _ in result.runs], dtype=float),
        "E_laminar": result.E_laminar, "E_turbulent": result.E_turbulent,
        "E_threshold": result.E_threshold, **ends,
    }, params | {"status": result.status, "rel_width_reached": result.rel_width,
                 "designs": list(case.designs), "ranks": world_size()})


def thresholds_table_stage(inputs: Sequence[str], csv_path: str, md_path: str) -> None:
    """``thresholds.csv`` and ``.md``: one row per (controller, disturbance).

    The row is the 'base' search's; ``resolution_uncertainty`` is
    |E_threshold(fine) - E_threshold(base)| / E_threshold(base) where a 'fine' search exists
    (nan otherwise, or if either search did not bracket its threshold).

    Parameters
    ----------
    inputs : sequence of str
        The :func:`threshold_stage` artefacts.
    csv_path, md_path : str
        The two tables (columns :data:`COLUMNS`; the Markdown one adds the status, the runs
        and the fine grid's threshold).
    """
    searches: dict[tuple[str, str], dict[str, tuple[dict, dict]]] = {}
    for path in inputs:
        data, attrs = read_h5(path)
        key = (str(attrs["controller"]), str(attrs["disturbance"]))
        searches.setdefault(key, {})[str(attrs["resolution"])] = (data, attrs)
    rows, md_rows = [], []
    for (controller, disturbance), found in searches.items():
        data, attrs = found["base"]
        E_thr = float(data["E_threshold"])
        fine = float(found["fine"][0]["E_threshold"]) if "fine" in found else math.nan
        row = {"controller": controller, "disturbance": disturbance,
               "reynolds": float(attrs["reynolds"]), "E_threshold": E_thr,
               "E_laminar": float(data["E_laminar"]), "E_turbulent": float(data["E_turbulent"]),
               "resolution_uncertainty": abs(fine - E_thr) / E_thr}
        rows.append(row)
        md_rows.append([controller, disturbance, f"{row['reynolds']:g}",
                        *(f"{row[k]:.4g}" for k in ("E_threshold", "E_laminar", "E_turbulent",
                                                    "resolution_uncertainty")),
                        f"{fine:.4g}", str(attrs["status"]), str(len(data["E0"]))])
    write_text(csv_path, to_csv(rows, COLUMNS))
    header = ["controller", "disturbance", "R", "E threshold", "E laminar", "E turbulent",
              "resolution unc.", "E threshold (fine grid)", "status", "runs"]
    lines = ["# Transition thresholds (DNS)", "",
             *markdown_table(header, md_rows, "llrrrrrrlr"), "",
             "E threshold: geometric mean of the largest laminar and the smallest turbulent "
             "initial energy of the bisection (nan unless it bracketed the threshold).  "
             "Resolution uncertainty: relative change of the threshold on the finer grid "
             "(nan without a `fine_grid` search).", ""]
    write_text(md_path, "\n".join(lines))


def transition_figures_stage(searches: Sequence[str], thresholds: str, energy_stem: str,
                             bars_stem: str) -> None:
    """The E(t) figure of the bracketing runs and the bar chart of the thresholds.

    Parameters
    ----------
    searches : sequence of str
        The base :func:`threshold_stage` artefacts (their bracketing runs' E(t)).
    thresholds : str
        ``thresholds.csv`` (:func:`thresholds_table_stage`).
    energy_stem, bars_stem : str
        The figures' paths without suffix (PNG and PDF are written).
    """
    import csv

    from ...report.plots.transition import energy_histories_figure, thresholds_figure

    runs = []
    for path in searches:
        data, attrs = read_h5(path)
        entry: dict[str, Any] = {"controller": str(attrs["controller"]),
                                 "disturbance": str(attrs["disturbance"])}
        for kind in ("laminar", "turbulent"):
            if f"{kind}/E" in data:
                entry[kind] = {"E0": float(data[f"{kind}/E0"]), "t": data[f"{kind}/t"],
                               "E": data[f"{kind}/E"]}
        runs.append(entry)
    energy_histories_figure(runs, energy_stem)
    with open(thresholds, newline="") as f:
        rows = list(csv.DictReader(f))
    thresholds_figure(rows, bars_stem)
