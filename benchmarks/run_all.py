"""Run every benchmark in this folder (``make bench``)."""

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).parent

for script in ("bench_linear.py", "bench_cfd.py", "bench_studies.py"):
    print(f"== {script}", flush=True)
    subprocess.run([sys.executable, str(HERE / script)], check=True)
