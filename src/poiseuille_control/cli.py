"""Command line: ``python -m poiseuille_control {bound,eigs,optimal,response,min-growth,
verify} ...`` (section 5).

Every failure gives one line on stderr and exit status 2 (argparse's convention): bad
arguments, an unstable system (infinite bound), a Riccati solution that misses the paper's
residual threshold (sections 6.1-6.2), numerical overflow (raised, or numpy's warning:
then no result is printed), or running out of memory.
N is at most ``N_MAX`` = 400: the cost grows as N^3 (bound: N = 200 about 6 s, 400 about
50 s, 800 several minutes), and the paper's production N is 100.  When the reader of the
output goes away (``... | head``) the command stops with one line and status 141, as a
shell reports a tool killed by SIGPIPE; any other output failure (full disk, closed stdout)
is one line and status 2.  ``verify`` checks a results folder (:mod:`.verify`).

Each command imports the numerics it uses when it runs (SciPy's optimisers, the Riccati
solvers, the min-growth and response modules are not needed to parse arguments or to
report a bad one): a refused command exits in about 70 % of the former start-up time.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

from .errors import REPORTED, InvalidValueError
from .io.terminal import OneLineErrorParser, emit
from .model.bases import DISCRETISATIONS
from .workflow import verify

__all__ = [
    "N_MIN", "N_MAX", "GRID_MAX", "R_DEFAULT", "S_DEFAULT", "build_parser", "study_degrees",
    "RESPONSE_HELP", "main", "check_order"
]


if TYPE_CHECKING:
    from .model.plant import PlantModel

N_MIN, N_MAX = 8, 400  # documented ceiling: see the module docstring
GRID_MAX = 100  # optimal's starting grid: GRID_MAX^2 = 10^4 bounds, about 20 min at N = 40
R_DEFAULT, S_DEFAULT = 128.0, 2.0**-6  # the paper's LQR and LQE weights (section 6)


def _finite_float(name: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return value

    return parse


def _positive_float(name: str):
    def parse(text: str) -> float:
        value = _finite_float(name)(text)
        if value <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be > 0, got {text!r}")
        return value

    return parse


def _fraction(name: str):
    def parse(text: str) -> float:
        value = _finite_float(name)(text)
        if not 0 <= value < 1:
            raise argparse.ArgumentTypeError(f"{name} must be in [0, 1), got {text!r}")
        return value

    return parse


def _reynolds(text: str) -> float:
    """A Reynolds number, by the model's own check (model.limits.check_reynolds)."""
    from .model.limits import check_reynolds

    value = _finite_float("reynolds")(text)
    try:
        check_reynolds(value)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None
    return value


def _integer(name: str, minimum: int):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{name} must be >= {minimum}, got {value}")
        return value

    return parse


def _degree(text: str) -> int:
    value = _integer("N", N_MIN)(text)
    if value > N_MAX:
        raise argparse.ArgumentTypeError(
            f"N must be <= {N_MAX} (the cost grows as N^3; N = 400 takes about a minute), "
            f"got {value}"
        )
    return value


def _grid(text: str) -> int:
    value = _integer("grid", 2)(text)
    if value > GRID_MAX:
        raise argparse.ArgumentTypeError(
            f"grid must be <= {GRID_MAX} (grid^2 bounds: {GRID_MAX} is 10^4 of them), got {value}")
    return value


def _flow_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--alpha", type=_finite_float("alpha"), required=True)
    parser.add_argument("--beta", type=_finite_float("beta"), required=True)
    parser.add_argument("--reynolds", type=_reynolds, required=True)
    parser.add_argument("--N", type=_degree, required=True,
                        help=f"Chebyshev degree, {N_MIN} <= N <= {N_MAX}")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.add_argument("--discretisation", choices=DISCRETISATIONS, default=DISCRETISATIONS[0],
                        help="weak (default): tangential no-slip imposed weakly; galerkin: every "
                             "boundary condition in the states (LQR converges like N^-2)")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every command (``bound``, ``eigs``, ``optimal``, ``min-growth``,
    ``response``, ``verify``).

    Returns
    -------
    argparse.ArgumentParser
        The parser, whose errors are one line.
    """
    parser = OneLineErrorParser(
        prog="poiseuille-control",
        description="Transient energy bounds and spectra of plane Poiseuille flow models.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    bound = sub.add_parser("bound", help="diachronic transient energy bound theta and t_max")
    _flow_arguments(bound)
    bound.add_argument("--system", choices=("ol", "lqr"), default="ol")
    bound.add_argument("--r", type=_positive_float("r"), default=None,
                        help=f"LQR weight (default {R_DEFAULT:g})")
    bound.add_argument("--N-study", action="store_true",
                       help="also at 2N/3 and N/2: the N result's uncertainty (Richardson)")
    eigs = sub.add_parser("eigs", help="eigenvalues of the control-by-velocity model")
    _flow_arguments(eigs)
    _add_optimal_parser(sub)
    _add_min_growth_parser(sub)
    _add_response_parser(sub)
    verify.add_parser(sub)
    return parser


def _model(args: argparse.Namespace, N: int | None = None) -> PlantModel:
    """The model of the command's flow arguments, at degree ``N`` (default ``--N``)."""
    from .model.params import FlowParameters
    from .model.plant import build_model

    params = FlowParameters(args.alpha, args.beta, args.reynolds, args.N if N is None else N)
    return build_model(params, discretisation=args.discretisation)


