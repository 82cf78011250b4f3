"""One transition run: a disturbance at E0, open loop, LQR or LQG on one mode, to its outcome.

The disturbances are those of :mod:`.disturbances`; the controlled modes are the
disturbance's own waves (the vortices' (0, beta); both waves (kx, +-kz) of the oblique pair,
or only (kx, kz) with ``both_waves=False``) or, with a cut-off (:func:`control_waves`),
every wave of the box up to given indices in x and z, each with its own full-information LQR
(:class:`~.coupling.ModeStateFeedback`) or LQG (the LQR gain on an estimator driven by the
wave's wall shear, :class:`~.coupling.ModeOutputFeedback`), their wall rates added
(:class:`SumOfFeedbacks`).
The run stops as soon as the :class:`~.thresholds.Criterion` decides, or at ``horizon``.
Numerics only (no file output).
"""

from __future__ import annotations

import logging
import time as _time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import InvalidValueError
from ._library import (
    FlowParameters,
    PlantModel,
    build_model,
    lqe,
    lqr,
    min_growth_estimator,
    min_growth_feedback,
    open_loop_bound,
)
from .box import Box
from .thresholds import Criterion
from .timestepping import InitialState

__all__ = ["CONTROLLERS", "DISTURBANCES", "Case", "RunResult", "SumOfFeedbacks", "WaveDesign",
           "control_waves", "design_wave", "make_case", "run_to_outcome", "wave_indices",
           "wave_model"]

LOGGER = logging.getLogger(__name__)
CONTROLLERS = ("ol", "lqr", "lqg", "min_growth", "min_growth_of")
OUTPUT_FEEDBACK = ("lqg", "min_growth_of")  # the controllers with an estimator
DISTURBANCES = ("vortices", "oblique")


@dataclass
class Case:
    """What a run at any E0 shares: box, the controlled mode's model, its worst state, gain.

    Parameters
    ----------
    box : Box
        The domain.
    disturbance : str
        'vortices' or 'oblique'.
    controller : str
        One of :data:`CONTROLLERS`.
    model : PlantModel
        The linear model of the controlled mode.
    x_worst : numpy.ndarray
        Its worst initial state (paper basis).
    K_complex : numpy.ndarray or None
        The LQR gain of ``model`` (None in open loop).
    noise_fraction : float
        The noise's share of E0 (vortices only).
    seed : int
        The noise's seed.
    extra_modes : list of (PlantModel, numpy.ndarray)
        Further controlled waves and their gains (the oblique pair's mirror wave).
    estimators : list of numpy.ndarray
        LQG: the estimator gain of each controlled wave, in the order of :attr:`controlled`
        (empty for full-information control).
    designs : list of str
        Min-growth: per controlled wave, why its gains are kept (``GrowthDesign.reason``).
    """

    box: Box
    disturbance: str
    controller: str
    model: PlantModel
    x_worst: NDArray
    K_complex: NDArray | None
    noise_fraction: float = 0.01
    seed: int = 0
    extra_modes: list[tuple[PlantModel, NDArray]] = field(default_factory=list)
    estimators: list[NDArray] = field(default_factory=list)
    designs: list[str] = field(default_factory=list)

    @property
    def controlled(self) -> list[tuple[PlantModel, NDArray]]:
        """(model, gain) of every controlled wave (empty in open loop)."""
        if self.K_complex is None:
            return []
        return [(self.model, self.K_complex), *self.extra_modes]

    def feedback(self, flow: Any, dt: float) -> SumOfFeedbacks | None:
        """The wall-rate feedback of every controlled wave in ``flow`` (None in open loop).

        Parameters
        ----------
        flow : Flow
            The DNS.
        dt : float
            Its time step (the estimators step with it).

        Returns
        -------
        SumOfFeedbacks or None
            Full-information or output feedback per wave.
        """
        from .coupling import ModeOutputFeedback, ModeStateFeedback

        if not self.controlled:
            return None
        if self.estimators:
            return SumOfFeedbacks([ModeOutputFeedback(m, K, L, flow, dt) for (m, K), L
                                   in zip(self.controlled, self.estimators, strict=True)])
        return SumOfFeedbacks([ModeStateFeedback(m, K, flow) for m, K in self.controlled])

    def initial_state(self, E0: float) -> InitialState:
        """The disturbance of energy ``E0``.

        Parameters
        ----------
        E0 : float
            The initial energy E.

        Returns
        -------
        InitialState
            Vortices plus noise, or the oblique pair.
        """
        from .disturbances import oblique_waves, streamwise_vortices

        if self.disturbance == "vortices":
            return streamwise_vortices(self.model, self.x_worst, E0, self.box,
                                       self.noise_fraction, self.seed)
        return oblique_waves(self.model, self.x_worst, E0)


