"""The command line when its output cannot be written: one line on stderr, a non-zero exit,
no traceback (a reader that went away: status 141, as the shell reports SIGPIPE)."""

from __future__ import annotations

import os
import shlex
import subprocess
import sys

import pytest

EIGS = "eigs --alpha 1 --beta 0 --reynolds 1000 --N 8"
BOUND = "bound --alpha 0 --beta 2.044 --reynolds 5000 --N 8 --json"


def shell(command: str) -> subprocess.CompletedProcess:
    cli = f"{shlex.quote(sys.executable)} -m poiseuille_control"
    return subprocess.run(["bash", "-c", f"set -o pipefail; {cli} {command}"],
                          capture_output=True, text=True, timeout=120,
                          env=os.environ | {"OPENBLAS_NUM_THREADS": "1"})


@pytest.mark.parametrize("command", [EIGS, BOUND, "verify"], ids=["eigs", "bound", "verify"])
@pytest.mark.parametrize("redirect,problem", [
    ("> /dev/full", "No space left on device"),
    (">&-", "standard output is closed"),
], ids=["full-disk", "closed-stdout"])
def test_an_output_that_cannot_be_written_is_one_line(tmp_path, command, redirect, problem):
    if command == "verify":  # something to print: one bad artefact
        (tmp_path / "results").mkdir()
        (tmp_path / "results" / "x.h5").write_bytes(b"not hdf5")
        command = f"verify {shlex.quote(str(tmp_path / 'results'))}"
    result = shell(f"{command} {redirect}")
    assert result.returncode == 2
    assert result.stderr.splitlines() == [
        f"poiseuille-control: error: cannot write the output: {problem}"]


def test_a_reader_that_goes_away_is_one_line_and_141():
    result = shell(f"{EIGS} | true")
    assert result.returncode == 141
    assert result.stderr.splitlines() == [
        "poiseuille-control: output stopped: its reader closed the pipe"]
