# forceasm — every target sets itself up: a fresh clone needs only python3.
#   make test       unit, property and golden-value tests
#   make reproduce  every claim, figure and the report under build/
#   make check-report  the report in headless Chromium (installed with apt-get when missing and root)
#   make bench      speed targets of the issues -> build/bench.csv
#   make sweep      the long Monte-Carlo sweeps (not part of reproduce; python -m forceasm sweep --help)
SHELL := /bin/bash
PYTHON3 ?= python3
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
PAPERS  := schimmels1992 schimmels1994 simunovic1979 pham1979
LIB     := $(shell find forceasm sims -name '*.py' -o -name '*.mplstyle')

.PHONY: all test reproduce bench claims clean lock sweep sweep-fixtures sweep-friction sweep-insertion sweep-bias sweep-unimate sweep-unimate-relinearized sweep-unimate-drift sweep-simunovic-mating sweep-simunovic-mating-compliant sweep-simunovic-mating-information sweep-worktable sweep-fixture-drake sweep-fixture-321 sweep-insertion-mujoco sweep-insertion-engines sweep-wrist-sensitivity sweep-wrist-unimate sweep-wrist-region-grid sweep-wrist-design sweep-wrist-design-plate sweep-wrist-design-plate-family unimate-experiment
.DELETE_ON_ERROR:
.SECONDEXPANSION:

all: test reproduce

$(STAMP): requirements.lock pyproject.toml
	test -x $(PY) || $(PYTHON3) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

# The suite runs in two processes (one a core: it keeps make test near its 5 minutes on a 2-core
# machine), a file's tests together (its module fixtures built once) except test_claims.py's,
# dealt out one by one (tests/conftest.py).
test: $(STAMP)
	$(PY) -m pytest -n 2 --dist loadgroup

# One stamp per paper, so `make -j2 reproduce` runs papers in parallel and an
# unchanged paper is not recomputed.
build/papers/%.json: $(STAMP) $(LIB) $$(shell find papers/$$* data/$$* -type f -not -path '*/__pycache__/*' 2>/dev/null)
	$(PY) -m forceasm reproduce --paper $* --no-report

build/report.html: $(PAPERS:%=build/papers/%.json)
	$(PY) -m forceasm report

reproduce: build/report.html
	$(PY) -m forceasm claims --check

# The report as a reader opens it: every link and anchor resolved on disk, then headless
# Chromium (no console error, every image decoded, the filters working) and a screenshot,
# build/report-screenshot.png; first the checker's own browser tests (skipped by make test).
# Chromium is $$CHROMIUM, or Debian's package, installed here when missing and running as root.
.PHONY: check-report
check-report: build/report.html
	@command -v chromium >/dev/null || command -v chromium-browser >/dev/null || [ -n "$$CHROMIUM" ] || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "installing Chromium (apt-get install chromium)"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	  else \
	    echo "check-report needs Chromium: install it (Debian: sudo apt-get install chromium) or set CHROMIUM=/path/to/chrome" >&2; \
	    exit 1; \
	  fi; }
	FORCEASM_BROWSER_TESTS=1 $(PY) -m pytest -q tests/test_report.py -k chromium
	$(PY) -m forceasm.report_check build/report.html

claims: $(STAMP)
	$(PY) -m forceasm claims

bench: $(STAMP)
	$(PY) -m forceasm bench

# Long sweeps, outside `make reproduce` (minutes to hours; progress on the terminal).
# One target per sweep of `python -m forceasm sweep --help` (the studies of sims/).
sweep: sweep-fixtures sweep-friction sweep-fixture-drake sweep-fixture-321 sweep-bias sweep-unimate sweep-unimate-relinearized sweep-unimate-drift sweep-simunovic-mating sweep-simunovic-mating-compliant sweep-simunovic-mating-information sweep-worktable sweep-insertion sweep-insertion-mujoco sweep-insertion-engines sweep-wrist-sensitivity sweep-wrist-unimate sweep-wrist-region-grid sweep-wrist-design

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

sweep-unimate-relinearized: $(STAMP)
	$(PY) -m forceasm sweep unimate-mc-relinearized

# Writes data/simunovic1979/results/unimate_drift.csv and its canaries (about 12 min on one loaded core).
sweep-unimate-drift: $(STAMP)
	$(PY) -m forceasm sweep unimate-drift

# The mating after the estimate, one Drake trial per Monte Carlo seed and belief (about 8 min on one core).
sweep-simunovic-mating: $(STAMP)
	$(PY) -m forceasm sweep simunovic-mating --workers 1

# The beliefs mated through the compliant hand (issue 26): mating_compliant_trials.csv and its canaries.
sweep-simunovic-mating-compliant: $(STAMP)
	$(PY) -m forceasm sweep simunovic-mating-compliant --workers 2

# The information curve (issue 26): Drake runs spanning the belief errors, mating_information.csv and its canaries.
sweep-simunovic-mating-information: $(STAMP)
	$(PY) -m forceasm sweep simunovic-mating-information --workers 2

sweep-worktable: $(STAMP)
	$(PY) -m forceasm sweep worktable

sweep-insertion: $(STAMP)
	$(PY) -m forceasm sweep insertion

sweep-wrist-design: $(STAMP)
	$(PY) -m forceasm sweep wrist-design --workers 1

sweep-wrist-design-plate: $(STAMP)
	$(PY) -m forceasm sweep wrist-design-plate --workers 1

sweep-wrist-design-plate-family: $(STAMP)
	$(PY) -m forceasm sweep wrist-design-plate-family

sweep-insertion-mujoco: $(STAMP)
	$(PY) -m forceasm sweep insertion-mujoco

sweep-insertion-engines: $(STAMP)
	$(PY) -m forceasm sweep insertion-engines

# the Drake design of the wrist-region study (runs drawn from the declared prior; resumes from the insertion cache);
# the Morris and Sobol indices are computed from it in make reproduce (figure ins-region-1)
sweep-wrist-sensitivity: $(STAMP)
	$(PY) -m forceasm sweep wrist-region

# the Unimate repeat in both readings over every drill-press peg (cached per cell)
sweep-wrist-unimate: $(STAMP)
	$(PY) -m forceasm sweep wrist-unimate

# the Drake maps of the dominant factors on a grid (diameter × lean, diameter × tilt stiffness)
sweep-wrist-region-grid: $(STAMP)
	$(PY) -m forceasm sweep wrist-region-grid

unimate-experiment: $(STAMP)
	$(PY) -m forceasm.sims.unimate

lock:
	rm -rf build/lockvenv && $(PYTHON3) -m venv build/lockvenv
	build/lockvenv/bin/pip install --quiet -r requirements.in
	{ echo "# Exact pins for Python 3.11 (x86_64 Linux). Regenerate with 'make lock'."; \
	  build/lockvenv/bin/pip freeze --all --exclude-editable | grep -v "^pip=="; } > requirements.lock.tmp && mv requirements.lock.tmp requirements.lock

clean:
	rm -rf build
