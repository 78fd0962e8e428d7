# Two commands set everything up on a fresh machine with python3 and make:
#   make lab    open the course in JupyterLab
#   make test   run the whole test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PORT   ?= 8888
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root)

.PHONY: lab test test-fast lint release handout bench clean help

help:
	@echo "make lab     start JupyterLab on the course (creates .venv with the runtime only on first use)"
	@echo "make test    run the whole test suite (adds the test and lint tools to .venv on first use)"
	@echo "make lint    run ruff"
	@echo "make release rebuild notebooks/ from solutions/ (and the stored cases from the suites)"
	@echo "make handout A=03_quaternions [OUT=handout-03_quaternions]  the class handout of an assignment"
	@echo "make bench   run the speed benchmarks"

# Two levels of install, each with its own stamp:
#   $(LAB_STAMP)   the course and its runtime (`pip install -e .`), for `make lab` and `make release`;
#   $(STAMP)       the runtime plus the test and lint tools (`pip install -e '.[dev]'`), for the rest.
# A level is (re)installed when its stamp is missing or older than pyproject.toml, and the whole
# virtual environment is rebuilt when it is missing or broken (e.g. moved). The test level contains
# the lab level, so `make lab` after `make test` installs nothing, and `make test` after `make lab`
# adds only the test and lint tools.
LAB_STAMP := $(VENV)/.installed-lab

# Shell commands that create .venv, or rebuild it when broken (e.g. moved).
VENV_READY := $(BIN)/python -c "import sys" >/dev/null 2>&1 || \
	{ rm -rf $(VENV) && $(PYTHON) -m venv $(VENV) && $(BIN)/python -m pip install --quiet --upgrade pip; }

$(LAB_STAMP): pyproject.toml
	@if [ $(STAMP) -nt pyproject.toml ] && $(BIN)/python -c "import sys" >/dev/null 2>&1; then \
		echo "$(VENV) already holds the course (installed by make test)"; \
	else \
		$(VENV_READY) && echo "pip install -e ." && $(BIN)/python -m pip install --quiet -e .; fi
	@touch $(LAB_STAMP)

# The tests run on the versions the Gradescope bundle pins (autograder/gradescope-constraints.txt), so that
# the pins are the tested versions whenever a dependency releases. To move to newer versions:
# `$(BIN)/python -m pip install -U -e '.[dev]'`, run the tests, then `$(BIN)/python -m autograder lock`.
$(STAMP): pyproject.toml autograder/gradescope-constraints.txt
	@$(VENV_READY)
	$(BIN)/python -m pip install --quiet -e '.[dev]' -c autograder/gradescope-constraints.txt
	@touch $(STAMP) $(LAB_STAMP)

lab: $(LAB_STAMP)
	$(BIN)/jupyter lab --ServerApp.root_dir=. --ServerApp.port=$(PORT) $(ROOT_FLAG) \
		--ServerApp.default_url=/lab/tree/notebooks

test: $(STAMP)
	$(BIN)/python -m pytest

test-fast: $(STAMP)
	$(BIN)/python -m pytest tests -m "not slow and not browser"

lint: $(STAMP)
	$(BIN)/ruff check artanim_ref autograder tests benchmarks

release: $(LAB_STAMP)
	$(BIN)/python -m autograder release

handout: $(LAB_STAMP)
	@test -n "$(A)" || { echo "usage: make handout A=03_quaternions [OUT=folder] [FORCE=1]"; exit 2; }
	$(BIN)/python -m autograder handout $(A) --out $(or $(OUT),handout-$(A)) $(if $(FORCE),--force)

bench: $(STAMP)
	for script in benchmarks/bench_*.py; do $(BIN)/python $$script || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info