def _cutoff_indices(box: Box, kx_max: int, kz_max: int) -> list[tuple[int, int]]:
    """The indices (i, j) of :func:`control_waves` (checked against the grid)."""
    if kx_max < 0 or kz_max < 0 or kx_max + kz_max == 0:
        raise InvalidValueError(f"control cut-off must be >= 0 and not both 0, got kx "
                                f"{kx_max!r}, kz {kz_max!r}")
    if kx_max > box.nx // 2 - 1 or kz_max > box.nz // 2 - 1:
        raise InvalidValueError(f"control cut-off (kx {kx_max}, kz {kz_max}) beyond the grid "
                                f"{box.nx} x {box.nz}: at most {box.nx // 2 - 1}, "
                                f"{box.nz // 2 - 1}")
    return [(i, j) for i in range(kx_max + 1) for j in range(-kz_max, kz_max + 1)
            if (i, j) != (0, 0) and not (i == 0 and j < 0)]


def control_waves(box: Box, kx_max: int, kz_max: int) -> list[tuple[float, float]]:
    """Every wave (i 2 pi / Lx, j 2 pi / Lz) of the box with 0 <= i <= kx_max, |j| <= kz_max.

    Left out: (0, 0) (the mean flow, not a model of eq. 5) and (0, -j) for j > 0, the complex
    conjugate of (0, j) in a real field (its projection already holds both).  Both signs of
    j are kept for i > 0: (kx, kz) and (kx, -kz) are distinct waves (an oblique pair).

    Parameters
    ----------
    box : Box
        The domain.
    kx_max, kz_max : int
        The largest wave index in x and in z (inside the box's resolved range).

    Returns
    -------
    list of (float, float)
        The wavenumbers (kx, kz), in order of i then j.

    Raises
    ------
    InvalidValueError
        If an index is negative, beyond the resolution (nx // 2 - 1, nz // 2 - 1), or both
        are zero.
    """
    ax, az = 2 * np.pi / box.Lx, 2 * np.pi / box.Lz
    return [(i * ax, j * az) for i, j in _cutoff_indices(box, kx_max, kz_max)]


def wave_indices(box: Box, disturbance: str, control_cutoff: tuple[int, int] | None = None,
                 both_waves: bool = True) -> list[tuple[int, int]]:
    """The controlled waves of a case as the box's wave indices (i, j), wave (i 2 pi / Lx,
    j 2 pi / Lz): the disturbance's own first.

    Parameters
    ----------
    box : Box
        The domain (the disturbance's wave is its fundamental: (0, 1) for the vortices,
        (1, 1) for the oblique pair).
    disturbance : str
        'vortices' or 'oblique'.
    control_cutoff : tuple of int, optional
        (kx_max, kz_max): every wave of :func:`control_waves`; else the disturbance's own
        waves: (0, 1), or (1, 1) and its mirror (1, -1) (only (1, 1) if not ``both_waves``).
    both_waves : bool, optional
        See ``control_cutoff``.

    Returns
    -------
    list of (int, int)
        The indices, the disturbance's wave first.

    Raises
    ------
    InvalidValueError
        If ``disturbance`` is unknown or the cut-off is invalid (:func:`control_waves`).
    """
    if disturbance not in DISTURBANCES:
        raise InvalidValueError(f"disturbance must be one of {DISTURBANCES}, got {disturbance!r}")
    own = (0, 1) if disturbance == "vortices" else (1, 1)
    if control_cutoff is not None:
        return [own, *(w for w in _cutoff_indices(box, *control_cutoff) if w != own)]
    return [own, (1, -1)] if disturbance == "oblique" and both_waves else [own]


