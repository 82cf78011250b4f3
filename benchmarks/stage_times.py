"""Wall time per workflow stage from Snakemake's benchmark files (results/benchmarks/*.tsv).

    python benchmarks/stage_times.py [results/benchmarks]

Prints a Markdown table: stage (rule-name prefix of the benchmark file), jobs, total and
longest wall time.  Stages run in parallel on the cores, so the totals add up to more than
the elapsed time of the run.
"""

from __future__ import annotations

import csv
import re
import sys
from collections import defaultdict
from pathlib import Path

STAGES = [
    ("model", "model build"), ("open_loop_bound", "open-loop bound"),
    ("lqr_sweep", "LQR r sweep (fig. 1)"), ("lqr_bound", "closed-loop bound"), ("lqr", "LQR"),
    ("lqe_sweep", "LQE s sweep"), ("lqe", "LQE"), ("modes", "modal analysis"),
    ("linsim", "linear simulations"), ("cfd_convergence", "tables"),
    ("cfd_grid", "CFD grid studies"), ("cfd_dt", "CFD time-step studies"), ("cfd", "CFD runs"),
    ("fig", "figures"),
    ("table", "tables"), ("summary", "summary table"),
]


def stage_of(name: str) -> str:
    for prefix, label in STAGES:
        if name.startswith(prefix):
            return label
    return re.sub(r"_N\d+$", "", name)


def main(folder: str = "results/benchmarks") -> None:
    totals: dict[str, list[float]] = defaultdict(list)
    for path in sorted(Path(folder).glob("*.tsv")):
        with path.open() as f:
            row = next(csv.DictReader(f, delimiter="\t"))
        totals[stage_of(path.stem)].append(float(row["s"]))
    print("| stage | jobs | total wall time | longest job |")
    print("|---|---:|---:|---:|")
    for label in dict.fromkeys(label for _, label in STAGES):
        if label in totals:
            t = totals[label]
            print(f"| {label} | {len(t)} | {sum(t):.1f} s | {max(t):.1f} s |")


if __name__ == "__main__":
    main(*sys.argv[1:])
