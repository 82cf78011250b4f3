"""`snakemake --lint` reports exactly the exceptions documented in workflow/README.md: a
new lint fails here, and so does a documented exception that no longer occurs.
The workflow files are snakefmt-formatted."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def documented_exceptions() -> set[str]:
    text = (REPO / "workflow" / "README.md").read_text()
    block = text.split("<!-- lint-exceptions:", 1)[1].split("<!-- lint-exceptions:end -->")[0]
    return set(re.findall(r"^- `(.+?)`", block, re.M))


@pytest.mark.slow
def test_snakemake_lint_reports_only_the_documented_exceptions():
    result = subprocess.run(
        [str(SNAKEMAKE), "--lint"], cwd=REPO, capture_output=True, text=True, timeout=300
    )
    out = result.stdout + result.stderr
    titles = set(re.findall(r"^\s+\* (.+?):$", out, re.M))
    assert result.returncode == (1 if titles else 0), out[-3000:]
    assert "Lints for" in out or "Congratulations" in out, out[-3000:]
    assert documented_exceptions(), "no exceptions found in workflow/README.md"
    assert titles == documented_exceptions(), out[-3000:]


def test_workflow_files_are_snakefmt_formatted():
    snakefmt = Path(sys.executable).with_name("snakefmt")
    result = subprocess.run([str(snakefmt), "--check", "Snakefile", "workflow"], cwd=REPO,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, (result.stdout + result.stderr)[-3000:]