def wave_model(Lx: float, Lz: float, reynolds: float, i: int, j: int, N: int = 40,
               discretisation: str = "weak", outputs: str = "both", shear_stress: bool = True
               ) -> PlantModel:
    """The linear model (eq. 5) of the box's wave (i 2 pi / Lx, j 2 pi / Lz).

    Parameters
    ----------
    Lx, Lz : float
        The box's periods.
    reynolds : float
        R.
    i, j : int
        The wave's indices (:func:`wave_indices`).
    N, discretisation, outputs, shear_stress : int, str, str, bool, optional
        The model (``build_model``): the paper's design model measuring both wall shear
        stresses, by default.

    Returns
    -------
    PlantModel
        The wave's model.
    """
    params = FlowParameters(i * 2 * np.pi / Lx, j * 2 * np.pi / Lz, reynolds, N)
    return build_model(params, outputs=outputs, shear_stress=shear_stress,
                       discretisation=discretisation)


@dataclass(frozen=True)
class WaveDesign:
    """The gains of one controlled wave.

    Parameters
    ----------
    K_complex : numpy.ndarray
        The state-feedback gain on the complex paper states (eq. 8).
    L_complex : numpy.ndarray or None
        The estimator gain (eq. 12-16) of the output-feedback controllers, else None.
    reason : str
        Min-growth: why its gains are kept (``GrowthDesign.reason``); else ''.
    """

    K_complex: NDArray
    L_complex: NDArray | None = None
    reason: str = ""


def design_wave(model: PlantModel, controller: str, r: float = 128.0, s: float = 2.0**-6,
                process_noise: str = "tuned-outer", min_growth: dict | None = None
                ) -> WaveDesign:
    """The gains of ``controller`` at one wave's model.

    Parameters
    ----------
    model : PlantModel
        The wave's linear model.
    controller : str
        One of :data:`CONTROLLERS` but 'ol': 'lqr' (eq. 7-8 with weight ``r``), 'lqg' (that K
        on the LQE gain, eq. 12-16), 'min_growth' (the min-growth K refined from the LQR
        gain, docs/min_growth.md), 'min_growth_of' (that K on the min-growth L refined from
        the LQE gain).
    r, s, process_noise : float, float, str, optional
        The LQR weight, the estimator's measurement-noise weight and process noise.
    min_growth : dict, optional
        Keyword arguments of :func:`~poiseuille_control.design.min_growth.
        min_growth_feedback` (``order``, ``time_limit``, ``decay_floor``, ...).

    Returns
    -------
    WaveDesign
        K, and L where the controller estimates.

    Raises
    ------
    InvalidValueError
        If ``controller`` is not a designed one.
    """
    if controller not in CONTROLLERS[1:]:
        raise InvalidValueError(f"controller must be one of {CONTROLLERS[1:]}, got "
                                f"{controller!r}")
    K = lqr(model, r).K_complex
    L = lqe(model, s, process_noise).L_complex if controller in OUTPUT_FEEDBACK else None
    if not controller.startswith("min_growth"):
        return WaveDesign(K, L)
    options = dict(min_growth or {})
    k_design = min_growth_feedback(model, K, **options)
    reason = f"K: {k_design.reason}"
    if L is not None:
        l_design = min_growth_estimator(model, L, **options)
        L, reason = l_design.gain, f"{reason}; L: {l_design.reason}"
    return WaveDesign(k_design.gain, L, reason)


