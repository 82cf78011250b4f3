# Configuration checks and path helpers shared by every rule.
import math
import sys
from pathlib import Path

import jsonschema
import yaml
from snakemake.utils import validate
from poiseuille_control.plots import PAPER_FIGURES, REGISTRY, STUDY_FIGURES
from poiseuille_control.runnames import run_name, study_input

SCHEMA = Path(workflow.basedir) / "config" / "schema.yaml"


def refuse(key: str, message: str) -> None:
    """Stop before any job with one line naming the bad key."""
    print(f"config error: {key}: {message}", file=sys.stderr)
    sys.exit(1)


def check_config(cfg: dict) -> None:
    """Stop before any job with one line naming the first bad key or value."""
    check_finite(cfg)
    schema = yaml.safe_load(SCHEMA.read_text())
    errors = sorted(
        jsonschema.Draft202012Validator(schema).iter_errors(cfg),
        key=lambda e: [str(p) for p in e.absolute_path],
    )
    if errors:
        err = errors[0]
        refuse(".".join(str(p) for p in err.absolute_path) or "<top level>", err.message)
    validate(cfg, str(SCHEMA))
    check_published(cfg["published"])
    check_times(cfg)


def check_finite(value, key: str = "") -> None:
    """YAML's .nan and .inf are numbers to the schema; refuse them here, naming the key."""
    if isinstance(value, float) and not math.isfinite(value):
        refuse(key, f"{value} is not a finite number")
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        return
    for name, item in items:
        check_finite(item, f"{key}.{name}" if key else str(name))


def check_published(path: str) -> None:
    """A clone must run with nothing beside it: inputs live in the checkout."""
    root = Path(workflow.basedir).resolve()
    if not Path(path).resolve().is_relative_to(root):
        refuse("published", f"{path!r} lies outside the checkout {root}")
    if not Path(path).is_file():
        refuse("published", f"{path!r} does not exist")


def whole_multiple(a: float, b: float) -> bool:
    """a is a whole number (>= 1) of b."""
    n = a / b
    return round(n) >= 1 and abs(n - round(n)) <= 1e-9 * n


def check_times(cfg: dict) -> None:
    """Cross-field checks the schema cannot express.

    Each run is a whole number (>= 2) of time steps, and each CFD run covers the window
    Table 3 takes its maxima over, so no table compares a truncated run with a full one.
    The convergence studies (Table 3's uncertainty) run to the window (or to cfd.t_end): each member's
    samples reach the window exactly, and its grid is another member of cfd.grid's family.
    """
    linsim, cfd = cfg["linsim"], cfg["cfd"]
    window = cfd["table_window"]
    conv_dts = [(f"cfd.convergence.dt.{i}", dt) for i, dt in enumerate(cfd["convergence"]["dt"])]
    runs = (
        ("linsim.dt", linsim["dt"], "linsim.t_end", linsim["t_end"]),
        ("linsim.dt", linsim["dt"], "linsim.t_end_lqr", linsim["t_end_lqr"]),
        ("cfd.dt", cfd["dt"], "cfd.t_end", cfd["t_end"]),
        ("cfd.dt", cfd["dt"], "cfd.table_window", window),
    )
    for dt_key, dt, end_key, t_end in runs:
        if not dt < t_end:
            refuse(dt_key, f"{dt:g} must be smaller than {end_key} = {t_end:g}")
        if not whole_multiple(t_end, dt):
            refuse(end_key, f"{t_end:g} is not a whole number of time steps {dt_key} = {dt:g}")
    if linsim["t_end_lqr"] < linsim["t_end"]:
        refuse(
            "linsim.t_end_lqr",
            f"{linsim['t_end_lqr']:g} is shorter than linsim.t_end = "
            f"{linsim['t_end']:g} (it lengthens the LQR runs only)",
        )
    if cfd["t_end"] < window:
        refuse(
            "cfd.t_end",
            f"{cfd['t_end']:g} is shorter than cfd.table_window = {window:g} "
            "(the tables take maxima over t < table_window)",
        )
    interval = cfd["dt"] * cfd["sample_every"]
    if not whole_multiple(window, interval):
        refuse(
            "cfd.table_window",
            f"{window:g} is not a whole number of sample intervals "
            f"cfd.dt * cfd.sample_every = {interval:g}",
        )
    for key, dt in conv_dts:
        if dt == cfd["dt"]:
            refuse(key, f"{dt:g} equals cfd.dt (the production run is the study's third member)")
        member_interval = dt * study_sample_every(cfd, dt)
        if not whole_multiple(window, member_interval):
            refuse(
                key,
                f"{window:g} = cfd.table_window is not a whole number of its sample "
                f"intervals {member_interval:g}",
            )
    grid, levels = cfd["grid"], cfd["convergence"]["grids"]
    cells = [grid["ny"] * grid["nz"]]
    for i, g in enumerate(levels):
        if g["ny"] * g["nz"] in cells:
            refuse(
                f"cfd.convergence.grids.{i}",
                f"{g['ny']} x {g['nz']} has as many cells as cfd.grid or the other member "
                "(a study needs three resolutions)",
            )
        cells.append(g["ny"] * g["nz"])
        if g["stretching"] != grid["stretching"]:
            refuse(
                f"cfd.convergence.grids.{i}.stretching",
                f"{g['stretching']:g} differs from cfd.grid.stretching = "
                f"{grid['stretching']:g} (the study refines one family of grids)",
            )
    names = [run_name(system, m) for system, multiples in cfd["runs"].items() for m in multiples]
    for name in cfd["convergence"].get("to_t_end", []):
        if name not in names:
            refuse("cfd.convergence.to_t_end", f"{name!r} is not one of cfd.runs ({names})")


