"""The Snakemake workflow end to end on config/quick.yaml, and what a change reruns.

Runs on a temporary copy of the tracked files (``git ls-files``) in a folder with nothing
beside it, so the checkout's results/ is never touched and nothing outside the checkout is
read (a clone must run on its own). The copy is its own git repository, so a test can check
that the workflow leaves every tracked file as it was.
"""

from __future__ import annotations

import csv
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from poiseuille_control.artefacts import read_h5

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")

pytestmark = pytest.mark.e2e


def git(work: Path, *args: str) -> str:
    return subprocess.run(
        ["git", "-C", str(work), *args], capture_output=True, text=True, check=True
    ).stdout


def copy_workflow(root: Path) -> Path:
    """A clone-like copy of the tracked files as they are now, alone in ``root``, committed."""
    work = root / "main"
    for name in git(REPO, "ls-files", "-z").split("\0"):
        if name and (REPO / name).is_file():  # skip files deleted but not yet staged
            (work / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(REPO / name, work / name)
    assert sorted(p.name for p in root.iterdir()) == ["main"]
    git(work, "init", "-q")
    git(work, "add", "-A")
    git(work, "-c", "user.name=test", "-c", "user.email=test@example.invalid",
        "commit", "-q", "-m", "copy")
    return work


def snakemake(
    work: Path, *args: str, config: str = "config/quick.yaml"
) -> subprocess.CompletedProcess:
    return subprocess.run(
        # --configfile takes several values, so it goes last: a target after it is a file
        [str(SNAKEMAKE), *args, "--cores", "2", "--configfile", config],
        cwd=work, capture_output=True, text=True, timeout=900,
    )


def planned_rules(result: subprocess.CompletedProcess) -> dict[str, int]:
    """Rule -> job count from a dry run's job stats table."""
    assert result.returncode == 0, result.stderr[-3000:]
    text = result.stdout + result.stderr
    if "Nothing to be done" in text:
        return {}
    stats = text.split("Job stats:")[1].split("total")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", stats, re.M)}


def with_config(work: Path, change) -> str:
    cfg = yaml.safe_load((work / "config" / "quick.yaml").read_text())
    change(cfg)
    (work / "config" / "changed.yaml").write_text(yaml.safe_dump(cfg))
    return "config/changed.yaml"


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    work = copy_workflow(tmp_path_factory.mktemp("workflow"))
    result = snakemake(work)
    assert result.returncode == 0, result.stderr[-5000:]
    return work


def test_quick_workflow_produces_every_figure_and_table(finished, published):
    for n in range(1, 20):
        for ext in ("png", "pdf"):
            assert (finished / f"results/figures/fig{n:02d}.{ext}").stat().st_size > 1000
    table1 = (finished / "results/tables/table1.csv").read_text().splitlines()
    assert table1[0] == "quantity,paper,reproduced,rel_error,reading"
    assert len(table1) == 1 + 8
    rows = {line.split(",")[0]: float(line.split(",")[2]) for line in table1[1:]}
    paper = published["table1"]["eigensystem"]["ol"]
    assert rows["eigensystem.ol"] == pytest.approx(paper, rel=1e-3)
    data, attrs = read_h5(finished / "results/models/N24.h5")
    assert attrs["N"] == 24 and attrs["beta"] == 2.044 and "git_revision" in attrs
    assert data["A"].shape == (50, 50)  # weak (config): 2N + 2 states


def test_the_run_writes_no_tracked_file_and_nothing_unignored(finished):
    """After the whole DAG the checkout is clean, so an
    artefact's git_revision never gets '+dirty' from the workflow's own writes."""
    changed = git(finished, "status", "--porcelain", "--untracked-files=all",
                  "--", ".", ":!config/changed.yaml")  # written by the rerun tests below
    assert changed == ""
    assert (finished / "results/tables/summary.md").stat().st_size > 1000


def test_noop_rerun(finished):
    assert planned_rules(snakemake(finished, "-n")) == {}


def test_changing_the_lqr_weight_reruns_only_what_depends_on_it(finished):
    config = with_config(finished, lambda c: c["lqr"].__setitem__("r", 100.0))
    rules = planned_rules(snakemake(finished, "-n", config=config))
    assert {"lqr", "lqr_bound", "linsim_lqr", "linsim_lqg", "table1", "table2"} <= set(rules)
    assert not {"model", "open_loop_bound", "lqr_sweep", "linsim_open_loop", "lqe"} & set(rules)


def test_changing_the_reynolds_number_rebuilds_the_models(finished):
    config = with_config(finished, lambda c: c["case"].__setitem__("reynolds", 4000.0))
    rules = planned_rules(snakemake(finished, "-n", config=config))
    assert rules["model"] == len({12, 16, 24})


def test_changing_the_cfd_grid_reruns_only_the_cfd_and_what_shows_it(finished):
    config = with_config(finished, lambda c: c["cfd"]["grid"].__setitem__("ny", 28))
    rules = planned_rules(snakemake(finished, "-n", config=config))
    # the production runs and the time-step studies (on cfd.grid); the grid studies' own
    # grids are unchanged
    assert rules["cfd_run"] == 8 and rules["cfd_dt_study"] == 16
    allowed = {"cfd_run", "cfd_dt_study", "table3", "cfd_convergence_table", "fig16", "fig17",
               "fig18", "fig19", "table_text", "summary", "all"}
    assert set(rules) <= allowed, set(rules) - allowed


def test_table3_shows_each_value_with_its_uncertainty_and_the_onset(finished, published):
    """Table 3's uncertainties from the convergence studies in the workflow."""
    with open(finished / "results/tables/table3.csv") as f:
        rows = {row["quantity"]: row for row in csv.DictReader(f)}
    window = yaml.safe_load((finished / "config/quick.yaml").read_text())["cfd"]["table_window"]
    n_fields = sum(len({"E_max", "t", "E_est_max", "t_est"} & set(row))
                   + (2 if row.get("unstable") else 0) for row in published["table3"])
    assert len(rows) == n_fields
    onset = rows["LQG.m10000.onset"]
    assert float(onset["paper"]) == published["nonlinear_text"]["onset_erratic"]
    assert f"LQG.m10000.E({window:g})" in rows
    for name, row in rows.items():
        if name.endswith(".onset"):
            continue  # the studies stop at the window: no uncertainty of the onset
        u = [float(row[k]) for k in ("u_grid", "u_dt", "u_total")]
        assert all(x >= 0 for x in u) and u[2] >= (u[0] + u[1]) * (1 - 1e-5), (name, u)
        gap = abs(float(row["reproduced"]) - float(row["paper"]))
        allowed = u[2] + float(row["paper_rounding"])
        assert row["exceeds"] == ("yes" if gap > allowed else "no"), name
    convergence = (finished / "results/tables/cfd_convergence.csv").read_text().splitlines()
    # two studies per peak field, and of E(window) of every run
    assert len(convergence) == 1 + 2 * (n_fields - 2 + len(published["table3"]))


def test_report_has_every_figure_with_its_caption(finished):
    result = snakemake(finished, "--report", "results/report.html")
    assert result.returncode == 0, result.stderr[-3000:]
    html = (finished / "results/report.html").read_text(errors="replace")
    # captions and notes of plots.common (mathtext becomes HTML formulas between the words)
    captions = ("Open-Loop Synchronic Transient Energy Bound", "LQG Transient Energy",
                "Under the doubling the paper", "State-projected")
    for caption in captions:
        assert caption in html


def test_a_copy_with_nothing_beside_it_plans_everything_and_a_target_only_what_it_needs(
        tmp_path):
    """Nothing the workflow reads lies outside the checkout (the shared quick run is such a
    copy too, and builds every table)."""
    work = copy_workflow(tmp_path)
    assert planned_rules(snakemake(work, "-n"))["all"] == 1
    rules = planned_rules(snakemake(work, "-n", "results/tables/table1.csv"))
    assert set(rules) == {"model", "open_loop_bound", "lqr", "lqr_bound", "linsim_open_loop",
                          "linsim_lqr", "table1"}


STAGE_DRIVER = """
import runpy, sys, warnings
from types import SimpleNamespace
from poiseuille_control import pipeline

def warn_and_fail(output):
    warnings.warn("a warning from the stage")
    raise ValueError("the stage failed")

pipeline.warn_and_fail = warn_and_fail
params = {"stage": "warn_and_fail"}
snakemake = SimpleNamespace(log=[sys.argv[1]], threads=1, input={}, output={"output": "x"},
                            params=SimpleNamespace(items=params.items, stage="warn_and_fail"))
runpy.run_path(sys.argv[2], init_globals={"snakemake": snakemake})
"""


def test_stage_script_logs_warnings_and_the_traceback(tmp_path):
    """The rule's log, which Snakemake shows on failure, has everything."""
    log = tmp_path / "stage.log"
    result = subprocess.run(
        [sys.executable, "-c", STAGE_DRIVER, str(log), str(REPO / "workflow/scripts/stage.py")],
        capture_output=True, text=True, timeout=120,
    )
    assert result.returncode != 0
    text = log.read_text()
    assert "a warning from the stage" in text
    assert "stage warn_and_fail failed" in text and "Traceback" in text
    assert "ValueError: the stage failed" in text


def test_a_bad_config_stops_the_dry_run_and_the_run_alike_with_one_line(tmp_path):
    """The wiring of config_checks (tested directly in test_config_checks): the same line in
    ``-n`` as in the real run, before any job, naming the key."""
    work = copy_workflow(tmp_path)
    config = with_config(work, lambda c: c["cfd"]["runs"].update(lqr=[2, 10000]))
    for args in (["-n"], []):
        result = snakemake(work, *args, config=config)
        assert result.returncode != 0
        # the real run has Snakemake's own "Config file ... is extended" line before ours
        assert result.stderr.strip().splitlines()[-1:] == [
            "config error: cfd.runs.lqr: [2, 10000] lacks 1, the run of Table 3's LQR row "
            "at 1 E_0"], result.stderr
        assert "Traceback" not in result.stderr
    assert [p.name for p in (work / "results").iterdir()] == ["README.md"]