def make_case(box: Box, disturbance: str, controller: str, N: int = 40,
              discretisation: str = "weak", r: float = 128.0, noise_fraction: float = 0.01,
              seed: int = 0, both_waves: bool = True, s: float = 2.0**-6,
              process_noise: str = "tuned-outer", outputs: str = "both",
              shear_stress: bool = True, control_cutoff: tuple[int, int] | None = None,
              min_growth: dict | None = None,
              designs: list[WaveDesign] | None = None) -> Case:
    """The :class:`Case` of a disturbance and controller in ``box``.

    Parameters
    ----------
    box : Box
        The domain (its Reynolds number is the model's).
    disturbance : str
        'vortices' (mode (0, 2 pi / Lz)) or 'oblique' (mode (2 pi / Lx, 2 pi / Lz)).
    controller : str
        One of :data:`CONTROLLERS` (:func:`design_wave`).
    N : int, optional
        The models' resolution.
    discretisation : str, optional
        The model (``build_model``): 'weak', the paper's design model, by default.
    r : float, optional
        The LQR weight (eq. 7).
    noise_fraction, seed : float, int, optional
        The vortices' noise.
    both_waves : bool, optional
        Oblique pair: control (kx, -kz) too (its own model and gain, the mirror image of the
        first's), not only (kx, kz).
    s, process_noise : float, str, optional
        LQG: the estimator's measurement-noise weight and process noise (eq. 12-16; the
        paper's 2^-6 and the workflow's reading of eq. 16 by default).
    outputs, shear_stress : str, bool, optional
        The measured wall shear (``build_model``): the workflow's, both components as
        stresses, by default.  Only the estimators measure.
    control_cutoff : tuple of int, optional
        (kx_max, kz_max): control every wave of :func:`control_waves`, each with its own
        model and gains (the disturbance's wave first), not only the disturbance's waves.
    min_growth : dict, optional
        The min-growth designs' options (:func:`design_wave`).
    designs : list of WaveDesign, optional
        Gains designed elsewhere (the workflow's gain artefacts), one per wave of
        :func:`wave_indices`, in its order; designed here (:func:`design_wave`) if not given.

    Returns
    -------
    Case
        Ready for :func:`run_to_outcome`.

    Raises
    ------
    InvalidValueError
        If ``disturbance`` or ``controller`` is unknown, or ``designs`` does not match the
        waves.
    """
    if controller not in CONTROLLERS:
        raise InvalidValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    indices = wave_indices(box, disturbance, control_cutoff, both_waves)

    def wave(i: int, j: int) -> PlantModel:
        return wave_model(box.Lx, box.Lz, box.reynolds, i, j, N, discretisation, outputs,
                          shear_stress)

    model = wave(*indices[0])
    x_worst = open_loop_bound(model).x_worst
    if controller == "ol":
        return Case(box, disturbance, controller, model, x_worst, None, noise_fraction, seed)
    models = [model, *(wave(i, j) for i, j in indices[1:])]
    if designs is None:
        designs = [design_wave(m, controller, r, s, process_noise, min_growth) for m in models]
    if len(designs) != len(models):
        raise InvalidValueError(f"{len(designs)} wave designs for {len(models)} controlled "
                                f"waves {indices}")
    estimators = ([d.L_complex for d in designs] if controller in OUTPUT_FEEDBACK else [])
    reasons = [d.reason for d in designs] if controller.startswith("min_growth") else []
    return Case(box, disturbance, controller, model, x_worst, designs[0].K_complex,
                noise_fraction, seed, [(m, d.K_complex) for m, d in zip(models[1:], designs[1:],
                                                                       strict=True)],
                estimators, reasons)