def _bound_at(args: argparse.Namespace, N: int) -> tuple[float, float, float, float]:
    """theta, t_max, theta_lower and theta_upper (the certified interval, docs/bounds.md)."""
    from .analysis.bounds import closed_loop_bound, open_loop_bound

    model = _model(args, N)
    if args.system == "ol":
        result = open_loop_bound(model)
    else:
        from .design.synthesis import lqr

        result = closed_loop_bound(model, lqr(model, args.r).K_complex)
    return result.theta, result.t_max, result.theta_lower, result.theta_upper


def study_degrees(N: int) -> tuple[int, int, int]:
    """N and the two coarser members of its N study: N, round(2N/3), N // 2.

    Parameters
    ----------
    N : int
        The finest degree (N // 2 at least N_MIN).

    Returns
    -------
    tuple of (int, int, int)
        The three degrees, finest first.
    """
    if N // 2 < N_MIN:
        raise InvalidValueError(f"--N-study needs N >= {2 * N_MIN} (members N/2 >= {N_MIN}), "
                                f"got {N}")
    return N, round(2 * N / 3), N // 2


def _bound(args: argparse.Namespace) -> dict:
    degrees = study_degrees(args.N) if args.N_study else None  # refused before any numerics
    theta, t_max, theta_lower, theta_upper = _bound_at(args, args.N)
    out = {"system": args.system, "theta": theta, "t_max": t_max, "theta_lower": theta_lower,
           "theta_upper": theta_upper}
    if degrees is not None:
        from .analysis.convergence import refinement_study

        # the given N is the finest member, so the study estimates the error of its result
        # (slow algebraic convergence in N shows up here: theta_LQR at alpha != 0 with
        # discretisation galerkin, docs/model.md)
        members = [(theta, t_max)] + [_bound_at(args, N)[:2] for N in degrees[1:]]
        h = [1.0 / N for N in degrees]
        out["N_study"] = {"N": list(degrees)}
        for i, name in enumerate(("theta", "t_max")):
            study = refinement_study(h, [m[i] for m in members])
            out["N_study"][name] = {"values": [m[i] for m in members], "method": study.method,
                                    "order": study.order, "extrapolated": study.extrapolated,
                                    "uncertainty": study.uncertainty(h[0])}
    return out


def _eigs(args: argparse.Namespace) -> dict:
    import numpy as np

    model = _model(args)
    eig = np.linalg.eigvals(model.bound_system()[0])
    eig = eig[np.argsort(-eig.real, kind="stable")]
    return {"eigenvalues": [[float(z.real), float(z.imag)] for z in eig]}


def _lines(args: argparse.Namespace, result: dict) -> list[str]:
    if args.json:
        return [json.dumps(result)]
    if args.command == "bound":
        lines = [f"theta = {result['theta']:.6f} at t_max = {result['t_max']:.4f} (certified "
                 f"in [{result['theta_lower']:.10g}, {result['theta_upper']:.10g}])"]
        if "N_study" in result:
            study = result["N_study"]
            lines += [f"N study (N = {', '.join(map(str, study['N']))}), {name}: "
                      f"{study[name]['method']}, order {study[name]['order']:.2f}, "
                      f"extrapolated {study[name]['extrapolated']:.6g}, "
                      f"uncertainty at N = {study['N'][0]}: {study[name]['uncertainty']:.2g}"
                      for name in ("theta", "t_max")]
        return lines
    if args.command == "optimal":
        return [_optimal_text(result)]
    if args.command == "min-growth":
        return _min_growth_text(result)
    if args.command == "response":
        return [f"H-infinity = {result['hinf']:.8g} at omega_peak = {result['omega_peak']:.6g}, "
                f"H2 = {result['h2']:.8g}"]
    return [f"{re: .12e} {im:+.12e}j" for re, im in result["eigenvalues"]]


