# flight_stack: two commands on a fresh machine, `make demo` and `make test`.
# Both create .venv and install every pinned dependency when missing.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.flight_stack-installed
BENCH_STAMP := $(VENV)/.flight_stack-bench-installed
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: all venv demo test bench soak clean

all: venv

venv: $(STAMP)

$(STAMP): requirements.txt constraints.txt setup.py setup.cfg package.xml tools/venv_ament.py
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip==26.0.1 setuptools==80.9.0 wheel==0.45.1
	$(PY) -m pip install --quiet -r requirements.txt -c constraints.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	$(PY) tools/venv_ament.py $(VENV)
	@touch $@

$(BENCH_STAMP): $(STAMP) requirements-bench.txt
	$(PY) -m pip install --quiet -r requirements-bench.txt -c constraints.txt
	@touch $@

demo: $(STAMP)
	$(VENV)/bin/flight-demo

test: $(STAMP)
	$(PY) -m pytest -q test

bench: $(BENCH_STAMP)
	@set -e; for b in bench/bench_*.py; do echo "== $$b"; $(PY) $$b; done

# 30-minute real-time soak (not part of `make test`); SOAK_MINUTES=... to shorten.
soak: $(STAMP)
	$(PY) tools/soak.py --minutes $${SOAK_MINUTES:-30} --realtime-priority $${SOAK_PRIORITY:-0}

clean:
	rm -rf $(VENV) build *.egg-info
