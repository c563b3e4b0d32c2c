# flight_stack: two commands on a fresh machine, `make demo` and `make test`.
# Both create .venv and install every pinned dependency when missing.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.flight_stack-installed
BENCH_STAMP := $(VENV)/.flight_stack-bench-installed
DEV_STAMP := $(VENV)/.flight_stack-dev-installed
# pytest-xdist workers of `make test`: three on the 2-core machine, since most ROS tests wait on
# DDS and processes rather than compute (the first pass of a clean clone: 6 min 38 s with three).
# The incomplete lockstep bag that three workers and a CPU hog once produced was fly's end-of-run
# drain, since fixed at its root. TEST_WORKERS=0 runs in one process.
TEST_WORKERS ?= 3
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: all venv demo test test-unit lint bench soak clean

all: venv

venv: $(STAMP)

# pip compiles every installed module to bytecode one file after the other (~6,000 files, about
# 18 s of CPU, half of what the venv costs); --no-compile and one compileall over both cores
# afterwards does the same work in about half the wall time.
$(STAMP): requirements.txt constraints.txt setup.py setup.cfg pyproject.toml package.xml tools/venv_ament.py
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --no-compile --upgrade pip==26.0.1 setuptools==80.9.0 wheel==0.45.1
	$(PY) -m pip install --quiet --no-compile -r requirements.txt -c constraints.txt
	$(PY) -m pip install --quiet --no-compile --no-deps --no-build-isolation -e .
	$(PY) -m compileall -q -j 0 $(VENV)/lib >/dev/null
	$(PY) tools/venv_ament.py $(VENV)
	@touch $@

$(BENCH_STAMP): $(STAMP) requirements-bench.txt
	$(PY) -m pip install --quiet -r requirements-bench.txt -c constraints.txt
	@touch $@

$(DEV_STAMP): $(STAMP) requirements-dev.txt
	$(PY) -m pip install --quiet -r requirements-dev.txt -c constraints.txt
	@touch $@

demo: $(STAMP)
	$(VENV)/bin/flight-demo

# The whole suite: unit, ros and slow (test/conftest.py says which is which), in two passes: every
# test not marked `exclusive` on $(TEST_WORKERS) pytest-xdist workers, then the `exclusive` ones (wall-
# clock timing: the network-namespace links, the DDS flood budgets) in one plain process, as they
# were measured; both passes run, and the target fails if either does. The slowest tests of each
# pass are listed at its end (--durations), so the CI log says where its time goes. First,
# tools/warm_kernels.py fills numba's cache in two processes at once (a fresh clone has none, and
# the node processes of the first minutes would each compile the same kernels). The exclusive
# pass collects only the files that mark tests exclusive (EXCLUSIVE_FILES; test/conftest.py refuses
# an exclusive test whose file does not say so), not all ~90 modules again.
EXCLUSIVE_FILES = $(shell grep -rl --include='test_*.py' 'mark\.exclusive' test)
test: $(STAMP)
	@status=0; \
	$(PY) tools/warm_kernels.py b747 & warm=$$!; $(PY) tools/warm_kernels.py others || status=1; \
	wait $$warm || status=1; \
	$(PY) -m pytest -q -n $(TEST_WORKERS) --dist worksteal --durations=30 -m "not exclusive" test || status=1; \
	$(PY) -m pytest -q -p no:xdist --durations=10 -m exclusive $(or $(EXCLUSIVE_FILES),test) || status=1; \
	exit $$status

# In-process tests only (no node, no DDS): well under a minute.
test-unit: $(STAMP)
	$(PY) -m pytest -q test/unit

# ruff (lint and format check) over the tree, mypy over the two cores; configuration in pyproject.toml.
# All three run, so one report shows every finding; the target fails if any of them does.
lint: $(DEV_STAMP)
	@status=0; \
	$(VENV)/bin/ruff check . || status=1; \
	$(VENV)/bin/ruff format --check . || status=1; \
	$(VENV)/bin/mypy || status=1; \
	exit $$status

bench: $(BENCH_STAMP)
	@set -e; for b in bench/bench_*.py; do echo "== $$b"; $(PY) $$b; done

# 30-minute real-time soak (not part of `make test`); SOAK_MINUTES=... to shorten.
soak: $(STAMP)
	$(PY) tools/soak.py --minutes $${SOAK_MINUTES:-30} --realtime-priority $${SOAK_PRIORITY:-0}

clean:
	rm -rf $(VENV) build *.egg-info