def _error(err: BaseException) -> str:
    """One line for an error the computation can raise (solver messages span lines)."""
    text = " ".join(str(err).split())
    if isinstance(err, MemoryError):
        return f"out of memory{': ' + text if text else ''}; try a smaller N"
    if isinstance(err, ArithmeticError):
        return f"numerical overflow ({type(err).__name__}: {text}); the parameters are out of range"
    return text or type(err).__name__


def _add_optimal_parser(sub) -> None:
    """``optimal``: the worst (alpha, beta) at one R (grid maximum refined by L-BFGS-B)."""
    optimal = sub.add_parser("optimal", help="wavenumber pair of the largest theta at R")
    optimal.add_argument("--reynolds", type=_reynolds, required=True)
    optimal.add_argument("--N", type=_degree, required=True, help="Chebyshev degree")
    optimal.add_argument("--system", choices=("ol", "lqr"), default="ol")
    optimal.add_argument("--r", type=_positive_float("r"), default=None,
                        help=f"LQR weight (default {R_DEFAULT:g})")
    optimal.add_argument("--alpha-max", type=_positive_float("alpha-max"), default=2.0)
    optimal.add_argument("--beta-max", type=_positive_float("beta-max"), default=4.0)
    optimal.add_argument("--grid", type=_grid, default=9,
                         help="points per axis of the starting grid (from 0 to the maximum), "
                              f"2 <= grid <= {GRID_MAX}")
    optimal.add_argument("--discretisation", choices=DISCRETISATIONS, default=DISCRETISATIONS[0])
    optimal.add_argument("--json", action="store_true", help="print JSON")


def _optimal(args: argparse.Namespace) -> dict:
    from .studies.axes import axis
    from .studies.maps import optimum, point_function

    point = point_function(args.system, args.reynolds, args.N, args.r, args.discretisation)
    best = optimum(point, axis(0.0, args.alpha_max, args.grid),
                   axis(0.0, args.beta_max, args.grid))
    return {"alpha": best.alpha, "beta": best.beta, "theta": best.theta, "t_max": best.t_max}


def _optimal_text(result: dict) -> str:
    return (f"theta = {result['theta']:.6f} at t_max = {result['t_max']:.4f}, "
            f"alpha = {result['alpha']:.6f}, beta = {result['beta']:.6f}")


def _add_min_growth_parser(sub) -> None:
    """``min-growth``: feedback (or, with --estimator, an estimator) designed for theta."""
    design = sub.add_parser(
        "min-growth", help="gain that minimises the transient energy bound theta",
        description="Min-growth design (docs/min_growth.md): a reduced LMI gain and the LQ "
                    "gain refined by direct minimisation of theta on the full model; the "
                    "model measures both wall shear stresses, as the paper's config does.")
    _flow_arguments(design)
    design.add_argument("--input-bound", type=_positive_float("input-bound"), default=None,
                        metavar="MU", help="LMI input bound: ||u(t)|| <= MU sqrt(gamma)")
    design.add_argument("--order", type=_integer("order", 2), default=None,
                        # the number written out: importing min_growth would cost every
                        # command SciPy's optimisers (tests/test_cli.py checks it)
                        help="order of the reduced design model (default 10, "
                             "min_growth.DEFAULT_ORDER)")
    design.add_argument("--decay-floor", type=_fraction("decay-floor"), default=None,
                        metavar="F",
                        help="a refinement keeps at least F times its start gain's decay rate "
                             "-max Re(lambda); 0: stability only (default 0.5, "
                             "min_growth.DECAY_FLOOR)")
    design.add_argument("--max-effort", type=_positive_float("max-effort"), default=None,
                        help="the kept gain needs at most this times the LQ gain's peak input "
                             "(default 2, min_growth.MAX_EFFORT)")
    design.add_argument("--estimator", action="store_true",
                        help="design the estimator gain L (theta_Error of A - LC) instead")
    design.add_argument("--r", type=_positive_float("r"), default=None,
                        help=f"LQR weight (default {R_DEFAULT:g})")
    design.add_argument("--s", type=_positive_float("s"), default=None,
                        help="with --estimator: LQE measurement noise weight (tuned-outer "
                             f"process noise; default {S_DEFAULT:g})")


