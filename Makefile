# Two commands set everything up on a fresh machine with python3 and make:
#   make lab    open the course in JupyterLab
#   make test   run the whole test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PORT   ?= 8888
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root)

.PHONY: lab test test-fast lint release bench clean help

help:
	@echo "make lab     start JupyterLab on the course (creates .venv on first use)"
	@echo "make test    run the whole test suite (unit, property, notebooks, autograder, browser)"
	@echo "make lint    run ruff"
	@echo "make release rebuild notebooks/ from solutions/"
	@echo "make bench   run the speed benchmarks"

# The virtual environment is rebuilt when missing, broken (e.g. moved) or
# older than pyproject.toml.
$(STAMP): pyproject.toml
	@if ! $(BIN)/python -c "import sys" >/dev/null 2>&1; then \
		rm -rf $(VENV) && $(PYTHON) -m venv $(VENV); fi
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

lab: $(STAMP)
	$(BIN)/jupyter lab --ServerApp.root_dir=. --ServerApp.port=$(PORT) $(ROOT_FLAG) \
		--ServerApp.default_url=/lab/tree/notebooks

test: $(STAMP)
	$(BIN)/python -m pytest

test-fast: $(STAMP)
	$(BIN)/python -m pytest tests -m "not slow and not browser"

lint: $(STAMP)
	$(BIN)/ruff check artanim_ref autograder tests benchmarks

release: $(STAMP)
	$(BIN)/python -m autograder release

bench: $(STAMP)
	for script in benchmarks/bench_*.py; do $(BIN)/python $$script || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info