class SumOfFeedbacks:
    """Several single-mode feedbacks at once: their wall-velocity rates add.

    Parameters
    ----------
    feedbacks : list of ModeStateFeedback
        One per controlled wave (distinct waves: each projects only its own).
    """

    def __init__(self, feedbacks: list[Any]):
        self.feedbacks = feedbacks

    def __call__(self, t: float, flow: Any) -> tuple[NDArray, NDArray]:
        """The summed rates (upper, lower) on the local wall grid.

        Parameters
        ----------
        t : float
            The time.
        flow : Flow
            The DNS.

        Returns
        -------
        tuple of numpy.ndarray
            Upper and lower wall rates.
        """
        parts = [f(t, flow) for f in self.feedbacks]
        return sum(p[0] for p in parts), sum(p[1] for p in parts)


@dataclass
class RunResult:
    """The history and outcome of one run.

    Parameters
    ----------
    E0 : float
        The initial energy asked for.
    outcome : str
        The criterion's verdict.
    t, E, shear : numpy.ndarray
        Sample times, energy and mean wall shear (the two walls' mean |dU/dy + du/dy|).
    seconds : float
        Wall-clock time of the run.
    """

    E0: float
    outcome: str
    t: NDArray
    E: NDArray
    shear: NDArray
    seconds: float


def run_to_outcome(case: Case, E0: float, criterion: Criterion, dt: float, horizon: float,
                   sample_every: int = 10, comm: Any = None, log_every_seconds: float = 60.0,
                   logger: logging.Logger | None = None) -> RunResult:
    """Run the DNS of ``case`` from E(0) = ``E0`` until the criterion decides or ``horizon``.

    Parameters
    ----------
    case : Case
        Box, disturbance and controller.
    E0 : float
        The initial energy.
    criterion : Criterion
        The transition criterion (checked at every sample).
    dt : float
        The time step.
    horizon : float
        The longest run.
    sample_every : int, optional
        Steps between samples (and criterion checks).
    comm : optional
        The MPI communicator (default: the world).
    log_every_seconds : float, optional
        Wall-time interval of the progress lines (simulated time, E, ETA to the horizon).
    logger : logging.Logger, optional
        Defaults to this module's logger.

    Returns
    -------
    RunResult
        The history and outcome.

    Raises
    ------
    InvalidValueError
        If ``dt`` or ``horizon`` is not positive.
    """
    from .timestepping import build_flow

    if not (dt > 0 and horizon > 0):
        raise InvalidValueError(f"dt and horizon must be > 0, got {dt!r}, {horizon!r}")
    start = _time.perf_counter()
    flow = build_flow(case.box, case.initial_state(E0), comm=comm)
    controller = case.feedback(flow, dt)
    t, E, shear = [], [], []

    def sample() -> None:
        d = flow.diagnostics()
        t.append(flow.t)
        E.append(d["E"])
        shear.append(0.5 * (abs(d["shear_upper"]) + abs(d["shear_lower"])))

    sample()
    n_steps = int(round(horizon / dt))
    log = LOGGER if logger is None else logger
    last_log = _time.perf_counter()
    for k in range(n_steps):
        rates = None if controller is None else controller(flow.t, flow)
        flow.hold_rates(rates, dt)
        flow.solver.step(dt)
        flow.advance_walls(dt)
        if (k + 1) % sample_every == 0 or k + 1 == n_steps:
            sample()
            if criterion.decided(t, E, shear):
                break
            now = _time.perf_counter()
            if now - last_log >= log_every_seconds:
                last_log = now
                eta = (now - start) / (k + 1) * (n_steps - k - 1)
                log.info("E0 = %.4g: t=%.4g/%.4g E=%.4e shear=%.4g ETA %.0f s (at most)",
                         E0, flow.t, horizon, E[-1], shear[-1], eta)
    return RunResult(E0, criterion.classify(t, E, shear), np.asarray(t), np.asarray(E),
                     np.asarray(shear), _time.perf_counter() - start)