def check_order(order: int, model: PlantModel) -> None:
    """A reduced design model has at most the model's states (the library would quietly use
    all of them, and ``--order 1000`` ran for minutes as if it were the state size).

    Parameters
    ----------
    order : int
        The reduced order asked for (``--order``).
    model : PlantModel
        The model designed on; raises InvalidValueError if ``order`` exceeds its state size.
    """
    n = model.A_internal.shape[0]
    if order > n:
        raise InvalidValueError(f"--order {order} is above the state size {n} of the model at "
                                f"N = {model.params.N}: give an order from 2 to {n}")


def _min_growth(args: argparse.Namespace) -> dict:
    from .design.min_growth import (
        DECAY_FLOOR,
        DEFAULT_ORDER,
        MAX_EFFORT,
        min_growth_estimator,
        min_growth_feedback,
    )
    from .design.synthesis import lqe, lqr
    from .model.params import FlowParameters
    from .model.plant import build_model

    order = DEFAULT_ORDER if args.order is None else args.order
    params = FlowParameters(args.alpha, args.beta, args.reynolds, args.N)
    model = build_model(params, "both", shear_stress=True, discretisation=args.discretisation)
    check_order(order, model)
    rules = {"decay_floor": DECAY_FLOOR if args.decay_floor is None else args.decay_floor,
             "max_effort": MAX_EFFORT if args.max_effort is None else args.max_effort}
    if args.estimator:
        start = lqe(model, args.s, "tuned-outer").L_complex
        design = min_growth_estimator(model, start, order, args.input_bound, **rules)
        lq, gain = "lqe", "L"
    else:
        start = lqr(model, args.r).K_complex
        design = min_growth_feedback(model, start, order, args.input_bound, **rules)
        lq, gain = "lqr", "K"
    return {
        "system": "estimator" if args.estimator else "state-feedback",
        "theta": design.theta, "theta_lower": design.theta_lower,
        "theta_upper": design.theta_upper, "t_max": design.t_max,
        "slowest_pole": design.slowest_pole, "stationarity": design.stationarity,
        "peak_input": design.peak_input,
        "start": design.start, "reason": design.reason, "decay_floor": design.decay_floor,
        "max_effort": design.max_effort, "refined_slowest_pole": design.refined_slowest_pole,
        "gamma_reduced": design.gamma, "theta_lmi": design.theta_lmi,
        f"theta_{lq}": design.theta_lq, f"peak_input_{lq}": design.peak_input_lq,
        "unavoidable_rate": design.unavoidable_rate, "solver_status": design.solver_status,
        "order": design.order,
        gain: [[[float(z.real), float(z.imag)] for z in row] for row in design.gain],
    }


def _min_growth_text(result: dict) -> list[str]:
    from .design.min_growth import NO_REFINEMENT  # loaded already: the design ran

    lq = "lqe" if result["system"] == "estimator" else "lqr"
    origin = (f"the {lq.upper()} gain: no refinement within the input cap"
              if result["start"] == NO_REFINEMENT else f"from the {result['start']} gain")
    return [f"theta = {result['theta']:.6f} at t_max = {result['t_max']:.4f} "
            f"({origin}), peak input {result['peak_input']:.4g}",
            f"why: {result['reason']} (decay floor {result['decay_floor']:g})",
            f"certified theta in [{result['theta_lower']:.10g}, {result['theta_upper']:.10g}], "
            f"slowest pole Re = {result['slowest_pole']:.6g}, stationarity "
            f"{result['stationarity']:.2g} (Clarke, in the design's directions)",
            f"{lq.upper()}: theta = {result[f'theta_{lq}']:.6f}, "
            f"peak input {result[f'peak_input_{lq}']:.4g}",
            f"LMI (order {result['order']}): gamma_reduced = {result['gamma_reduced']:.6g} "
            "(bounds the reduced loop only), true theta "
            f"{result['theta_lmi']:.6g}, solver {result['solver_status']}",
            f"unavoidable initial growth rate (1/E) dE/dt = {result['unavoidable_rate']:.6f}"]


RESPONSE_HELP = (
    "forcing response (docs/response.md): H-infinity = sup_omega sigma_max of the map from "
    "body forcing to velocity, both in the energy norm, its frequency omega_peak, and H2. "
    "Modes are exp(i(alpha x + beta z + omega t)): a wave travelling downstream (alpha > 0) "
    "at phase speed c has omega = -alpha c. ol: walls at rest; lqr, lqg: forcing of the "
    "fluid, output the energy of the whole plant state"
)


