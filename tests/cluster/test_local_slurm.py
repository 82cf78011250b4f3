"""The workflow through a real SLURM: runs tests/cluster/run-local-slurm.sh.

It installs slurm-wlm and munge with apt and starts a private one-node cluster, so it runs
only where that is wanted: in CI (CI=true, as root) or when POISEUILLE_SLURM_TEST=1.
"""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

SCRIPT = Path(__file__).with_name("run-local-slurm.sh")
WANTED = os.environ.get("CI") == "true" or os.environ.get("POISEUILLE_SLURM_TEST") == "1"

# a workflow run: starts first under xdist; `make test-workflow` and CI, not `make test`
pytestmark = [pytest.mark.e2e, pytest.mark.full_run]


@pytest.mark.skipif(not WANTED, reason="set POISEUILLE_SLURM_TEST=1 (CI sets CI=true)")
@pytest.mark.skipif(os.geteuid() != 0 or not shutil.which("apt-get"),
                    reason="needs root on Debian")
def test_quick_subset_runs_through_slurm():
    result = subprocess.run(["bash", str(SCRIPT)], capture_output=True, text=True, timeout=1200)
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    assert "PASS" in result.stdout + result.stderr
