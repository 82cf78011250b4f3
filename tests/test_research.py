"""research/ scripts run on the public API: a smoke run at small N keeps them from rotting."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_lqe_readings_study_runs_and_its_equivalent_readings_agree():
    result = subprocess.run(
        [sys.executable, str(REPO / "research" / "lqe_readings.py"), "--N", "12",
         "--no-convergence"], capture_output=True, text=True, timeout=120,
        env=os.environ | {"OPENBLAS_NUM_THREADS": "1"},
    )
    assert result.returncode == 0, result.stderr[-2000:]
    sections = [
        {line.split(" | ")[0].lstrip("| "): line.split(" | ")[1:6]
         for line in part.splitlines() if line.startswith("| ") and " @" in line}
        for part in result.stdout.split("\n## ")[1:]
    ]
    assert [len(rows) for rows in sections] == [18, 13, 12, 3]
    assert "nan" not in result.stdout
    # eq. 16 vanishes at the walls of the no-slip X_cp, whatever the model's layout
    assert result.stdout.count("eq. 16 on the wall diagonal: 0e+00") == 2

    def values(cells):
        return [float(re.match(r"[-\d.]+", c).group()) for c in cells]

    # the same estimator solved in other coordinates gives the same peaks, in every section
    for rows in sections[1:3]:
        base = next(v for k, v in rows.items() if k.startswith("base: tuned-outer"))
        assert values(rows["designed in the paper's states (eq. 5A)"]) == pytest.approx(
            values(base), rel=1e-3, abs=0.1)  # printed to 0.1
    assert values(sections[3]["s x 1"]) == values(
        next(v for k, v in sections[1].items() if k.startswith("base: tuned-outer")))
