"""`verify`: every damaged or missing artefact of a results folder, one line each."""

from __future__ import annotations

import base64
import json
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

from poiseuille_control.artefacts import write_h5
from poiseuille_control.verify import check


def artefact(root: Path, name: str) -> Path:
    path = root / "results" / name
    write_h5(path, {"x": np.arange(100.0)}, {"N": 24})
    return path


def record(root: Path, output: str, inputs: list[str]) -> None:
    """A job record as Snakemake keeps it: .snakemake/metadata/<urlsafe base64 of output>."""
    folder = root / ".snakemake" / "metadata"
    folder.mkdir(parents=True, exist_ok=True)
    name = base64.urlsafe_b64encode(output.encode()).decode()
    (folder / name).write_text(json.dumps({"rule": "r", "input": inputs, "incomplete": False}))


def flip_a_byte_keeping_the_mtime(path: Path) -> None:
    stat = path.stat()
    with h5py.File(path) as f:
        offset = f["x"].id.get_offset()
    with open(path, "r+b") as f:
        f.seek(offset + 3)
        byte = f.read(1)
        f.seek(offset + 3)
        f.write(bytes([byte[0] ^ 0xFF]))
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def test_damaged_artefacts_are_found_whatever_their_mtime(tmp_path):
    good = artefact(tmp_path, "models/N12.h5")
    flipped = artefact(tmp_path, "models/N24.h5")
    truncated = artefact(tmp_path, "bounds/lqr_N24.h5")
    flip_a_byte_keeping_the_mtime(flipped)
    with open(truncated, "r+b") as f:
        f.truncate(1000)
    # a CFD checkpoint and a temporary file are not artefacts (checked where they are used)
    (tmp_path / "results/cfd").mkdir()
    (tmp_path / "results/cfd/ol_m1.h5.checkpoint.h5").write_bytes(b"partial")
    (tmp_path / "results/models/.N16.h5.tmp").write_bytes(b"partial")
    bad = check(tmp_path / "results")
    assert [(b.path, b.problem.split(" (")[0]) for b in bad] == [
        ("results/bounds/lqr_N24.h5", "is unreadable"),
        ("results/models/N24.h5", "is corrupt"),
    ]
    assert good.exists()


def test_an_artefact_gone_while_something_made_from_it_is_there_is_missing(tmp_path):
    artefact(tmp_path, "synthesis/lqr_N24.h5")
    artefact(tmp_path, "synthesis/lqr_N12.h5")
    record(tmp_path, "results/synthesis/lqr_N24.h5", ["results/models/N24.h5"])
    record(tmp_path, "results/synthesis/lqr_N12.h5", ["results/models/N12.h5"])
    artefact(tmp_path, "models/N12.h5")
    # gone together with everything made from it (make clean-results): not missing
    record(tmp_path, "results/bounds/lqr_N16.h5", ["results/models/N16.h5"])
    record(tmp_path, "results/tables/table1.csv", ["data/published.yaml"])  # not a result
    bad = check(tmp_path / "results")
    assert [b.path for b in bad] == ["results/models/N24.h5"]
    assert "results/synthesis/lqr_N24.h5 was made from it" in bad[0].line()


def verify(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "poiseuille_control", "verify", *args],
                          cwd=cwd, capture_output=True, text=True, timeout=60)


def test_the_command_prints_one_line_per_bad_file_and_the_remedy(tmp_path):
    artefact(tmp_path, "models/N12.h5")
    result = verify(cwd=tmp_path)
    assert (result.returncode, result.stdout, result.stderr) == (0, "", "")
    with open(artefact(tmp_path, "models/N24.h5"), "r+b") as f:
        f.truncate(10)
    result = verify("results", "--configfile", "config/quick.yaml", cwd=tmp_path)
    assert result.returncode == 1
    assert result.stdout.splitlines() == [
        "results/models/N24.h5 is unreadable (truncated, or not HDF5)"]
    assert result.stderr.splitlines() == [
        f"poiseuille-control: 1 bad artefact(s); repair with: {sys.executable} -m "
        "poiseuille_control verify results --repair --configfile config/quick.yaml"]
    result = verify("nowhere", cwd=tmp_path)
    assert result.returncode == 2 and result.stderr.count("\n") == 1 and "nowhere" in result.stderr
