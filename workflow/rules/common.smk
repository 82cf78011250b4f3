# Configuration checks and path helpers shared by every rule.
import sys
from pathlib import Path

import jsonschema
import yaml
from snakemake.utils import validate

SCHEMA = Path(workflow.basedir) / "config" / "schema.yaml"


def refuse(key: str, message: str) -> None:
    """Stop before any job with one line naming the bad key."""
    print(f"config error: {key}: {message}", file=sys.stderr)
    sys.exit(1)


def check_config(cfg: dict) -> None:
    """Stop before any job with one line naming the first bad key or value."""
    schema = yaml.safe_load(SCHEMA.read_text())
    errors = sorted(
        jsonschema.Draft202012Validator(schema).iter_errors(cfg),
        key=lambda e: [str(p) for p in e.absolute_path],
    )
    if errors:
        err = errors[0]
        refuse(".".join(str(p) for p in err.absolute_path) or "<top level>", err.message)
    validate(cfg, str(SCHEMA))
    check_inside_checkout(cfg)


def check_inside_checkout(cfg: dict) -> None:
    """A clone must run with nothing beside it (issue 10): inputs live in the checkout."""
    root = Path(workflow.basedir).resolve()
    if not Path(cfg["published"]).resolve().is_relative_to(root):
        refuse("published", f"{cfg['published']!r} lies outside the checkout {root}")


check_config(config)

RESULTS = "results"
CASE = config["case"]
N_PROD = config["N"]["production"]
LQE_KIND = config["lqe"]["process_noise"]
LQE_KINDS = sorted({LQE_KIND, config["lqe"]["compare_with"]})
FIGURES = [f"fig{n:02d}" for n in range(1, 20)] + ["fig_lqe_sweep"]


def figure_files(names):
    return [f"{RESULTS}/figures/{name}.{ext}" for name in names for ext in ("png", "pdf")]


def all_targets():
    targets = figure_files(FIGURES)
    tables = ("table1", "table2", "table3", "text", "cfd_grid_convergence")
    targets += [f"{RESULTS}/tables/{t}.{ext}" for t in tables for ext in ("csv", "md")]
    return targets + [f"{RESULTS}/tables/summary.md"]


def lqg_initial_condition(N):
    """The bound artefact whose X_worst starts the LQG runs (config lqg.initial_condition)."""
    system = "lqr" if config["lqg"]["initial_condition"] == "lqr" else "open_loop"
    return f"{RESULTS}/bounds/{system}_N{N}.h5"
