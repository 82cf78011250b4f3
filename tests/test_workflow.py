"""The Snakemake workflow end to end on config/quick.yaml, and what a change reruns (issue 5).

Runs on a temporary copy of the workflow (Snakefile, workflow/, config/) beside a link to
../shared, so the checkout's results/ is never touched.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import pytest
import yaml

from poiseuille_control.artefacts import read_h5

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")

pytestmark = pytest.mark.e2e


def copy_workflow(root: Path) -> Path:
    work = root / "main"
    work.mkdir()
    for item in ("Snakefile", "workflow", "config"):
        src = REPO / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, work / item)
    (root / "shared").symlink_to(REPO.parent / "shared")
    return work


def snakemake(
    work: Path, *args: str, config: str = "config/quick.yaml"
) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(SNAKEMAKE), "--cores", "2", "--configfile", config, *args],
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
    assert table1[0] == "quantity,paper,reproduced,rel_error"
    assert len(table1) == 1 + 8
    rows = {line.split(",")[0]: float(line.split(",")[2]) for line in table1[1:]}
    paper = published["table1"]["eigensystem"]["ol"]
    assert rows["eigensystem.ol"] == pytest.approx(paper, rel=1e-3)
    data, attrs = read_h5(finished / "results/models/N24.h5")
    assert attrs["N"] == 24 and attrs["beta"] == 2.044 and "git_revision" in attrs
    assert data["A"].shape == (46, 46)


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
    assert rules["cfd_run"] == 8
    allowed = {"cfd_run", "table3", "cfd_grid_convergence_table", "fig16", "fig17", "fig18",
               "fig19", "table_text", "readme", "all"}
    assert set(rules) <= allowed, set(rules) - allowed


def test_report_has_every_figure_with_its_caption(finished):
    result = snakemake(finished, "--report", "results/report.html")
    assert result.returncode == 0, result.stderr[-3000:]
    html = (finished / "results/report.html").read_text(errors="replace")
    captions = ("Open-Loop Synchronic Transient Energy Bound", "LQG Transient Energy E vs Time")
    for caption in captions:
        assert caption in html


def test_killed_cfd_job_leaves_no_artefact_and_resumes_from_its_checkpoint(tmp_path):
    work = copy_workflow(tmp_path)
    target = "results/cfd/lqr_m1.h5"
    checkpoint = work / f"{target}.checkpoint.h5"
    long = with_config(work, lambda c: c["cfd"].update(t_end=1e5, checkpoint_every=200))
    proc = subprocess.Popen(
        [str(SNAKEMAKE), target, "--cores", "1", "--configfile", long], cwd=work,
        start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    deadline = time.time() + 300
    while not checkpoint.exists():
        assert proc.poll() is None and time.time() < deadline, "no checkpoint was written"
        time.sleep(0.2)
    time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGKILL)  # the worst case: no clean-up at all
    proc.wait()
    assert not (work / target).exists()
    with h5py.File(checkpoint) as f:
        t_resume = int(f.attrs["step"]) * float(f.attrs["dt"])
    t_end = t_resume + 2.0
    short = with_config(work, lambda c: c["cfd"].update(t_end=t_end, checkpoint_every=200))
    assert snakemake(work, "--unlock", config=short).returncode == 0
    result = snakemake(work, "--rerun-incomplete", target, config=short)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "resuming" in (work / "results/logs/cfd_lqr_m1.log").read_text()
    data, attrs = read_h5(work / target)
    assert data["t"][0] == 0.0 and data["t"][-1] == pytest.approx(t_end)
    assert attrs["status"] == "completed" and not checkpoint.exists()


def test_single_target_builds_only_what_table1_needs(tmp_path):
    work = copy_workflow(tmp_path)
    rules = planned_rules(snakemake(work, "-n", "results/tables/table1.csv"))
    assert set(rules) == {"model", "open_loop_bound", "lqr", "lqr_bound", "linsim_open_loop",
                          "linsim_lqr", "table1"}


@pytest.mark.parametrize(
    "change,needle",
    [
        (lambda c: c["lqr"].__setitem__("weight", 1.0), "lqr: Additional properties"),
        (lambda c: c["N"].__setitem__("production", 4), "N.production: 4 is less than"),
        (lambda c: c["lqe"].__setitem__("process_noise", "white"), "lqe.process_noise: 'white'"),
    ],
)
def test_bad_config_stops_with_one_line(tmp_path, change, needle):
    work = copy_workflow(tmp_path)
    result = snakemake(work, "-n", config=with_config(work, change))
    assert result.returncode != 0
    lines = [line for line in result.stderr.splitlines() if line.startswith("config error")]
    assert len(lines) == 1 and needle in lines[0], result.stderr
    assert not (work / "results").exists()
