"""Run a stage on every rank of an MPI job: the DNS stages' ``ranks`` > 1.

A stage asked for ``ranks`` > 1 while it runs alone (Snakemake starts it as one process)
calls :func:`relaunch`: its arguments go to a JSON file and ``mpiexec -n ranks python -m
poiseuille_control.workflow.mpi_stage STAGE FILE`` runs the same stage on every rank, where
:func:`under_mpi` is true.  Every rank takes the same decisions (the DNS diagnostics are
summed over the ranks); only rank 0 writes files and logs.  The job's stdout and stderr (the
rule's log) are inherited.
"""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys
from collections.abc import Mapping
from importlib import import_module
from pathlib import Path
from typing import Any

from .stage_code import stage_location

__all__ = ["is_writer", "relaunch", "under_mpi", "world_size"]


def world_size() -> int:
    """The number of MPI ranks of this job (1 without mpi4py).

    Returns
    -------
    int
        ``MPI.COMM_WORLD``'s size.
    """
    try:
        from mpi4py import MPI
    except ImportError:
        return 1
    return MPI.COMM_WORLD.Get_size()


def under_mpi() -> bool:
    """Whether this process is one of several MPI ranks.

    Returns
    -------
    bool
        True if ``MPI.COMM_WORLD`` has more than one rank.
    """
    return world_size() > 1


def is_writer() -> bool:
    """Whether this process writes the stage's files: rank 0, or a process without MPI.

    Returns
    -------
    bool
        True on rank 0 of an MPI job and outside one.
    """
    if not under_mpi():
        return True
    from mpi4py import MPI

    return MPI.COMM_WORLD.Get_rank() == 0


def relaunch(stage: str, kwargs: Mapping[str, Any], ranks: int, scratch: str | os.PathLike
             ) -> None:
    """Run ``stage(**kwargs)`` on ``ranks`` MPI ranks and wait for it.

    Parameters
    ----------
    stage : str
        The stage, "module.function" of ``workflow.stages``.
    kwargs : mapping
        Its arguments (JSON-serialisable).
    ranks : int
        The number of ranks.
    scratch : str or os.PathLike
        Where to put the arguments' file (removed afterwards).

    Raises
    ------
    subprocess.CalledProcessError
        If the MPI job fails (its traceback is in the inherited stderr).
    """
    from ..cfd.dns.launch import mpi_command

    path = Path(scratch)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(dict(kwargs)))
    try:
        cmd, env = mpi_command(int(ranks), ["-m", __name__, stage, str(path)])
        subprocess.run(cmd, env=env, check=True)
    finally:
        path.unlink(missing_ok=True)


def _main(argv: list[str]) -> None:
    """``python -m poiseuille_control.workflow.mpi_stage STAGE FILE`` (on every rank)."""
    stage, path = argv
    logging.basicConfig(stream=sys.stderr, format="%(asctime)s %(levelname)s %(name)s: "
                        "%(message)s", level=logging.INFO if is_writer() else logging.WARNING)
    module, function = stage_location(stage)
    getattr(import_module(f"poiseuille_control.{module}"), function)(
        **json.loads(Path(path).read_text()))


if __name__ == "__main__":
    _main(sys.argv[1:])
