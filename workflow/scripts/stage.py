"""Run one pipeline stage: named inputs, outputs and params are the stage function's arguments.

Log records, warnings and the traceback of a failing stage all go to the rule's log file;
Snakemake shows that log when the job fails.
"""

import logging

from threadpoolctl import threadpool_limits

from poiseuille_control import pipeline

snakemake = globals()["snakemake"]  # injected by Snakemake
logging.basicConfig(
    filename=snakemake.log[0] if snakemake.log else None,
    level=logging.INFO,
    format="%(asctime)s %(levelname)s %(name)s: %(message)s",
)
logging.captureWarnings(True)  # warnings.warn(...) -> the "py.warnings" logger -> the log
params = {k: v for k, v in snakemake.params.items() if k != "stage"}
kwargs = dict(snakemake.input.items()) | dict(snakemake.output.items()) | params
try:
    with threadpool_limits(snakemake.threads):
        getattr(pipeline, snakemake.params.stage)(**kwargs)
except BaseException:
    logging.getLogger("stage").exception("stage %s failed", snakemake.params.stage)
    raise
