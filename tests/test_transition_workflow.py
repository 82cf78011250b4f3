"""`snakemake transition` on config/quick.yaml (docs/transition.md): every search (the
controlled ones started from the open loop's), the table and both figures, through Snakemake;
a second run does nothing.  Needs the DNS (``make install-dns``); one tiny run per search.

Runs on a temporary copy of the workflow (see test_workflow.copy_workflow).
"""

from __future__ import annotations

import csv
import json

import pytest
import yaml

from poiseuille_control.io.artefacts import read_h5

from .test_studies_workflow import snakemake
from .test_workflow import copy_workflow

pytestmark = [pytest.mark.e2e, pytest.mark.full_run]
pytest.importorskip("dedalus", reason="Dedalus 3 not installed (make install-dns)")


@pytest.fixture(scope="module")
def transitioned(tmp_path_factory):
    work = copy_workflow(tmp_path_factory.mktemp("transition"))
    result = snakemake(work, "transition")
    assert result.returncode == 0, result.stderr[-5000:]
    return work


def test_every_search_its_table_and_both_figures(transitioned):
    out = transitioned / "results" / "studies" / "transition"
    with open(out / "thresholds.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    controllers = yaml.safe_load((transitioned / "config" / "quick.yaml").read_text())[
        "transition"]["controllers"]
    assert "min_growth_of" in controllers
    assert {(r["controller"], r["disturbance"]) for r in rows} == {
        (c, d) for c in controllers for d in ("vortices", "oblique")}
    for controller in controllers:
        fine, attrs = read_h5(out / f"{controller}_vortices_fine.h5")
        assert attrs["resolution"] == "fine" and float(attrs["dt"]) == 0.05
        base, attrs = read_h5(out / f"{controller}_vortices_base.h5")
        assert len(base["seconds"]) == len(base["E0"]) == 1
        if controller != "ol":  # started from the open loop's (unbracketed here: E_low)
            assert json.loads(attrs["bracket"])["controlled_margin"] == 1.0
    for name in ("energy_histories", "thresholds"):
        assert (out / f"{name}.png").stat().st_size > 0


def test_a_second_run_has_nothing_to_do(transitioned):
    result = snakemake(transitioned, "transition", "-n")
    assert result.returncode == 0
    assert "Nothing to be done" in result.stdout + result.stderr
