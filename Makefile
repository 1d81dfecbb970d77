# rlns: install, test, benchmark, reproduce the paper's tables.
PYTHON ?= python3.11
VENV   ?= .venv
BIN    := $(VENV)/bin
# The official CEC 2015 and CEC 2013 niching data is never committed: point at ../shared when present.
SHARED_DATA := $(abspath ../shared/cec2015_niching)
ifeq ($(origin RLNS_CEC2015_DATA), undefined)
  ifneq ($(wildcard $(SHARED_DATA)/input_data),)
    export RLNS_CEC2015_DATA := $(SHARED_DATA)
  endif
endif

SHARED_2013 := $(abspath ../shared/cec2013_niching/data)
ifeq ($(origin RLNS_CEC2013_DATA), undefined)
  ifneq ($(wildcard $(SHARED_2013)/optima.dat),)
    export RLNS_CEC2013_DATA := $(SHARED_2013)
  endif
endif

.PHONY: install lint test bench run reproduce-tables league baseline clean

# every extra by default (as .ci/run): the launcher tests (Ray, Slurm) run, none is skipped;
# EXTRAS=test installs the lean set (those two test files then skip, saying why)
EXTRAS ?= test,ray,slurm
install:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --upgrade pip
	$(BIN)/pip install -e ".[$(EXTRAS)]"

# ruff (the rule set: pyproject's [tool.ruff.lint]), then the layers (import-linter: [tool.importlinter])
lint:
	$(BIN)/ruff check .
	$(BIN)/lint-imports

# one worker per core (pytest-xdist), each test file on one worker (module fixtures built once);
# PYTEST_ARGS adds pytest options (e.g. -m "not slow")
PYTEST_ARGS ?=
test:
	$(BIN)/python -m pytest -n auto --dist loadfile $(PYTEST_ARGS)

bench:
	$(BIN)/python -m runners.bench
	$(BIN)/python -m tests.reference_speed

run:
	$(BIN)/rlns-run

SCALE ?= paper
reproduce-tables:
	$(BIN)/python -m runners.reproduce --scale $(SCALE)

# The CEC 2013 league table (results/tables/cec2013.md): every algorithm, 50 seeds, MaxFEs;
# SCALE=quick: 2 seeds at 2e4 evaluations. ALGORITHMS=ssa_rlns,cde selects a subset.
ALGORITHMS ?=
league:
	$(BIN)/python -m rlns.league --scale $(SCALE) $(if $(ALGORITHMS),--algorithms $(ALGORITHMS))

# Deliberately refresh the metrics baseline guarded by tests/test_regression.py.
baseline:
	$(BIN)/python -m runners.regression update

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis .benchmarks