def _add_response_parser(sub) -> None:
    """``response``: H-infinity, omega_peak and H2 of the open loop or a loop."""
    response = sub.add_parser("response", help="H-infinity and H2 of the forcing response",
                              description=RESPONSE_HELP)
    _flow_arguments(response)
    response.add_argument("--system", choices=("ol", "lqr", "lqg"), default="ol")
    response.add_argument("--r", type=_positive_float("r"), default=None,
                        help=f"LQR weight (default {R_DEFAULT:g})")
    response.add_argument("--s", type=_positive_float("s"), default=None,
                          help="LQE measurement-noise weight (lqg; process noise tuned-outer, "
                               f"both wall shear stresses measured; default {S_DEFAULT:g})")


def _response(args: argparse.Namespace) -> dict:
    from .design.loops import loop_response
    from .model.params import FlowParameters
    from .model.plant import build_model

    params = FlowParameters(args.alpha, args.beta, args.reynolds, args.N)
    model = build_model(params, outputs="both", shear_stress=True,
                        discretisation=args.discretisation)
    result = loop_response(model, args.system, args.r, args.s)
    return {"system": args.system, "hinf": result.hinf, "omega_peak": result.omega_peak,
            "h2": result.h2}


def _weights(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """Refuse a weight the chosen system does not use (it would be ignored without a word:
    ``bound --r 5`` is the open loop), then fill in the defaults."""
    if args.command == "min-growth":
        name, where = ("r", "with --estimator") if args.estimator else ("s", "without --estimator")
        value = getattr(args, name)
        if value is not None:
            parser.error(f"--{name} {value:g} is not used {where}: --r is the state feedback's "
                         "weight, --s the estimator's")
    elif args.command in ("bound", "optimal", "response"):
        uses = {"r": ("lqr", "lqg") if args.command == "response" else ("lqr",), "s": ("lqg",)}
        for name, systems in uses.items():
            value = getattr(args, name, None)
            if value is not None and args.system not in systems:
                parser.error(f"--{name} {value:g} is not used with --system {args.system}: it "
                             f"applies to --system {' and '.join(systems)} only")
    for name, default in (("r", R_DEFAULT), ("s", S_DEFAULT)):
        if getattr(args, name, default) is None:
            setattr(args, name, default)


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; a failure exits with one line on stderr (module docstring).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (``sys.argv[1:]`` by default).

    Returns
    -------
    int
        The exit status.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command == "verify":
        return verify.run(parser.prog, args)
    _weights(parser, args)
    from threadpoolctl import threadpool_limits

    caught: list[warnings.WarningMessage] = []
    try:
        with threadpool_limits(1), warnings.catch_warnings(record=True) as caught:
            result = {"bound": _bound, "eigs": _eigs, "optimal": _optimal,
                      "min-growth": _min_growth, "response": _response}[args.command](args)
        overflow = _overflow(caught)
        if overflow is not None:  # a result computed through an overflow is no result
            raise FloatingPointError(overflow)
    # the package's errors (a value refused, an unstable system, a Riccati residual above the
    # paper's threshold) and the numerical libraries' own failures: errors.REPORTED
    except REPORTED as err:
        overflow = _overflow(caught)
        if overflow is not None and not isinstance(err, ArithmeticError):
            # numpy's overflow warning is the cause ("array must not contain infs or NaNs")
            err = FloatingPointError(f"{overflow}, then: {' '.join(str(err).split())}")
        parser.exit(2, f"{parser.prog}: error: {_error(err)}\n")
    except KeyboardInterrupt:
        parser.exit(130, f"{parser.prog}: interrupted\n")
    for w in caught:  # any other warning is shown as it would have been
        warnings.showwarning(w.message, w.category, w.filename, w.lineno, w.file, w.line)
    return emit(parser.prog, _lines(args, result))


def _overflow(caught: Sequence[warnings.WarningMessage]) -> str | None:
    """The first of numpy's floating-point warnings (overflow, invalid value, division by
    zero) among ``caught``: out-of-range parameters (R = 1e-308, beta = 1e150) make
    infinities that end in a solver's error or in a meaningless result."""
    for w in caught:
        if issubclass(w.category, RuntimeWarning) and any(
                word in str(w.message) for word in ("overflow", "invalid value", "divide by zero")):
            return str(w.message)
    return None


if __name__ == "__main__":
    sys.exit(main())
