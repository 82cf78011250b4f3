# poiseuille_control — build / test / workflow entry points.
#
# From a clean clone:  `make test`  and  `make paper`  (each installs .venv first if needed).

SHELL       := bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= all

# Single-threaded BLAS/OpenMP for reproducible, non-oversubscribed test runs.
THREAD_ENV := OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

.PHONY: help install install-dns lock-dns test-dns bench-dns transition transition-quick test test-fast test-workflow verify paper quick readme studies studies-quick lint docs bench lock clean-results clean-venv

help:
	@echo "make test           install .venv (if needed) and run the tests of every stage, with the"
	@echo "                    workflow's wiring on a few targets (both cores, about 3 min)"
	@echo "make test-fast      the same without any workflow run and the slowest numerics (edit loop)"
	@echo "make test-workflow  the whole-workflow runs: quick paper, studies, faults, SLURM (CI runs it)"
	@echo "make paper          run the full workflow (config/config.yaml) into results/"
	@echo "make quick          run the reduced workflow (config/quick.yaml)"
	@echo "make readme         make paper, then copy its tables into docs/results.md"
	@echo "make verify         check every artefact of results/ (paper, quick and studies end with it)"
	@echo "make lint           ruff, snakefmt --check, snakemake --lint (exceptions: workflow/README.md)"
	@echo "make studies        maps over (alpha, beta), R scaling, robustness (results/studies/)"
	@echo "make studies-quick  the same at small N on coarse grids (config/quick.yaml)"
	@echo "make docs           build the API reference into docs/api/_build/html (warnings are errors)"
	@echo "make bench          run benchmarks/run_all.py"
	@echo "make lock           regenerate environment.lock from requirements.in"
	@echo "make clean-results  remove workflow output (keeps results/README.md)"
	@echo "make clean-venv     remove .venv"
	@echo "make install-dns    add the optional 3-D DNS environment (FFTW, Open MPI, Dedalus 3.0.5)"
	@echo "make test-dns       the DNS tests (tests/cfd/dns, one core)"
	@echo "make bench-dns      ms/step of the DNS on 1 and 2 MPI ranks"
	@echo "make lock-dns       regenerate environment-dns.lock from requirements-dns.in"
	@echo "make transition     transition thresholds by DNS bisection (config transition:, long)"
	@echo "make transition-quick  the same wiring on config/quick.yaml (one tiny run per job)"

install: $(STAMP)

# Environment: exactly what environment.lock says (hash-checked), plus this package
# installed editable without dependencies so nothing unhashed sneaks in.
$(STAMP): environment.lock pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --disable-pip-version-check --require-hashes -r environment.lock
	$(BIN)/python -m pip install --disable-pip-version-check --no-deps --no-build-isolation -e .
	@# bytecode once, so that the workflow's jobs (each a new interpreter) do not compile the
	@# package again when PYTHONDONTWRITEBYTECODE is set; an edited module just recompiles
	$(BIN)/python -m compileall -q src
	$(BIN)/python -c "import slycot, control, poiseuille_control; print('control', control.__version__)"
	touch $@

# On every core (pytest-xdist); tests/conftest.py keeps the tests of one module-scoped fixture
# (a workflow run, a large model) on one worker, so it is built once.
PYTEST := $(THREAD_ENV) $(BIN)/python -m pytest -n auto --dist loadgroup

test: $(STAMP)
	$(PYTEST) -m "not full_run"

test-fast: $(STAMP)
	$(PYTEST) -m "not e2e and not slow"

# What `make test` leaves out: every table and figure of the quick workflow and what a change
# reruns, the studies, the fault cases and the SLURM check (docs/performance.md says why).
test-workflow: $(STAMP)
	$(PYTEST) -m full_run

# Every run ends with the verify pass: damage a rerun cannot see (bytes changed with the
# modification time kept, an intermediate gone) is found here (docs/faults.md).
VERIFY := $(BIN)/python -m poiseuille_control verify results --configfile
CONFIG ?= config/config.yaml

paper: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --configfile config/config.yaml
	$(VERIFY) config/config.yaml

quick: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --configfile config/quick.yaml
	$(VERIFY) config/quick.yaml

# The studies beyond the paper (config `studies:`), then their report.
studies: $(STAMP)
	$(BIN)/snakemake studies --cores $(CORES) --configfile config/config.yaml
	$(BIN)/snakemake studies --cores $(CORES) --configfile config/config.yaml \
	  --report results/studies/report.html
	$(VERIFY) config/config.yaml

