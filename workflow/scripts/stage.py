"""Run one pipeline stage: named inputs, outputs and params are the stage function's arguments.

``params.stage`` names a function of poiseuille_control.pipeline, or "module.function" for
another module of the package (the studies' stages are in study_stages).
"""

import logging
from importlib import import_module

from threadpoolctl import threadpool_limits

snakemake = globals()["snakemake"]  # injected by Snakemake
logging.basicConfig(
    filename=snakemake.log[0] if snakemake.log else None,
    level=logging.INFO,
    format="%(asctime)s %(levelname)s %(name)s: %(message)s",
)
params = {k: v for k, v in snakemake.params.items() if k != "stage"}
kwargs = dict(snakemake.input.items()) | dict(snakemake.output.items()) | params
module, _, function = snakemake.params.stage.rpartition(".")
stage = getattr(import_module(f"poiseuille_control.{module or 'pipeline'}"), function)
with threadpool_limits(snakemake.threads):
    stage(**kwargs)
