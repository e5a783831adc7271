# forceasm — every target sets itself up: a fresh clone needs only python3.
#   make test       unit, property and golden-value tests
#   make reproduce  every claim, figure and the report under build/
#   make bench      speed targets of the issues -> build/bench.csv
#   make sweep      the long Monte-Carlo sweeps (not part of reproduce; python -m forceasm sweep --help)
SHELL := /bin/bash
PYTHON3 ?= python3
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
PAPERS  := schimmels1992 schimmels1994 simunovic1979 pham1979
LIB     := $(shell find forceasm -name '*.py' -o -name '*.mplstyle')

.PHONY: all test reproduce bench claims clean lock sweep sweep-fixtures sweep-friction sweep-insertion sweep-bias sweep-unimate sweep-simunovic-mating sweep-worktable sweep-fixture-drake sweep-fixture-321 sweep-fast-contact unimate-experiment
.DELETE_ON_ERROR:
.SECONDEXPANSION:

all: test reproduce

$(STAMP): requirements.lock pyproject.toml
	test -x $(PY) || $(PYTHON3) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

test: $(STAMP)
	$(PY) -m pytest

# One stamp per paper, so `make -j2 reproduce` runs papers in parallel and an
# unchanged paper is not recomputed.
build/papers/%.json: $(STAMP) $(LIB) $$(shell find papers/$$* data/$$* -type f -not -path '*/__pycache__/*' 2>/dev/null)
	$(PY) -m forceasm reproduce --paper $* --no-report

build/report.html: $(PAPERS:%=build/papers/%.json)
	$(PY) -m forceasm report

reproduce: build/report.html
	$(PY) -m forceasm claims --check

claims: $(STAMP)
	$(PY) -m forceasm claims

bench: $(STAMP)
	$(PY) -m forceasm bench

# Long sweeps, outside `make reproduce` (minutes to hours; progress on the terminal).
sweep: sweep-fixtures sweep-friction sweep-fixture-drake sweep-fixture-321 sweep-bias sweep-unimate sweep-simunovic-mating sweep-worktable sweep-insertion sweep-fast-contact

sweep-fixtures: $(STAMP)
	$(PY) -m forceasm sweep fixtures

sweep-friction: $(STAMP)
	$(PY) -m forceasm sweep friction

sweep-fixture-drake: $(STAMP)
	$(PY) -m forceasm sweep fixture-drake

# Writes the committed table data/schimmels1992/results/fixture_321_sweep.csv (make reproduce reads it).
sweep-fixture-321: $(STAMP)
	$(PY) -m forceasm sweep fixture-321

sweep-bias: $(STAMP)
	$(PY) -m forceasm sweep bias

sweep-unimate: $(STAMP)
	$(PY) -m forceasm sweep unimate-mc

# The mating after the estimate, one Drake trial per Monte Carlo seed and belief (about 8 min on one core).
sweep-simunovic-mating: $(STAMP)
	$(PY) -m forceasm sweep simunovic-mating --workers 1

sweep-worktable: $(STAMP)
	$(PY) -m forceasm sweep worktable

sweep-insertion: $(STAMP)
	$(PY) -m forceasm sweep insertion

sweep-fast-contact: $(STAMP)
	$(PY) -m forceasm sweep fast-contact
	$(PY) -m forceasm sweep insertion-landed

unimate-experiment: $(STAMP)
	$(PY) -m forceasm.sims.unimate

lock:
	rm -rf build/lockvenv && $(PYTHON3) -m venv build/lockvenv
	build/lockvenv/bin/pip install --quiet -r requirements.in
	{ echo "# Exact pins for Python 3.11 (x86_64 Linux). Regenerate with 'make lock'."; \
	  build/lockvenv/bin/pip freeze --all --exclude-editable | grep -v "^pip=="; } > requirements.lock.tmp && mv requirements.lock.tmp requirements.lock

clean:
	rm -rf build