studies-quick: $(STAMP)
	$(BIN)/snakemake studies --cores $(CORES) --configfile config/quick.yaml
	$(VERIFY) config/quick.yaml

# Check every artefact of results/ (CONFIG: the configuration they were made with, for the
# repair command printed when one is bad).
verify: $(STAMP)
	$(VERIFY) $(CONFIG)

# The only step that writes a tracked file: docs/results.md's tables, from the paper config's
# summary (the DAG declares results/tables/summary.md and never touches docs/).
readme: paper
	$(BIN)/python -m poiseuille_control.report.readme --page docs/results.md --summary results/tables/summary.md

# The lint test checks that `snakemake --lint` reports only the exceptions documented in
# workflow/README.md, and that snakefmt leaves the workflow files unchanged.
lint: $(STAMP)
	$(BIN)/ruff check src tests workflow benchmarks research
	$(BIN)/snakefmt --check Snakefile workflow
	$(THREAD_ENV) $(BIN)/python -m pytest -q tests/test_lint.py

# The API reference (Sphinx: autodoc, autosummary, numpydoc), one page per layer and module,
# generated from the installed package; any warning fails the build.  The stubs autosummary
# writes (docs/api/_autosummary) and the output are git-ignored.
docs: $(STAMP)
	rm -rf docs/api/_autosummary
	$(THREAD_ENV) $(BIN)/sphinx-build -W --keep-going -q -b html docs/api docs/api/_build/html
	@echo "API reference: docs/api/_build/html/index.html"

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

# Resolve against PyPI only (ignore local pip.conf find-links / extra indexes), so every
# hash in the lock belongs to a file a fresh machine can download from PyPI.
lock: $(STAMP)
	env -u PIP_FIND_LINKS PIP_CONFIG_FILE=/dev/null \
	  $(BIN)/pip-compile --generate-hashes --allow-unsafe --strip-extras \
	  --output-file environment.lock requirements.in

clean-results:
	find results -mindepth 1 -maxdepth 1 ! -name README.md -exec rm -rf {} +

clean-venv:
	rm -rf $(VENV)

# Optional 3-D DNS (poiseuille_control.cfd.dns): Debian FFTW + Open MPI (apt-get as root),
# then Dedalus 3.0.5 and mpi4py built from their sdists without build isolation, every file
# hash-checked from environment-dns.lock (tools/install_dns.sh says how).  Nothing else needs it.
DNS_STAMP := $(VENV)/.installed-dns

install-dns: $(DNS_STAMP)

$(DNS_STAMP): $(STAMP) environment-dns.lock tools/install_dns.sh
	tools/install_dns.sh $(BIN)
	touch $@

test-dns: $(DNS_STAMP)
	$(THREAD_ENV) NUMEXPR_NUM_THREADS=1 $(BIN)/python -m pytest -p no:xdist -q tests/cfd/dns \
	  tests/workflow/test_transition_stage.py

bench-dns: $(DNS_STAMP)
	$(THREAD_ENV) NUMEXPR_NUM_THREADS=1 $(BIN)/python benchmarks/bench_dns.py

# Dedalus's metadata comes from its setup.py, which imports Cython, numpy and mpi4py: resolve
# without build isolation, in the venv that has them (make install-dns first).
lock-dns: $(DNS_STAMP)
	env -u PIP_FIND_LINKS PIP_CONFIG_FILE=/dev/null \
	  $(BIN)/pip-compile --generate-hashes --allow-unsafe --strip-extras --no-build-isolation \
	  --output-file environment-dns.lock requirements-dns.in

# Transition thresholds (config `transition:`, docs/transition.md): one bisection on E0 per
# (controller, disturbance), each a DNS per E0 on one core; a killed job resumes from its
# record.  Not part of `make paper` (it needs the DNS).
transition: $(DNS_STAMP)
	$(THREAD_ENV) NUMEXPR_NUM_THREADS=1 $(BIN)/snakemake transition --cores $(CORES) \
	  --configfile config/config.yaml
	$(VERIFY) config/config.yaml

transition-quick: $(DNS_STAMP)
	$(THREAD_ENV) NUMEXPR_NUM_THREADS=1 $(BIN)/snakemake transition --cores $(CORES) \
	  --configfile config/quick.yaml
	$(VERIFY) config/quick.yaml
