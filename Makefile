# Set-up on a fresh machine needs only Python >= 3.10 with venv and pip.
#   make run    create .venv if missing, install, run a case (CASE=..., ARGS=...), replacing
#               its earlier run in runs/<case name>/ (the command itself refuses to without --overwrite)
#   make test   create .venv if missing, install, run the fast test suite
#   make validate   the slow validation runs (figures in VALIDATION.md)
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CASE   ?= cases/dam_break.yaml
ARGS   ?=

.PHONY: install run test validate bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

run: $(STAMP)
	$(BIN)/wcsph-spim run $(CASE) --overwrite $(ARGS)

test: $(STAMP)
	$(BIN)/python -m pytest -q

validate: $(STAMP)
	$(BIN)/python -m pytest -q -m slow

bench: $(STAMP)
	$(BIN)/python scripts/bench_fluid.py --breakdown

clean:
	rm -rf runs .pytest_cache