def study_sample_every(cfd: dict, dt: float) -> int:
    """Steps between the samples of a study member at ``dt``: the production run's sample
    interval where dt divides it, else every step."""
    return max(1, round(cfd["dt"] * cfd["sample_every"] / dt))


check_config(config)

_SCHEMA = yaml.safe_load(SCHEMA.read_text())["properties"]
NOISE_KINDS = _SCHEMA["lqe"]["properties"]["process_noise"]["enum"]
CFD_SYSTEMS = list(_SCHEMA["cfd"]["properties"]["runs"]["properties"])


# The one wildcard_constraints block: every {N}, {m} (multiple of E_0) and {i} (index of a
# study member) is an integer; {noise} and {system} take the values the schema allows.
wildcard_constraints:
    N=r"\d+",
    m=r"\d+",
    i=r"\d+",
    noise="|".join(NOISE_KINDS),
    system="|".join(CFD_SYSTEMS),


def scaled(request):
    """A resource request that grows with each retry (profiles/slurm sets `retries`).

    Rules are the only place resources are requested; the profile only sets
    default-resources for rules that request none (figures, tables).
    """
    return lambda wildcards, attempt: request * attempt


RESULTS = "results"
CASE = config["case"]
N_PROD = config["N"]["production"]
LQE_KIND = config["lqe"]["process_noise"]
LQE_KINDS = sorted({LQE_KIND, config["lqe"]["compare_with"]})
FIGURES = list(PAPER_FIGURES)  # poiseuille_control.plots: the one figure registry


def figure_files(names):
    return [
        f"{RESULTS}/figures/{REGISTRY[name].stem}.{ext}" for name in names for ext in ("png", "pdf")
    ]


def all_targets():
    targets = figure_files(FIGURES)
    tables = ("table1", "table2", "table2_readings", "table3", "text", "cfd_convergence")
    targets += [f"{RESULTS}/tables/{t}.{ext}" for t in tables for ext in ("csv", "md")]
    return targets + [f"{RESULTS}/tables/summary.md"]


def lqg_initial_condition(N):
    """The bound artefact whose X_worst starts the LQG runs (config lqg.initial_condition)."""
    system = "lqr" if config["lqg"]["initial_condition"] == "lqr" else "open_loop"
    return f"{RESULTS}/bounds/{system}_N{N}.h5"


def cfd_inputs(system):
    """The artefacts a CFD run of ``system`` (ol, lqr, lqg) reads."""
    prod = f"N{N_PROD}"
    inputs = {
        "model_path": f"{RESULTS}/models/{prod}.h5",
        "reference_path": f"{RESULTS}/bounds/open_loop_{prod}.h5",
    }
    if system == "ol":
        inputs["bound_path"] = f"{RESULTS}/bounds/open_loop_{prod}.h5"
    elif system == "lqr":
        inputs["bound_path"] = f"{RESULTS}/bounds/lqr_{prod}.h5"
    else:
        inputs["bound_path"] = lqg_initial_condition(N_PROD)
    if system in ("lqr", "lqg"):
        inputs["lqr_path"] = f"{RESULTS}/synthesis/lqr_{prod}.h5"
    if system in ("ol", "lqg"):
        inputs["lqe_path"] = f"{RESULTS}/synthesis/lqe_{LQE_KIND}_{prod}.h5"
    return inputs


CFD = config["cfd"]
CFD_RUNS = [(system, m) for system, multiples in CFD["runs"].items() for m in multiples]
CONV = CFD["convergence"]


def study_t_end(wc):
    """A study member's end: the window, or cfd.t_end for the runs in to_t_end."""
    if run_name(wc.system, wc.m) in CONV.get("to_t_end", []):
        return CFD["t_end"]
    return CFD["table_window"]


def study_path(system, m, kind, member):
    return f"{RESULTS}/cfd/convergence/{system}_m{m}_{kind}_{member}.h5"


def table3_inputs():
    """Every production run and its study members, named as cfd_tables reads them."""
    inputs = {}
    for system, m in CFD_RUNS:
        run = run_name(system, m)
        inputs[run] = f"{RESULTS}/cfd/{run}.h5"
        members = [("grid", i) for i in range(len(CONV["grids"]))]
        members += [("dt", i) for i in range(len(CONV["dt"]))]
        for kind, member in members:
            inputs[study_input(run, kind, member)] = study_path(system, m, kind, member)
    return inputs
